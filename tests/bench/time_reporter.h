#pragma once
// A console reporter that also keeps each benchmark's real time (ms in the benchmark's unit;
// the median when repeated), keyed "BM_Name" or "BM_Name/args", for the summaries the
// benchmarks print after their runs.
#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

class TimeReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> ms;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Iteration || r.aggregate_name == "median")
        ms[r.run_name.function_name + (r.run_name.args.empty() ? "" : "/" + r.run_name.args)] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
};

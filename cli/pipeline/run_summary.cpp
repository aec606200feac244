#include "cli/pipeline/run_summary.h"

#include <sys/resource.h>

#include "cli/pipeline/interrupt.h"
#include "cli/pipeline/stats_json.h"
#include "io/sequence.h"

namespace s3d::cli {
namespace {

nlohmann::json stage(double totalMs, size_t frames) {
  return {{"total", totalMs}, {"per_frame", frames ? totalMs / double(frames) : 0.0}};
}

}  // namespace

long long peakRssBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<long long>(usage.ru_maxrss) * 1024;  // Linux reports KiB
}

nlohmann::json runSummaryJson(const RunSummary& s) {
  const PipelineResult& p = s.pipeline;
  nlohmann::json failures = nlohmann::json::array();
  for (const FrameFailure& f : p.failures)
    failures.push_back({{"frame", f.frame}, {"file", f.file}, {"message", f.message}});
  nlohmann::json j;
  j["frames"] = {{"selected", s.selected}, {"done", p.done}, {"skipped", s.skipped},
                 {"failed", p.failures.size()}, {"not_run", p.notRun}};
  j["failures"] = failures;
  j["wall_s"] = s.wallS;
  j["fps"] = s.wallS > 0 ? double(p.done) / s.wallS : 0.0;
  j["stages_ms"] = {{"read", stage(p.totals.readMs, p.done)},
                    {"convert", stage(p.totals.convertMs, p.done)},
                    {"write", stage(p.totals.writeMs, p.done)}};
  j["peak_rss_bytes"] = s.peakRssBytes;
  j["peak_rss_mb"] = double(s.peakRssBytes) / (1024.0 * 1024.0);
  j["max_in_flight"] = s.maxInFlight;
  j["threads"] = s.threads;
  if (!s.chunk.empty()) j["chunk"] = s.chunk;
  j["exit_code"] = s.exitCode;
  j["done_frames"] = formatFrames(p.doneFrames);
  j["interrupted"] = p.interruptedBy != 0;
  if (p.interruptedBy) j["signal"] = signalName(p.interruptedBy);
  if (!s.autoConvergence.empty()) {
    nlohmann::json ac = nlohmann::json::array();
    for (const auto& [frame, used] : s.autoConvergence) {
      nlohmann::json e = autoConvergenceJson(used);
      e["frame"] = frame;
      ac.push_back(e);
    }
    j["auto_convergence"] = ac;
  }
  return j;
}

void printRunSummary(const RunSummary& s, std::FILE* out) {
  const PipelineResult& p = s.pipeline;
  const size_t n = p.done ? p.done : 1;
  std::fprintf(out, "%zu of %zu frames done, %zu skipped, %zu failed", p.done, s.selected,
               s.skipped, p.failures.size());
  if (p.notRun) std::fprintf(out, ", %zu not run", p.notRun);
  std::fprintf(out, " in %.2f s (%.2f fps)\n", s.wallS, s.wallS > 0 ? p.done / s.wallS : 0.0);
  std::fprintf(out, "per frame: read %.1f ms, convert %.1f ms, write %.1f ms; %zu in flight, "
               "%d threads; peak RSS %.0f MiB\n",
               p.totals.readMs / n, p.totals.convertMs / n, p.totals.writeMs / n, s.maxInFlight,
               s.threads, double(s.peakRssBytes) / (1024.0 * 1024.0));
  std::fflush(out);
}

}  // namespace s3d::cli

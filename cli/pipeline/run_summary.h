#pragma once
// The record of one batch run: what was done, skipped (resume), failed (and why), how long
// each stage took, and the peak memory. Written as JSON by --summary and printed short at
// the end of a run.

#include <cstddef>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/pipeline/pipeline.h"

namespace s3d::cli {

struct RunSummary {
  size_t selected = 0;  // frames of the run (after --frames and --chunk)
  size_t skipped = 0;   // complete before the run (--resume)
  PipelineResult pipeline;
  double wallS = 0;             // the whole run, seconds
  long long peakRssBytes = 0;   // of the process, at the end of the run
  size_t maxInFlight = 0;
  int threads = 0;
  std::string chunk;            // "I/N", empty without --chunk
  // 0 all done, 1 stopped by an error, 2 some frames failed, 128 + signal interrupted
  int exitCode = 0;
  // With --auto-convergence: per done frame, in frame order, what it used.
  std::vector<std::pair<int, AutoConvergenceUsed>> autoConvergence;
};

// The process's peak resident set so far (getrusage ru_maxrss), bytes.
long long peakRssBytes();

// Keys: frames {selected, done, skipped, failed, not_run}, failures [{frame, file, message}],
// wall_s, fps, stages_ms {read, convert, write: {total, per_frame}} (wall time of each stage,
// summed over done frames; stages of different frames overlap), peak_rss_bytes, peak_rss_mb,
// max_in_flight, threads, chunk (when given), exit_code, done_frames (this run's written
// frames as --frames text, e.g. "1-12,14"), interrupted (true when SIGINT or SIGTERM ended the
// run early) with signal ("SIGINT", "SIGTERM"), and with --auto-convergence
// auto_convergence [{frame, z_c | offset_px, frame_percentile, cut}].
nlohmann::json runSummaryJson(const RunSummary& s);

// A few lines for people: counts, time, fps, the stages' share, peak RSS.
void printRunSummary(const RunSummary& s, std::FILE* out);

}  // namespace s3d::cli

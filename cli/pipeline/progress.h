#pragma once
// Progress of a batch run on stderr: on a terminal one line redrawn in place
// ("frame 1012  37/48  77%  [#####...]  4.1 fps  ETA 0:03"); otherwise (a log file, a farm's
// output) plain lines, one every `every` frames and one for the last; quiet prints nothing.
// Errors are not progress: they are printed by whoever handles them.

#include <chrono>
#include <cstddef>
#include <cstdio>

namespace s3d::cli {

enum class ProgressMode { Bar, Lines, Quiet };

// Bar when `stream` is a terminal, else Lines; Quiet when asked.
ProgressMode progressModeFor(std::FILE* stream, bool quiet);

class Progress {
 public:
  // total: frames this run converts (skipped ones excluded); every >= 1 (Lines only).
  Progress(ProgressMode mode, size_t total, size_t every, std::FILE* out = stderr);

  // A frame finished (written or failed), in frame order. readMs.. are its stage times.
  void frameDone(int frame, bool failed, double readMs, double convertMs, double writeMs);

  // Ends the bar's line (so that what follows starts on a fresh line).
  void finish();

  // Prints a message (a failure under --keep-going) without breaking the bar.
  void message(const char* text);

 private:
  void drawBar(int frame);

  ProgressMode mode_;
  size_t total_, every_;
  std::FILE* out_;
  size_t finished_ = 0, failed_ = 0;
  std::chrono::steady_clock::time_point start_;
  bool barShown_ = false;
};

}  // namespace s3d::cli

#include "cli/pipeline/progress.h"

#include <unistd.h>

#include <algorithm>
#include <string>

namespace s3d::cli {
namespace {

// "m:ss" or "h:mm:ss".
std::string clock(double seconds) {
  const long s = seconds > 0 ? static_cast<long>(seconds + 0.5) : 0;
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

}  // namespace

ProgressMode progressModeFor(std::FILE* stream, bool quiet) {
  if (quiet) return ProgressMode::Quiet;
  return ::isatty(::fileno(stream)) ? ProgressMode::Bar : ProgressMode::Lines;
}

Progress::Progress(ProgressMode mode, size_t total, size_t every, std::FILE* out)
    : mode_(mode), total_(total), every_(std::max<size_t>(every, 1)), out_(out),
      start_(std::chrono::steady_clock::now()) {}

void Progress::frameDone(int frame, bool failed, double readMs, double convertMs, double writeMs) {
  ++finished_;
  failed_ += failed ? 1 : 0;
  if (mode_ == ProgressMode::Bar) {
    drawBar(frame);
  } else if (mode_ == ProgressMode::Lines && (finished_ % every_ == 0 || finished_ == total_)) {
    std::fprintf(out_, "frame %d (%zu/%zu)%s: read %.1f ms, convert %.1f ms, write %.1f ms\n",
                 frame, finished_, total_, failed ? " FAILED" : "", readMs, convertMs, writeMs);
    std::fflush(out_);
  }
}

void Progress::drawBar(int frame) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fps = elapsed > 0 ? finished_ / elapsed : 0;
  const double eta = fps > 0 ? (total_ - finished_) / fps : 0;
  const double share = total_ ? double(finished_) / total_ : 1;
  constexpr int kWidth = 24;
  const int filled = static_cast<int>(share * kWidth);
  std::string bar(filled, '#');
  bar.append(kWidth - filled, '.');
  std::string failed = failed_ ? "  " + std::to_string(failed_) + " failed" : "";
  std::fprintf(out_, "\r\033[Kframe %d  %zu/%zu  %3.0f%%  [%s]  %.1f fps  ETA %s%s", frame,
               finished_, total_, share * 100, bar.c_str(), fps, clock(eta).c_str(),
               failed.c_str());
  std::fflush(out_);
  barShown_ = true;
}

void Progress::message(const char* text) {
  if (barShown_) std::fprintf(out_, "\r\033[K");
  std::fprintf(out_, "%s\n", text);
  std::fflush(out_);
  barShown_ = false;
}

void Progress::finish() {
  if (barShown_) std::fprintf(out_, "\n");
  std::fflush(out_);
  barShown_ = false;
}

}  // namespace s3d::cli

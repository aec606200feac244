#include "cli/pipeline/pipeline.h"

#include <atomic>
#include <cassert>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include <tbb/parallel_pipeline.h>

namespace s3d::cli {
namespace {

constexpr size_t kNone = std::numeric_limits<size_t>::max();

// One frame in flight: its position in the run and what went wrong with it.
struct Slot {
  size_t position = 0;
  ConvertedFrame f;
  std::exception_ptr error;
};

// The recycled slots. Tokens never outnumber slots (parallel_pipeline admits at most
// maxInFlight), so take() always finds one; the mutex guards two serial stages' hand-offs.
class SlotPool {
 public:
  explicit SlotPool(size_t n) {
    for (size_t i = 0; i < n; ++i) free_.push_back(std::make_unique<Slot>());
  }
  std::unique_ptr<Slot> take() {
    std::lock_guard lock(mutex_);
    assert(!free_.empty());
    auto s = std::move(free_.back());
    free_.pop_back();
    s->error = nullptr;
    s->f.times = {};
    return s;
  }
  void give(std::unique_ptr<Slot> s) {
    std::lock_guard lock(mutex_);
    free_.push_back(std::move(s));
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<Slot>> free_;
};

// The smallest position that failed so far (kNone: none), raised only downwards.
void lowerTo(std::atomic<size_t>& first, size_t position) {
  size_t seen = first.load();
  while (position < seen && !first.compare_exchange_weak(seen, position)) {
  }
}

// The what() of an exception, for the failure record.
std::string messageOf(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown error";
  }
}

// One run of the three stages. The serial stages own nextPosition_, inputEnded_, stopped_
// and result_; firstFailed_ is atomic because the parallel stage lowers it too. Without
// keepGoing, frames after the first failure are not started (read, convert) or not
// written; frames before it always finish.
class PipelineRun {
 public:
  PipelineRun(std::span<const int> frames, const PipelineStages& stages, const PipelineOptions& options,
              const FrameDone& onDone)
      : frames_(frames), stages_(stages), options_(options), onDone_(onDone),
        pool_(options.maxInFlight) {}

  PipelineResult run() {
    tbb::parallel_pipeline(
        options_.maxInFlight,
        tbb::make_filter<void, Slot*>(tbb::filter_mode::serial_in_order,
                                      [this](tbb::flow_control& fc) { return read(fc); }) &
            tbb::make_filter<Slot*, Slot*>(tbb::filter_mode::parallel,
                                           [this](Slot* s) { return convert(s); }) &
            tbb::make_filter<Slot*, void>(tbb::filter_mode::serial_in_order,
                                          [this](Slot* s) { write(s); }));
    // Listed frames never read because the run stopped or was interrupted.
    if ((stopped_ || result_.interruptedBy) && nextPosition_ < frames_.size())
      result_.notRun += frames_.size() - nextPosition_;
    return std::move(result_);
  }

 private:
  bool stoppedBefore(size_t position) const {
    return !options_.keepGoing && firstFailed_.load() < position;
  }

  // The frame at a position: the list's, then (toEnd) the ones after firstUnlisted.
  int frameAt(size_t position) const {
    return position < frames_.size() ? frames_[position]
                                     : options_.firstUnlisted + int(position - frames_.size());
  }

  // Runs one stage on the slot's frame; an exception marks the slot failed.
  template <class Stage>
  void guarded(Slot& s, Stage&& stage) {
    try {
      stage();
    } catch (...) {
      s.error = std::current_exception();
      lowerTo(firstFailed_, s.position);
    }
  }

  // Serial, in order: the next frame in a free slot, or a stop at the end of the list, the
  // end of the input, after a stopping failure, or at an interruption (asked only when there
  // is a frame left to read: a run whose last frame is read is not cut short).
  Slot* read(tbb::flow_control& fc) {
    const size_t position = nextPosition_;
    const bool listed = position < frames_.size();
    if (inputEnded_ || (!listed && !options_.toEnd) || stoppedBefore(position)) {
      fc.stop();
      return nullptr;
    }
    if (options_.interrupted) {
      if (const int signal = options_.interrupted()) {
        result_.interruptedBy = signal;
        fc.stop();
        return nullptr;
      }
    }
    std::unique_ptr<Slot> s = pool_.take();
    s->position = position;
    bool gotFrame = true;
    guarded(*s, [&] { gotFrame = stages_.read(frameAt(position), s->f); });
    if (!gotFrame) {
      inputEnded_ = true;
      pool_.give(std::move(s));
      fc.stop();
      return nullptr;
    }
    ++nextPosition_;
    return s.release();
  }

  // Parallel: several frames at once.
  Slot* convert(Slot* s) {
    if (s->error || stoppedBefore(s->position)) return s;
    guarded(*s, [&] { stages_.convert(s->f); });
    return s;
  }

  // Serial, in order: writes the frame, records it as done or failed, frees the slot.
  void write(Slot* raw) {
    std::unique_ptr<Slot> s(raw);
    if (stopped_) {
      ++result_.notRun;
    } else {
      if (!s->error) guarded(*s, [&] { stages_.write(s->f); });
      if (s->error)
        recordFailure(*s);
      else
        recordDone(*s);
    }
    pool_.give(std::move(s));
  }

  void recordFailure(const Slot& s) {
    result_.failures.push_back({s.f.frame, s.f.colorFile, messageOf(s.error), s.error});
    onDone_(s.f, &result_.failures.back());
    stopped_ = !options_.keepGoing;
  }

  void recordDone(const Slot& s) {
    ++result_.done;
    result_.doneFrames.push_back(s.f.frame);
    result_.totals.readMs += s.f.times.readMs;
    result_.totals.convertMs += s.f.times.convertMs;
    result_.totals.writeMs += s.f.times.writeMs;
    onDone_(s.f, nullptr);
  }

  std::span<const int> frames_;
  const PipelineStages& stages_;
  const PipelineOptions& options_;
  const FrameDone& onDone_;
  SlotPool pool_;
  PipelineResult result_;
  std::atomic<size_t> firstFailed_{kNone};
  size_t nextPosition_ = 0;
  bool inputEnded_ = false;
  bool stopped_ = false;  // the write stage has reported a stopping failure
};

}  // namespace

PipelineResult runPipeline(std::span<const int> frames, const PipelineStages& stages,
                           const PipelineOptions& options, const FrameDone& onDone) {
  assert(options.maxInFlight >= 1);
  return PipelineRun(frames, stages, options, onDone).run();
}

}  // namespace s3d::cli

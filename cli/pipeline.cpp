#include "cli/pipeline.h"

#include <atomic>
#include <cassert>
#include <limits>
#include <memory>
#include <mutex>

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

}  // namespace

PipelineResult runPipeline(std::span<const int> frames, const PipelineStages& stages,
                           const PipelineOptions& options, const FrameDone& onDone) {
  assert(options.maxInFlight >= 1);
  SlotPool pool(options.maxInFlight);
  PipelineResult result;
  // Without keepGoing, frames after the first failure are not started (read, convert) or
  // not written; frames before it always finish.
  std::atomic<size_t> firstFailed{kNone};
  const bool stopOnFailure = !options.keepGoing;
  auto stoppedBefore = [&](size_t position) {
    return stopOnFailure && firstFailed.load() < position;
  };
  size_t nextPosition = 0;
  bool inputEnded = false;

  auto read = [&](tbb::flow_control& fc) -> Slot* {
    const size_t position = nextPosition;
    const bool listed = position < frames.size();
    if (inputEnded || (!listed && !options.toEnd) || stoppedBefore(position)) {
      fc.stop();
      return nullptr;
    }
    const int frame =
        listed ? frames[position] : options.firstUnlisted + int(position - frames.size());
    std::unique_ptr<Slot> s = pool.take();
    s->position = position;
    try {
      if (!stages.read(frame, s->f)) {
        inputEnded = true;
        pool.give(std::move(s));
        fc.stop();
        return nullptr;
      }
    } catch (...) {
      s->error = std::current_exception();
      lowerTo(firstFailed, position);
    }
    ++nextPosition;
    return s.release();
  };

  auto convert = [&](Slot* s) -> Slot* {
    if (s->error || stoppedBefore(s->position)) return s;
    try {
      stages.convert(s->f);
    } catch (...) {
      s->error = std::current_exception();
      lowerTo(firstFailed, s->position);
    }
    return s;
  };

  bool stopped = false;  // the write stage has reported a stopping failure
  auto write = [&](Slot* raw) {
    std::unique_ptr<Slot> s(raw);
    if (stopped) {
      ++result.notRun;
    } else {
      if (!s->error) {
        try {
          stages.write(s->f);
        } catch (...) {
          s->error = std::current_exception();
          lowerTo(firstFailed, s->position);
        }
      }
      if (s->error) {
        FrameFailure failure{s->f.frame, s->f.colorFile, "", s->error};
        try {
          std::rethrow_exception(s->error);
        } catch (const std::exception& e) {
          failure.message = e.what();
        } catch (...) {
          failure.message = "unknown error";
        }
        result.failures.push_back(failure);
        onDone(s->f, &result.failures.back());
        stopped = stopOnFailure;
      } else {
        ++result.done;
        result.totals.readMs += s->f.times.readMs;
        result.totals.convertMs += s->f.times.convertMs;
        result.totals.writeMs += s->f.times.writeMs;
        onDone(s->f, nullptr);
      }
    }
    pool.give(std::move(s));
  };

  tbb::parallel_pipeline(
      options.maxInFlight,
      tbb::make_filter<void, Slot*>(tbb::filter_mode::serial_in_order, read) &
          tbb::make_filter<Slot*, Slot*>(tbb::filter_mode::parallel, convert) &
          tbb::make_filter<Slot*, void>(tbb::filter_mode::serial_in_order, write));
  // Listed frames never read because the run stopped.
  if (stopped && nextPosition < frames.size()) result.notRun += frames.size() - nextPosition;
  return result;
}

}  // namespace s3d::cli

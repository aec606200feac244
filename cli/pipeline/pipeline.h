#pragma once
// The batch pipeline of `s3d convert`: read in order -> convert in parallel -> write in
// order (oneTBB parallel_pipeline), with at most `maxInFlight` frames alive at once. Each
// frame travels in a ConvertedFrame taken from a pool of maxInFlight, returned after its
// write: eye planes and staging buffers are allocated (and page-faulted) once per slot, not
// once per frame, so memory stays flat over any clip length.
//
// Errors never unwind through the pipeline (that would drop frames already read but not
// yet written): a failing stage marks its frame, and the write stage, in frame order,
// reports it. Without keepGoing the first failure stops the run: no frame after it is read
// (or, already in flight, written), and every frame before it is complete.
//
// An interruption (options.interrupted, asked by the read stage before each frame) ends the
// input as if the list ended there: the frames already read are converted and written, no
// frame after them is read, and the result says which signal it was.

#include <cstddef>
#include <exception>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "cli/pipeline/frame_job.h"

namespace s3d::cli {

struct PipelineStages {
  // Serial, in order: reads `frame` into f; false = the input ended (stop quietly).
  std::function<bool(int frame, ConvertedFrame& f)> read;
  std::function<void(ConvertedFrame& f)> convert;  // parallel: several frames at once
  std::function<void(ConvertedFrame& f)> write;    // serial, in order
};

struct FrameFailure {
  int frame = 0;
  std::string file;     // the frame's input (color) file
  std::string message;  // the exception's what(): names file, frame and problem
  std::exception_ptr error;
};

struct PipelineOptions {
  size_t maxInFlight = 3;  // >= 1
  bool keepGoing = false;  // a failed frame is reported and skipped; the run goes on
  bool toEnd = false;      // after the list, go on reading frames firstUnlisted, +1, ... until
  int firstUnlisted = 0;   // read() returns false
  // Asked before each frame is read: nonzero (the signal received) ends the input there.
  // Empty: never interrupted.
  std::function<int()> interrupted;
};

// Called in the write stage (serial, in frame order) after each frame: failure is null for
// a written frame.
using FrameDone = std::function<void(const ConvertedFrame& f, const FrameFailure* failure)>;

struct PipelineResult {
  size_t done = 0;
  std::vector<int> doneFrames;  // the done frames, in frame order
  size_t notRun = 0;  // listed frames not converted because a failure or an interruption stopped the run
  std::vector<FrameFailure> failures;  // in frame order
  FrameTimes totals;                   // summed over done frames
  int interruptedBy = 0;               // the signal that ended the input early, or 0
};

// Runs the stages over `frames` (processed in list order). Returns when every frame is
// written, failed, (after a stopping failure) dropped or (after an interruption) not read;
// never throws for a frame's error.
PipelineResult runPipeline(std::span<const int> frames, const PipelineStages& stages,
                           const PipelineOptions& options, const FrameDone& onDone);

}  // namespace s3d::cli

// s3d convert: frames (color + depth; an image, an image sequence or a video) in, left/right
// eyes out in the chosen layout (image files or a video), through the batch pipeline:
// progress, a run summary, --resume, --keep-going and --chunk for a render farm.
// Exit codes: 0 every frame done, 1 an error stopped the run (main prints it), 2 some frames
// failed under --keep-going (each reported) and the others are done.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numeric>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "cli/chunk.h"
#include "cli/commands.h"
#include "cli/diagnostics_output.h"
#include "cli/frame_input.h"
#include "cli/frame_job.h"
#include "cli/pipeline.h"
#include "cli/progress.h"
#include "cli/resume.h"
#include "cli/run_summary.h"
#include "cli/stats_json.h"
#include "cli/stereo_options.h"
#include "cli/temporal_stage.h"
#include "cli/video_output.h"
#include "io/sequence.h"

namespace s3d::cli {
namespace {

struct ConvertOptions {
  StereoOptions stereo;
  TemporalOptions temporal;
  std::string output;  // pattern: %V / %v, # / %04d; or a video file
  std::optional<Layout> layout;
  std::optional<PixelType> pixelType;
  ExrCompression compression = ExrCompression::Zip;
  std::string diagnosticsDir;
  std::string statsPath;
  // Batch:
  std::optional<size_t> maxInFlight;
  std::optional<Chunk> chunk;
  std::string chunkText;
  bool resume = false;
  bool keepGoing = false;
  std::string summaryPath;
  bool quiet = false;
  size_t progressEvery = 1;
  std::string codec;
  std::optional<double> fps;
};

int effectiveThreads() {
  return static_cast<int>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

// The frames this run converts, after --frames and --chunk. A video without --frames lists
// the frames its container reports; toEnd stays set (read on past an estimate that was
// short) unless a chunk needs the list to be final.
std::vector<int> selectedFrames(const ConvertOptions& o, FramePlan& plan, const FrameInput& input) {
  std::vector<int> frames = plan.frames;
  if (plan.toEnd) {
    frames.resize(static_cast<size_t>(std::max(input.videoFrameCount(), 0)));
    std::iota(frames.begin(), frames.end(), 0);
    if (o.chunk) plan.toEnd = false;
  }
  if (o.chunk) frames = chunkFrames(frames, *o.chunk);
  return frames;
}

int runConvert(ConvertOptions& o) {
  const auto started = std::chrono::steady_clock::now();
  const auto threadLimit = limitThreads(o.stereo);
  validateStereoOptions(o.stereo);
  FramePlan plan = planFrames(o.stereo);
  const bool videoOut = isVideoFile(o.output);
  const std::vector<EyeView> eyes = eyeViews(o.stereo.source, o.stereo.eyes, o.stereo.flat);
  if (videoOut && (hasFrameField(o.output) || hasViewField(o.output)))
    throw OptionError("the output '" + o.output + "' is a video: it takes no frame or view field");
  if (!videoOut) checkOutputPattern(o.output, plan.sequence);
  const Layout layout = resolveLayout(o.layout, o.output, eyes.size(), o.pixelType);
  if (videoOut) checkVideoLayout(layout, eyes.size(), o.output);
  if (videoOut && o.keepGoing)
    throw OptionError("--keep-going cannot skip frames of a video output ('" + o.output + "')");
  // Temporal state would need the frames already done re-read (see temporal_stage.h).
  if (o.resume && o.temporal.any())
    throw OptionError("--resume cannot rebuild the state of --smooth-depth / --auto-convergence "
                      "from the frames already done: run without --resume (or per --chunk)");

  ReprojectSettings settings = o.stereo.settings;
  // Window violations need the parallax plane, so statistics imply the diagnostic planes.
  settings.diagnostics = !o.diagnosticsDir.empty() || !o.statsPath.empty();
  settings.stats = settings.diagnostics;

  FrameInput input(o.stereo, plan);
  const std::vector<int> selected = selectedFrames(o, plan, input);
  const OutputSet outputs{layout, o.output, eyes, o.diagnosticsDir, plan.sequence};
  std::vector<int> todo;
  if (o.resume && videoOut && std::filesystem::exists(o.output)) {
    plan.toEnd = false;  // the video is whole: nothing to do
  } else {
    for (int frame : selected) {
      if (!o.resume || videoOut) {
        todo.push_back(frame);
      } else if (!frameComplete(outputs, frame)) {
        removeStaleTemporaries(outputs, frame);  // a killed run's leftovers of this frame
        todo.push_back(frame);
      }
    }
  }

  RunSummary summary;
  summary.threads = effectiveThreads();
  summary.maxInFlight = o.maxInFlight.value_or(static_cast<size_t>(summary.threads) + 1);
  summary.selected = selected.size();
  summary.skipped = selected.size() - todo.size();
  summary.chunk = o.chunkText;

  const bool chatty = plan.sequence && !o.quiet;
  Progress progress(progressModeFor(stderr, !chatty), todo.size(), o.progressEvery);
  std::optional<VideoOutput> video;
  if (videoOut)
    video.emplace(o.output, o.codec, o.fps.value_or(plan.video && input.videoFps() > 0 ? input.videoFps() : 24));

  PipelineStages stages;
  TemporalState temporal;  // fresh for this run (a chunk is a run)
  stages.read = [&](int frame, ConvertedFrame& f) {
    if (!input.read(frame, f)) return false;
    applyTemporal(f, temporal, o.temporal, o.stereo);  // serial, in frame order
    return true;
  };
  stages.convert = [&](ConvertedFrame& f) {
    reprojectFrame(f, o.stereo, settings);
    packLayout(f, layout);
    if (videoOut) prepareVideoPicture(f, layout);
  };
  stages.write = [&](ConvertedFrame& f) {
    if (video)
      video->write(f);
    else
      writeLayout(f, layout, o.output, o.pixelType, o.compression);
    if (!o.diagnosticsDir.empty()) writeDiagnostics(f, o.diagnosticsDir);
  };
  nlohmann::json frameStats = nlohmann::json::array();
  auto onDone = [&](const ConvertedFrame& f, const FrameFailure* failure) {
    if (!failure && !o.statsPath.empty()) frameStats.push_back(frameStatsJson(f));
    if (!failure && f.autoConvergence) summary.autoConvergence.emplace_back(f.frame, *f.autoConvergence);
    progress.frameDone(f.frame, failure != nullptr, f.times.readMs, f.times.convertMs,
                       f.times.writeMs);
    if (failure && o.keepGoing)  // without --keep-going main reports the error
      progress.message(("s3d: frame " + std::to_string(failure->frame) + " failed (" +
                        failure->file + "): " + failure->message).c_str());
  };
  PipelineOptions popts;
  popts.maxInFlight = summary.maxInFlight;
  popts.keepGoing = o.keepGoing;
  popts.toEnd = plan.toEnd;
  popts.firstUnlisted = selected.empty() ? 0 : selected.back() + 1;
  summary.pipeline = runPipeline(todo, stages, popts, onDone);
  progress.finish();

  const PipelineResult& result = summary.pipeline;
  const bool stopped = !result.failures.empty() && !o.keepGoing;
  if (video && !stopped) video->close();  // a stopped run leaves no partial video
  if (!stopped && !o.statsPath.empty() && !frameStats.empty())
    writeJsonFile(o.statsPath, {{"frames", frameStats}}, frameStats.back()["frame"].get<int>());
  summary.exitCode = stopped ? 1 : result.failures.empty() ? 0 : 2;
  summary.wallS = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  summary.peakRssBytes = peakRssBytes();
  if (!o.summaryPath.empty())
    writeJsonFile(o.summaryPath, runSummaryJson(summary), todo.empty() ? 0 : todo.back());
  if (chatty) printRunSummary(summary, stderr);
  if (stopped) std::rethrow_exception(result.failures.front().error);
  return summary.exitCode;
}

}  // namespace

Command addConvertCommand(CLI::App& root) {
  auto o = std::make_shared<ConvertOptions>();
  CLI::App* app = root.add_subcommand(
      "convert",
      "Synthesize stereo eyes from color + depth frames (images, sequences or video).\n"
      "Exit codes: 0 all frames done, 1 an error stopped the run, 2 some frames failed "
      "(--keep-going)");
  addStereoOptions(*app, o->stereo);
  addTemporalOptions(*app, o->temporal);
  addEnumOption(*app, "--packed", o->stereo.packed,
                {{"sbs", PackedDepth::SideBySide}, {"tb", PackedDepth::TopBottom}},
                "A video with color and depth in one picture: color left | depth right (sbs) "
                "or color over depth (tb)");
  app->add_option("-o,--output", o->output,
                  "Output file or pattern (%V / %v view, # / %04d frame), or a video file "
                  "(.mp4, .mkv, .avi, .mov, ...)")
      ->required();
  addEnumOption(*app, "--layout", o->layout,
                {{"separate", Layout::Separate}, {"stereo-exr", Layout::StereoExr},
                 {"sbs", Layout::Sbs}, {"sbs-half", Layout::SbsHalf}, {"tb", Layout::Tb},
                 {"tb-half", Layout::TbHalf}, {"anaglyph", Layout::Anaglyph}},
                "Output layout (default: separate with %V, stereo-exr for .exr, else sbs)");
  addEnumOption(*app, "--pixel-type", o->pixelType,
                {{"half", PixelType::Half}, {"float", PixelType::Float},
                 {"uint8", PixelType::UInt8}, {"uint16", PixelType::UInt16}},
                "Stored pixel type (default from the extension)");
  addEnumOption(*app, "--exr-compression", o->compression,
                {{"none", ExrCompression::None}, {"rle", ExrCompression::Rle}, {"zips", ExrCompression::Zips},
                 {"zip", ExrCompression::Zip}, {"piz", ExrCompression::Piz}, {"pxr24", ExrCompression::Pxr24},
                 {"b44", ExrCompression::B44}, {"dwaa", ExrCompression::Dwaa}, {"dwab", ExrCompression::Dwab}},
                "EXR compression (default zip; piz writes faster on any content, files ~40% larger; "
                "pxr24, b44, dwaa, dwab are lossy)");
  app->add_option("--diagnostics", o->diagnosticsDir,
                  "Folder for per-eye diagnostics images and stats JSON");
  app->add_option("--stats", o->statsPath, "JSON file with per-frame statistics");
  app->add_option("--max-in-flight", o->maxInFlight,
                  "Frames in the pipeline at once (default threads + 1)")
      ->check(CLI::Range(1, 256));
  app->add_option_function<std::string>(
         "--chunk",
         [o](const std::string& t) {
           o->chunk = parseChunk(t);
           o->chunkText = t;
         },
         "Farm share I/N (1-based): the I-th of N contiguous parts of the selected frames")
      ->check(parsedCheck(parseChunk, "I/N"));
  app->add_flag("--resume", o->resume, "Skip frames whose output files all exist");
  app->add_flag("--keep-going", o->keepGoing,
                "Report a bad frame and go on with the others (exit code 2)");
  app->add_option("--summary", o->summaryPath, "JSON file with the run's summary");
  app->add_flag("-q,--quiet", o->quiet, "Print nothing but errors");
  app->add_option("--progress-every", o->progressEvery,
                  "Without a terminal: a progress line every N frames (default 1)")
      ->check(CLI::Range(1, 1 << 30));
  app->add_option("--codec", o->codec, "Video output codec FOURCC (default: by container)");
  app->add_option("--fps", o->fps, "Video output frame rate (default: the input video's, or 24)")
      ->check(CLI::PositiveNumber);
  return {app, [o] { return runConvert(*o); }};
}

}  // namespace s3d::cli

// s3d convert: frames (color + depth) in, left/right eyes out in the chosen layout, with
// optional diagnostics per frame and a statistics file for the run.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/diagnostics_output.h"
#include "cli/frame_job.h"
#include "cli/stats_json.h"
#include "cli/stereo_options.h"

namespace s3d::cli {
namespace {

struct ConvertOptions {
  StereoOptions stereo;
  std::string output;  // pattern: %V / %v, # / %04d
  std::optional<Layout> layout;
  std::optional<PixelType> pixelType;
  std::string diagnosticsDir;
  std::string statsPath;
};

int runConvert(const ConvertOptions& o) {
  const auto threads = limitThreads(o.stereo);
  validateStereoOptions(o.stereo);
  const FramePlan plan = planFrames(o.stereo);
  checkOutputPattern(o.output, plan.sequence);
  const Layout layout = resolveLayout(o.layout, o.output,
                                      eyeViews(o.stereo.source, o.stereo.eyes).size(), o.pixelType);

  ReprojectSettings settings = o.stereo.settings;
  // Window violations need the parallax plane, so statistics imply the diagnostic planes.
  settings.diagnostics = !o.diagnosticsDir.empty() || !o.statsPath.empty();
  settings.stats = settings.diagnostics;

  nlohmann::json frames = nlohmann::json::array();
  const size_t count = plan.frames.size();
  for (size_t i = 0; i < count; ++i) {
    const int frame = plan.frames[i];
    ConvertedFrame f = convertFrame(o.stereo, plan, frame, settings);
    writeLayout(f, layout, o.output, o.pixelType);
    if (!o.diagnosticsDir.empty()) writeDiagnostics(f, o.diagnosticsDir);
    if (!o.statsPath.empty()) frames.push_back(frameStatsJson(f));
    if (plan.sequence)
      std::printf("frame %d (%zu/%zu): read %.1f ms, convert %.1f ms, write %.1f ms\n", frame,
                  i + 1, count, f.times.readMs, f.times.convertMs, f.times.writeMs);
    std::fflush(stdout);
  }
  if (!o.statsPath.empty())
    writeJsonFile(o.statsPath, {{"frames", frames}}, plan.frames.back());
  return 0;
}

}  // namespace

Command addConvertCommand(CLI::App& root) {
  auto o = std::make_shared<ConvertOptions>();
  CLI::App* app = root.add_subcommand("convert", "Synthesize stereo eyes from color + depth frames");
  addStereoOptions(*app, o->stereo);
  app->add_option("-o,--output", o->output,
                  "Output file or pattern (%V / %v view, # / %04d frame)")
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
  app->add_option("--diagnostics", o->diagnosticsDir,
                  "Folder for per-eye diagnostics images and stats JSON");
  app->add_option("--stats", o->statsPath, "JSON file with per-frame statistics");
  return {app, [o] { return runConvert(*o); }};
}

}  // namespace s3d::cli

// s3d report: error against run time. Renders a clip with its true eyes and sweeps the
// settings (raster filter, hole fill including OpenCV inpainting, clamps, the center view's
// HDR format, threads) one axis at a time; per setting the time per frame and the error of
// the synthesized eyes per pixel class. Writes DIR/report.md, DIR/report.csv and
// DIR/report.png (error against time, the Pareto front marked, the default ringed).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands/clip_frames.h"
#include "cli/commands/commands.h"
#include "cli/pipeline/render_setup.h"
#include "cli/pipeline/stereo_options.h"
#include "cli/report/measure.h"
#include "cli/report/pareto.h"
#include "cli/report/plot.h"
#include "cli/report/table.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/sequence.h"
#include "render/probe/probe_cache.h"
#include "render/scene/clip_parser.h"

namespace s3d::cli {
namespace {

struct ReportOptions {
  std::string clip;  // a clip file, or a folder that s3d render --truth wrote
  std::string outputDir;
  std::string framesText;
  FrameSettings frame;
  std::vector<std::string> axes = sweepAxes();
  bool axesGiven = false;
  double tieTimePercent = 5;
  double tiePsnrDb = 0.05;
  bool quiet = false;
};

// The frames of a render folder: --frames, else every center.####.exr in it, in order.
std::vector<int> folderFrames(const ReportOptions& o) {
  if (!o.framesText.empty()) return parseFrames(o.framesText);
  std::vector<int> frames;
  for (const auto& entry : std::filesystem::directory_iterator(o.clip)) {
    const std::string name = entry.path().filename().string();
    const bool digits = name.size() == 15 && std::all_of(name.begin() + 7, name.begin() + 11, ::isdigit);
    if (digits && name.starts_with("center.") && name.ends_with(".exr")) frames.push_back(std::stoi(name.substr(7, 4)));
  }
  std::sort(frames.begin(), frames.end());
  if (frames.empty())
    throw OptionError(o.clip + ": no center.####.exr in the folder (give a clip, or a folder that s3d render --truth wrote)");
  return frames;
}

int runReport(const ReportOptions& o) {
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const bool folder = std::filesystem::is_directory(o.clip);
  std::vector<std::string> axes = o.axes;
  if (folder && !o.axesGiven)  // the frames are stored already: no render axes
    for (const char* a : {"hdr_format", "probe_lookup", "shadow_mask"}) std::erase(axes, a);
  const std::vector<SweepSetting> settings = sweepSettings(axes, cores);
  std::vector<int> frames;
  std::vector<SettingResult> results;
  auto progress = [&](int done, int total) {
    if (o.quiet) return;
    std::printf("\r  frame %d of %d", done, total);
    std::fflush(stdout);
  };
  if (folder) {
    frames = folderFrames(o);
    if (!o.quiet) std::printf("report: %zu settings over %zu frames in %s\n", settings.size(), frames.size(), o.clip.c_str());
    results = measureSweepOnFiles(o.clip, frames, settings, progress);
  } else {
    const Scene scene = loadClip(o.clip);
    frames = clipFrames(o.framesText, scene, o.clip);
    const SceneMeshes meshes = buildMeshes(scene);
    // What the scene does not have is not swept.
    const bool dynamic = std::any_of(scene.instances.begin(), scene.instances.end(),
                                     [](const SceneInstance& i) { return i.dynamic; });
    std::vector<SweepSetting> used;
    for (const SweepSetting& s : settings) {
      if (s.axis == "probe_lookup" && !scene.probes.enabled) continue;
      if (s.axis == "shadow_mask" && !dynamic) continue;
      used.push_back(s);
    }
    // The frames as s3d render makes them: shadows on, the probes and the lightmap from their caches.
    FrameSettings base = o.frame;
    base.shadows = base.staticShadows = base.lightmaps = true;
    RenderSetupOptions setupOptions;
    setupOptions.probeCache = defaultProbeCacheDir().string();
    setupOptions.quiet = o.quiet;
    const std::unique_ptr<RenderSetup> setup = prepareRender(scene, meshes, base, setupOptions);
    if (!o.quiet) std::printf("report: %zu settings over %zu frames of %s\n", used.size(), frames.size(), o.clip.c_str());
    results = measureSweep(scene, meshes, frames, setup->settings, &setup->lighting, used, progress);
  }
  if (!o.quiet) std::printf("\n");

  std::vector<double> times, psnr;
  for (const SettingResult& r : results) {
    times.push_back(r.totalMs());
    psnr.push_back(r.errors[static_cast<int>(ErrorClass::All)].psnrDb);
  }
  const std::vector<bool> front = paretoFront(times, psnr, {o.tieTimePercent / 100, o.tiePsnrDb});
  std::vector<PlotPoint> points;
  for (size_t i = 0; i < results.size(); ++i) {
    results[i].onFront = front[i];
    points.push_back({settingLabel(results[i].setting), times[i], psnr[i], front[i], i == 0});
  }

  const std::filesystem::path dir(o.outputDir);
  const std::string md = markdownTable(results);
  writeTextFile((dir / "report.md").string(), md);
  writeTextFile((dir / "report.csv").string(), csvTable(results));
  ImageToWrite plot;
  const std::string title = std::filesystem::path(o.clip).filename().string() + ", " + std::to_string(frames.size()) +
                            " frame" + (frames.size() == 1 ? "" : "s") + ": error against run time";
  plot.pixels = errorTimePlot(points, title,
                              folder ? "time per frame, ms (both eyes from the stored center view)"
                                     : "time per frame, ms (center view + both eyes)",
                              "PSNR of both eyes vs the true renders, dB (display)");
  plot.transfer = Transfer::SRGB;
  writeImage((dir / "report.png").string(), plot, frames.back(), PixelType::UInt8);

  std::printf("%s", md.c_str());
  std::printf("the default setting is %s the Pareto front (ties: times within %g%%, PSNR within %g dB)\n",
              front[0] ? "on" : "NOT on", o.tieTimePercent, o.tiePsnrDb);
  std::printf("wrote %s, %s, %s\n", (dir / "report.md").c_str(), (dir / "report.csv").c_str(),
              (dir / "report.png").c_str());
  return 0;
}

}  // namespace

Command addReportCommand(CLI::App& root) {
  auto o = std::make_shared<ReportOptions>();
  FrameSettings& f = o->frame;
  CLI::App* app = root.add_subcommand(
      "report",
      "Error against run time: render a clip with its true eyes, sweep the settings one axis at a time, "
      "write a table (Markdown, CSV) and a plot with the Pareto front");
  app->add_option("clip", o->clip,
                  "Clip file (JSON), e.g. clips/track.json, or a folder that s3d render --truth wrote "
                  "(center.####.exr against left.####.exr and right.####.exr)")
      ->required()
      ->check(CLI::ExistingPath);
  app->add_option("-o,--output", o->outputDir, "Output folder (report.md, report.csv, report.png)")->required();
  addClipFrameOptions(*app, o->framesText, f);
  std::string axesHelp = "Axes to sweep, comma-separated (default all:";
  for (const std::string& a : sweepAxes()) axesHelp += " " + a;
  app->add_option("--axes", o->axes, axesHelp + "; a folder: all but hdr_format)")
      ->delimiter(',')
      ->check(CLI::IsMember(sweepAxes()))
      ->each([o](const std::string&) { o->axesGiven = true; });
  app->add_option("--tie-time-percent", o->tieTimePercent,
                  "Times within this many percent tie on the Pareto front (default 5: run-to-run noise)")
      ->check(CLI::Range(0.0, 100.0));
  app->add_option("--tie-psnr-db", o->tiePsnrDb, "PSNRs within this many dB tie on the Pareto front (default 0.05)")
      ->check(CLI::Range(0.0, 100.0));
  app->add_flag("-q,--quiet", o->quiet, "No progress line");
  return {app, [o] { return runReport(*o); }};
}

}  // namespace s3d::cli

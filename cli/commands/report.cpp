// s3d report: error against run time. Renders a clip with its true eyes and sweeps the
// settings (raster filter, hole fill including OpenCV inpainting, clamps, the center view's
// HDR format, threads, and the stereo stage's cut of the post chain) one axis at a time; per
// setting the time per frame and the error of the synthesized eyes per pixel class. Writes
// DIR/report.md, DIR/report.csv and DIR/report.png (error against time, the Pareto front
// marked, the default ringed); with the finished-eye axis (stereo_at) its own block as well:
// DIR/report_finished_eyes.csv and DIR/report_finished_eyes.png, and its table in report.md.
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
#include "render/frame/passes.h"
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

// Whether the clip's post chain runs any effect (the tone map always runs): where it runs none,
// the stereo stage's cuts differ only in where the tone map sits, not what the axis measures.
bool postEffectsRun(const Scene& scene, const FrameSettings& settings) {
  const PassPlan plan = planPasses(scene, settings);
  return plan.runs(Pass::MotionBlur) || plan.runs(Pass::Bloom) || plan.runs(Pass::ColorGrade) || plan.runs(Pass::Mlaa);
}

// What report.md says above the finished eyes' table: what they are, and what the time holds.
const char* kFinishedEyesText =
    "## Finished eyes: the stereo stage at each cut of the post chain (axes stereo_at, translucent)\n\n"
    "What `s3d render --stereo --stereo-at CUT` makes: the center's post-chain image at the cut is reprojected "
    "into both eyes, and each eye runs the rest of the chain. The axis translucent (clips with translucent "
    "surfaces) compares, at the hdr cut, the blend moved with the opaque depth (flat, the talk's) with the "
    "translucent layer reprojected with its own depth (layered). Error: these finished 8-bit eyes against the true "
    "eyes, each rendered and run through its own post chain at the center's exposure (display-referred, "
    "codes / 255), on all pixels and per pixel class (the classes of a reprojection of the same center view with "
    "diagnostics: they depend on the depth and the rig, not on the cut). Time (stage ms): the stage alone, the "
    "reprojection at the cut with the cut's hand-over (reproject ms) plus both eyes' rest of the post chain "
    "(eyes' post ms), the fastest of 3 runs, median over the frames. Not in it, and the same for every cut: the "
    "center view's render (render ms of the default above) and its own whole post chain. These rows measure "
    "other images and other times than the table above, so they have a Pareto front of their own.\n\n";

// One block of settings measured alike: its Pareto front marked in `results`, its table and plot.
struct Block {
  std::string table;      // Markdown
  std::string frontLine;  // whether the block's default is on its front
};

Block reportBlock(std::vector<SettingResult>& results, Measured measured, const ReportOptions& o,
                  const std::filesystem::path& dir, const std::string& fileStem, const std::string& title,
                  const std::string& xLabel, const std::string& yLabel, int plotFrame) {
  std::vector<size_t> rows;
  std::vector<double> times, psnr;
  for (size_t i = 0; i < results.size(); ++i)
    if (measuredOf(results[i].setting) == measured) {
      rows.push_back(i);
      times.push_back(results[i].totalMs());
      psnr.push_back(results[i].errors[static_cast<int>(ErrorClass::All)].psnrDb);
    }
  const std::vector<bool> front = paretoFront(times, psnr, {o.tieTimePercent / 100, o.tiePsnrDb});
  std::vector<PlotPoint> points;
  std::string defaultLabel;
  bool defaultOnFront = false;
  for (size_t k = 0; k < rows.size(); ++k) {
    SettingResult& r = results[rows[k]];
    r.onFront = front[k];
    const bool isDefault = isBlockDefault(r.setting);
    if (isDefault) {
      defaultLabel = settingLabel(r.setting);
      defaultOnFront = front[k];
    }
    points.push_back({settingLabel(r.setting), times[k], psnr[k], front[k], isDefault});
  }
  Block b{markdownTable(results, measured), {}};
  char ties[96];
  std::snprintf(ties, sizeof ties, " (ties: times within %g%%, PSNR within %g dB)\n", o.tieTimePercent, o.tiePsnrDb);
  b.frontLine = measured == Measured::Conversion
                    ? std::string("the default setting is ") + (defaultOnFront ? "on" : "NOT on") + " the Pareto front" + ties
                    : defaultLabel.empty()
                        ? "the finished eyes' default (stereo_at=display) is not among these rows (add --axes stereo_at)\n"
                        : "the default cut (" + defaultLabel + ") is " + (defaultOnFront ? "on" : "NOT on") +
                              " the finished eyes' Pareto front" + ties;
  writeTextFile((dir / (fileStem + ".csv")).string(), csvTable(results, measured));
  ImageToWrite plot;
  plot.pixels = errorTimePlot(points, title, xLabel, yLabel);
  plot.transfer = Transfer::SRGB;
  writeImage((dir / (fileStem + ".png")).string(), plot, plotFrame, PixelType::UInt8);
  return b;
}

int runReport(const ReportOptions& o) {
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const bool folder = std::filesystem::is_directory(o.clip);
  std::vector<std::string> axes = o.axes;
  if (folder && !o.axesGiven)  // the frames are stored already: no render axes, no post chain
    for (const char* a : {"hdr_format", "probe_lookup", "shadow_mask", "stereo_at", "translucent"}) std::erase(axes, a);
  const std::vector<SweepSetting> settings = sweepSettings(axes, cores);
  std::vector<int> frames;
  std::vector<SettingResult> results;
  std::string notes;  // axes asked for that the clip has nothing to measure with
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
    // The frames as s3d render makes them: shadows on, the probes and the lightmap from their caches.
    FrameSettings base = o.frame;
    base.shadows = base.staticShadows = base.lightmaps = true;
    RenderSetupOptions setupOptions;
    setupOptions.probeCache = defaultProbeCacheDir().string();
    setupOptions.quiet = o.quiet;
    const std::unique_ptr<RenderSetup> setup = prepareRender(scene, meshes, base, setupOptions);
    // What the scene does not have is not swept.
    const bool dynamic = std::any_of(scene.instances.begin(), scene.instances.end(),
                                     [](const SceneInstance& i) { return i.dynamic; });
    const bool post = postEffectsRun(scene, setup->settings);
    const bool translucent = std::any_of(scene.instances.begin(), scene.instances.end(),
                                         [&scene](const SceneInstance& i) { return isTranslucent(scene, i); });
    if (!translucent && std::find(axes.begin(), axes.end(), "translucent") != axes.end())
      notes += "translucent: not swept, the clip has no translucent surface (no material with opacity below 1)\n";
    if (!post && std::find(axes.begin(), axes.end(), "stereo_at") != axes.end())
      notes += "stereo_at: not swept, the clip's post chain runs no effect (its `effects` key turns on none of bloom, "
               "grade, MLAA, motion blur of dynamic objects)\n";
    std::vector<SweepSetting> used;
    for (const SweepSetting& s : settings) {
      if (s.axis == "probe_lookup" && !scene.probes.enabled) continue;
      if (s.axis == "shadow_mask" && !dynamic) continue;
      if (s.axis == "stereo_at" && !post) continue;
      if (s.axis == "translucent" && !translucent) continue;
      used.push_back(s);
    }
    if (!o.quiet) std::printf("report: %zu settings over %zu frames of %s\n", used.size(), frames.size(), o.clip.c_str());
    results = measureSweep(scene, meshes, frames, setup->settings, &setup->lighting, used, progress);
  }
  if (!o.quiet) std::printf("\n");

  const std::filesystem::path dir(o.outputDir);
  const std::string name = std::filesystem::path(o.clip).filename().string() + ", " + std::to_string(frames.size()) +
                           " frame" + (frames.size() == 1 ? "" : "s");
  const Block conversion =
      reportBlock(results, Measured::Conversion, o, dir, "report", name + ": error against run time",
                  folder ? "time per frame, ms (both eyes from the stored center view)"
                         : "time per frame, ms (center view + both eyes)",
                  "PSNR of both eyes vs the true renders, dB (display)", frames.back());
  std::string md = conversion.table + "\n" + conversion.frontLine;
  const bool finished = std::any_of(results.begin(), results.end(), [](const SettingResult& r) {
    return measuredOf(r.setting) == Measured::FinishedEyes;
  });
  if (finished) {
    const Block b = reportBlock(results, Measured::FinishedEyes, o, dir, "report_finished_eyes",
                                name + ": finished eyes against the stereo stage's time",
                                "stereo stage per frame, ms (reprojection + both eyes' rest of the chain)",
                                "PSNR of the finished eyes vs the true finished eyes, dB (8-bit display)", frames.back());
    md += std::string("\n") + kFinishedEyesText + b.table + "\n" + b.frontLine;
  }
  if (!notes.empty()) md += "\n" + notes;
  writeTextFile((dir / "report.md").string(), md);

  std::printf("%s", md.c_str());
  std::printf("wrote %s, %s, %s", (dir / "report.md").c_str(), (dir / "report.csv").c_str(), (dir / "report.png").c_str());
  if (finished)
    std::printf(", %s, %s", (dir / "report_finished_eyes.csv").c_str(), (dir / "report_finished_eyes.png").c_str());
  std::printf("\n");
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
  app->add_option("--axes", o->axes,
                  axesHelp + "; a folder: all but the render axes hdr_format, probe_lookup, shadow_mask, stereo_at and "
                             "translucent)")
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

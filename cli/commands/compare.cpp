// s3d compare: a synthesized view against the true one (files or sequences): PSNR, SSIM, mean
// and max absolute error over all pixels and per pixel class of the synthesized eye (visible
// in both, rounding hole, disocclusion, screen edge), as a table on stdout and as JSON, and an
// error heat map with a legend. The measures are stereo/image_metrics.h's.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands/commands.h"
#include "cli/commands/stereo_flags.h"
#include "cli/pipeline/compare_input.h"
#include "cli/pipeline/diagnostics_output.h"
#include "cli/pipeline/error_classes.h"
#include "cli/pipeline/output_paths.h"
#include "cli/pipeline/stats_json.h"
#include "io/sequence.h"
#include "stereo/image_metrics.h"
#include "stereo/reproject.h"

namespace s3d::cli {
namespace {

struct CompareOptions {
  std::string synth, truth;        // files or patterns (# / %04d frame, %V / %v the --view)
  std::vector<int> frames;
  bool framesGiven = false;
  std::string classes;             // pixel-class image or pattern (<view>.holes.png)
  std::string diagnosticsDir;      // or: the diagnostics folder of s3d convert, with --view
  std::string view;                // "left" / "right"
  std::string mask;                // visible-in-both mask (white = visible), file or pattern
  bool linear = false;
  double peak = 1;
  std::optional<double> exposure;
  std::string json;
  std::string heatmap;             // PNG file or pattern
  std::optional<double> heatmapRange;
};

struct FrameResult {
  int frame = 0;
  std::string synthPath, truthPath;
  std::vector<std::pair<ErrorClass, ErrorMetrics>> rows;
};

std::string expand(const std::string& pattern, int frame, const CompareOptions& o) {
  return expandPattern(pattern, frame, o.view);
}

nlohmann::json metricsJson(const ErrorMetrics& m) {
  nlohmann::json j = {{"pixels", m.pixels}};
  if (m.pixels == 0) {  // nothing measured: null rather than a number that looks like one
    j["psnr_db"] = j["ssim"] = j["mae"] = j["max_abs"] = nullptr;
  } else {
    j["psnr_db"] = m.psnrDb;
    j["ssim"] = m.ssim;
    j["mae"] = m.mae;
    j["max_abs"] = m.maxAbs;
  }
  return j;
}

void printTable(const std::vector<std::pair<ErrorClass, ErrorMetrics>>& rows) {
  std::printf("  %-13s %10s %9s %8s %10s %10s\n", "class", "pixels", "psnr_db", "ssim", "mae", "max_abs");
  for (const auto& [row, m] : rows) {
    if (m.pixels == 0) {
      std::printf("  %-13s %10lld  no pixels\n", kErrorClassKeys[static_cast<int>(row)], 0LL);
      continue;
    }
    std::printf("  %-13s %10lld %9.3f %8.5f %10.6f %10.6f\n", kErrorClassKeys[static_cast<int>(row)],
                static_cast<long long>(m.pixels), m.psnrDb, m.ssim, m.mae, m.maxAbs);
  }
}

// Per row over the frames that have pixels in it: mean PSNR, SSIM and MAE, the largest max
// error, the total pixel count.
std::vector<std::pair<ErrorClass, ErrorMetrics>> meanRows(const std::vector<FrameResult>& results,
                                                   std::vector<int>& framesPerRow) {
  std::vector<std::pair<ErrorClass, ErrorMetrics>> out;
  framesPerRow.assign(kErrorClassCount, 0);
  for (int r = 0; r < kErrorClassCount; ++r) {
    ErrorMetrics sum;
    bool present = false;
    int n = 0;
    for (const FrameResult& f : results)
      for (const auto& [row, m] : f.rows) {
        if (static_cast<int>(row) != r) continue;
        present = true;
        if (m.pixels == 0) continue;
        ++n;
        sum.psnrDb += m.psnrDb;
        sum.ssim += m.ssim;
        sum.mae += m.mae;
        sum.maxAbs = std::max(sum.maxAbs, m.maxAbs);
        sum.pixels += m.pixels;
      }
    if (!present) continue;
    if (n > 0) {
      sum.psnrDb /= n;
      sum.ssim /= n;
      sum.mae /= n;
    }
    framesPerRow[r] = n;
    out.emplace_back(static_cast<ErrorClass>(r), sum);
  }
  return out;
}

void checkOptions(const CompareOptions& o) {
  const bool sequence = hasFrameField(o.synth) || hasFrameField(o.truth);
  if (sequence && !o.framesGiven)
    throw OptionError("'" + (hasFrameField(o.synth) ? o.synth : o.truth) +
                      "' holds a frame field (# or %04d): give --frames (for example 1-48)");
  if (!sequence && o.framesGiven)
    throw OptionError("--frames needs a sequence pattern (# or %04d) in SYNTH or TRUTH");
  if (!o.heatmap.empty() && o.frames.size() > 1 && !hasFrameField(o.heatmap))
    throw OptionError("--heatmap '" + o.heatmap + "' needs a frame field (# or %04d) for several frames");
  if (!(o.peak > 0) || !std::isfinite(o.peak)) throw OptionError("--peak must be finite and > 0");
}

// The pixel-class file of `frame`: --classes, or the holes image in --diagnostics; empty: none.
std::string classesFile(const CompareOptions& o, int frame) {
  if (!o.classes.empty()) return expand(o.classes, frame, o);
  if (!o.diagnosticsDir.empty()) return diagnosticPath(o.diagnosticsDir, o.view + ".holes", o.framesGiven, frame, "png");
  return "";
}

// Refuses --json or --heatmap on an input (SYNTH, TRUTH, the classes, --mask) of any frame,
// and --heatmap equal to --json (output_paths.h). Throws OptionError.
void checkCompareFiles(const CompareOptions& o, const std::vector<int>& frames) {
  auto number = [&o](int frame) { return o.framesGiven ? std::optional<int>(frame) : std::nullopt; };
  RunFiles files;
  files.frames = frames;
  files.frameInputs = [&](int frame) {
    std::vector<RunFile> list = {{expand(o.synth, frame, o), "SYNTH", number(frame)},
                                 {expand(o.truth, frame, o), "TRUTH", number(frame)}};
    if (const std::string classes = classesFile(o, frame); !classes.empty())
      list.push_back({classes, o.classes.empty() ? "--diagnostics" : "--classes", number(frame)});
    if (!o.mask.empty()) list.push_back({expand(o.mask, frame, o), "--mask", number(frame)});
    return list;
  };
  if (!o.json.empty()) files.outputs.push_back({o.json, "--json", std::nullopt});
  files.frameOutputs = [&](int frame) {
    std::vector<RunFile> list;
    if (!o.heatmap.empty()) list.push_back({expand(o.heatmap, frame, o), "--heatmap", number(frame)});
    return list;
  };
  checkRunFiles(files);
}

int runCompare(const CompareOptions& o) {
  checkOptions(o);
  const bool sequence = o.framesGiven;
  const std::vector<int> frames = sequence ? o.frames : std::vector<int>{0};
  checkCompareFiles(o, frames);  // before the first heat map
  const CompareScale scale = o.linear ? CompareScale::Linear : CompareScale::Display;
  const double peak = 1;  // toCompareScale maps both scales to [0, 1]

  std::vector<FrameResult> results;
  nlohmann::json framesJson = nlohmann::json::array();
  std::optional<double> exposureUsed;  // set once a float file was tone-mapped for display
  for (int frame : frames) {
    FrameResult res;
    res.frame = frame;
    res.synthPath = expand(o.synth, frame, o);
    res.truthPath = expand(o.truth, frame, o);
    const bool wantExposure = scale == CompareScale::Display && !o.exposure;
    const ComparedFile synth = readComparedFile(res.synthPath, frame, wantExposure);
    const ComparedFile truth = readComparedFile(res.truthPath, frame, wantExposure);
    if (synth.rgb.size() != truth.rgb.size())
      throw IoError("frame " + std::to_string(frame) + ": " + res.synthPath + " is " +
                    std::to_string(synth.rgb.cols) + "x" + std::to_string(synth.rgb.rows) + " but " +
                    res.truthPath + " is " + std::to_string(truth.rgb.cols) + "x" +
                    std::to_string(truth.rgb.rows) + ": the images must be the same size");
    // One exposure for both, so that they are on one scale: the flag, else the truth's header
    // (s3d render writes it), else the synthesized view's, else 1.
    const double exposure = o.exposure.value_or(truth.exposure.value_or(synth.exposure.value_or(1.0)));
    if (scale == CompareScale::Display &&
        (synth.transfer == Transfer::Linear || truth.transfer == Transfer::Linear))
      exposureUsed = exposure;
    const cv::Mat a = toCompareScale(synth, scale, exposure, o.peak, res.synthPath, frame);
    const cv::Mat b = toCompareScale(truth, scale, exposure, o.peak, res.truthPath, frame);

    cv::Mat classes, visible;
    if (const std::string file = classesFile(o, frame); !file.empty()) classes = readPixelClasses(file, a.size(), frame);
    if (!o.mask.empty()) visible = readVisibleMask(expand(o.mask, frame, o), a.size(), frame);

    const ErrorMaps maps = errorMaps(a, b, peak);
    nlohmann::json fj = {{"frame", frame}, {"synth", res.synthPath}, {"truth", res.truthPath}};
    for (const auto& [row, mask] : errorClassMasks(classes, visible)) {
      const ErrorMetrics m = summarizeErrors(maps, mask);
      res.rows.emplace_back(row, m);
      fj[kErrorClassKeys[static_cast<int>(row)]] = metricsJson(m);
    }
    framesJson.push_back(fj);

    if (!o.heatmap.empty()) {
      ImageToWrite img;
      img.pixels = errorHeatMap(maps.maxErr, o.heatmapRange.value_or(0),
                                o.linear ? "abs error (linear / peak)" : "abs error (display 0-1)");
      img.transfer = Transfer::SRGB;
      writeImage(expand(o.heatmap, frame, o), img, frame, PixelType::UInt8);
    }

    std::printf("frame %d: %s vs %s\n", frame, res.synthPath.c_str(), res.truthPath.c_str());
    printTable(res.rows);
    results.push_back(std::move(res));
  }

  std::vector<int> framesPerRow;
  const auto mean = meanRows(results, framesPerRow);
  if (results.size() > 1) {
    std::printf("mean over %zu frames:\n", results.size());
    printTable(mean);
  }
  if (scale == CompareScale::Display && exposureUsed)
    std::printf("scale: display-referred [0, 1] (float files: Reinhard at exposure %g, sRGB-encoded)\n",
                *exposureUsed);
  else if (scale == CompareScale::Display)
    std::printf("scale: display-referred [0, 1] (sRGB codes)\n");
  else
    std::printf("scale: linear / peak %g, clamped to [0, 1]\n", o.peak);

  if (!o.json.empty()) {
    nlohmann::json meanJson = nlohmann::json::object();
    for (const auto& [row, m] : mean) {
      nlohmann::json j = metricsJson(m);
      j["frames"] = framesPerRow[static_cast<int>(row)];
      meanJson[kErrorClassKeys[static_cast<int>(row)]] = j;
    }
    nlohmann::json scaleJson = {{"kind", o.linear ? "linear" : "display"}};
    if (o.linear) scaleJson["peak"] = o.peak;
    if (exposureUsed) scaleJson["exposure"] = *exposureUsed;  // the tone map of float files
    writeJsonFile(o.json, {{"scale", scaleJson}, {"frames", framesJson}, {"mean", meanJson}},
                  results.back().frame);
  }
  return 0;
}

}  // namespace

Command addCompareCommand(CLI::App& root) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* app = root.add_subcommand(
      "compare",
      "A synthesized view against the true one: PSNR, SSIM, mean and max absolute error, over all "
      "pixels and per pixel class of the synthesized eye. Display-referred by default (8-bit files "
      "as their sRGB codes, float files Reinhard tone-mapped and sRGB-encoded)");
  app->add_option("SYNTH", o->synth, "Synthesized image or pattern (# / %04d frame, %V / %v the --view)")
      ->required();
  app->add_option("TRUTH", o->truth, "True image or pattern")->required();
  app->add_option_function<std::string>(
         "--frames",
         [o](const std::string& t) {
           o->frames = parseFrames(t);
           o->framesGiven = true;
         },
         "Frames of the sequences (1-48, 1-48x2, 1,5,9)")
      ->check(parsedCheck([](const std::string& t) { parseFrames(t); }, "FRAMES"));
  auto* classes = app->add_option(
      "--classes", o->classes,
      "Pixel-class image (or pattern) of the synthesized eye, as s3d convert --diagnostics writes it "
      "(<view>.holes.png): rows per class");
  auto* diag = app->add_option("--diagnostics", o->diagnosticsDir,
                               "The diagnostics folder of s3d convert: reads <view>.holes[.####].png");
  diag->excludes(classes);
  auto* view = addEnumOption(*app, "--view", o->view, {{"left", "left"}, {"right", "right"}},
                             "The synthesized eye (for --diagnostics and %V / %v in patterns)");
  diag->needs(view);
  app->add_option("--mask", o->mask,
                  "Visible-in-both mask (or pattern): white = visible in both views, as Middlebury's "
                  "occl.png; with classes, visible = source class and white");
  auto* linear = app->add_flag("--linear", o->linear,
                               "Compare linear light / --peak (integer files sRGB-decoded), clamped to [0, 1]");
  app->add_option("--peak", o->peak, "The linear value of full scale with --linear (default 1)")
      ->check(numberCheck([](double v) { return v > 0 && std::isfinite(v); }, "a finite number > 0"))
      ->needs(linear);
  app->add_option("--exposure", o->exposure,
                  "Exposure of the display tone map of float files (default: the file's s3d:exposure, else 1)")
      ->check(numberCheck([](double v) { return v > 0 && std::isfinite(v); }, "a finite number > 0"))
      ->excludes(linear);
  app->add_option("--json", o->json, "JSON file with the figures (per frame, per class, and the mean)");
  app->add_option("--heatmap", o->heatmap,
                  "PNG (or pattern) of the per-pixel error (max over channels) with a legend");
  app->add_option("--heatmap-range", o->heatmapRange,
                  "Error at full scale of the heat map (default: the frame's largest error)")
      ->check(numberCheck([](double v) { return v > 0 && std::isfinite(v); }, "a finite number > 0"));
  return {app, [o] { return runCompare(*o); }};
}

}  // namespace s3d::cli

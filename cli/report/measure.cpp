#include "cli/report/measure.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <memory>
#include <filesystem>
#include <optional>
#include <string>

#include <opencv2/imgproc.hpp>

#include "cli/pipeline/compare_input.h"
#include "cli/pipeline/render_output.h"
#include "cli/pipeline/stereo_options.h"
#include "cli/pipeline/stereo_stage.h"
#include "cli/report/inpaint_holes.h"
#include "io/image_io.h"
#include "io/sequence.h"

namespace s3d::cli {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::optional<int> threadsOf(const SweepSetting& s) {
  return s.threads > 0 ? std::optional<int>(s.threads) : std::nullopt;
}

// One center-view render configuration and its exposure history.
struct RenderConfig {
  SweepSetting setting;  // format and threads
  FrameSettings frame;
  AdaptationState adaptation;
  RenderedFrame rendered;
  std::vector<double> rasterShadeMs, storeMs;
};

// Conversions are timed as the fastest of this many runs (the first run of a frame also
// page-faults the eyes' planes on the first frame; the minimum is the usual noise-robust
// estimate of a CPU time).
constexpr int kConvertRuns = 3;

// A scene-referred RGBA view as the EXR files hold it: half-quantized.
cv::Mat halfQuantized(const cv::Mat& rgba) {
  cv::Mat half, out;
  rgba.convertTo(half, CV_16F);
  half.convertTo(out, CV_32F);
  return out;
}

// A synthesized or true eye (RGBA, scene-referred) on the display scale of s3d compare.
cv::Mat displayScale(const cv::Mat& rgba, double exposure, int frame) {
  ComparedFile f;
  cv::cvtColor(halfQuantized(rgba), f.rgb, cv::COLOR_RGBA2RGB);
  f.transfer = Transfer::Linear;
  return toCompareScale(f, CompareScale::Display, exposure, 1, "(report)", frame);
}

// Pooled error sums of one setting and class.
struct ErrorSums {
  double mse = 0, ssim = 0, mae = 0, maxAbs = 0;  // MSE, SSIM, MAE times pixels
  int64_t pixels = 0;
  void add(const ErrorMetrics& m) {
    if (m.pixels == 0) return;
    const double n = double(m.pixels);
    mse += std::pow(10.0, -m.psnrDb / 10) * n;  // peak 1
    ssim += m.ssim * n;
    mae += m.mae * n;
    maxAbs = std::max(maxAbs, m.maxAbs);
    pixels += m.pixels;
  }
  ErrorMetrics pooled() const {
    ErrorMetrics m;
    if (pixels == 0) return m;
    const double n = double(pixels);
    m.psnrDb = mse > 0 ? std::min(kPsnrCapDb, -10 * std::log10(mse / n)) : kPsnrCapDb;
    m.ssim = ssim / n;
    m.mae = mae / n;
    m.maxAbs = maxAbs;
    m.pixels = pixels;
    return m;
  }
};

constexpr EyeView kEyes[2] = {{"left", -0.5}, {"right", 0.5}};

// One frame's conversion input: the center view, its rig and what the eyes are measured
// against (display scale).
struct SweepFrame {
  int frame = 0;
  cv::Mat depth;
  DepthEncoding encoding;
  StereoRig rig;  // with the clamps
  int outWidth = 0;
  double exposure = 1;
  std::array<cv::Mat, 2> truth;
  std::array<cv::Mat, 2> finishedTruth;  // the true eyes after their own post chains (codes / 255), when measured
  std::array<std::optional<std::array<cv::Mat, 2>>, 2> classes;  // per rig (clamps off, on)
};

StereoRig withoutClamps(StereoRig rig) {
  rig.zMin = 0;
  rig.dBackPx = rig.dFrontPx = kUnlimited;
  return rig;
}

// The pixel classes of both eyes for the rig with or without clamps: a stretch-filled
// conversion of the reference's center view (computed once per frame and rig).
const std::array<cv::Mat, 2>& classesOf(SweepFrame& f, const cv::Mat& referenceColor, bool clamps,
                                        std::vector<EyeResult>& scratch) {
  auto& slot = f.classes[clamps ? 1 : 0];
  if (!slot) {
    ReprojectSettings rs;
    rs.diagnostics = true;
    reproject(scratch, referenceColor, f.depth, f.encoding, clamps ? f.rig : withoutClamps(f.rig), kEyes, f.outWidth,
              rs);
    slot = std::array<cv::Mat, 2>{scratch[0].pixelClass.clone(), scratch[1].pixelClass.clone()};
  }
  return *slot;
}

// Converts `color` (the center view as setting s renders it) with s, timed, and adds the
// error of both eyes per class to `sums`; returns the time (ms).
double measureSetting(SweepFrame& f, const cv::Mat& color, const cv::Mat& referenceColor, const SweepSetting& s,
                      std::array<ErrorSums, kErrorClassCount>& sums, std::vector<EyeResult>& eyes,
                      std::vector<EyeResult>& scratch) {
  ReprojectSettings rs = s.reproject;
  rs.diagnostics = s.inpaint;  // inpainting needs the empty pixels' mask
  const StereoRig rig = s.clamps ? f.rig : withoutClamps(f.rig);
  double best = 0;
  {
    const auto limit = limitThreads(threadsOf(s));
    for (int run = 0; run < kConvertRuns; ++run) {
      const auto start = Clock::now();
      reproject(eyes, color, f.depth, f.encoding, rig, kEyes, f.outWidth, rs);
      if (s.inpaint)
        for (EyeResult& e : eyes) inpaintHoles(e);
      const double ms = msSince(start);
      best = run == 0 ? ms : std::min(best, ms);
    }
  }
  const auto& cls = classesOf(f, referenceColor, s.clamps, scratch);
  for (int e = 0; e < 2; ++e) {
    const ErrorMaps maps = errorMaps(displayScale(eyes[e].color, f.exposure, f.frame), f.truth[e], 1);
    for (const auto& [c, mask] : errorClassMasks(cls[e], cv::Mat()))
      sums[static_cast<int>(c)].add(summarizeErrors(maps, mask));
  }
  return best;
}

// An 8-bit display image (CV_8UC3) on the display scale of s3d compare: codes / 255.
cv::Mat displayCodes(const cv::Mat& srgb8) {
  cv::Mat out;
  srgb8.convertTo(out, CV_32FC3, 1.0 / 255);
  return out;
}

// How `s3d render --stereo` makes the finished eyes of setting s: the frame settings with its
// finished-eye axes (the cut), and the stage's treatment of a translucent layer (the command's
// default, layered at hdr and flat elsewhere; a further finished-eye axis sets its part here).
struct FinishedEyesRun {
  FrameSettings frame;
  StageTranslucency translucency = StageTranslucency::Auto;
};

FinishedEyesRun finishedEyesOf(const FrameSettings& frame, const SweepSetting& s) {
  FinishedEyesRun run{frame};
  run.frame.cut = s.stereoAt;
  run.translucency = s.translucent;
  return run;
}

struct StageTimes {
  double reprojectMs = 0, eyesPostMs = 0;
};

// Runs the center's post chain of `center` (rendered from the exposure history `before` with
// `frame`) with s's cut, then the stereo stage on it, timed (the fastest of kConvertRuns), and
// adds the error of both finished eyes per class against the truth's finished eyes to `sums`.
StageTimes measureFinishedEyes(SweepFrame& f, RenderedFrame& center, const AdaptationState& before,
                               const FrameSettings& frame, const RenderedFrame& truth, const cv::Mat& referenceColor,
                               const Scene& scene, const SceneMeshes& meshes, const SweepSetting& s,
                               std::array<ErrorSums, kErrorClassCount>& sums, StereoStage& stage,
                               std::vector<EyeResult>& scratch) {
  const FinishedEyesRun run = finishedEyesOf(frame, s);
  StageTimes best;
  {
    const auto limit = limitThreads(threadsOf(s));
    AdaptationState adaptation = before;  // the same exposure as the render: the history it started from
    [[maybe_unused]] const double exposure = center.exposure.bufferExposure;
    runPostPasses(center, scene, meshes, run.frame, adaptation);
    assert(center.exposure.bufferExposure == exposure);  // the true eyes' chains had it too
    for (int attempt = 0; attempt < kConvertRuns; ++attempt) {
      runStereoStage(stage, center, scene, run.frame, run.translucency);
      if (attempt == 0 || stage.reprojectMs + stage.postMs < best.reprojectMs + best.eyesPostMs)
        best = {stage.reprojectMs, stage.postMs};
    }
  }
  const std::array<const ViewPost*, 2> truePost = {&truth.leftPost, &truth.rightPost};
  for (int e = 0; e < 2; ++e)
    if (f.finishedTruth[e].empty()) f.finishedTruth[e] = displayCodes(truePost[e]->result.display);
  const auto& cls = classesOf(f, referenceColor, s.clamps, scratch);
  for (int e = 0; e < 2; ++e) {
    const cv::Mat eye = displayCodes(stage.post[e].result.display);
    assert(eye.size() == f.finishedTruth[e].size());  // both the output size
    const ErrorMaps maps = errorMaps(eye, f.finishedTruth[e], 1);
    for (const auto& [c, mask] : errorClassMasks(cls[e], cv::Mat()))
      sums[static_cast<int>(c)].add(summarizeErrors(maps, mask));
  }
  return best;
}

}  // namespace

std::vector<SettingResult> measureSweep(const Scene& scene, const SceneMeshes& meshes, const std::vector<int>& frames,
                                        const FrameSettings& base, const SceneLighting* lighting,
                                        const std::vector<SweepSetting>& settings,
                                        const std::function<void(int, int)>& progress) {
  // The render configurations; the first, the default's, renders the truth too.
  std::vector<std::unique_ptr<RenderConfig>> configs;
  std::vector<size_t> configOf(settings.size());
  for (size_t i = 0; i < settings.size(); ++i) {
    size_t c = 0;
    while (c < configs.size() && !sameRender(configs[c]->setting, settings[i])) ++c;
    if (c == configs.size()) {
      auto cfg = std::make_unique<RenderConfig>();
      cfg->setting = settings[i];
      cfg->frame = base;
      cfg->frame.format = settings[i].format;
      cfg->frame.probeLookup = settings[i].probeLookup;
      cfg->frame.fullResolutionMask = settings[i].fullResolutionMask;
      // The true eyes of this lighting: rendered by its configuration at the default format
      // and threads (one-axis sweeps always have it).
      cfg->frame.truth = settings[i].format == SweepSetting{}.format && settings[i].threads == SweepSetting{}.threads;
      configs.push_back(std::move(cfg));
    }
    configOf[i] = c;
  }

  std::vector<size_t> truthOf(settings.size());
  for (size_t i = 0; i < settings.size(); ++i)
    for (size_t c = 0; c < configs.size(); ++c)
      if (configs[c]->frame.truth && sameLighting(configs[c]->setting, settings[i])) truthOf[i] = c;

  std::vector<std::vector<double>> convertMs(settings.size()), reprojectMs(settings.size()), eyesPostMs(settings.size());
  std::vector<std::array<ErrorSums, kErrorClassCount>> sums(settings.size());
  std::vector<EyeResult> eyes, scratch;
  StereoStage stage;
  std::vector<AdaptationState> adaptationBefore(configs.size());  // each configuration's, before this frame
  int done = 0;
  for (int frame : frames) {
    for (size_t c = 0; c < configs.size(); ++c) {
      RenderConfig* cfg = configs[c].get();
      const auto limit = limitThreads(threadsOf(cfg->setting));
      adaptationBefore[c] = cfg->adaptation;
      renderFrame(cfg->rendered, scene, meshes, frame, cfg->frame, cfg->adaptation, lighting);
      const ViewTimes& t = cfg->rendered.center.times;
      cfg->rasterShadeMs.push_back(t.rasterMs + t.shadowMs + t.shadeMs);
      cfg->storeMs.push_back(t.storeMs);
    }
    // Per lighting: the true eyes and the frame's conversion input (the reference, configs[0],
    // gives the rig, the depth and the display exposure).
    const RenderedFrame& ref = configs[0]->rendered;
    std::vector<cv::Mat> colors(configs.size());  // the center view as each configuration stores it
    for (size_t c = 0; c < configs.size(); ++c)
      colors[c] = halfQuantized(sceneRadianceRgba(configs[c]->rendered.center, configs[c]->rendered.exposure.preExposure));
    std::vector<std::unique_ptr<SweepFrame>> perTruth(configs.size());
    for (size_t i = 0; i < settings.size(); ++i) {
      const size_t tc = truthOf[i];
      if (perTruth[tc]) continue;
      const RenderedFrame& tr = configs[tc]->rendered;
      auto f = std::make_unique<SweepFrame>();
      f->frame = frame;
      f->depth = ref.center.gbuffer.depth;
      f->rig = stereoRigOf(ref.pose.camera, scene.stereo);
      f->outWidth = ref.pose.camera.width;
      f->exposure = ref.exposure.exposure;
      f->truth = {displayScale(sceneRadianceRgba(*tr.left, tr.exposure.preExposure), f->exposure, frame),
                  displayScale(sceneRadianceRgba(*tr.right, tr.exposure.preExposure), f->exposure, frame)};
      perTruth[tc] = std::move(f);
    }
    for (size_t i = 0; i < settings.size(); ++i)
      if (measuredOf(settings[i]) == Measured::Conversion)
        convertMs[i].push_back(measureSetting(*perTruth[truthOf[i]], colors[configOf[i]], colors[truthOf[i]],
                                              settings[i], sums[i], eyes, scratch));
    // After every conversion of the frame: the finished eyes run the center's post chain again,
    // in the configuration's own frame.
    for (size_t i = 0; i < settings.size(); ++i) {
      if (measuredOf(settings[i]) != Measured::FinishedEyes) continue;
      const size_t c = configOf[i], tc = truthOf[i];
      const StageTimes t =
          measureFinishedEyes(*perTruth[tc], configs[c]->rendered, adaptationBefore[c], configs[c]->frame,
                              configs[tc]->rendered, colors[tc], scene, meshes, settings[i], sums[i], stage, scratch);
      reprojectMs[i].push_back(t.reprojectMs);
      eyesPostMs[i].push_back(t.eyesPostMs);
    }
    if (progress) progress(++done, int(frames.size()));
  }

  std::vector<SettingResult> out(settings.size());
  for (size_t i = 0; i < settings.size(); ++i) {
    out[i].setting = settings[i];
    // Rasterizing and shading are the same work for every target format: their time is the
    // default format's render at the setting's threads, so that the formats differ by
    // their store step only (and not by the noise of two measurements of the same work).
    size_t shared = configOf[i];
    for (size_t c = 0; c < configs.size(); ++c)
      if (configs[c]->setting.format == SweepSetting{}.format && configs[c]->setting.threads == settings[i].threads &&
          sameLighting(configs[c]->setting, settings[i]))
        shared = c;
    if (measuredOf(settings[i]) == Measured::FinishedEyes) {
      out[i].reprojectMs = median(reprojectMs[i]);
      out[i].eyesPostMs = median(eyesPostMs[i]);
    } else {
      out[i].renderMs = median(configs[shared]->rasterShadeMs) + median(configs[configOf[i]]->storeMs);
      out[i].convertMs = median(convertMs[i]);
    }
    for (int c = 0; c < kErrorClassCount; ++c) out[i].errors[c] = sums[i][c].pooled();
  }
  return out;
}

namespace {

// The color channels R, G, B, A of a frame read from a file, as CV_32FC4 (A = 1 if absent).
cv::Mat rgbaOf(const Frame& in, const std::string& file, int frame) {
  std::vector<cv::Mat> planes(in.color.channels());
  cv::split(in.color, planes);
  std::vector<cv::Mat> rgba;
  for (const char* name : {"R", "G", "B", "A"}) {
    const auto it = std::find(in.colorChannels.begin(), in.colorChannels.end(), name);
    if (it != in.colorChannels.end()) rgba.push_back(planes[it - in.colorChannels.begin()]);
    else if (std::string(name) == "A") rgba.push_back(cv::Mat(in.color.size(), CV_32F, cv::Scalar(1)));
    else throw IoError(file + " (frame " + std::to_string(frame) + "): no channel " + name);
  }
  cv::Mat out;
  cv::merge(rgba, out);
  return out;
}

}  // namespace

std::vector<SettingResult> measureSweepOnFiles(const std::string& dir, const std::vector<int>& frames,
                                               const std::vector<SweepSetting>& settings,
                                               const std::function<void(int, int)>& progress) {
  for (const SweepSetting& s : settings) {
    if (measuredOf(s) == Measured::FinishedEyes)
      throw OptionError("--axes " + s.axis + ": setting " + settingLabel(s) +
                        " measures the finished eyes of the post chain's stereo stage: it needs a clip to render, "
                        "not the frames in " + dir);
    if (s.format != settings.front().format || !sameLighting(s, settings.front()))
      throw OptionError("setting " + settingLabel(s) + " changes the render: it needs a clip, not the frames in " + dir);
  }
  std::vector<std::vector<double>> convertMs(settings.size());
  std::vector<std::array<ErrorSums, kErrorClassCount>> sums(settings.size());
  std::vector<EyeResult> eyes, scratch;
  int done = 0;
  for (int frame : frames) {
    const std::filesystem::path d(dir);
    const std::string center = (d / expandPattern("center.####.exr", frame)).string();
    FrameSource src;
    src.colorPath = center;
    src.frame = frame;
    const Frame in = readFrame(src);
    const FrameRig fr = resolveFrameRig(StereoOptions{}, in.color.cols, in.depthCodeMax, in.attributes, center, frame);
    SweepFrame f;
    f.frame = frame;
    f.depth = in.depth;
    f.encoding = fr.encoding;
    f.rig = fr.rig;
    f.outWidth = fr.outWidth;
    const cv::Mat color = rgbaOf(in, center, frame);
    std::array<ComparedFile, 2> truth;
    std::array<std::string, 2> truthPath;
    for (int e = 0; e < 2; ++e) {
      truthPath[e] = (d / expandPattern(std::string(kEyes[e].name) + ".####.exr", frame)).string();
      truth[e] = readComparedFile(truthPath[e], frame, true);
      if (truth[e].rgb.cols != f.outWidth || truth[e].rgb.rows != in.color.rows)
        throw IoError(truthPath[e] + " (frame " + std::to_string(frame) + "): the true eye is " +
                      std::to_string(truth[e].rgb.cols) + "x" + std::to_string(truth[e].rgb.rows) + " but " + center +
                      " makes eyes of " + std::to_string(f.outWidth) + "x" + std::to_string(in.color.rows));
    }
    // As s3d compare: the truth's s3d:exposure (checked by readComparedFile; s3d render writes
    // the same one into every view of a frame), else 1.
    f.exposure = truth[0].exposure.value_or(1.0);
    for (int e = 0; e < 2; ++e)
      f.truth[e] = toCompareScale(truth[e], CompareScale::Display, f.exposure, 1, truthPath[e], frame);
    for (size_t i = 0; i < settings.size(); ++i)
      convertMs[i].push_back(measureSetting(f, color, color, settings[i], sums[i], eyes, scratch));
    if (progress) progress(++done, int(frames.size()));
  }
  std::vector<SettingResult> out(settings.size());
  for (size_t i = 0; i < settings.size(); ++i) {
    out[i].setting = settings[i];
    out[i].convertMs = median(convertMs[i]);
    for (int c = 0; c < kErrorClassCount; ++c) out[i].errors[c] = sums[i][c].pooled();
  }
  return out;
}

}  // namespace s3d::cli

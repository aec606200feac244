#include "cli/report/measure.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "cli/compare_input.h"
#include "cli/render_output.h"
#include "cli/report/inpaint_holes.h"
#include "cli/stereo_options.h"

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

StereoRig rigOf(const Camera& cam, const ClipStereo& stereo, bool clamps) {
  ClipStereo s = stereo;
  if (!clamps) s.zMin = s.dBackPx = s.dFrontPx = 0;
  return stereoRigOf(cam, s);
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

}  // namespace

std::vector<SettingResult> measureSweep(const Scene& scene, const SceneMeshes& meshes, const std::vector<int>& frames,
                                        const FrameSettings& base, const std::vector<SweepSetting>& settings,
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
      cfg->frame.truth = configs.empty();
      configs.push_back(std::move(cfg));
    }
    configOf[i] = c;
  }

  std::vector<std::vector<double>> convertMs(settings.size());
  std::vector<std::array<ErrorSums, kErrorClassCount>> sums(settings.size());
  std::vector<EyeResult> eyes, classEyes;
  int done = 0;
  for (int frame : frames) {
    for (auto& cfg : configs) {
      const auto limit = limitThreads(threadsOf(cfg->setting));
      renderFrame(cfg->rendered, scene, meshes, frame, cfg->frame, cfg->adaptation);
      const ViewTimes& t = cfg->rendered.center.times;
      cfg->rasterShadeMs.push_back(t.rasterMs + t.shadeMs);
      cfg->storeMs.push_back(t.storeMs);
    }
    const RenderedFrame& ref = configs[0]->rendered;
    const double exposure = ref.exposure.exposure;
    const Camera& cam = ref.pose.camera;
    const cv::Mat truth[2] = {displayScale(sceneRadianceRgba(*ref.left, ref.exposure.preExposure), exposure, frame),
                              displayScale(sceneRadianceRgba(*ref.right, ref.exposure.preExposure), exposure, frame)};

    // The pixel classes per rig (clamps on / off), from the reference's center view.
    std::array<std::optional<std::array<cv::Mat, 2>>, 2> classes;
    auto classesOf = [&](bool clamps) -> const std::array<cv::Mat, 2>& {
      auto& slot = classes[clamps ? 1 : 0];
      if (!slot) {
        ReprojectSettings rs;
        rs.diagnostics = true;
        const cv::Mat color = halfQuantized(sceneRadianceRgba(ref.center, ref.exposure.preExposure));
        reproject(classEyes, color, ref.center.gbuffer.depth, DepthEncoding{}, rigOf(cam, scene.stereo, clamps), kEyes,
                  cam.width, rs);
        slot = std::array<cv::Mat, 2>{classEyes[0].pixelClass.clone(), classEyes[1].pixelClass.clone()};
      }
      return *slot;
    };

    for (size_t i = 0; i < settings.size(); ++i) {
      const SweepSetting& s = settings[i];
      const RenderedFrame& rf = configs[configOf[i]]->rendered;
      const cv::Mat color = halfQuantized(sceneRadianceRgba(rf.center, rf.exposure.preExposure));
      ReprojectSettings rs = s.reproject;
      rs.diagnostics = s.inpaint;  // inpainting needs the empty pixels' mask
      {
        const auto limit = limitThreads(threadsOf(s));
        double best = 0;
        for (int run = 0; run < kConvertRuns; ++run) {
          const auto start = Clock::now();
          reproject(eyes, color, rf.center.gbuffer.depth, DepthEncoding{}, rigOf(cam, scene.stereo, s.clamps), kEyes,
                    cam.width, rs);
          if (s.inpaint)
            for (EyeResult& e : eyes) inpaintHoles(e);
          const double ms = msSince(start);
          best = run == 0 ? ms : std::min(best, ms);
        }
        convertMs[i].push_back(best);
      }
      const auto& cls = classesOf(s.clamps);
      for (int e = 0; e < 2; ++e) {
        const ErrorMaps maps = errorMaps(displayScale(eyes[e].color, exposure, frame), truth[e], 1);
        for (const auto& [c, mask] : errorClassMasks(cls[e], cv::Mat()))
          sums[i][static_cast<int>(c)].add(summarizeErrors(maps, mask));
      }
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
      if (configs[c]->setting.format == SweepSetting{}.format && configs[c]->setting.threads == settings[i].threads)
        shared = c;
    out[i].renderMs = median(configs[shared]->rasterShadeMs) + median(configs[configOf[i]]->storeMs);
    out[i].convertMs = median(convertMs[i]);
    for (int c = 0; c < kErrorClassCount; ++c) out[i].errors[c] = sums[i][c].pooled();
  }
  return out;
}

}  // namespace s3d::cli

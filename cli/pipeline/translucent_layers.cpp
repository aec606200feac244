#include "cli/pipeline/translucent_layers.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

#include "io/image_io.h"

namespace s3d::cli {
namespace {

int indexOf(const std::vector<std::string>& channels, const std::string& name) {
  const auto it = std::find(channels.begin(), channels.end(), name);
  return it == channels.end() ? -1 : int(it - channels.begin());
}

// Above this translucent alpha the opaque surface behind contributes too little to take back
// out of the blend (the division by 1 - alpha would amplify the blend's rounding): the blend
// itself stands for it.
constexpr float kMaxUnblendAlpha = 0.98f;

// How far the flat conversion puts a translucent color from where each eye sees it: half the
// difference of the full parallax d(z) of the two surfaces (each eye moves by half of d).
double misplacementPx(const StereoRig& rig, float zTranslucent, float zOpaque) {
  const double d = std::abs(parallaxPx(rig, zTranslucent) - parallaxPx(rig, zOpaque)) / 2;  // each eye's half
  return std::isfinite(d) ? d : 0;
}

}  // namespace

TranslucentChannels findTranslucentLayer(const std::vector<std::string>& channels, const std::string& file, int frame) {
  TranslucentChannels t;
  t.r = indexOf(channels, "translucent.R");
  t.g = indexOf(channels, "translucent.G");
  t.b = indexOf(channels, "translucent.B");
  t.a = indexOf(channels, "translucent.A");
  t.z = indexOf(channels, "translucent.Z");
  t.baseR = indexOf(channels, "R");
  t.baseG = indexOf(channels, "G");
  t.baseB = indexOf(channels, "B");
  const int found = (t.r >= 0) + (t.g >= 0) + (t.b >= 0) + (t.a >= 0) + (t.z >= 0);
  if (found == 0) return {};
  std::string missing;
  for (const auto& [index, name] : {std::pair{t.r, "translucent.R"}, std::pair{t.g, "translucent.G"},
                                    std::pair{t.b, "translucent.B"}, std::pair{t.a, "translucent.A"},
                                    std::pair{t.z, "translucent.Z"}, std::pair{t.baseR, "R"},
                                    std::pair{t.baseG, "G"}, std::pair{t.baseB, "B"}})
    if (index < 0) missing += std::string(missing.empty() ? "" : ", ") + name;
  if (!missing.empty())
    throw IoError(file + " (frame " + std::to_string(frame) + "): the translucent layer is incomplete, missing " +
                  missing + (t.z < 0 ? " (its own depth, to reproject it with)" : ""));
  return t;
}

void reprojectLayered(std::vector<EyeResult>& eyes, LayeredScratch& s, const cv::Mat& color,
                      const TranslucentChannels& t, const cv::Mat& depth, const DepthEncoding& enc,
                      const StereoRig& rig, std::span<const EyeView> views, int outWidth,
                      const ReprojectSettings& settings, ReprojectStats* stats) {
  const int n = color.channels();
  s.opaque.create(color.size(), color.type());
  s.layer.create(color.size(), CV_32FC4);
  s.layerDepth.create(color.size(), CV_32F);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  // The opaque surfaces: the blend with the layer taken out; the layer and its depth apart.
  tbb::parallel_for(0, color.rows, [&](int y) {
    const float* c = color.ptr<float>(y);
    float* o = s.opaque.ptr<float>(y);
    float* l = s.layer.ptr<float>(y);
    float* z = s.layerDepth.ptr<float>(y);
    for (int x = 0; x < color.cols; ++x, c += n, o += n, l += 4) {
      std::copy(c, c + n, o);
      const float a = std::isfinite(c[t.a]) ? std::clamp(c[t.a], 0.0f, 1.0f) : 0.0f;
      const float tr[3] = {c[t.r], c[t.g], c[t.b]};
      l[0] = a > 0 ? tr[0] : 0;
      l[1] = a > 0 ? tr[1] : 0;
      l[2] = a > 0 ? tr[2] : 0;
      l[3] = a;
      z[x] = a > 0 ? c[t.z] : kInf;
      if (a > 0 && a <= kMaxUnblendAlpha) {
        const int base[3] = {t.baseR, t.baseG, t.baseB};
        for (int k = 0; k < 3; ++k) o[base[k]] = (c[base[k]] - tr[k]) / (1 - a);
      }
    }
  });
  reproject(eyes, s.opaque, depth, enc, rig, views, outWidth, settings, stats);
  ReprojectSettings layerSettings = settings;
  layerSettings.diagnostics = layerSettings.stats = false;
  layerSettings.nearestChannels.clear();  // the layer is color and alpha only
  reproject(s.layerEyes, s.layer, s.layerDepth, enc, rig, views, outWidth, layerSettings);
  // Per eye: the layer over the opaque surfaces, and the layer's own channels.
  for (std::size_t e = 0; e < eyes.size(); ++e) {
    cv::Mat& out = eyes[e].color;
    const cv::Mat& layer = s.layerEyes[e].color;
    const cv::Mat& layerZ = s.layerEyes[e].depth;
    tbb::parallel_for(0, out.rows, [&](int y) {
      float* o = out.ptr<float>(y);
      const float* l = layer.ptr<float>(y);
      const float* z = layerZ.ptr<float>(y);
      for (int x = 0; x < out.cols; ++x, o += n, l += 4) {
        const float a = l[3];
        o[t.baseR] = l[0] + (1 - a) * o[t.baseR];
        o[t.baseG] = l[1] + (1 - a) * o[t.baseG];
        o[t.baseB] = l[2] + (1 - a) * o[t.baseB];
        o[t.r] = l[0];
        o[t.g] = l[1];
        o[t.b] = l[2];
        o[t.a] = a;
        o[t.z] = z[x];
      }
    });
  }
}

void measureFlatMisplacement(TranslucentReport& report, const cv::Mat& color, const TranslucentChannels& t,
                             const cv::Mat& depth, const StereoRig& rig, bool plane) {
  const int n = color.channels();
  if (plane) report.misplacementPx.create(color.size(), CV_32F);
  std::vector<double> rowSum(std::size_t(color.rows), 0.0), rowMax(std::size_t(color.rows), 0.0);
  std::vector<long long> rowCount(std::size_t(color.rows), 0);
  tbb::parallel_for(0, color.rows, [&](int y) {
    const float* c = color.ptr<float>(y);
    const float* zo = depth.ptr<float>(y);
    float* m = plane ? report.misplacementPx.ptr<float>(y) : nullptr;
    for (int x = 0; x < color.cols; ++x, c += n) {
      const double d = c[t.a] > 0 ? misplacementPx(rig, c[t.z], zo[x]) : 0;
      if (m) m[x] = float(d);
      if (!(c[t.a] > 0)) continue;
      ++rowCount[std::size_t(y)];
      rowSum[std::size_t(y)] += d;
      rowMax[std::size_t(y)] = std::max(rowMax[std::size_t(y)], d);
    }
  });
  double sum = 0;  // rows in order: the same figures for any thread count
  report.pixels = 0;
  report.maxMisplacementPx = 0;
  for (int y = 0; y < color.rows; ++y) {
    sum += rowSum[std::size_t(y)];
    report.pixels += rowCount[std::size_t(y)];
    report.maxMisplacementPx = std::max(report.maxMisplacementPx, rowMax[std::size_t(y)]);
  }
  report.meanMisplacementPx = report.pixels ? sum / double(report.pixels) : 0;
}

}  // namespace s3d::cli

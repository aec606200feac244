// Overlays composited over finished eyes at a parallax, and the nearest content under one.
#include "stereo/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace s3d {
namespace {

constexpr float kMax = std::numeric_limits<float>::max();

// NaN -> 0, +-inf -> +-FLT_MAX: what the overlay's values count as, and what is written.
float finite(float v) { return std::isnan(v) ? 0.0f : std::clamp(v, -kMax, kMax); }

std::string describe(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows) + " " + cv::typeToString(m.type());
}

void requireOverlay(const cv::Mat& overlay, const char* what) {
  if (overlay.type() != CV_32FC4)
    throw std::invalid_argument(std::string(what) + ": the overlay is " + describe(overlay) +
                                ", expected CV_32FC4 (R, G, B, A)");
}

void checkComposite(const cv::Mat& eye, const cv::Mat& overlay, double shiftPx,
                    const OverlayTarget& target) {
  const char* what = "compositeOverlay";
  requireOverlay(overlay, what);
  if (eye.depth() != CV_32F || eye.channels() < 3)
    throw std::invalid_argument(std::string(what) + ": the eye is " + describe(eye) +
                                ", expected CV_32FC(n) with n >= 3 (R, G, B first)");
  if (eye.size() != overlay.size())
    throw std::invalid_argument(std::string(what) + ": the overlay is " + describe(overlay) +
                                ", the eye " + describe(eye) + ": sizes differ");
  if (target.alphaChannel != -1 && (target.alphaChannel < 3 || target.alphaChannel >= eye.channels()))
    throw std::invalid_argument(std::string(what) + ": alpha channel " +
                                std::to_string(target.alphaChannel) + " of a " +
                                std::to_string(eye.channels()) + "-channel eye");
  if ((target.toCompose == nullptr) != (target.fromCompose == nullptr))
    throw std::invalid_argument(std::string(what) + ": give both transfer conversions or neither");
  if (!std::isfinite(shiftPx))
    throw std::invalid_argument(std::string(what) + ": the shift is not finite");
}

// The overlay's sampling for one shift: eye column x reads columns x + n (weight w0) and
// x + n + 1 (weight w1).
struct Taps {
  int n = 0;
  float w0 = 1, w1 = 0;
};

Taps tapsFor(double shiftPx) {
  const double u = -shiftPx, n = std::floor(u), t = u - n;
  return {static_cast<int>(n), static_cast<float>(1.0 - t), static_cast<float>(t)};
}

// The shifted overlay at eye column x (premultiplied RGBA, cleaned); false when all zero.
bool sampleAt(const float* ov, int cols, const Taps& taps, int x, float o[4]) {
  const int i0 = x + taps.n, i1 = i0 + 1;
  const bool in0 = i0 >= 0 && i0 < cols, in1 = taps.w1 != 0 && i1 >= 0 && i1 < cols;
  bool any = false;
  for (int c = 0; c < 4; ++c) {
    float v = 0;
    if (in0) v = taps.w0 * finite(ov[i0 * 4 + c]);
    if (in1) v += taps.w1 * finite(ov[i1 * 4 + c]);
    o[c] = finite(v);
    any = any || o[c] != 0;
  }
  return any;
}

// e (one eye pixel) = o over e.
void over(float* e, const float o[4], const OverlayTarget& target) {
  const float alpha = std::clamp(o[3], 0.0f, 1.0f), keep = 1.0f - alpha;
  const float eyeAlpha = target.alphaChannel >= 0 ? finite(e[target.alphaChannel]) : 1.0f;
  const float outAlpha = alpha + keep * eyeAlpha;
  for (int c = 0; c < 3; ++c) {
    float v = target.toCompose ? target.toCompose(e[c]) : e[c];
    if (target.straightAlpha) v *= eyeAlpha;
    float r = alpha >= 1.0f ? o[c] : o[c] + keep * finite(v);
    if (target.straightAlpha && outAlpha > 0) r /= outAlpha;
    if (target.fromCompose) r = target.fromCompose(finite(r));
    e[c] = finite(r);
  }
  if (target.alphaChannel >= 0) e[target.alphaChannel] = finite(outAlpha);
}

}  // namespace

void compositeOverlay(cv::Mat& eye, const cv::Mat& overlay, double shiftPx,
                      const OverlayTarget& target) {
  checkComposite(eye, overlay, shiftPx, target);
  const int cols = eye.cols, ch = eye.channels();
  if (std::abs(shiftPx) >= cols + 1.0) return;  // the whole overlay is beyond the eye's edge
  const Taps taps = tapsFor(shiftPx);
  tbb::parallel_for(tbb::blocked_range<int>(0, eye.rows, 16), [&](const tbb::blocked_range<int>& r) {
    for (int y = r.begin(); y < r.end(); ++y) {
      const float* ov = overlay.ptr<float>(y);
      float* row = eye.ptr<float>(y);
      float o[4];
      for (int x = 0; x < cols; ++x)
        if (sampleAt(ov, cols, taps, x, o)) over(row + x * ch, o, target);
    }
  });
}

std::optional<float> nearestParallaxUnder(const cv::Mat& overlay, const cv::Mat& depth,
                                          const DepthEncoding& enc, const StereoRig& rig,
                                          int marginPx) {
  const char* what = "nearestParallaxUnder";
  requireOverlay(overlay, what);
  if (depth.type() != CV_32F || marginPx < 0 || overlay.rows != depth.rows ||
      overlay.cols != depth.cols - 2 * marginPx)
    throw std::invalid_argument(std::string(what) + ": the overlay is " + describe(overlay) +
                                ", the depth " + describe(depth) + " with a margin of " +
                                std::to_string(marginPx) + " px per side");
  const int w = depth.cols, h = depth.rows;
  std::vector<float> d(w), key(w), out(w);
  std::vector<uint8_t> flags(w);
  const ParallaxRow pr{d.data(), key.data(), out.data(), flags.data()};
  std::optional<float> nearest;
  for (int y = 0; y < h; ++y) {
    const float* ov = overlay.ptr<float>(y);
    auto covers = [ov](int x) { return ov[x * 4 + 3] > 0; };  // NaN alpha covers nothing
    bool any = false;
    for (int x = 0; x < overlay.cols && !any; ++x) any = covers(x);
    if (!any) continue;
    decodeDepthRow(pr, depth.ptr<float>(y), w, y, w, h, enc, rig);
    for (int x = 0; x < overlay.cols; ++x) {
      const int s = x + marginPx;
      if (covers(x) && !(flags[s] & kFlagInvalid)) nearest = std::min(nearest.value_or(d[s]), d[s]);
    }
  }
  return nearest;
}

}  // namespace s3d

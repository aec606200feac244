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

bool isZero(const float* px) { return px[0] == 0 && px[1] == 0 && px[2] == 0 && px[3] == 0; }

// One row of the overlay as an eye row shows it. Only the overlay's columns that hold
// anything are read, and only the eye columns whose taps reach them are composited, so a
// sparse overlay (subtitles, a logo) costs little.
struct ShiftedRow {
  std::vector<float> clean;    // (cols + 2) * 4: overlay pixel i (finite values) at index i + 1
  std::vector<float> shifted;  // eye columns [x0, x1]: the shifted overlay, 4 values each
  int x0 = 0, x1 = -1;

  void fill(const float* ov, int cols, const Taps& taps) {
    int first = 0, last = cols - 1;  // the overlay's columns holding anything but zeros
    while (first < cols && isZero(ov + first * 4)) ++first;
    while (last >= first && isZero(ov + last * 4)) --last;
    // Eye column x reads overlay columns x + n and x + n + 1: those that reach [first, last].
    x0 = std::max(0, first - 1 - taps.n);
    x1 = first > last ? x0 - 1 : std::min(cols - 1, last - taps.n);
    if (x0 > x1) return;  // nothing to composite
    clean.resize(static_cast<size_t>(cols + 2) * 4);
    std::fill_n(clean.begin() + first * 4, 4, 0.0f);     // overlay column first - 1
    std::fill_n(clean.begin() + (last + 2) * 4, 4, 0.0f);  // overlay column last + 1
    for (int i = first * 4; i < (last + 1) * 4; ++i) clean[i + 4] = finite(ov[i]);
    // Consecutive eye columns read consecutive overlay pixels: one straight loop.
    const int n = (x1 - x0 + 1) * 4;
    shifted.resize(n);
    const float* a = clean.data() + (x0 + taps.n + 1) * 4;
    const float* b = a + 4;
    for (int i = 0; i < n; ++i) shifted[i] = finite(taps.w0 * a[i] + taps.w1 * b[i]);
  }
};

// Eye pixels e[0 .. count) (ch values apart) = o over e, o the shifted overlay (4 values a
// pixel); pixels where o is all zero are skipped. The target's options are template
// arguments so that the common case has no branches on them.
template <bool kEyeAlpha, bool kStraight, bool kTransfer>
void overRow(float* e, int ch, const float* o, int count, const OverlayTarget& target) {
  for (int i = 0; i < count; ++i, e += ch, o += 4) {
    if (isZero(o)) continue;
    const float alpha = std::clamp(o[3], 0.0f, 1.0f), keep = 1.0f - alpha;
    float eyeAlpha = 1.0f, outAlpha = 1.0f;
    if constexpr (kEyeAlpha) {
      eyeAlpha = finite(e[target.alphaChannel]);
      outAlpha = alpha + keep * eyeAlpha;
    }
    for (int c = 0; c < 3; ++c) {
      float v = e[c];
      if constexpr (kTransfer) v = target.toCompose(v);
      if constexpr (kStraight) v *= eyeAlpha;
      float r = alpha >= 1.0f ? o[c] : o[c] + keep * finite(v);
      if constexpr (kStraight) r = outAlpha > 0 ? r / outAlpha : r;
      if constexpr (kTransfer) r = target.fromCompose(finite(r));
      e[c] = finite(r);
    }
    if constexpr (kEyeAlpha) e[target.alphaChannel] = finite(outAlpha);
  }
}

template <bool kEyeAlpha, bool kStraight>
void overRowFor(float* e, int ch, const float* o, int count, const OverlayTarget& target) {
  if (target.toCompose)
    overRow<kEyeAlpha, kStraight, true>(e, ch, o, count, target);
  else
    overRow<kEyeAlpha, kStraight, false>(e, ch, o, count, target);
}

void overRowFor(float* e, int ch, const float* o, int count, const OverlayTarget& target) {
  if (target.alphaChannel < 0)
    overRowFor<false, false>(e, ch, o, count, target);
  else if (target.straightAlpha)
    overRowFor<true, true>(e, ch, o, count, target);
  else
    overRowFor<true, false>(e, ch, o, count, target);
}

}  // namespace

void compositeOverlay(cv::Mat& eye, const cv::Mat& overlay, double shiftPx,
                      const OverlayTarget& target) {
  checkComposite(eye, overlay, shiftPx, target);
  const int cols = eye.cols, ch = eye.channels();
  if (std::abs(shiftPx) >= cols + 1.0) return;  // the whole overlay is beyond the eye's edge
  const Taps taps = tapsFor(shiftPx);
  tbb::parallel_for(tbb::blocked_range<int>(0, eye.rows, 16), [&](const tbb::blocked_range<int>& r) {
    ShiftedRow row;
    for (int y = r.begin(); y < r.end(); ++y) {
      row.fill(overlay.ptr<float>(y), cols, taps);
      if (row.x0 <= row.x1)
        overRowFor(eye.ptr<float>(y) + row.x0 * ch, ch, row.shifted.data(), row.x1 - row.x0 + 1, target);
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

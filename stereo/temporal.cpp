// Temporal depth smoothing and automatic convergence; see temporal.h. The EMA is the usual
// first-order recursive filter; flicker of amplitude A (alternating sign) settles to
// A * alpha / (2 - alpha), because the filter's gain at the Nyquist frequency is
// alpha / (2 - alpha).
#include "stereo/temporal.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

namespace s3d {

DepthSmoothing depthSmoothingFor(DepthKind kind, float alpha) {
  assert(alpha > 0.f && alpha <= 1.f);
  return {alpha, kind == DepthKind::Z || kind == DepthKind::Distance};
}

void smoothDepth(cv::Mat& depth, DepthHistory& history, const cv::Mat& invalid,
                 const DepthSmoothing& s, bool reset) {
  assert(depth.type() == CV_32F);
  assert(invalid.empty() || (invalid.type() == CV_8U && invalid.size() == depth.size()));
  assert(s.alpha > 0.f && s.alpha <= 1.f);
  if (reset || history.smoothed.size() != depth.size() || history.smoothed.type() != CV_32F)
    history.smoothed = cv::Mat(depth.size(), CV_32F, cv::Scalar(std::nanf("")));
  const float a = s.alpha, keep = 1.f - s.alpha;
  for (int y = 0; y < depth.rows; ++y) {
    float* v = depth.ptr<float>(y);
    float* h = history.smoothed.ptr<float>(y);
    const uint8_t* bad = invalid.empty() ? nullptr : invalid.ptr<uint8_t>(y);
    for (int x = 0; x < depth.cols; ++x) {
      const float cur = v[x];
      const bool valid = std::isfinite(cur) && (!s.inverse || cur > 0.f) && !(bad && bad[x]);
      if (!valid) continue;  // neither pollutes the history nor is overwritten
      if (std::isnan(h[x])) {
        h[x] = cur;  // first valid value since the reset: passes through
        continue;
      }
      const float out = s.inverse ? 1.f / (a / cur + keep / h[x]) : a * cur + keep * h[x];
      h[x] = out;
      v[x] = out;
    }
  }
}

double depthPercentile(const cv::Mat& values, double percentile, bool disparity) {
  assert(values.type() == CV_32F);
  assert(percentile >= 0 && percentile <= 100);
  std::vector<float> valid;
  valid.reserve(values.total());
  for (int y = 0; y < values.rows; ++y) {
    const float* v = values.ptr<float>(y);
    for (int x = 0; x < values.cols; ++x)
      if (std::isfinite(v[x]) && (disparity || v[x] > 0.f)) valid.push_back(v[x]);
  }
  if (valid.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double rank = percentile / 100.0 * double(valid.size() - 1);
  const size_t lo = size_t(std::floor(rank));
  std::nth_element(valid.begin(), valid.begin() + lo, valid.end());
  const double vLo = valid[lo];
  if (lo + 1 >= valid.size()) return vLo;
  const double vHi = *std::min_element(valid.begin() + lo + 1, valid.end());
  return vLo + (rank - double(lo)) * (vHi - vLo);
}

ConvergencePick updateAutoConvergence(ConvergenceState& state, const cv::Mat& depth,
                                      const AutoConvergence& a, bool cut) {
  assert(a.alpha > 0 && a.alpha <= 1);
  ConvergencePick pick;
  pick.framePercentile = depthPercentile(depth, a.percentile, a.disparity);
  auto toValue = [&a](double w) { return a.disparity ? w : 1.0 / w; };
  if (cut) state.primed = false;
  if (std::isnan(pick.framePercentile)) {
    if (state.primed) pick.value = toValue(state.smoothed);
    return pick;
  }
  const double w = a.disparity ? pick.framePercentile : 1.0 / pick.framePercentile;
  if (!state.primed || std::fabs(w - state.smoothed) > a.cutThreshold) {
    pick.cut = state.primed || cut;  // the very first frame is not a cut
    state.primed = true;
    state.smoothed = w;
  } else {
    state.smoothed = a.alpha * w + (1 - a.alpha) * state.smoothed;
  }
  pick.value = toValue(state.smoothed);
  return pick;
}

}  // namespace s3d

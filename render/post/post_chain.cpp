#include "render/post/post_chain.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "render/hdr/srgb8.h"

namespace s3d {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// srgbFromLinear on [0, 1] by a 4096-interval table, linearly interpolated (error < 1e-4 above
// the linear toe, far below the 8-bit step): pow per channel would cost more than the chain.
float srgbEncode(float v) {
  static const std::vector<float> table = [] {
    std::vector<float> t(4097);
    for (int i = 0; i <= 4096; ++i) t[std::size_t(i)] = float(srgbFromLinear(i / 4096.0));
    return t;
  }();
  const float x = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f) * 4096.0f;
  const int i = std::min(int(x), 4095);
  const float f = x - float(i);
  return table[std::size_t(i)] + f * (table[std::size_t(i) + 1] - table[std::size_t(i)]);
}

}  // namespace

void runPostChain(PostResult& out, const cv::Mat& buffer, double bufferExposure, const cv::Mat* velocity,
                  const PostSettings& s) {
  out = PostResult{};
  auto t = Clock::now();
  cv::Mat hdr;
  if (s.motionBlur && velocity) {
    motionBlur(hdr, buffer, *velocity, s.motion);
    out.motionBlurMs = msSince(t);
  } else {
    hdr = buffer;
  }
  t = Clock::now();
  cv::Mat exposed = hdr * bufferExposure;
  if (s.bloom) {
    out.bloomHadSource = addBloom(exposed, s.bloomSettings);
    out.bloomMs = msSince(t);
  }
  t = Clock::now();
  cv::Mat display = toneMapImage(exposed, 1.0, s.curve);
  tbb::parallel_for(0, display.rows, [&](int y) {
    cv::Vec3f* p = display.ptr<cv::Vec3f>(y);
    for (int x = 0; x < display.cols; ++x)
      for (int c = 0; c < 3; ++c) p[x][c] = srgbEncode(p[x][c]);
  });
  out.toneMapMs = msSince(t);
  if (s.grade) {
    t = Clock::now();
    applyLut(display, s.lut);
    out.gradeMs = msSince(t);
  }
  if (s.mlaa) {
    t = Clock::now();
    cv::Mat aa;
    out.mlaaPixels = mlaa(aa, display, s.mlaaSettings);
    display = aa;
    out.mlaaMs = msSince(t);
  }
  display.convertTo(out.display, CV_8UC3, 255.0);  // rounds to nearest, saturates
}

}  // namespace s3d

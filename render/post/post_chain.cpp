#include "render/post/post_chain.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "render/hdr/srgb8.h"

namespace s3d {
namespace {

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

void toneMapToSrgb(cv::Mat& img, ToneCurve curve) {
  tbb::parallel_for(0, img.rows, [&](int y) {
    float* p = img.ptr<float>(y);
    for (int x = 0; x < img.cols * 3; ++x) {
      const float v = p[x];
      const float mapped = curve == ToneCurve::Reinhard ? (v > 0 ? (std::isinf(v) ? 1.0f : v / (1.0f + v)) : 0.0f)
                                                        : float(toneMap(v, curve));
      p[x] = srgbEncode(mapped);  // NaN -> 0
    }
  });
}

}  // namespace s3d

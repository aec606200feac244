#include "render/post/post_chain.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "render/hdr/srgb8.h"

namespace s3d {
namespace {

// srgbFromLinear at 4097 points on [0, 1]: the nodes of the chain's sRGB encode.
const float* srgbTable() {
  static const std::vector<float> table = [] {
    std::vector<float> t(4097);
    for (int i = 0; i <= 4096; ++i) t[std::size_t(i)] = float(srgbFromLinear(i / 4096.0));
    return t;
  }();
  return table.data();
}

// srgbFromLinear on [0, 1] by the 4096-interval table, linearly interpolated (error < 1e-4 above
// the linear toe, far below the 8-bit step): pow per channel would cost more than the chain.
inline float srgbEncode(const float* table, float v) {
  const float x = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f) * 4096.0f;
  const int i = std::min(int(x), 4095);
  const float f = x - float(i);
  return table[i] + f * (table[i + 1] - table[i]);
}

inline float reinhardFloat(float v) { return v > 0 ? (std::isinf(v) ? 1.0f : v / (1.0f + v)) : 0.0f; }

// One row: exposure, curve and encode per channel into out, then the grade per pixel while the
// row is in cache.
template <class Curve>
void encodeRow(float* out, const float* in, int cols, float exposure, const Curve& curve, const PackedLut* grade) {
  const float* table = srgbTable();
  for (int x = 0; x < cols * 3; ++x) out[x] = srgbEncode(table, curve(in[x] * exposure));
  if (grade) applyLutRow(*grade, reinterpret_cast<cv::Vec3f*>(out), cols);
}

}  // namespace

float toneMapToSrgb(float exposed, ToneCurve curve) {
  return srgbEncode(srgbTable(), curve == ToneCurve::Reinhard ? reinhardFloat(exposed) : float(toneMap(exposed, curve)));
}

void encodeDisplay(cv::Mat& dst, const cv::Mat& src, float exposure, ToneCurve curve, const ColorLut* grade) {
  CV_Assert(src.type() == CV_32FC3);
  if (dst.data != src.data) dst.create(src.size(), CV_32FC3);
  CV_Assert(dst.size() == src.size());
  const PackedLut packed = grade ? packLut(*grade) : PackedLut{};
  const PackedLut* lut = grade ? &packed : nullptr;
  tbb::parallel_for(0, src.rows, [&](int y) {
    float* out = dst.ptr<float>(y);
    const float* in = src.ptr<float>(y);
    if (curve == ToneCurve::Reinhard)
      encodeRow(out, in, src.cols, exposure, reinhardFloat, lut);
    else
      encodeRow(out, in, src.cols, exposure, [&](float v) { return float(toneMap(v, curve)); }, lut);
  });
}

}  // namespace s3d

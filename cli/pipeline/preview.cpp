#include "cli/pipeline/preview.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "stereo/diagnostics.h"

namespace s3d::cli {

cv::Mat rgbChannels(const cv::Mat& color) {
  CV_Assert(color.depth() == CV_32F && color.channels() >= 1);
  if (color.channels() == 3) return color;  // already R, G, B: no copy
  std::vector<cv::Mat> planes;
  cv::split(color, planes);
  if (planes.size() < 3) planes = {planes[0], planes[0], planes[0]};
  planes.resize(3);
  cv::Mat rgb;
  cv::merge(planes, rgb);
  return rgb;
}

cv::Mat linearRgb(const cv::Mat& color, Transfer transfer) {
  cv::Mat rgb = rgbChannels(color);
  if (rgb.data == color.data) rgb = rgb.clone();  // converted in place below
  if (transfer == Transfer::SRGB)
    rgb.forEach<cv::Vec3f>([](cv::Vec3f& p, const int*) {
      for (int c = 0; c < 3; ++c) p[c] = srgbToLinear(p[c]);
    });
  return rgb;
}

namespace {

template <typename T>
void encodeDisplay(const cv::Mat& rgb, cv::Mat& out, bool encode, float scale) {
  for (int y = 0; y < rgb.rows; ++y) {
    const auto* src = rgb.ptr<cv::Vec3f>(y);
    auto* dst = out.ptr<cv::Vec<T, 3>>(y);
    for (int x = 0; x < rgb.cols; ++x)
      for (int c = 0; c < 3; ++c) {
        float v = src[x][c];
        v = v > 0 ? std::min(v, 1.0f) : 0.0f;  // also maps NaN to 0
        if (encode) v = linearToSrgb(v);
        dst[x][c] = static_cast<T>(v * scale + 0.5f);
      }
  }
}

}  // namespace

void displayPreviewInto(const cv::Mat& color, Transfer transfer, int depth, cv::Mat& out) {
  const cv::Mat rgb = rgbChannels(color);
  const bool encode = transfer == Transfer::Linear;
  if (depth == CV_16U) {
    out.create(rgb.size(), CV_16UC3);
    encodeDisplay<uint16_t>(rgb, out, encode, 65535.0f);
  } else {
    out.create(rgb.size(), CV_8UC3);
    encodeDisplay<uint8_t>(rgb, out, encode, 255.0f);
  }
}

cv::Mat displayPreview(const cv::Mat& color, Transfer transfer, int depth) {
  cv::Mat out;
  displayPreviewInto(color, transfer, depth, out);
  return out;
}

cv::Mat sourceDepthPreview(const cv::Mat& depth, const DepthEncoding& enc, const StereoRig& rig) {
  CV_Assert(depth.type() == CV_32FC1);
  const int w = depth.cols;
  cv::Mat z(depth.size(), CV_32F), key(depth.size(), CV_32F);
  std::vector<float> dPx(w);
  for (int y = 0; y < depth.rows; ++y)
    decodeDepthRow({dPx.data(), key.ptr<float>(y), z.ptr<float>(y), nullptr},
                   depth.ptr<float>(y), w, y, w, depth.rows, enc, rig);
  if (enc.kind != DepthKind::Disparity) return depthPreview(z);

  // key is the unclamped parallax, smaller nearer; 1 / (top - key) is a positive stand-in
  // depth whose inverse grows with nearness. Unscattered pixels (key = +inf) give -0: invalid.
  float top = -std::numeric_limits<float>::infinity();
  for (int y = 0; y < key.rows; ++y)
    for (float k : std::span(key.ptr<float>(y), w))
      if (std::isfinite(k)) top = std::max(top, k);
  for (int y = 0; y < key.rows; ++y) {
    float* k = key.ptr<float>(y);
    float* out = z.ptr<float>(y);
    for (int x = 0; x < w; ++x) out[x] = std::isfinite(k[x]) ? 1.0f / (top + 1.0f - k[x]) : -1.0f;
  }
  return depthPreview(z);
}

}  // namespace s3d::cli

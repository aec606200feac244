#include "render/post/bloom.h"

#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace s3d {

bool addBloom(cv::Mat& exposed, const BloomSettings& s) {
  CV_Assert(exposed.type() == CV_32FC3);
  cv::Mat high(exposed.size(), CV_32FC3);
  std::vector<std::uint8_t> anyRow(std::size_t(exposed.rows), 0);
  tbb::parallel_for(0, exposed.rows, [&](int y) {
    const cv::Vec3f* in = exposed.ptr<cv::Vec3f>(y);
    cv::Vec3f* out = high.ptr<cv::Vec3f>(y);
    bool any = false;
    for (int x = 0; x < exposed.cols; ++x)
      for (int c = 0; c < 3; ++c) {
        const float v = in[x][c];
        const float h = std::isfinite(v) ? std::clamp(v - s.threshold, 0.0f, 1e4f) : 0.0f;
        out[x][c] = h;
        any |= h > 0;
      }
    anyRow[std::size_t(y)] = any;
  });
  if (std::find(anyRow.begin(), anyRow.end(), 1) == anyRow.end()) return false;
  std::vector<cv::Mat> chain{high};
  for (int l = 0; l < std::max(1, s.levels) && chain.back().cols >= 4 && chain.back().rows >= 4; ++l) {
    cv::Mat down;
    cv::pyrDown(chain.back(), down);
    chain.push_back(down);
  }
  cv::Mat acc = chain.back();
  for (std::size_t l = chain.size() - 1; l-- > 1;) {
    cv::Mat up;
    cv::pyrUp(acc, up, chain[l].size());
    acc = up + chain[l];
  }
  cv::Mat full;
  cv::pyrUp(acc, full, exposed.size());
  const float w = s.intensity / float(std::max<std::size_t>(1, chain.size() - 1));
  cv::scaleAdd(full, w, exposed, exposed);
  return true;
}

}  // namespace s3d

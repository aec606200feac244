#include "io/data_window.h"

#include <cstring>

namespace s3d {

cv::Mat placeInDisplayWindow(const cv::Mat& data, const cv::Rect& dataWindow,
                             const cv::Rect& displayWindow) {
  CV_Assert(data.cols == dataWindow.width && data.rows == dataWindow.height);
  if (dataWindow == displayWindow) return data;
  // Zero outside the data window, as Nuke shows it: black, no alpha, depth 0 (invalid).
  // (memset, because cv::Scalar fills cover at most 4 channels and these may have more)
  cv::Mat full(displayWindow.size(), data.type());
  std::memset(full.data, 0, full.total() * full.elemSize());
  const cv::Rect overlap = dataWindow & displayWindow;
  if (overlap.empty()) return full;
  data(overlap - dataWindow.tl()).copyTo(full(overlap - displayWindow.tl()));
  return full;
}

}  // namespace s3d

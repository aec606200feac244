#include "cli/pipeline/error_classes.h"

#include "stereo/reproject.h"

namespace s3d::cli {
namespace {

cv::Mat classMask(const cv::Mat& classes, PixelClass c) {
  cv::Mat m;
  cv::compare(classes, static_cast<int>(c), m, cv::CMP_EQ);
  return m;
}

}  // namespace

std::vector<std::pair<ErrorClass, cv::Mat>> errorClassMasks(const cv::Mat& classes, const cv::Mat& visibleMask) {
  std::vector<std::pair<ErrorClass, cv::Mat>> rows = {{ErrorClass::All, cv::Mat()}};
  if (!classes.empty() || !visibleMask.empty()) {
    cv::Mat visible = classes.empty() ? visibleMask : classMask(classes, PixelClass::Source);
    if (!classes.empty() && !visibleMask.empty()) cv::bitwise_and(visible, visibleMask, visible);
    rows.emplace_back(ErrorClass::Visible, visible);
  }
  if (!classes.empty()) {
    rows.emplace_back(ErrorClass::Rounding, classMask(classes, PixelClass::Rounding));
    rows.emplace_back(ErrorClass::Disocclusion, classMask(classes, PixelClass::Disocclusion));
    rows.emplace_back(ErrorClass::ScreenEdge, classMask(classes, PixelClass::ScreenEdge));
  }
  return rows;
}

}  // namespace s3d::cli

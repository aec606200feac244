#pragma once
// EXR data windows: a file may store only a rectangle (the data window) of the image it
// describes (the display window), e.g. an auto-cropped render. Internal to io/.

#include <opencv2/core.hpp>

namespace s3d {

// Returns `data` (pixels of dataWindow, any type) placed in a zero image of the display
// window's size; parts of the data window outside the display window are dropped. Returns
// `data` itself when the windows are equal. Both windows are in the same pixel coordinates.
cv::Mat placeInDisplayWindow(const cv::Mat& data, const cv::Rect& dataWindow,
                             const cv::Rect& displayWindow);

}  // namespace s3d

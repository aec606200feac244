#include "cli/report/inpaint_holes.h"

#include <stdexcept>
#include <vector>

#include <opencv2/photo.hpp>

namespace s3d::cli {

void inpaintHoles(EyeResult& eye, double radiusPx) {
  if (eye.pixelClass.empty() || eye.pixelClass.size() != eye.color.size())
    throw std::invalid_argument("inpaintHoles: the eye has no pixel classes (reproject with diagnostics)");
  cv::Mat holes;
  cv::compare(eye.pixelClass, static_cast<int>(PixelClass::Empty), holes, cv::CMP_EQ);
  if (cv::countNonZero(holes) == 0) return;
  std::vector<cv::Mat> planes;
  cv::split(eye.color, planes);
  for (cv::Mat& p : planes) {
    cv::Mat filled;
    // Navier-Stokes: OpenCV 4.6's Telea on 32-bit float planes overshoots far outside the
    // values around the hole (a constant 0.25 came back as -0.58 .. 2.1); NS keeps it.
    cv::inpaint(p, holes, filled, radiusPx, cv::INPAINT_NS);
    p = filled;
  }
  cv::merge(planes, eye.color);
}

}  // namespace s3d::cli

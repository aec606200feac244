#include "stereo/rig.h"

#include <cmath>
#include <numbers>

namespace s3d {

double focalFromFov(double fovDeg, int widthPx) {
  return 0.5 * widthPx / std::tan(fovDeg * std::numbers::pi / 360.0);
}

double dBackFromDisplay(double eyeSeparationMm, double screenWidthMm, int widthPx) {
  return eyeSeparationMm / screenWidthMm * widthPx;
}

double parallaxPx(const StereoRig& rig, double z) {
  return rig.focalPx * rig.interaxial * (1.0 / rig.convergence - 1.0 / z);
}

}  // namespace s3d

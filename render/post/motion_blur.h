#pragma once
// Per-object motion blur: screen-space velocity of the pixels of dynamic objects (where the
// surface point under the pixel was one frame earlier, through that frame's camera), then a
// gather of `samples` bilinear taps along the velocity over the shutter, on those pixels only.
// Static objects keep velocity 0 and are left untouched, whatever the camera does.

#include <opencv2/core.hpp>

#include <vector>

#include "render/camera/camera.h"
#include "render/raster/gbuffer.h"

namespace s3d {

struct MotionBlurSettings {
  float shutter = 0.5f;  // fraction of a frame the shutter is open
  int samples = 8;       // taps along the velocity (>= 2)
  float maxPx = 32;      // velocity length clamp, pixels
};

// `velocity` (CV_32FC2, allocated): current minus previous pixel position of the surface point,
// pixels per frame, for pixels whose object has a motion; 0 elsewhere. nowToPrev[objectId] is
// the world-now to world-previous transform of that object (empty or absent = static).
// Returns the number of moving pixels.
struct ObjectMotion {
  bool moving = false;
  cv::Matx44d nowToPrev = cv::Matx44d::eye();
};
long long objectVelocity(cv::Mat& velocity, const GBuffer& g, const Camera& now, const Camera& prev,
                         const std::vector<ObjectMotion>& byObjectId);

// Blurs `src` (CV_32FC3) along `velocity` into `dst` (allocated, must not alias src); pixels
// with zero velocity are copied exactly. Rows in parallel, deterministic.
void motionBlur(cv::Mat& dst, const cv::Mat& src, const cv::Mat& velocity, const MotionBlurSettings& s = {});

}  // namespace s3d

#pragma once
// The sky at this stage of the renderer: a gradient from the horizon to the zenith, and the
// irradiance it gives a surface. Light probes (a later pass) replace the ambient part.

#include <opencv2/core.hpp>

#include "render/scene/scene.h"

namespace s3d {

// Radiance of the sky seen in world direction `dir` (unit; z up): the horizon colour at and
// below the horizon, blending linearly in dir.z to the zenith colour straight up, times the
// sky's intensity.
cv::Vec3f skyRadiance(const SkyLight& sky, const cv::Vec3f& dir);

// Irradiance from the sky on a surface with unit normal n: a hemisphere model, pi times the
// sky's radiance towards the normal's side blended by how far the normal faces up (a surface
// facing down sees the ground, taken as a quarter of the horizon colour). Exact for n = +z
// under a uniform sky: pi * L.
cv::Vec3f skyIrradiance(const SkyLight& sky, const cv::Vec3f& n);

}  // namespace s3d

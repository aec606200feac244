#pragma once
// Instance transforms as 4x4 matrices (column vectors: world = M * object).

#include "render/scene/scene.h"

#include <opencv2/core.hpp>

namespace s3d {

// The rotation of `t`: Rz(yaw) * Rx(pitch) * Ry(roll), or the axis-angle rotation (right-hand
// rule about the unit axis). Degrees in, orthonormal matrix out.
cv::Matx33d rotationOf(const Transform& t);

// translate * rotate * scale.
cv::Matx44d transformMatrix(const Transform& t);

}  // namespace s3d

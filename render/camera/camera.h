#pragma once
// The renderer's cameras: the center camera and the two true eyes, exactly the parallax model
// of docs/parallax.md so that a diffuse plane reprojected by s3d matches the true eye.
//
// World: metres, right-handed, z up. A camera has a pose (position, forward, up; right =
// forward x up). View space: x = right, y = up, z = forward; z is the planar depth that the
// renderer writes and s3d converts. An eye at offset k (interaxials; -0.5 left, +0.5 right,
// 0 center) sits at position + k*b*right with a parallel axis, and shifts its sensor so that
// the plane z = z_c has zero parallax. With f = (width/2)/tan(fov/2), cx = (width+2*overscan)/2,
// cy = height/2, a view-space point v lands at pixel coordinates
//     x = cx + f*v.x/v.z + f*k*b/z_c,   y = cy - f*v.y/v.z
// (pixel (px,py) covers [px,px+1) x [py,py+1); its center is px+0.5). So a point at planar
// depth z moves by k*d(z) with d(z) = f*b*(1/z_c - 1/z) between the center camera and eye k.

#include <opencv2/core.hpp>

namespace s3d {

struct CameraPose {
  cv::Vec3d position{0, 0, 0};  // world, metres
  cv::Vec3d forward{0, 1, 0};   // unit
  cv::Vec3d up{0, 0, 1};        // unit, orthogonal to forward
};

struct Camera {
  CameraPose pose;
  int width = 1280;           // output width, pixels, without overscan
  int height = 720;
  int overscanPx = 0;         // extra columns rendered on each side, same focal length
  double fovDeg = 60;         // horizontal field of view of `width`
  double nearZ = 0.1;         // near clipping plane, metres (planar depth)
  double farZ = 5000;         // far plane, metres: nothing beyond is drawn
  double eyeK = 0;            // eye offset in interaxials: 0 center, -0.5 left, +0.5 right
  double interaxial = 0.065;  // b, metres
  double convergence = 10;    // z_c, metres (> 0; inf = parallel rig)
};

inline int fullWidth(const Camera& c) { return c.width + 2 * c.overscanPx; }
double focalPx(const Camera& c);                 // (width/2)/tan(fov/2)
cv::Vec3d eyePosition(const Camera& c);          // position + k*b*right
cv::Matx44d worldToView(const Camera& c);        // rows: right, up, forward; origin at the eye
// Projection of view space to clip space (x_c, y_c, z_c, w_c) with w_c = v.z (planar depth):
// x_ndc = x_c/w_c in [-1,1] maps to pixel x = (x_ndc+1)*fullWidth/2, y_ndc to y = (1-y_ndc)*height/2,
// z_ndc in [0,1] from near to far (D3D style). Includes the sensor shift f*k*b/z_c.
cv::Matx44d viewToClip(const Camera& c);

}  // namespace s3d

#pragma once
// Clipping of a triangle in homogeneous clip space (before the divide by w), against the
// near plane w >= near and a guard band around the screen, with Sutherland-Hodgman.
// Only the near plane changes what is visible; the guard band (far outside the screen)
// keeps fixed-point screen coordinates in range (see triangle_setup.h).

#include <opencv2/core.hpp>

namespace s3d::raster {

// A vertex in clip space with the attributes the G-buffer interpolates. Attributes are
// linear in clip space, so clipping interpolates them with the same t as x, y, w.
struct ClipVertex {
  double x = 0, y = 0, w = 0;  // clip space (z is not needed: depth is 1/w)
  cv::Vec3f position;          // world, metres
  cv::Vec3f normal;            // world, unit (or zero)
  cv::Vec2f uv;                // metres
};

// Half-spaces kept: w >= nearW, |x| <= guardX * w, |y| <= guardY * w.
struct ClipPlanes {
  double nearW = 0.1;
  double guardX = 1, guardY = 1;
};

inline constexpr int kMaxClipVertices = 8;  // 3 + one per plane

// Clips triangle v[0..2] to `planes`; writes the convex polygon (same winding) to out and
// returns its vertex count (0 if nothing remains, else 3 .. kMaxClipVertices).
// A new vertex on an edge is computed from the edge's inside end toward its outside end, so
// two triangles sharing that edge get the same vertex bit for bit (no crack along it).
int clipTriangle(ClipVertex out[kMaxClipVertices], const ClipVertex v[3], const ClipPlanes& planes);

// True if every vertex lies inside the guard band and in front of the near plane.
bool insideClipPlanes(const ClipVertex v[3], const ClipPlanes& planes);

}  // namespace s3d::raster

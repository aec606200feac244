#pragma once
// Coverage of triangles given directly in screen space, through the rasterizer's own setup,
// binning and tile loop but without depth test: each covered sample is counted. This is how
// the fill rule is tested (every sample of a mesh counted exactly once, D3D's examples).

#include <opencv2/core.hpp>

#include <span>

#include "render/raster/rasterize.h"

namespace s3d {

// Pixel coordinates: x right, y down, pixel (i, j) covers [i, i+1) x [j, j+1) with its sample
// at the center. Counter-clockwise on screen is front-facing (as rasterize() sees a mesh).
struct ScreenTriangle {
  cv::Vec2d v[3];
};

// Returns a CV_32S image of `size` holding, per pixel, how many triangles cover its center.
// Back faces are skipped if s.cullBackFaces. Tiles of s.tileWidth x s.tileHeight in parallel.
// Throws std::invalid_argument for an empty size or one over 16384 px, a bad tile size, or a
// vertex that is not finite or lies more than 8192 px outside the image.
cv::Mat rasterizeScreenTriangles(cv::Size size, std::span<const ScreenTriangle> tris,
                                 const RasterSettings& s = {});

}  // namespace s3d

#pragma once
// The G-buffer the rasterizer writes and the shading pass reads: per pixel, what the
// nearest surface at the pixel center is (docs/renderer.md section 7).

#include <opencv2/core.hpp>

#include "render/camera/camera.h"

namespace s3d {

// All planes are fullWidth(camera) x height. Where nothing was drawn (sky): depth +inf,
// objectId 0, materialId 0, and normal, position and uv all zero.
struct GBuffer {
  cv::Mat depth;       // CV_32F planar view depth z, metres (1 / interpolated 1/w)
  cv::Mat normal;      // CV_32FC3 world-space unit normal (interpolated vertex normal)
  cv::Mat position;    // CV_32FC3 world position, metres
  cv::Mat uv;          // CV_32FC2 surface coordinates, metres
  cv::Mat objectId;    // CV_32S DrawItem::objectId; 0 = sky
  cv::Mat materialId;  // CV_32S DrawItem::materialId
  cv::Mat triangle;    // CV_32S index of the triangle in its draw item's mesh (per-vertex probe lookup); 0 for sky
};

// (Re)allocates every plane of g to the camera's full size. Planes that already have the
// right size and type are kept (no new memory, contents left as they were), so a renderer
// reusing one GBuffer per frame page-faults its memory once.
// Throws std::invalid_argument for a camera with a non-positive size or negative overscan.
void allocateGBuffer(GBuffer& g, const Camera& cam);

}  // namespace s3d

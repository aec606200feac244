#pragma once
// Triangle meshes and what the rasterizer draws: the meeting point of the scene model
// (render/scene/, which tessellates primitives into meshes and poses instances per frame)
// and the rasterizer (render/raster/, which draws them).
//
// World space: metres, right-handed, z up (the SH basis of docs/renderer.md uses z up too).

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace s3d {

// An indexed triangle mesh in object space. positions, normals and uvs are per vertex and of
// equal size; indices holds three vertex indices per triangle, counter-clockwise seen from
// the side the normal points to (the front face). uv is in metres along the surface, so a
// procedural texture's period is in metres whatever the primitive's size.
struct Mesh {
  std::vector<cv::Vec3f> positions;  // object space, metres
  std::vector<cv::Vec3f> normals;    // object space, unit length
  std::vector<cv::Vec2f> uvs;        // metres
  std::vector<std::uint32_t> indices;
};

// One mesh placed in the world for one frame.
struct DrawItem {
  const Mesh* mesh = nullptr;       // not owned; outlives the draw
  cv::Matx44d modelToWorld = cv::Matx44d::eye();  // rigid or scaled; normals use its inverse transpose
  std::uint32_t objectId = 0;       // written to the G-buffer's id channel; 0 is reserved for sky
  std::uint32_t materialId = 0;     // index into the scene's materials
  bool dynamic = false;             // moves during the clip (cars): matters for shadows and probes
  bool translucent = false;         // its material's opacity is below 1 (isTranslucent)
};

}  // namespace s3d

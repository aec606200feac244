#pragma once
// The tiled CPU rasterizer: draw items in, G-buffer out (docs/renderer.md section 7).
//
// Pipeline: vertices to clip space (items and vertex blocks in parallel); per chunk of
// consecutive triangles (in parallel): frustum rejection, clipping against the near plane
// in clip space (and a guard band far off screen), screen mapping x = (x/w+1)*W/2, y = (1-y/w)*H/2,
// snapping to 1/256 pixel, back-face culling, setup and binning to tiles; then tiles in
// parallel, each drawing its triangles in submission order into a tile-local visibility
// buffer (q = 1/planar depth and a triangle id; strictly nearer wins, so of equal depths the
// first submitted wins), then resolving every pixel's attributes from the winning
// triangle's setup and the pixel's exact edge values (perspective-correct: lambda_i/w_i
// normalised by their sum). Each pixel's result depends only on the pixel and the triangle
// list, so the G-buffer is bit-identical for any thread count and tile size.

#include <memory>
#include <span>

#include "render/camera/camera.h"
#include "render/raster/gbuffer.h"
#include "render/scene/mesh.h"

namespace s3d {

struct RasterSettings {
  int tileWidth = 64;         // pixels; any tile size gives the same G-buffer
  int tileHeight = 32;
  bool cullBackFaces = true;  // drop triangles seen from behind (see Mesh: CCW = front)
};

// Draws `items` (in order) as seen by `cam` into `out`, which is (re)allocated with
// allocateGBuffer and has every pixel written (GBuffer documents the sky values). A pixel is
// covered by a triangle if its center is (top-left rule on shared edges); only surfaces with
// near <= z < far are drawn. Normals are transformed by the inverse transpose of
// modelToWorld and renormalised per pixel.
// Throws std::invalid_argument for: a camera outside its ranges (size, fov in (0, 180),
// 0 < nearZ < farZ, a pose whose forward and up are parallel, a size over 16384 px), a draw
// item without a mesh, a mesh whose attribute arrays differ in size, whose index count is
// not a multiple of 3 or which indexes past its vertices, a non-finite or non-affine or
// singular modelToWorld, a non-finite vertex, or an id above INT32_MAX.
void rasterize(GBuffer& out, const Camera& cam, std::span<const DrawItem> items, const RasterSettings& s = {});

// The working memory of rasterize() (transformed vertices, set-up triangles, bins, tile
// buffers, ~200 bytes per triangle). A render loop keeps one and passes it to every frame
// so that steady-state frames allocate and page-fault nothing (fresh pages would cost
// more than the rasterization). One scratch per concurrent rasterize() call.
struct RasterScratchData;
struct RasterScratch {
  RasterScratch();
  ~RasterScratch();
  RasterScratch(RasterScratch&&) noexcept;
  RasterScratch& operator=(RasterScratch&&) noexcept;
  std::unique_ptr<RasterScratchData> data;  // opaque, defined in rasterize.cpp
};

// rasterize() reusing `scratch`; the same G-buffer bit for bit.
void rasterize(GBuffer& out, RasterScratch& scratch, const Camera& cam, std::span<const DrawItem> items,
               const RasterSettings& s = {});

}  // namespace s3d

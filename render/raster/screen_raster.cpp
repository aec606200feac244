#include "render/raster/screen_raster.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/raster/bins.h"
#include "render/raster/tile_grid.h"
#include "render/raster/triangle_setup.h"

namespace s3d {

using namespace raster;

cv::Mat rasterizeScreenTriangles(cv::Size size, std::span<const ScreenTriangle> tris, const RasterSettings& s) {
  if (size.width > kMaxImageSide || size.height > kMaxImageSide)
    throw std::invalid_argument("screen raster: image larger than " + std::to_string(kMaxImageSide) + " px on a side");
  const TileGrid grid = makeTileGrid(size, s.tileWidth, s.tileHeight);
  for (size_t i = 0; i < tris.size(); ++i)
    for (const cv::Vec2d& p : tris[i].v)
      if (!(p[0] >= -kGuardBandPx && p[0] <= size.width + kGuardBandPx && p[1] >= -kGuardBandPx &&
            p[1] <= size.height + kGuardBandPx))
        throw std::invalid_argument("screen raster: triangle " + std::to_string(i) +
                                    " has a vertex that is not finite or lies outside the guard band");
  if (tris.size() > size_t(kChunkTriangles) * ((size_t(1) << (32 - kLocalBits)) - 2))
    throw std::invalid_argument("screen raster: too many triangles");

  std::vector<TriangleChunk> chunks((tris.size() + kChunkTriangles - 1) / kChunkTriangles);
  tbb::parallel_for(size_t(0), chunks.size(), [&](size_t c) {
    const size_t g0 = c * kChunkTriangles, g1 = std::min(tris.size(), g0 + kChunkTriangles);
    const double invW[3] = {1, 1, 1};
    for (size_t g = g0; g < g1; ++g) {
      RasterTri t;
      if (setupTriangle(t, tris[g].v, invW, size, s.cullBackFaces) != SetupResult::Rejected)
        chunks[c].tris.push_back(t);
    }
    binChunk(chunks[c], grid);
  });

  cv::Mat count(size, CV_32S, cv::Scalar(0));
  parallelForTiles(grid, [&](int tile, const cv::Rect& r) {
    forEachTriangleInTile(std::span<const TriangleChunk>(chunks), tile, [&](const RasterTri& t, uint32_t) {
      forEachCoveredPixel(t, r, [&](int px, int py, int64_t, int64_t, int64_t) { ++count.at<int32_t>(py, px); });
    });
  });
  return count;
}

}  // namespace s3d

#include "render/raster/bins.h"

#include <algorithm>

namespace s3d::raster {

void binChunk(TriangleChunk& chunk, const TileGrid& grid) {
  const int cols = tileCols(grid), tiles = tileCount(grid);
  chunk.binStart.assign(size_t(tiles) + 1, 0);
  // Two passes (count, then place) so the bins are one flat array per chunk.
  auto forEachTile = [&](const RasterTri& t, auto&& g) {
    const int tx0 = t.px0 / grid.tileWidth, tx1 = t.px1 / grid.tileWidth;
    const int ty0 = t.py0 / grid.tileHeight, ty1 = t.py1 / grid.tileHeight;
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) g(ty * cols + tx);
  };
  for (const RasterTri& t : chunk.tris) forEachTile(t, [&](int tile) { ++chunk.binStart[size_t(tile) + 1]; });
  for (int i = 0; i < tiles; ++i) chunk.binStart[size_t(i) + 1] += chunk.binStart[size_t(i)];
  chunk.binTris.resize(chunk.binStart.back());
  std::vector<uint32_t> fill(chunk.binStart.begin(), chunk.binStart.end() - 1);
  for (size_t k = 0; k < chunk.tris.size(); ++k)
    forEachTile(chunk.tris[k], [&](int tile) { chunk.binTris[fill[size_t(tile)]++] = uint32_t(k); });
}

}  // namespace s3d::raster

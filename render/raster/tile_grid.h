#pragma once
// The screen cut into tiles: the rasterizer's unit of parallel work, and the shading pass's.
// Tile i is row-major: column i % cols, row i / cols; edge tiles are clipped to the image.

#include <opencv2/core.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>

namespace s3d {

struct TileGrid {
  cv::Size size;       // image size, pixels
  int tileWidth = 64;  // pixels
  int tileHeight = 32;
};

// Throws std::invalid_argument for an empty image or a tile size below 1.
inline TileGrid makeTileGrid(cv::Size size, int tileWidth, int tileHeight) {
  if (size.width < 1 || size.height < 1)
    throw std::invalid_argument("tile grid: empty image");
  if (tileWidth < 1 || tileHeight < 1)
    throw std::invalid_argument("tile grid: tile size must be at least 1x1 pixel");
  return {size, tileWidth, tileHeight};
}

inline int tileCols(const TileGrid& g) { return (g.size.width + g.tileWidth - 1) / g.tileWidth; }
inline int tileRows(const TileGrid& g) { return (g.size.height + g.tileHeight - 1) / g.tileHeight; }
inline int tileCount(const TileGrid& g) { return tileCols(g) * tileRows(g); }

// Pixels of tile i, clipped to the image.
inline cv::Rect tileRect(const TileGrid& g, int i) {
  const int x = (i % tileCols(g)) * g.tileWidth, y = (i / tileCols(g)) * g.tileHeight;
  return {x, y, std::min(g.tileWidth, g.size.width - x), std::min(g.tileHeight, g.size.height - y)};
}

// Calls f(tileIndex, rect) for every tile, tiles in parallel (oneTBB), each tile once.
// f must touch only its tile's pixels for the result to be independent of the scheduling.
template <class F>
void parallelForTiles(const TileGrid& g, F&& f) {
  tbb::parallel_for(tbb::blocked_range<int>(0, tileCount(g), 1), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i < r.end(); ++i) f(i, tileRect(g, i));
  });
}

}  // namespace s3d

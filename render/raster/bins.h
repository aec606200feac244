#pragma once
// Binning of set-up triangles to screen tiles. Triangles are set up in chunks of
// consecutive submissions (chunks in parallel, each serial), and each chunk bins its own
// triangles by bounding box. A tile visits the chunks in order and each chunk's bin in order,
// so it sees its triangles in submission order whatever the threads did.

#include <cassert>
#include <cstdint>
#include <span>
#include <vector>

#include "render/raster/tile_grid.h"
#include "render/raster/triangle_setup.h"

namespace s3d::raster {

// Input triangles per chunk: a constant, never derived from the thread count.
inline constexpr int kChunkTriangles = 2048;
// A triangle's id in a frame: chunk index in the high 16 bits, index in its chunk below.
inline constexpr uint32_t kNoTriangle = 0xffffffffu;
inline constexpr int kLocalBits = 16;
inline uint32_t packTriangleId(size_t chunk, size_t local) {
  assert(chunk < (size_t(1) << (32 - kLocalBits)) - 1 && local < (size_t(1) << kLocalBits));
  return uint32_t(chunk << kLocalBits | local);
}
inline size_t chunkOf(uint32_t id) { return id >> kLocalBits; }
inline size_t localOf(uint32_t id) { return id & ((1u << kLocalBits) - 1); }

struct TriangleChunk {
  std::vector<RasterTri> tris;     // set up, in submission order
  std::vector<uint32_t> binStart;  // per tile, into binTris; tileCount + 1 entries
  std::vector<uint32_t> binTris;   // local triangle indices, tile after tile
};

// Fills chunk.binStart/binTris from chunk.tris: a triangle goes to every tile its pixel
// bounds overlap, in its order within the chunk. Serial (one chunk is one task).
void binChunk(TriangleChunk& chunk, const TileGrid& grid);

// Calls f(tri, id) for every triangle binned to `tile`, in submission order.
template <class F>
void forEachTriangleInTile(std::span<const TriangleChunk> chunks, int tile, F&& f) {
  for (size_t c = 0; c < chunks.size(); ++c) {
    const TriangleChunk& ch = chunks[c];
    for (uint32_t k = ch.binStart[size_t(tile)]; k < ch.binStart[size_t(tile) + 1]; ++k) {
      const uint32_t local = ch.binTris[k];
      f(ch.tris[local], packTriangleId(c, local));
    }
  }
}

}  // namespace s3d::raster

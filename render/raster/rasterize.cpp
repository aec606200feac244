#include "render/raster/rasterize.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/raster/bins.h"
#include "render/raster/clip.h"
#include "render/raster/tile_grid.h"
#include "render/raster/triangle_setup.h"

namespace s3d {

using namespace raster;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();  // the depth of a sky pixel

// What the resolve needs of a set-up triangle besides its RasterTri: per vertex (in the
// RasterTri's possibly swapped order) the 8 interpolated floats, normal xyz, position xyz,
// uv, packed so that one pixel's interpolation is two 4-wide multiply-adds per vertex.
enum AttrSlot { kNormal = 0, kPosition = 3, kUv = 6, kAttrCount = 8 };
struct TriAttrs {
  alignas(16) float v[3][kAttrCount];
  int32_t objectId = 0, materialId = 0, triangle = 0;
};

// One chunk's set-up triangles (binned) and, index for index, their attributes.
struct Chunk {
  TriangleChunk* raster;
  std::vector<TriAttrs>* attrs;
};

bool finite(const cv::Matx44d& m) {
  for (double v : m.val)
    if (!std::isfinite(v)) return false;
  return true;
}

std::string itemName(size_t i) { return "rasterize: draw item " + std::to_string(i) + ": "; }

void validateCamera(const Camera& cam) {
  if (cam.width < 1 || cam.height < 1 || cam.overscanPx < 0)
    throw std::invalid_argument("rasterize: camera size must be positive and overscan non-negative");
  if (fullWidth(cam) > kMaxImageSide || cam.height > kMaxImageSide)
    throw std::invalid_argument("rasterize: camera image larger than " + std::to_string(kMaxImageSide) +
                                " px on a side");
  if (!(cam.fovDeg > 0 && cam.fovDeg < 180))
    throw std::invalid_argument("rasterize: camera fovDeg must be in (0, 180)");
  if (!(cam.nearZ > 0 && std::isfinite(cam.nearZ) && cam.farZ > cam.nearZ))
    throw std::invalid_argument("rasterize: camera needs 0 < nearZ < farZ (nearZ finite)");
  // worldToView's rows are unit vectors unless forward and up are parallel (then its right
  // row is zero: camera.cpp normalizes a zero cross product to zero).
  const cv::Matx44d view = worldToView(cam);
  const double rightLen = std::sqrt(view(0, 0) * view(0, 0) + view(0, 1) * view(0, 1) + view(0, 2) * view(0, 2));
  if (!finite(view) || !finite(viewToClip(cam)) || !(std::abs(rightLen - 1) < 1e-6))
    throw std::invalid_argument(
        "rasterize: camera pose or stereo settings give a non-finite view (parallel forward and up, zero "
        "convergence?)");
}

size_t validateItems(std::span<const DrawItem> items) {
  size_t triangles = 0;
  for (size_t i = 0; i < items.size(); ++i) {
    const DrawItem& it = items[i];
    if (!it.mesh) throw std::invalid_argument(itemName(i) + "no mesh");
    const Mesh& m = *it.mesh;
    if (m.normals.size() != m.positions.size() || m.uvs.size() != m.positions.size())
      throw std::invalid_argument(itemName(i) + "mesh positions, normals and uvs differ in size");
    if (m.indices.size() % 3 != 0)
      throw std::invalid_argument(itemName(i) + "mesh index count is not a multiple of 3");
    for (uint32_t idx : m.indices)
      if (idx >= m.positions.size())
        throw std::invalid_argument(itemName(i) + "mesh index " + std::to_string(idx) + " past its " +
                                    std::to_string(m.positions.size()) + " vertices");
    const cv::Matx44d& M = it.modelToWorld;
    if (!finite(M) || M(3, 0) != 0 || M(3, 1) != 0 || M(3, 2) != 0 || M(3, 3) != 1)
      throw std::invalid_argument(itemName(i) + "modelToWorld must be finite and affine");
    if (cv::determinant(M.get_minor<3, 3>(0, 0)) == 0)
      throw std::invalid_argument(itemName(i) + "modelToWorld is singular");
    if (it.objectId > uint32_t(INT32_MAX) || it.materialId > uint32_t(INT32_MAX))
      throw std::invalid_argument(itemName(i) + "objectId and materialId must not exceed INT32_MAX");
    triangles += m.indices.size() / 3;
  }
  if (triangles > size_t(kChunkTriangles) * ((size_t(1) << (32 - kLocalBits)) - 2))
    throw std::invalid_argument("rasterize: too many triangles in one frame");
  return triangles;
}

// Object space to clip space (x, y, w) plus world attributes, per vertex of one item.
void transformVertices(std::vector<ClipVertex>& out, const DrawItem& item, const cv::Matx44d& viewProj, size_t itemIndex) {
  const Mesh& m = *item.mesh;
  const cv::Matx44d& M = item.modelToWorld;
  const cv::Matx44d toClip = viewProj * M;
  const cv::Matx33d normalMatrix = M.get_minor<3, 3>(0, 0).inv().t();
  out.resize(m.positions.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, m.positions.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t v = r.begin(); v < r.end(); ++v) {
      const cv::Vec3d p = m.positions[v];
      const cv::Vec3d n = normalMatrix * cv::Vec3d(m.normals[v]);
      ClipVertex& o = out[v];
      o.x = toClip(0, 0) * p[0] + toClip(0, 1) * p[1] + toClip(0, 2) * p[2] + toClip(0, 3);
      o.y = toClip(1, 0) * p[0] + toClip(1, 1) * p[1] + toClip(1, 2) * p[2] + toClip(1, 3);
      o.w = toClip(3, 0) * p[0] + toClip(3, 1) * p[1] + toClip(3, 2) * p[2] + toClip(3, 3);
      for (int k = 0; k < 3; ++k)
        o.position[k] = float(M(k, 0) * p[0] + M(k, 1) * p[1] + M(k, 2) * p[2] + M(k, 3));
      const double len = std::sqrt(n.dot(n));
      o.normal = len > 0 ? cv::Vec3f(n / len) : cv::Vec3f(0, 0, 0);
      o.uv = m.uvs[v];
      if (!std::isfinite(o.x) || !std::isfinite(o.y) || !std::isfinite(o.w) || !std::isfinite(o.normal[0]) ||
          !std::isfinite(o.normal[1]) || !std::isfinite(o.normal[2]) || !std::isfinite(o.uv[0]) ||
          !std::isfinite(o.uv[1]))
        throw std::invalid_argument(itemName(itemIndex) + "vertex " + std::to_string(v) + " is not finite");
    }
  });
}

struct FrameSetup {
  double width = 0, height = 0;  // full image, pixels
  ClipPlanes planes;
  double farW = 0;
  cv::Size size;
  bool cullBackFaces = true;
};

// Screen-maps, sets up and appends one clip-space triangle (all planes satisfied).
void emitTriangle(Chunk& chunk, const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, const DrawItem& item,
                  int32_t triangle, const FrameSetup& f) {
  const ClipVertex* v[3] = {&a, &b, &c};
  cv::Vec2d p[3];
  double invW[3];
  for (int i = 0; i < 3; ++i) {
    invW[i] = 1.0 / v[i]->w;
    p[i] = {(v[i]->x * invW[i] + 1) * (0.5 * f.width), (1 - v[i]->y * invW[i]) * (0.5 * f.height)};
  }
  RasterTri t;
  const SetupResult r = setupTriangle(t, p, invW, f.size, f.cullBackFaces);
  if (r == SetupResult::Rejected) return;
  if (r == SetupResult::KeptSwapped) std::swap(v[1], v[2]);
  TriAttrs at;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      at.v[i][kNormal + k] = v[i]->normal[k];
      at.v[i][kPosition + k] = v[i]->position[k];
    }
    at.v[i][kUv] = v[i]->uv[0];
    at.v[i][kUv + 1] = v[i]->uv[1];
  }
  at.objectId = int32_t(item.objectId);
  at.materialId = int32_t(item.materialId);
  at.triangle = triangle;
  chunk.raster->tris.push_back(t);
  chunk.attrs->push_back(at);
}

// Rejects, clips and sets up one input triangle.
void setupInputTriangle(Chunk& chunk, const ClipVertex v[3], const DrawItem& item, int32_t triangle, const FrameSetup& f) {
  // Entirely outside one frustum plane (a half-space test, valid in clip space for any w),
  // behind the near plane or beyond the far plane: nothing to draw.
  auto allOut = [&](auto&& outside) { return outside(v[0]) && outside(v[1]) && outside(v[2]); };
  if (allOut([&](const ClipVertex& u) { return u.w < f.planes.nearW; }) ||
      allOut([&](const ClipVertex& u) { return u.w > f.farW; }) ||
      allOut([](const ClipVertex& u) { return u.x > u.w; }) || allOut([](const ClipVertex& u) { return u.x < -u.w; }) ||
      allOut([](const ClipVertex& u) { return u.y > u.w; }) || allOut([](const ClipVertex& u) { return u.y < -u.w; }))
    return;
  if (insideClipPlanes(v, f.planes)) {
    emitTriangle(chunk, v[0], v[1], v[2], item, triangle, f);
    return;
  }
  ClipVertex poly[kMaxClipVertices];
  const int n = clipTriangle(poly, v, f.planes);
  for (int i = 1; i + 1 < n; ++i) emitTriangle(chunk, poly[0], poly[i], poly[i + 1], item, triangle, f);
}

struct TileScratch {
  std::vector<float> q;  // 1 / planar depth of the nearest triangle so far
  std::vector<uint32_t> id;
};

}  // namespace

// Everything rasterize() allocates, kept between frames (vectors are cleared, not freed).
struct RasterScratchData {
  std::vector<std::vector<ClipVertex>> verts;  // per item
  std::vector<size_t> triBase;                 // per item + 1: first global triangle
  std::vector<TriangleChunk> chunks;
  std::vector<std::vector<TriAttrs>> attrs;    // per chunk, index for index with chunks[c].tris
  tbb::enumerable_thread_specific<TileScratch> tiles;
};

RasterScratch::RasterScratch() : data(std::make_unique<RasterScratchData>()) {}
RasterScratch::~RasterScratch() = default;
RasterScratch::RasterScratch(RasterScratch&&) noexcept = default;
RasterScratch& RasterScratch::operator=(RasterScratch&&) noexcept = default;

namespace {

// Writes the G-buffer pixels of one tile from its visibility buffer. Walks each row in runs
// of one triangle: its data is fetched once and the edge values step exactly (integers),
// so every pixel gets the same numbers as the depth test computed for it.
void resolveTile(GBuffer& out, const cv::Rect& r, const TileScratch& s, std::span<const TriangleChunk> chunks,
                 std::span<const std::vector<TriAttrs>> attrs) {
  const int xEnd = r.x + r.width;
  for (int py = r.y; py < r.y + r.height; ++py) {
    float* depth = out.depth.ptr<float>(py);
    float* normal = out.normal.ptr<float>(py);
    float* position = out.position.ptr<float>(py);
    float* uv = out.uv.ptr<float>(py);
    int32_t* objectId = out.objectId.ptr<int32_t>(py);
    int32_t* materialId = out.materialId.ptr<int32_t>(py);
    int32_t* triangle = out.triangle.ptr<int32_t>(py);
    const uint32_t* ids = &s.id[size_t(py - r.y) * size_t(r.width)] - r.x;  // indexed by px
    for (int px = r.x; px < xEnd;) {
      const uint32_t id = ids[px];
      int runEnd = px + 1;
      while (runEnd < xEnd && ids[runEnd] == id) ++runEnd;
      if (id == kNoTriangle) {
        for (; px < runEnd; ++px) {
          depth[px] = kInf;
          for (int k = 0; k < 3; ++k) normal[3 * px + k] = position[3 * px + k] = 0;
          uv[2 * px] = uv[2 * px + 1] = 0;
          objectId[px] = materialId[px] = triangle[px] = 0;
        }
        continue;
      }
      const RasterTri& t = chunks[chunkOf(id)].tris[localOf(id)];
      const TriAttrs& a = attrs[chunkOf(id)][localOf(id)];
      static_assert(kNormal == 0 && kPosition == 3 && kUv == 6 && kAttrCount == 8);
      const __m128 v0lo = _mm_load_ps(a.v[0]), v0hi = _mm_load_ps(a.v[0] + 4);
      const __m128 v1lo = _mm_load_ps(a.v[1]), v1hi = _mm_load_ps(a.v[1] + 4);
      const __m128 v2lo = _mm_load_ps(a.v[2]), v2hi = _mm_load_ps(a.v[2] + 4);
      const __m128 one = _mm_set_ss(1.0f);
      int64_t e[3], stepX[3];
      for (int i = 0; i < 3; ++i) {
        e[i] = edgeValue(t, i, px, py);
        stepX[i] = -int64_t(t.y[(i + 2) % 3] - t.y[(i + 1) % 3]) * kSubPixel;
      }
      for (; px < runEnd; ++px) {
        const double q = interpolateQ(t, e[0], e[1], e[2]);  // the depth test's q, bit for bit
        const double invQ = 1.0 / q;
        // Perspective-correct barycentrics: (lambda_i / w_i) / q.
        const float b0 = float(double(e[0]) * t.c[0] * invQ), b1 = float(double(e[1]) * t.c[1] * invQ),
                    b2 = float(double(e[2]) * t.c[2] * invQ);
        depth[px] = float(invQ);
        // sum_i b_i * v_i over the 8 floats as two SSE registers: [n0 n1 n2 p0], [p1 p2 u0 u1].
        const __m128 w0 = _mm_set1_ps(b0), w1 = _mm_set1_ps(b1), w2 = _mm_set1_ps(b2);
        const __m128 lo = _mm_add_ps(_mm_add_ps(_mm_mul_ps(w0, v0lo), _mm_mul_ps(w1, v1lo)), _mm_mul_ps(w2, v2lo));
        const __m128 hi = _mm_add_ps(_mm_add_ps(_mm_mul_ps(w0, v0hi), _mm_mul_ps(w1, v1hi)), _mm_mul_ps(w2, v2hi));
        const __m128 sq = _mm_mul_ps(lo, lo);
        const __m128 len2 = _mm_add_ss(_mm_add_ss(sq, _mm_shuffle_ps(sq, sq, 1)), _mm_shuffle_ps(sq, sq, 2));
        // Renormalize (SSE sqrt and division: correctly rounded, no errno check); 0 stays 0.
        const __m128 inv = _mm_and_ps(_mm_div_ss(one, _mm_sqrt_ss(len2)), _mm_cmpgt_ss(len2, _mm_setzero_ps()));
        const __m128 n = _mm_mul_ps(lo, _mm_shuffle_ps(inv, inv, 0));
        float* nOut = normal + 3 * px;
        float* pOut = position + 3 * px;
        _mm_storel_pi(reinterpret_cast<__m64*>(nOut), n);
        _mm_store_ss(nOut + 2, _mm_shuffle_ps(n, n, 2));
        _mm_store_ss(pOut, _mm_shuffle_ps(lo, lo, 3));
        _mm_storel_pi(reinterpret_cast<__m64*>(pOut + 1), hi);
        _mm_storeh_pi(reinterpret_cast<__m64*>(uv + 2 * px), hi);
        objectId[px] = a.objectId;
        materialId[px] = a.materialId;
        triangle[px] = a.triangle;
        for (int i = 0; i < 3; ++i) e[i] += stepX[i];
      }
    }
  }
}

}  // namespace

void rasterize(GBuffer& out, const Camera& cam, std::span<const DrawItem> items, const RasterSettings& s) {
  RasterScratch scratch;
  rasterize(out, scratch, cam, items, s);
}

void rasterize(GBuffer& out, RasterScratch& scratch, const Camera& cam, std::span<const DrawItem> items,
               const RasterSettings& s) {
  RasterScratchData& mem = *scratch.data;
  validateCamera(cam);
  const TileGrid grid = makeTileGrid(cv::Size(fullWidth(cam), cam.height), s.tileWidth, s.tileHeight);
  const size_t triangles = validateItems(items);
  allocateGBuffer(out, cam);

  FrameSetup f;
  f.size = grid.size;
  f.width = grid.size.width;
  f.height = grid.size.height;
  f.planes.nearW = cam.nearZ;
  f.planes.guardX = 1 + 2 * kGuardBandPx / f.width;
  f.planes.guardY = 1 + 2 * kGuardBandPx / f.height;
  f.farW = cam.farZ;
  f.cullBackFaces = s.cullBackFaces;

  // Vertices, items in parallel (and vertex blocks within an item).
  const cv::Matx44d viewProj = viewToClip(cam) * worldToView(cam);
  std::vector<std::vector<ClipVertex>>& verts = mem.verts;
  verts.resize(items.size());
  tbb::parallel_for(size_t(0), items.size(), [&](size_t i) { transformVertices(verts[i], items[i], viewProj, i); });

  // Triangles: chunks of kChunkTriangles consecutive submissions in parallel.
  std::vector<size_t>& triBase = mem.triBase;
  triBase.assign(items.size() + 1, 0);
  for (size_t i = 0; i < items.size(); ++i) triBase[i + 1] = triBase[i] + items[i].mesh->indices.size() / 3;
  const size_t chunkCount = (triangles + kChunkTriangles - 1) / kChunkTriangles;
  std::vector<TriangleChunk>& chunks = mem.chunks;
  std::vector<std::vector<TriAttrs>>& attrs = mem.attrs;
  chunks.resize(chunkCount);
  attrs.resize(chunkCount);
  tbb::parallel_for(size_t(0), chunkCount, [&](size_t c) {
    Chunk ch{&chunks[c], &attrs[c]};
    const size_t g0 = c * kChunkTriangles, g1 = std::min(triangles, g0 + kChunkTriangles);
    ch.raster->tris.clear();
    ch.attrs->clear();
    ch.raster->tris.reserve(g1 - g0);
    ch.attrs->reserve(g1 - g0);
    size_t item = size_t(std::upper_bound(triBase.begin(), triBase.end(), g0) - triBase.begin()) - 1;
    for (size_t g = g0; g < g1; ++g) {
      while (g >= triBase[item + 1]) ++item;
      const uint32_t* idx = &items[item].mesh->indices[3 * (g - triBase[item])];
      const std::vector<ClipVertex>& vs = verts[item];
      const ClipVertex v[3] = {vs[idx[0]], vs[idx[1]], vs[idx[2]]};
      setupInputTriangle(ch, v, items[item], int32_t(g - triBase[item]), f);
    }
    binChunk(*ch.raster, grid);
  });

  // Tiles: visibility (q and triangle id) per tile, then the resolve.
  const float qFar = std::isinf(cam.farZ) ? 0.0f : float(1.0 / cam.farZ);
  parallelForTiles(grid, [&](int tile, const cv::Rect& r) {
    TileScratch& ts = mem.tiles.local();
    ts.q.assign(size_t(r.area()), qFar);
    ts.id.assign(size_t(r.area()), kNoTriangle);
    forEachTriangleInTile(std::span<const TriangleChunk>(chunks), tile, [&](const RasterTri& t, uint32_t id) {
      forEachCoveredPixel(t, r, [&](int px, int py, int64_t e0, int64_t e1, int64_t e2) {
        const float q = float(interpolateQ(t, e0, e1, e2));
        const size_t k = size_t(py - r.y) * size_t(r.width) + size_t(px - r.x);
        if (q > ts.q[k]) {  // strictly nearer: the first submitted of equal depths stays
          ts.q[k] = q;
          ts.id[k] = id;
        }
      });
    });
    resolveTile(out, r, ts, chunks, attrs);
  });
}

}  // namespace s3d

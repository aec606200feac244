#include "render/probe/probe_lighting.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "render/raster/tile_grid.h"
#include "render/shade/sky.h"

namespace s3d {
namespace {

cv::Vec3f transformPoint(const cv::Matx44d& m, const cv::Vec3f& p) {
  return cv::Vec3f(float(m(0, 0) * p[0] + m(0, 1) * p[1] + m(0, 2) * p[2] + m(0, 3)),
                   float(m(1, 0) * p[0] + m(1, 1) * p[1] + m(1, 2) * p[2] + m(1, 3)),
                   float(m(2, 0) * p[0] + m(2, 1) * p[1] + m(2, 2) * p[2] + m(2, 3)));
}

// Barycentric coordinates of p's projection onto triangle (a, b, c), clamped to the triangle.
cv::Vec3f barycentric(const cv::Vec3f& a, const cv::Vec3f& b, const cv::Vec3f& c, const cv::Vec3f& p) {
  const cv::Vec3f e0 = b - a, e1 = c - a, d = p - a;
  const float d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = d.dot(e0), d21 = d.dot(e1);
  const float den = d00 * d11 - d01 * d01;
  if (!(den > 0)) return {1.0f / 3, 1.0f / 3, 1.0f / 3};
  float v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
  v = std::clamp(v, 0.0f, 1.0f);
  w = std::clamp(w, 0.0f, 1.0f - v);
  return {1 - v - w, v, w};
}

}  // namespace

cv::Vec3d meshCenterWorld(const DrawItem& item) {
  const Mesh& m = *item.mesh;
  if (m.positions.empty()) return transformPoint(item.modelToWorld, {0, 0, 0});
  cv::Vec3f lo = m.positions[0], hi = lo;
  for (const cv::Vec3f& p : m.positions)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  return transformPoint(item.modelToWorld, 0.5f * (lo + hi));
}

void prepareProbeFrame(ProbeFrame& out, const ProbeField& field, std::span<const DrawItem> items, ProbeLookup lookup,
                       double timeAveraging, ProbeHistory& history) {
  out.lookup = lookup;
  std::uint32_t maxId = 0;
  for (const DrawItem& d : items) maxId = std::max(maxId, d.objectId);
  out.itemOfObject.assign(size_t(maxId) + 1, -1);
  out.dynamic.resize(items.size());
  out.meshes.resize(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    out.itemOfObject[items[i].objectId] = int(i);
    out.dynamic[i] = items[i].dynamic;
    out.meshes[i] = items[i].mesh;
  }
  out.objectSh.assign(items.size(), Sh9{});
  if (lookup == ProbeLookup::Object) {
    tbb::parallel_for(std::size_t(0), items.size(), [&](std::size_t i) {
      out.objectSh[i] = lookupProbeField(field, meshCenterWorld(items[i]), ProbeSet::Indirect);
    });
    timeAverageObjects(out.objectSh, out.dynamic, timeAveraging, history);
  }
  if (lookup == ProbeLookup::Vertex) {
    out.vertexSh.resize(items.size());
    out.vertexWorld.resize(items.size());
    tbb::parallel_for(std::size_t(0), items.size(), [&](std::size_t i) {
      const Mesh& m = *items[i].mesh;
      std::vector<cv::Vec3f>& world = out.vertexWorld[i];
      std::vector<Sh9>& sh = out.vertexSh[i];
      world.resize(m.positions.size());
      sh.resize(m.positions.size());
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m.positions.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t v = r.begin(); v < r.end(); ++v) {
          world[v] = transformPoint(items[i].modelToWorld, m.positions[v]);
          sh[v] = lookupProbeField(field, cv::Vec3d(world[v]), ProbeSet::Indirect);
        }
      });
    });
  }
}

void computeProbeLighting(ProbeLighting& out, const GBuffer& g, const Camera& cam, const Scene& scene,
                          const ProbeField& field, const ProbeFrame& frame) {
  const cv::Size size = g.depth.size();
  out.irradiance.create(size, CV_32FC3);
  out.reflection.create(size, CV_32FC3);
  const cv::Vec3f eye(eyePosition(cam));
  const TileGrid grid = makeTileGrid(size, 64, 32);
  parallelForTiles(grid, [&](int, const cv::Rect& tile) {
    for (int y = tile.y; y < tile.y + tile.height; ++y) {
      const int* object = g.objectId.ptr<int>(y);
      const int* material = g.materialId.ptr<int>(y);
      const int* triangle = g.triangle.ptr<int>(y);
      const cv::Vec3f* normal = g.normal.ptr<cv::Vec3f>(y);
      const cv::Vec3f* position = g.position.ptr<cv::Vec3f>(y);
      cv::Vec3f* irr = out.irradiance.ptr<cv::Vec3f>(y);
      cv::Vec3f* refl = out.reflection.ptr<cv::Vec3f>(y);
      for (int x = tile.x; x < tile.x + tile.width; ++x) {
        irr[x] = refl[x] = cv::Vec3f(0, 0, 0);
        if (object[x] == 0) continue;
        assert(size_t(object[x]) < frame.itemOfObject.size() && frame.itemOfObject[size_t(object[x])] >= 0);
        const std::size_t item = size_t(frame.itemOfObject[size_t(object[x])]);
        Sh9 sh;
        switch (frame.lookup) {
          case ProbeLookup::Object: sh = frame.objectSh[item]; break;
          case ProbeLookup::Pixel: sh = lookupProbeField(field, cv::Vec3d(position[x]), ProbeSet::Indirect); break;
          case ProbeLookup::Vertex: {
            const std::uint32_t* idx = &frame.meshes[item]->indices[3 * size_t(triangle[x])];
            const std::vector<cv::Vec3f>& world = frame.vertexWorld[item];
            const std::vector<Sh9>& vsh = frame.vertexSh[item];
            const cv::Vec3f b = barycentric(world[idx[0]], world[idx[1]], world[idx[2]], position[x]);
            for (int k = 0; k < 3; ++k) shAccumulate(sh, vsh[idx[k]], b[k]);
            break;
          }
        }
        const cv::Vec3f e = shEvaluate(sh, normal[x]);
        irr[x] = cv::Vec3f(std::max(e[0], 0.0f), std::max(e[1], 0.0f), std::max(e[2], 0.0f));
        if (scene.materials[size_t(material[x])].reflective > 0) {
          const cv::Vec3f e2 = eye - position[x];
          const float len = std::sqrt(e2.dot(e2));
          const cv::Vec3f toEye = len > 0 ? e2 / len : normal[x];
          const cv::Vec3f r = 2 * normal[x].dot(toEye) * normal[x] - toEye;
          const Cubemap* env = environmentAt(field, cv::Vec3d(position[x]));
          refl[x] = env ? sampleCubemap(*env, r) : skyRadiance(scene.sky, r);
        }
      }
    }
  });
}

}  // namespace s3d

// Speed of the tiled rasterizer: draw items to a full G-buffer at 1280x720, a
// scene of ~49k triangles (a 100 x 100 quad ground grid reaching behind the camera, so the
// near plane clips it, and 28 UV spheres of 1024 triangles along the road), at 1 and 2
// threads. The G-buffer and the rasterizer's scratch are reused across iterations (as a clip
// render does) and touched once before timing: first-touch page faults are not what it measures.
// Needs s3d_render on s3d_bench's link line.
#include <benchmark/benchmark.h>

#include <tbb/global_control.h>

#include <cmath>
#include <vector>

#include "render/raster/rasterize.h"

namespace {

s3d::Mesh benchSphere(cv::Vec3f c, float r, int rings, int segments) {
  s3d::Mesh m;
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j <= segments; ++j) {
      const double th = CV_PI * i / rings, ph = 2 * CV_PI * j / segments;
      const cv::Vec3f n(float(std::sin(th) * std::cos(ph)), float(std::sin(th) * std::sin(ph)), float(std::cos(th)));
      m.positions.push_back(c + r * n);
      m.normals.push_back(n);
      m.uvs.push_back({float(r * ph), float(r * th)});
    }
  const auto at = [&](int i, int j) { return uint32_t(i * (segments + 1) + j); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j)
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)});
  return m;
}

s3d::Mesh benchGround(float half, int n) {
  s3d::Mesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const cv::Vec3f p(-half + 2 * half * j / n, -half + 2 * half * i / n, 0);
      m.positions.push_back(p);
      m.normals.push_back({0, 0, 1});
      m.uvs.push_back({p[0], p[1]});
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const uint32_t a = uint32_t(i * (n + 1) + j), b = a + 1, c = a + uint32_t(n) + 2, d = a + uint32_t(n) + 1;
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  return m;
}

struct BenchScene {
  std::vector<s3d::Mesh> meshes;
  std::vector<s3d::DrawItem> items;
  s3d::Camera cam;
};

const BenchScene& scene() {
  static const BenchScene s = [] {
    BenchScene b;
    b.meshes.reserve(29);
    b.meshes.push_back(benchGround(100, 100));
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 4; ++col)
        b.meshes.push_back(benchSphere({-6.f + 4.f * col, 6.f + 8.f * row, 1.f}, 1.f, 16, 32));
    for (size_t i = 0; i < b.meshes.size(); ++i) {
      s3d::DrawItem d;
      d.mesh = &b.meshes[i];
      d.objectId = uint32_t(i + 1);
      b.items.push_back(d);
    }
    b.cam.width = 1280;
    b.cam.height = 720;
    b.cam.pose.position = {0.5, -4, 1.6};
    b.cam.pose.forward = cv::normalize(cv::Vec3d(0, 1, -0.12));
    b.cam.pose.up = cv::normalize(cv::Vec3d(0, 0.12, 1));
    return b;
  }();
  return s;
}

void BM_RasterizeGBuffer720p(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  const BenchScene& s = scene();
  s3d::GBuffer g;
  s3d::RasterScratch scratch;
  s3d::rasterize(g, scratch, s.cam, s.items);  // allocate and fault in memory once
  size_t triangles = 0;
  for (const auto& d : s.items) triangles += d.mesh->indices.size() / 3;
  for (auto _ : state) {
    s3d::rasterize(g, scratch, s.cam, s.items);
    benchmark::DoNotOptimize(g.depth.data);
  }
  state.counters["triangles"] = double(triangles);
  state.counters["covered%"] = 100.0 * cv::countNonZero(g.objectId) / double(g.objectId.total());
}

}  // namespace

BENCHMARK(BM_RasterizeGBuffer720p)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

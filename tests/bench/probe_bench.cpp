// Light-probe lookup: per object at the mesh center (as shipped), per vertex and per
// pixel, each timed on one 1280x720 frame of clips/track.json (frame setup + the per-pixel
// planes the shading reads), and each one's error against a per-pixel ground truth: the
// per-pixel lookup in a field baked with 2x denser probes on every axis of every volume.
// Error = mean |E - E_truth| / mean E_truth over the covered pixels (irradiance luminance),
// and the 99th percentile of the per-pixel relative error. Run: build/tests/s3d_probe_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <tbb/global_control.h>

#include "render/probe/probe_cache.h"
#include "render/probe/probe_lighting.h"
#include "render/raster/rasterize.h"
#include "render/scene/clip_parser.h"

namespace {

constexpr int kFrame = 24;

struct Track {
  s3d::Scene scene, dense;
  s3d::SceneMeshes meshes;
  s3d::FrameScene pose;
  s3d::ProbeField field, denseField;
  s3d::GBuffer gbuffer;
  s3d::ProbeLighting truth;
};

const Track& track() {
  static const Track t = [] {
    Track f;
    f.scene = s3d::loadClip(S3D_SOURCE_DIR "/clips/track.json");
    f.meshes = s3d::buildMeshes(f.scene);
    s3d::BakeStats stats;
    f.field = s3d::loadOrBakeProbeField(f.scene, f.meshes, s3d::defaultProbeCacheDir(), &stats);
    std::printf("track probes: %s in %.0f ms, %zu invalid\n", stats.fromCache ? "from the cache" : "captured", stats.ms,
                stats.invalid);
    f.dense = f.scene;
    for (s3d::ProbeVolumeDesc& v : f.dense.probes.volumes)
      for (int a = 0; a < 3; ++a) v.probes[a] = v.probes[a] == 1 ? 1 : 2 * v.probes[a] - 1;
    f.denseField = s3d::loadOrBakeProbeField(f.dense, f.meshes, s3d::defaultProbeCacheDir(), &stats);
    std::printf("dense probes (ground truth): %s in %.0f ms\n", stats.fromCache ? "from the cache" : "captured", stats.ms);
    f.pose = s3d::poseScene(f.scene, f.meshes, kFrame);
    f.pose.camera.width = 1280;
    f.pose.camera.height = 720;
    s3d::rasterize(f.gbuffer, f.pose.camera, f.pose.items);
    s3d::ProbeFrame frame;
    s3d::ProbeHistory history;
    s3d::prepareProbeFrame(frame, f.denseField, f.pose.items, s3d::ProbeLookup::Pixel, 0, history);
    s3d::computeProbeLighting(f.truth, f.gbuffer, f.pose.camera, f.scene, f.denseField, frame);
    return f;
  }();
  return t;
}

float luminance(const cv::Vec3f& c) { return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]; }

struct Error {
  double meanRel, p99Rel;
};

Error errorAgainstTruth(const cv::Mat& irr, const Track& t) {
  double sumAbs = 0, sumTruth = 0;
  std::vector<float> rel;
  for (int y = 0; y < irr.rows; ++y)
    for (int x = 0; x < irr.cols; ++x) {
      if (t.gbuffer.objectId.at<int>(y, x) == 0) continue;
      const float a = luminance(irr.at<cv::Vec3f>(y, x)), b = luminance(t.truth.irradiance.at<cv::Vec3f>(y, x));
      sumAbs += std::abs(a - b);
      sumTruth += b;
      rel.push_back(std::abs(a - b) / std::max(b, 1e-3f));
    }
  std::sort(rel.begin(), rel.end());
  return {sumAbs / std::max(sumTruth, 1e-12), rel.empty() ? 0.0 : double(rel[rel.size() * 99 / 100])};
}

void BM_ProbeLookup(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(state.range(1)));
  const Track& t = track();
  const auto mode = s3d::ProbeLookup(state.range(0));
  s3d::ProbeFrame frame;
  s3d::ProbeHistory history;
  s3d::ProbeLighting lighting;
  for (auto _ : state) {
    s3d::prepareProbeFrame(frame, t.field, t.pose.items, mode, 0, history);
    s3d::computeProbeLighting(lighting, t.gbuffer, t.pose.camera, t.scene, t.field, frame);
    benchmark::DoNotOptimize(lighting.irradiance.data);
  }
  const Error e = errorAgainstTruth(lighting.irradiance, t);
  state.counters["meanRelErr"] = e.meanRel;
  state.counters["p99RelErr"] = e.p99Rel;
}

const char* kModes[] = {"object", "vertex", "pixel"};

}  // namespace

BENCHMARK(BM_ProbeLookup)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->ArgNames({"mode", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0)
    ->UseRealTime();

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  std::printf("modes: 0 = %s, 1 = %s, 2 = %s\n", kModes[0], kModes[1], kModes[2]);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// Speed of the renderer: one 1280x720 frame of clips/track.json, the center view
// (rasterize, shade, store in 16F) against the two true eyes, and the stereo conversion of
// the center view into both eyes. Prints the frame time against the 33 ms target (the
// talk's 30 fps) and the ratio (center render + conversion) / (two true eye renders):
// the talk's claim is that stereo by reprojection is nearly free (target <= 0.6).
// Run: build/tests/s3d_render_bench
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>

#include <opencv2/imgproc.hpp>
#include <tbb/global_control.h>

#include "render/frame/render_frame.h"
#include "time_reporter.h"
#include "render/scene/clip_parser.h"
#include "stereo/reproject.h"

namespace {

constexpr int kFrame = 24;

struct TrackFrame {
  s3d::Scene scene;
  s3d::SceneMeshes meshes;
  s3d::FrameScene pose;
};

const TrackFrame& track() {
  static const TrackFrame t = [] {
    TrackFrame f;
    f.scene = s3d::loadClip(S3D_SOURCE_DIR "/clips/track.json");
    f.meshes = s3d::buildMeshes(f.scene);
    f.pose = s3d::poseScene(f.scene, f.meshes, kFrame);
    f.pose.camera.width = 1280;
    f.pose.camera.height = 720;
    return f;
  }();
  return t;
}

void BM_RenderCenter(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  const TrackFrame& t = track();
  s3d::RenderedView view;
  s3d::renderView(view, t.scene, t.pose.items, t.pose.camera, {});  // first touch of the pages
  for (auto _ : state) {
    s3d::renderView(view, t.scene, t.pose.items, t.pose.camera, {});
    benchmark::DoNotOptimize(view.buffer.data);
  }
}

void BM_RenderTrueEyes(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  const TrackFrame& t = track();
  const s3d::Camera eyes[2] = {s3d::eyeCamera(t.pose.camera, -0.5), s3d::eyeCamera(t.pose.camera, 0.5)};
  s3d::RenderedView view[2];
  for (int e = 0; e < 2; ++e) s3d::renderView(view[e], t.scene, t.pose.items, eyes[e], {});
  for (auto _ : state) {
    for (int e = 0; e < 2; ++e) s3d::renderView(view[e], t.scene, t.pose.items, eyes[e], {});
    benchmark::DoNotOptimize(view[1].buffer.data);
  }
}

void BM_ConvertCenter(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  const TrackFrame& t = track();
  s3d::RenderedView view;
  s3d::renderView(view, t.scene, t.pose.items, t.pose.camera, {});
  cv::Mat rgba;
  cv::cvtColor(view.buffer, rgba, cv::COLOR_RGB2RGBA);
  s3d::StereoRig rig;
  rig.focalPx = s3d::focalPx(t.pose.camera);
  rig.interaxial = t.pose.camera.interaxial;
  rig.convergence = t.pose.camera.convergence;
  const s3d::EyeView eyes[2] = {{"left", -0.5}, {"right", 0.5}};
  std::vector<s3d::EyeResult> out;
  s3d::reproject(out, rgba, view.gbuffer.depth, {}, rig, eyes, 1280, {});
  for (auto _ : state) {
    s3d::reproject(out, rgba, view.gbuffer.depth, {}, rig, eyes, 1280, {});
    benchmark::DoNotOptimize(out[0].color.data);
  }
}

BENCHMARK(BM_RenderCenter)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderTrueEyes)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ConvertCenter)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();


}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  TimeReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  for (int threads : {1, 2}) {
    const std::string a = "/" + std::to_string(threads);
    const double center = reporter.ms["BM_RenderCenter" + a], eyes = reporter.ms["BM_RenderTrueEyes" + a],
                 convert = reporter.ms["BM_ConvertCenter" + a];
    if (center > 0 && eyes > 0 && convert > 0)
      std::printf("threads %d: center frame %.2f ms (target 33), conversion %.2f ms, two true eyes %.2f ms: "
                  "(center + conversion) / (two eyes) = %.3f (target <= 0.6)\n",
                  threads, center, convert, eyes, (center + convert) / eyes);
  }
  benchmark::Shutdown();
  return 0;
}

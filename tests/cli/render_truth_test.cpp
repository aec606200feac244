// The renderer and the stereo core together: on a diffuse, textured scene (no view-dependent
// effects), the eyes s3d synthesizes from the center render match the true eye renders on
// the pixels visible in both. "Visible in both": the synthesized pixel is a scattered source
// pixel (PixelClass::Source) and no depth edge of the true eye lies within one pixel (at a
// silhouette both renders are point-sampled, one at the center's pixel grid and one at the
// eye's, so a silhouette pixel differs by construction, not by the reprojection).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "cli/render_output.h"
#include "render/frame/render_frame.h"
#include "render/hdr/tonemap.h"
#include "render/scene/clip_parser.h"

namespace s3d::test {
namespace {

// Ground, a far wall, boxes and spheres at 4-20 m, checker / stripes / noise textures.
constexpr const char* kDiffuseClip = R"({
  "frames": {"first": 0, "last": 0, "fps": 24},
  "render": {"width": 640, "height": 360},
  "camera": {"fov": 60, "near": 0.1, "far": 500,
             "path": {"type": "fixed", "position": [0, -8, 1.7], "lookAt": [0, 10, 1.2]}},
  "sun": {"direction": [0.4, -0.5, 0.77], "color": [1, 0.95, 0.9], "intensity": 3},
  "sky": {"zenith": [0.2, 0.4, 0.8], "horizon": [0.7, 0.8, 0.9], "intensity": 1},
  "stereo": {"interaxial": 0.1, "convergence": 8},
  "materials": [
    {"name": "ground", "albedo": {"kind": "checker", "colors": [[0.2, 0.3, 0.1], [0.5, 0.45, 0.3]], "period": 1}},
    {"name": "wall", "albedo": {"kind": "stripes", "colors": [[0.6, 0.2, 0.1], [0.8, 0.8, 0.7]], "period": 0.8, "axis": "u"}},
    {"name": "stone", "albedo": {"kind": "noise", "colors": [[0.2, 0.2, 0.25], [0.7, 0.65, 0.6]], "period": 1.5, "octaves": 4, "seed": 7}}
  ],
  "instances": [
    {"name": "ground", "primitive": {"type": "plane", "size": [80, 80]}, "material": "ground"},
    {"name": "wall", "primitive": {"type": "box", "size": [40, 1, 8]}, "material": "wall",
     "transform": {"translate": [0, 20, 4]}},
    {"name": "box1", "primitive": {"type": "box", "size": [1.5, 1.5, 1.5]}, "material": "stone",
     "transform": {"translate": [-2, 0, 0.75], "rotate": {"yaw": 30}}},
    {"name": "box2", "primitive": {"type": "box", "size": [2, 2, 3]}, "material": "wall",
     "transform": {"translate": [3.5, 6, 1.5], "rotate": {"yaw": -20}}},
    {"name": "ball", "primitive": {"type": "sphere", "radius": 1}, "material": "stone",
     "transform": {"translate": [0.8, -3, 1]}}
  ]
})";

// 255 where no depth edge (relative jump > 2%, or sky next to surface) is within one pixel.
cv::Mat awayFromDepthEdges(const cv::Mat& depth) {
  cv::Mat edge(depth.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const float z = depth.at<float>(y, x);
      for (auto [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        if (x + dx >= depth.cols || y + dy >= depth.rows) continue;
        const float n = depth.at<float>(y + dy, x + dx);
        const bool jump = std::isinf(z) != std::isinf(n) || std::abs(n - z) > 0.02f * std::min(z, n);
        if (jump) edge.at<uint8_t>(y, x) = edge.at<uint8_t>(y + dy, x + dx) = 255;
      }
    }
  cv::dilate(edge, edge, cv::Mat::ones(3, 3, CV_8U));
  return 255 - edge;
}

// PSNR (dB) of display-referred RGB (tone-mapped, before 8-bit quantization) over a mask.
double psnrOver(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask, long* count) {
  double se = 0;
  long n = 0;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      if (!mask.at<uint8_t>(y, x)) continue;
      const cv::Vec3f d = a.at<cv::Vec3f>(y, x) - b.at<cv::Vec3f>(y, x);
      se += d.dot(d);
      n += 3;
    }
  *count = n / 3;
  return 10 * std::log10(1.0 / (se / double(n)));
}

TEST(RenderTruth, SynthesizedEyesMatchTrueEyesWhereVisibleInBoth) {
  const Scene scene = parseClip(kDiffuseClip, "diffuse.json");
  const SceneMeshes meshes = buildMeshes(scene);
  FrameSettings settings;
  settings.truth = true;
  settings.overscanPx = 32;
  settings.format = HdrFormat::Float32;  // the target format's rounding is not under test
  AdaptationState adaptation;
  RenderedFrame f;
  renderFrame(f, scene, meshes, 0, settings, adaptation);

  const cv::Mat color = cli::sceneRadianceRgba(f.center, f.exposure.preExposure);
  const EyeView views[2] = {{"left", -0.5}, {"right", 0.5}};
  ReprojectSettings rs;
  rs.diagnostics = true;
  const std::vector<EyeResult> eyes = reproject(color, f.center.gbuffer.depth, DepthEncoding{},
                                                cli::stereoRigOf(f.pose.camera, scene.stereo), views,
                                                f.pose.camera.width, rs);
  const RenderedView* truth[2] = {&*f.left, &*f.right};
  for (int e = 0; e < 2; ++e) {
    cv::Mat synthRgb;
    cv::cvtColor(eyes[e].color, synthRgb, cv::COLOR_RGBA2RGB);
    const cv::Mat trueRgb = truth[e]->buffer / f.exposure.preExposure;
    const cv::Mat a = toneMapImage(synthRgb, f.exposure.exposure), b = toneMapImage(trueRgb, f.exposure.exposure);
    cv::Mat mask = (eyes[e].pixelClass == uint8_t(PixelClass::Source)) & awayFromDepthEdges(truth[e]->gbuffer.depth);
    long n = 0;
    const double psnr = psnrOver(a, b, mask, &n);
    std::printf("[ figures ] %s eye: PSNR %.2f dB over %ld pixels visible in both (%.1f%% of the eye)\n",
                views[e].name, psnr, n, 100.0 * double(n) / double(a.total()));
    EXPECT_GT(n, long(a.total() * 0.8)) << views[e].name;  // the comparison covers most of the frame
    EXPECT_GE(psnr, 45.0) << views[e].name;
  }
}

TEST(RenderTruth, VerticalParallaxIsZero) {
  // Same rows in every view: the true eyes' depth rows equal the center's wherever a plane
  // parallel to the image is seen (the far wall), so nothing moves vertically.
  const Scene scene = parseClip(kDiffuseClip, "diffuse.json");
  const SceneMeshes meshes = buildMeshes(scene);
  FrameSettings settings;
  settings.truth = true;
  AdaptationState adaptation;
  RenderedFrame f;
  renderFrame(f, scene, meshes, 0, settings, adaptation);
  // The wall's top edge (sky above, wall below) sits on the same row in all three views.
  auto topRow = [](const cv::Mat& depth, int x) {
    for (int y = 0; y < depth.rows; ++y)
      if (std::isfinite(depth.at<float>(y, x))) return y;
    return -1;
  };
  const int x = f.pose.camera.width / 2;
  const int c = topRow(f.center.gbuffer.depth, x);
  ASSERT_GT(c, 0);
  EXPECT_EQ(topRow(f.left->gbuffer.depth, x), c);
  EXPECT_EQ(topRow(f.right->gbuffer.depth, x), c);
}

}  // namespace
}  // namespace s3d::test

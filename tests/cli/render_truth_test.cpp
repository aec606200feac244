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

#include "cli/pipeline/render_output.h"
#include "render/frame/render_frame.h"
#include "render/hdr/tonemap.h"
#include "render/scene/clip_parser.h"
#include "diffuse_clip.h"

namespace s3d::test {
namespace {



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

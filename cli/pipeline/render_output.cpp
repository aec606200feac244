#include "cli/pipeline/render_output.h"

#include "cli/pipeline/header_attributes.h"

#include <charconv>
#include <chrono>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "io/image_io.h"
#include "io/sequence.h"

namespace s3d::cli {
namespace {

using Attributes = std::vector<std::pair<std::string, std::string>>;

Attributes rigAttributes(const Camera& cam, const Scene& scene, const RenderedFrame& f, HdrFormat format) {
  Attributes a = {
      {"s3d:fovDeg", headerNumber(cam.fovDeg)},
      {"s3d:interaxial", headerNumber(cam.interaxial)},
      {"s3d:convergence", headerNumber(cam.convergence)},
      {"s3d:near", headerNumber(cam.nearZ)},
      {"s3d:far", headerNumber(cam.farZ)},
      {"s3d:overscanPx", std::to_string(cam.overscanPx)},
      {"s3d:eyeK", headerNumber(cam.eyeK)},
      {"s3d:exposure", headerNumber(f.exposure.exposure)},
      {"s3d:preExposure", headerNumber(f.exposure.preExposure)},
      {"s3d:hdrFormat", std::string(hdrFormatName(format))},
      kNoTimestamp,
  };
  if (scene.stereo.zMin > 0) a.emplace_back("s3d:zMin", headerNumber(scene.stereo.zMin));
  if (scene.stereo.dBackPx > 0) a.emplace_back("s3d:dBackPx", headerNumber(scene.stereo.dBackPx));
  if (scene.stereo.dFrontPx > 0) a.emplace_back("s3d:dFrontPx", headerNumber(scene.stereo.dFrontPx));
  return a;
}

// radiance: sceneRadianceRgba of the view.
void writeView(const std::filesystem::path& path, const cv::Mat& radiance, const RenderedView& view,
               const Camera& cam, const Scene& scene, const RenderedFrame& f, HdrFormat format) {
  ImageToWrite img;
  img.pixels = radiance;
  img.channels = {"R", "G", "B", "A"};
  img.transfer = Transfer::Linear;
  img.depth = view.gbuffer.depth;
  cv::Mat id;
  view.gbuffer.objectId.convertTo(id, CV_32F);  // exact below 2^24 objects
  img.floatPlanes = {{"id", id}};
  if (view.translucent.any) {  // the translucent layer: premultiplied RGBA and its own Z
    cv::Mat planes[4];
    cv::split(view.translucent.rgba, planes);
    for (int c = 0; c < 4; ++c) img.floatPlanes.emplace_back(std::string("translucent.") + "RGBA"[c], planes[c]);
    img.floatPlanes.emplace_back("translucent.Z", view.translucent.depth);
  }
  img.attributes = rigAttributes(cam, scene, f, format);
  writeImage(path.string(), img, f.pose.frame, PixelType::Half);
}

std::filesystem::path framePath(const std::filesystem::path& dir, const char* name, int frame, const char* ext) {
  return dir / expandPattern(std::string(name) + ".####." + ext, frame);
}

// An 8-bit sRGB display image (a post chain's result) as PNG.
void writeDisplay(const std::filesystem::path& path, const cv::Mat& srgb8, int frame) {
  ImageToWrite display;
  display.pixels = srgb8;
  display.attributes = {kNoTimestamp};
  writeImage(path.string(), display, frame, PixelType::UInt8);
}

}  // namespace

StereoRig stereoRigOf(const Camera& cam, const ClipStereo& stereo) {
  StereoRig rig;
  rig.focalPx = focalPx(cam);
  rig.interaxial = cam.interaxial;
  rig.convergence = cam.convergence;
  rig.zMin = stereo.zMin;
  rig.dBackPx = stereo.dBackPx > 0 ? stereo.dBackPx : kUnlimited;
  rig.dFrontPx = stereo.dFrontPx > 0 ? stereo.dFrontPx : kUnlimited;
  return rig;
}

cv::Mat sceneRadianceRgba(const RenderedView& view, double preExposure) {
  cv::Mat rgba;
  cv::cvtColor(view.buffer, rgba, cv::COLOR_RGB2RGBA);  // alpha 1
  if (preExposure != 1) {
    const float inv = float(1.0 / preExposure);
    rgba.forEach<cv::Vec4f>([inv](cv::Vec4f& p, const int*) {
      p[0] *= inv;
      p[1] *= inv;
      p[2] *= inv;
    });
  }
  return rgba;
}

cv::Mat writeRenderedFrame(const std::filesystem::path& dir, const RenderedFrame& f, const Scene& scene,
                           const FrameSettings& settings) {
  const int frame = f.pose.frame;
  const Camera& cam = f.pose.camera;
  cv::Mat centerRadiance = sceneRadianceRgba(f.center, f.exposure.preExposure);
  writeView(framePath(dir, "center", frame, "exr"), centerRadiance, f.center, cam, scene, f, settings.format);

  writeDisplay(framePath(dir, "display", frame, "png"), f.post.result.display, frame);

  if (f.left) {
    writeView(framePath(dir, "left", frame, "exr"), sceneRadianceRgba(*f.left, f.exposure.preExposure), *f.left,
              f.leftCamera, scene, f, settings.format);
    writeDisplay(framePath(dir, "left", frame, "png"), f.leftPost.result.display, frame);
  }
  if (f.right) {
    writeView(framePath(dir, "right", frame, "exr"), sceneRadianceRgba(*f.right, f.exposure.preExposure), *f.right,
              f.rightCamera, scene, f, settings.format);
    writeDisplay(framePath(dir, "right", frame, "png"), f.rightPost.result.display, frame);
  }
  return centerRadiance;
}

void writeFinishedEyes(const std::filesystem::path& dir, const StereoStage& st, int frame) {
  writeDisplay(framePath(dir, "left", frame, "png"), st.post[0].result.display, frame);
  writeDisplay(framePath(dir, "right", frame, "png"), st.post[1].result.display, frame);
}

void writeDisplayFrame(const std::filesystem::path& dir, const char* name, const cv::Mat& srgb8, int frame) {
  writeDisplay(framePath(dir, name, frame, "png"), srgb8, frame);
}

double writeSynthesizedEyes(const std::filesystem::path& dir, const RenderedFrame& f, const cv::Mat& centerRadiance,
                            const Scene& scene, std::vector<EyeResult>& eyes) {
  const Camera& cam = f.pose.camera;
  const auto start = std::chrono::steady_clock::now();
  // The color as center.####.exr holds it (half), so that `render --stereo` gives what
  // `s3d convert` of the written center view gives.
  cv::Mat color, half;
  centerRadiance.convertTo(half, CV_16F);
  half.convertTo(color, CV_32F);
  const EyeView views[2] = {{"left", -0.5}, {"right", 0.5}};
  reproject(eyes, color, f.center.gbuffer.depth, DepthEncoding{}, stereoRigOf(cam, scene.stereo), views,
            cam.width, ReprojectSettings{});
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  for (int e = 0; e < 2; ++e) {
    ImageToWrite img;
    img.pixels = eyes[e].color;
    img.channels = {"R", "G", "B", "A"};
    img.depth = eyes[e].depth;
    img.attributes = {{"view", views[e].name}, kNoTimestamp};
    writeImage(framePath(dir, views[e].name, f.pose.frame, "exr").string(), img, f.pose.frame, PixelType::Half);
  }
  return ms;
}

}  // namespace s3d::cli

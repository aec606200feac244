#include "render/frame/render_frame.h"

#include <stdexcept>

namespace s3d {

double preExposureKeyFor(HdrFormat format) { return format == HdrFormat::Xbox7e3 ? 1.0 : 0.18; }

Camera eyeCamera(const Camera& center, double eyeK) {
  Camera c = center;
  c.eyeK = eyeK;
  c.overscanPx = 0;
  return c;
}

void renderFrame(RenderedFrame& out, const Scene& scene, const SceneMeshes& meshes, int frame,
                 const FrameSettings& settings, AdaptationState& adaptation) {
  if (settings.width < 0 || settings.height < 0 || settings.overscanPx < 0)
    throw std::invalid_argument("render: width, height and overscan must be >= 0");
  out.pose = poseScene(scene, meshes, frame);
  Camera& cam = out.pose.camera;
  if (settings.width) cam.width = settings.width;
  if (settings.height) cam.height = settings.height;
  cam.overscanPx = settings.overscanPx;

  ExposureSettings exposure = settings.exposure;
  exposure.preExposureKey = preExposureKeyFor(settings.format);
  ViewSettings view;
  view.format = settings.format;
  view.raster = settings.raster;
  if (settings.probes) {
    prepareProbeFrame(out.probeFrame, *settings.probes, out.pose.items, settings.probeLookup, scene.probes.timeAveraging,
                      out.probeHistory);
    view.probes = settings.probes;
    view.probeFrame = &out.probeFrame;
  }
  view.preExposure = settings.preExpose ? preExposureScale(adaptation, exposure) : 1.0;
  renderView(out.center, scene, out.pose.items, cam, view);

  // Measured on the buffer the output shows (without the overscan margins), then brought
  // back to scene units by advanceExposure.
  const cv::Mat shown = out.center.buffer.colRange(cam.overscanPx, cam.overscanPx + cam.width);
  const LogLuminance m = averageLogLuminance(
      shown, bufferLogLuminanceSettings(view.preExposure, hdrFormatMaxLuminance(settings.format), exposure));
  out.exposure = advanceExposure(adaptation, m.average, view.preExposure, 1.0 / scene.frames.fps, exposure);

  if (settings.truth) {
    out.leftCamera = eyeCamera(cam, -0.5);
    out.rightCamera = eyeCamera(cam, 0.5);
    if (!out.left) out.left.emplace();
    if (!out.right) out.right.emplace();
    renderView(*out.left, scene, out.pose.items, out.leftCamera, view);
    renderView(*out.right, scene, out.pose.items, out.rightCamera, view);
  }
}

}  // namespace s3d

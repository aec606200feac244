// Probe capture by rendering (the Cars 2 talk: probes captured with the game's own renderer) and
// back-face classification (RTXGI DDGI probe classification: a probe seeing more than a quarter
// back faces is inside geometry; Kontkanen & Laine 2006 for why such probes must go).
#include "render/probe/capture.h"

#include <limits>
#include <stdexcept>

#include "render/hdr/hdr_format.h"
#include "render/shade/shade.h"
#include "render/shade/sky.h"

namespace s3d {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The sun visibility of every drawn texel of g (1 on sky texels, which the shading does not read).
void captureSunVisibility(cv::Mat& out, const GBuffer& g, const ShadowMap& map, const ShadowBias& bias) {
  out.create(g.depth.size(), CV_32F);
  for (int j = 0; j < out.rows; ++j) {
    const int* id = g.objectId.ptr<int>(j);
    const cv::Vec3f* nrm = g.normal.ptr<cv::Vec3f>(j);
    const cv::Vec3f* pos = g.position.ptr<cv::Vec3f>(j);
    float* v = out.ptr<float>(j);
    for (int i = 0; i < out.cols; ++i) v[i] = id[i] == 0 ? 1.0f : shadowVisibility(map, pos[i], nrm[i], bias);
  }
}

}  // namespace

void captureProbe(ProbeCapture& out, CaptureScratch& s, const Scene& scene, std::span<const DrawItem> items,
                  const cv::Vec3d& position, const CaptureSettings& settings) {
  if (settings.faceSize < 1) throw std::invalid_argument("probe capture: face size must be >= 1");
  const int n = settings.faceSize;
  allocateCubemap(out.radiance, n);
  const cv::Vec3f toSun(cv::normalize(scene.sun.direction));
  const CubeTexel sunTexel = cubeTexelOf(n, toSun);
  RasterSettings raster;
  raster.cullBackFaces = false;
  double back = 0, total = 0;
  for (int face = 0; face < 6; ++face) {
    Camera cam;
    cam.pose = {position, cubeFace(face).forward, cubeFace(face).up};
    cam.width = cam.height = n;
    cam.fovDeg = 90;
    cam.nearZ = settings.nearZ;
    cam.farZ = settings.farZ;
    cam.interaxial = 0;
    cam.convergence = kInf;
    rasterize(s.gbuffer, s.raster, cam, items, raster);
    ShadeLighting lighting;
    if (settings.sunShadows) {
      captureSunVisibility(s.sunVisibility, s.gbuffer, *settings.sunShadows, settings.shadowBias);
      lighting.sunVisibility = &s.sunVisibility;
    }
    shadeFrame(s.shaded, s.gbuffer, cam, scene, lighting);
    storeThroughFormat(s.shaded, HdrFormat::Half16);
    s.shaded.copyTo(out.radiance.faces[size_t(face)]);
    for (int j = 0; j < n; ++j) {
      const int* id = s.gbuffer.objectId.ptr<int>(j);
      const cv::Vec3f* nrm = s.gbuffer.normal.ptr<cv::Vec3f>(j);
      const cv::Vec3f* pos = s.gbuffer.position.ptr<cv::Vec3f>(j);
      for (int i = 0; i < n; ++i) {
        const double w = cubeTexelSolidAngle(n, i, j);
        total += w;
        if (id[i] != 0 && cv::Vec3d(nrm[i]).dot(cv::Vec3d(pos[i]) - position) > 0) back += w;
      }
    }
    if (face == sunTexel.face) {
      int sky = 0, count = 0;
      for (int j = std::max(0, sunTexel.j - 1); j <= std::min(n - 1, sunTexel.j + 1); ++j)
        for (int i = std::max(0, sunTexel.i - 1); i <= std::min(n - 1, sunTexel.i + 1); ++i, ++count)
          sky += s.gbuffer.objectId.at<int>(j, i) == 0;
      out.sunVisibility = double(sky) / count;
    }
  }
  out.backFaceShare = back / total;
}

void skyCubemap(Cubemap& out, const SkyLight& sky, int faceSize) {
  allocateCubemap(out, faceSize);
  for (int face = 0; face < 6; ++face)
    for (int j = 0; j < faceSize; ++j)
      for (int i = 0; i < faceSize; ++i)
        out.faces[size_t(face)].at<cv::Vec3f>(j, i) = skyRadiance(sky, cubeTexelDirection(face, faceSize, i, j));
}

}  // namespace s3d

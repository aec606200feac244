#include "render/frame/render_frame.h"

#include <chrono>
#include <stdexcept>

#include "render/shadow/lightmap_cache.h"

namespace s3d {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

std::vector<std::uint8_t> dynamicByObjectId(const std::vector<DrawItem>& items) {
  std::vector<std::uint8_t> d(items.size() + 1, 0);
  for (const DrawItem& it : items)
    if (it.objectId < d.size()) d[it.objectId] = it.dynamic;
  return d;
}

}  // namespace

ViewSettings frameViewSettings(const FrameSettings& s, const AdaptationState& adaptation, ExposureSettings& exposure) {
  exposure = s.exposure;
  exposure.preExposureKey = preExposureKeyFor(s.format);
  ViewSettings view;
  view.format = s.format;
  view.raster = s.raster;
  view.preExposure = s.preExpose ? preExposureScale(adaptation, exposure) : 1.0;
  return view;
}

FrameShadowing baseShadowing(const FrameSettings& s, const SceneLighting* lighting, const std::vector<DrawItem>& items) {
  FrameShadowing sh;
  sh.dynamicById = lighting ? lighting->dynamicById : dynamicByObjectId(items);
  sh.mask = s.mask;
  sh.fullResolutionMask = s.fullResolutionMask;
  sh.proxyBias = s.proxy.bias;
  if (lighting && lighting->haveLightmap) sh.lightmap = &lighting->lightmap;
  return sh;
}

std::vector<DrawItem> dynamicItems(const std::vector<DrawItem>& items) {
  std::vector<DrawItem> out;
  for (const DrawItem& it : items)
    if (it.dynamic && !it.translucent) out.push_back(it);
  return out;
}

void applyClipEffects(FrameSettings& s, const ClipEffects& e) {
  s.cascades.shadowDistanceM = e.shadowDistanceM;
  if (e.bloom) {
    s.post.bloom = true;
    s.post.bloomSettings.threshold = e.bloomThreshold;
    s.post.bloomSettings.intensity = e.bloomIntensity;
  }
  if (!e.grade.empty() && !s.post.grade) {
    s.post.grade = true;
    s.post.lut = e.grade == "warm" ? lookLut(1.1f, 1.1f, 1.0f) : lookLut(1.05f, 0.9f, -1.0f);
  }
  s.post.mlaa |= e.mlaa;
  s.post.motionBlur |= e.motionBlur;
}

SceneLighting prepareSceneLighting(const Scene& scene, const SceneMeshes& meshes, const FrameSettings& settings,
                                   const std::filesystem::path& cacheDir) {
  SceneLighting out;
  const PassPlan plan = planPasses(scene, settings);
  out.dynamicById.assign(scene.instances.size() + 1, 0);
  for (std::size_t i = 0; i < scene.instances.size(); ++i) out.dynamicById[i + 1] = scene.instances[i].dynamic;
  if (plan.runs(Pass::ProxyShadowMap)) out.proxies = buildShadowProxies(scene, meshes);
  if (plan.runs(Pass::LightmapBake)) {
    const auto t = Clock::now();
    if (cacheDir.empty()) {
      out.lightmap = bakeLightmap(scene, meshes, settings.lightmap);
    } else {
      out.lightmap = loadOrBakeLightmap(cacheDir, scene, meshes, settings.lightmap, out.lightmapFromCache);
    }
    out.haveLightmap = true;
    out.lightmapMs = msSince(t);
  }
  return out;
}

std::vector<ObjectMotion> objectMotions(const Scene& scene, const SceneMeshes& meshes, const FrameScene& pose) {
  std::vector<ObjectMotion> m(pose.items.size() + 1);
  const double prevT = pose.timeS - 1.0 / scene.frames.fps;
  for (std::size_t i = 0; i < pose.items.size(); ++i) {
    const DrawItem& it = pose.items[i];
    if (!it.dynamic || it.objectId >= m.size()) continue;
    const cv::Matx44d prev = instanceToWorld(scene, meshes, i, prevT);
    m[it.objectId].moving = true;
    m[it.objectId].nowToPrev = prev * it.modelToWorld.inv();
  }
  return m;
}

double preExposureKeyFor(HdrFormat format) { return format == HdrFormat::Xbox7e3 ? 1.0 : 0.18; }

Camera eyeCamera(const Camera& center, double eyeK) {
  Camera c = center;
  c.eyeK = eyeK;
  c.overscanPx = 0;
  return c;
}

void renderFrame(RenderedFrame& out, const Scene& scene, const SceneMeshes& meshes, int frame,
                 const FrameSettings& settings, AdaptationState& adaptation) {
  renderFrame(out, scene, meshes, frame, settings, adaptation, nullptr);
}

void renderFrame(RenderedFrame& out, const Scene& scene, const SceneMeshes& meshes, int frame,
                 const FrameSettings& settings, AdaptationState& adaptation, const SceneLighting* lighting) {
  if (settings.width < 0 || settings.height < 0 || settings.overscanPx < 0)
    throw std::invalid_argument("render: width, height and overscan must be >= 0");
  out.pose = poseScene(scene, meshes, frame);
  Camera& cam = out.pose.camera;
  if (settings.width) cam.width = settings.width;
  if (settings.height) cam.height = settings.height;
  cam.overscanPx = settings.overscanPx;

  runFramePasses(out, scene, meshes, settings, adaptation, lighting);
}

}  // namespace s3d

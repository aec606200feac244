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

// Per object id, where a world point of the object now was one frame earlier.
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
    if (it.dynamic) out.push_back(it);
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

  PassPlan& plan = out.passes;
  plan = planPasses(scene, settings);
  if (plan.runs(Pass::LightmapBake)) {
    if (lighting && lighting->haveLightmap) {
      plan[Pass::LightmapBake].ms = lighting->lightmapMs;
      plan[Pass::LightmapBake].why += lighting->lightmapFromCache ? ": read from the cache" : ": baked";
    } else {
      plan[Pass::LightmapBake] = {false, "no scene lighting prepared (prepareSceneLighting)", 0};
    }
  }
  if (plan.runs(Pass::ProxyShadowMap) && !lighting) plan[Pass::ProxyShadowMap] = {false, "no scene lighting prepared", 0};

  // Shadow work every view of the frame shares: done once, before the first view.
  FrameShadowing& sh = out.shadowing;
  sh = baseShadowing(settings, lighting, out.pose.items);
  if (plan.runs(Pass::ShadowCascades)) {
    const auto t = Clock::now();
    buildCascades(out.cascades, cam, scene.sun.direction, dynamicItems(out.pose.items), settings.cascades);
    sh.cascades = &out.cascades;
    plan[Pass::ShadowCascades].ms = msSince(t);
  }
  if (plan.runs(Pass::ProxyShadowMap)) {
    const auto t = Clock::now();
    renderProxyShadowMap(out.proxyMap, lighting->proxies, scene.sun.direction, cam.pose.position, settings.proxy);
    sh.proxyMap = &out.proxyMap;
    plan[Pass::ProxyShadowMap].ms = msSince(t);
  }
  const bool shadowed = sh.cascades || sh.proxyMap || sh.lightmap;

  ExposureSettings exposure;
  ViewSettings view = frameViewSettings(settings, adaptation, exposure);
  view.shadowing = shadowed ? &sh : nullptr;
  if (plan.runs(Pass::ProbeLookup)) {
    prepareProbeFrame(out.probeFrame, *settings.probes, out.pose.items, settings.probeLookup, scene.probes.timeAveraging,
                      out.probeHistory);
    view.probes = settings.probes;
    view.probeFrame = &out.probeFrame;
  }
  renderView(out.center, scene, out.pose.items, cam, view);
  plan[Pass::Rasterize].ms = out.center.times.rasterMs;
  plan[Pass::ProbeLookup].ms = out.center.times.probeMs;
  plan[Pass::ShadowMask].ms = out.center.shadowing.maskMs;
  plan[Pass::Shade].ms = out.center.times.shadeMs + out.center.shadowing.staticMs;
  plan[Pass::Store].ms = out.center.times.storeMs;
  auto t = Clock::now();

  // Measured on the buffer the output shows (without the overscan margins), then brought
  // back to scene units by advanceExposure.
  const cv::Mat shown = out.center.buffer.colRange(cam.overscanPx, cam.overscanPx + cam.width);
  const LogLuminance m = averageLogLuminance(
      shown, bufferLogLuminanceSettings(view.preExposure, hdrFormatMaxLuminance(settings.format), exposure));
  out.exposure = advanceExposure(adaptation, m.average, view.preExposure, 1.0 / scene.frames.fps, exposure);
  plan[Pass::Exposure].ms = msSince(t);

  const PostSettings& post = settings.post;
  if (post.motionBlur || post.bloom || post.grade || post.mlaa) {
    cv::Mat shownVelocity;
    if (plan.runs(Pass::MotionBlur)) {
      t = Clock::now();
      Camera prev = cam;
      prev.pose = cameraPoseAt(scene, meshes, out.pose.timeS - 1.0 / scene.frames.fps);
      objectVelocity(out.velocity, out.center.gbuffer, cam, prev, objectMotions(scene, meshes, out.pose));
      shownVelocity = out.velocity.colRange(cam.overscanPx, cam.overscanPx + cam.width);
      plan[Pass::MotionBlur].ms = msSince(t);
    }
    runPostChain(out.post, out.postScratch, shown, out.exposure.bufferExposure, shownVelocity.empty() ? nullptr : &shownVelocity, post);
    plan[Pass::MotionBlur].ms += out.post.motionBlurMs;
    plan[Pass::Bloom].ms = out.post.bloomMs;
    if (plan.runs(Pass::Bloom) && !out.post.bloomHadSource) plan[Pass::Bloom] = {false, "no pixel above the threshold this frame", 0};
    plan[Pass::ToneMap].ms = out.post.toneMapMs;
    plan[Pass::ColorGrade].ms = out.post.gradeMs;
    plan[Pass::Mlaa].ms = out.post.mlaaMs;
  } else {
    out.post = PostResult{};
    plan[Pass::ToneMap].why = "the display image, written by the caller (no post effect on)";
  }

  if (settings.truth) {
    out.leftCamera = eyeCamera(cam, -0.5);
    out.rightCamera = eyeCamera(cam, 0.5);
    if (!out.left) out.left.emplace();
    if (!out.right) out.right.emplace();
    t = Clock::now();
    renderView(*out.left, scene, out.pose.items, out.leftCamera, view);
    renderView(*out.right, scene, out.pose.items, out.rightCamera, view);
    plan[Pass::TrueEyes].ms = msSince(t);
  }
}

}  // namespace s3d

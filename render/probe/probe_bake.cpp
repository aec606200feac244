#include "render/probe/probe_bake.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cassert>
#include <chrono>

#include "render/probe/capture.h"
#include "render/probe/invalid_probes.h"
#include "render/probe/sh_window.h"
#include "render/probe/volume_grid.h"

namespace s3d {

std::vector<DrawItem> staticDrawItems(const Scene& scene, const SceneMeshes& meshes) {
  const FrameScene f = poseScene(scene, meshes, scene.frames.first);
  std::vector<DrawItem> items;
  for (const DrawItem& d : f.items)
    if (!d.dynamic && !d.translucent) items.push_back(d);  // probes see through translucent surfaces
  return items;
}

std::array<Sh9, 2> probeIrradiance(const Sh9& radiance, const Scene& scene, const ProbeVolumeDesc* overrides,
                                   double sunVisibility) {
  Sh9 indirect = radiance;
  if (overrides) {
    shAccumulate(indirect, shConstant(overrides->ambient), 1);
    for (const ProbeDirectionalLight& l : overrides->directional)
      shAddDirectional(indirect, cv::Vec3f(l.direction), l.color * l.intensity);
  }
  Sh9 withSun = indirect;
  shAddDirectional(withSun, cv::Vec3f(cv::normalize(scene.sun.direction)),
                   scene.sun.color * float(scene.sun.intensity * sunVisibility));
  std::array<Sh9, 2> out = {shIrradianceFromRadiance(indirect), shIrradianceFromRadiance(withSun)};
  if (scene.probes.dering)
    for (Sh9& s : out) s = shDering(s);
  return out;
}

namespace {

// The captures' shadow map of the static casters: one for the whole bake, fitted around every
// caster. 2048 texels over the casters' extent (2 cm for a 40 m yard, 10 cm for a 200 m track)
// is far finer than what a 16-texel face resolves; the margin keeps PCF taps at the casters'
// outline inside the map (as the lightmap's bake map).
constexpr int kCaptureShadowResolution = 2048;
constexpr double kCaptureShadowMarginM = 1.0;

// The static items that cast sun shadows (ground planes and ribbons do not).
std::vector<DrawItem> sunCasters(const Scene& scene, std::span<const DrawItem> items) {
  std::vector<DrawItem> casters;
  for (const DrawItem& d : items) {
    assert(d.objectId >= 1 && d.objectId <= scene.instances.size());  // instance index + 1 (frame_scene.h)
    if (!isGroundPrimitive(scene.instances[d.objectId - 1].primitive)) casters.push_back(d);
  }
  return casters;
}

// One capture of the bake: the global probe (volume -1), a probe of a volume, or a volume's
// environment (at its center).
struct CaptureJob {
  cv::Vec3d position;
  int volume;  // -1: global
  std::size_t probe;
  bool environment;
};

// Every capture of the bake in one list: the global probe (if captured), the probes of each
// volume, then each volume's environment.
std::vector<CaptureJob> captureJobs(const ProbeScene& ps) {
  std::vector<CaptureJob> jobs;
  if (ps.globalCaptured) jobs.push_back({ps.globalPosition, -1, 0, false});
  for (std::size_t v = 0; v < ps.volumes.size(); ++v) {
    const ProbeVolumeDesc& d = ps.volumes[v];
    for (int z = 0; z < d.probes[2]; ++z)
      for (int y = 0; y < d.probes[1]; ++y)
        for (int x = 0; x < d.probes[0]; ++x) jobs.push_back({probePosition(d, x, y, z), int(v), probeIndex(d, x, y, z), false});
    if (d.environment && d.environmentOf == v) jobs.push_back({d.center, int(v), 0, true});
  }
  return jobs;
}

// The field before the captures: every probe valid and sunlit, the global probe from the sky
// model when the scene does not capture it.
ProbeField emptyField(const Scene& scene) {
  const ProbeScene& ps = scene.probes;
  ProbeField field;
  field.volumes = ps.volumes;
  field.baked.resize(ps.volumes.size());
  field.environments.resize(ps.volumes.size());
  for (std::size_t v = 0; v < ps.volumes.size(); ++v) {
    const std::size_t n = probeCount(ps.volumes[v]);
    for (auto& s : field.baked[v].sh) s.resize(n);
    field.baked[v].valid.assign(n, 1);
    field.baked[v].sunVisibility.assign(n, 1);
  }
  if (!ps.globalCaptured) {
    Cubemap sky;
    skyCubemap(sky, scene.sky, ps.faceSize);
    field.global = probeIrradiance(projectCubemap(sky), scene, nullptr, 1);
  }
  return field;
}

// Stores one capture where its job says (each job writes its own slot).
void storeCapture(ProbeField& field, const CaptureJob& job, const ProbeCapture& cap, const Scene& scene) {
  const ProbeScene& ps = scene.probes;
  if (job.volume < 0) {
    field.global = probeIrradiance(projectCubemap(cap.radiance), scene, nullptr, cap.sunVisibility);
    return;
  }
  if (job.environment) {
    field.environments[size_t(job.volume)] = cap.radiance;
    for (cv::Mat& f : field.environments[size_t(job.volume)].faces) f = f.clone();
    return;
  }
  const ProbeVolumeDesc& d = ps.volumes[size_t(job.volume)];
  BakedVolume& b = field.baked[size_t(job.volume)];
  const std::array<Sh9, 2> e = probeIrradiance(projectCubemap(cap.radiance), scene, &d, cap.sunVisibility);
  b.sh[0][job.probe] = e[0];
  b.sh[1][job.probe] = e[1];
  b.valid[job.probe] = cap.backFaceShare <= ps.invalidBackFaceShare;
  b.sunVisibility[job.probe] = float(cap.sunVisibility);
}

// Replaces the invalid probes of every volume from their valid neighbours; returns how many there were.
std::size_t fillInvalid(ProbeField& field, const ProbeScene& ps) {
  std::size_t invalid = 0;
  for (std::size_t v = 0; v < ps.volumes.size(); ++v) {
    BakedVolume& b = field.baked[v];
    for (std::uint8_t ok : b.valid) invalid += !ok;
    for (int s = 0; s < 2; ++s) fillInvalidProbes(b.sh[size_t(s)], b.valid, ps.volumes[v], field.global[size_t(s)]);
  }
  return invalid;
}

}  // namespace

ProbeField bakeProbeField(const Scene& scene, const SceneMeshes& meshes, BakeStats* stats) {
  assert(scene.probes.enabled);
  const auto start = std::chrono::steady_clock::now();
  const ProbeScene& ps = scene.probes;
  const std::vector<DrawItem> items = staticDrawItems(scene, meshes);
  CaptureSettings cs;
  cs.faceSize = ps.faceSize;
  cs.farZ = scene.camera.farZ;
  ShadowMap sunShadows;
  if (renderCasterShadowMap(sunShadows, lightBasis(scene.sun.direction), sunCasters(scene, items), kCaptureShadowMarginM,
                            kCaptureShadowResolution))
    cs.sunShadows = &sunShadows;
  const std::vector<CaptureJob> jobs = captureJobs(ps);
  ProbeField field = emptyField(scene);

  tbb::enumerable_thread_specific<CaptureScratch> scratch;
  tbb::enumerable_thread_specific<ProbeCapture> captures;
  tbb::parallel_for(std::size_t(0), jobs.size(), [&](std::size_t j) {
    // Isolated: while the capture's own parallel loops wait, this thread must not start another
    // job on the same thread-local scratch.
    tbb::this_task_arena::isolate([&] {
      ProbeCapture& cap = captures.local();
      captureProbe(cap, scratch.local(), scene, items, jobs[j].position, cs);
      storeCapture(field, jobs[j], cap, scene);
    });
  });

  const std::size_t invalid = fillInvalid(field, ps);
  if (stats) {
    stats->captured = jobs.size();
    stats->invalid = invalid;
    stats->fromCache = false;
    stats->ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  return field;
}

}  // namespace s3d

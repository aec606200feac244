#include "render/frame/passes.h"

#include <cstdio>

#include "render/frame/render_frame.h"

namespace s3d {
namespace {

std::string names(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < 3; ++i) s += (i ? ", " : "") + v[i];
  if (v.size() > 3) s += ", ...";
  return s;
}

void decide(PassPlan& plan, Pass p, bool runs, std::string why) {
  plan[p].runs = runs;
  plan[p].why = std::move(why);
}

}  // namespace

const char* passName(Pass p) {
  static const char* const kNames[kPassCount] = {
      "lightmap bake", "proxy shadow map", "shadow cascades", "shadow mask", "rasterize", "probe lookup", "shade", "store",
      "exposure",      "motion blur",      "bloom",           "tone map",    "color grade", "mlaa", "true eyes"};
  return kNames[std::size_t(p)];
}

PassPlan planPasses(const Scene& scene, const FrameSettings& s) {
  std::vector<std::string> dynamicNames;
  std::size_t staticCasters = 0, staticInstances = 0;
  for (const SceneInstance& inst : scene.instances) {
    if (inst.dynamic) {
      dynamicNames.push_back(inst.name);
      continue;
    }
    ++staticInstances;
    if (!std::holds_alternative<PlanePrim>(inst.primitive) && !std::holds_alternative<RibbonPrim>(inst.primitive)) ++staticCasters;
  }
  const bool sunOn = scene.sun.intensity > 0 && (scene.sun.color[0] > 0 || scene.sun.color[1] > 0 || scene.sun.color[2] > 0);
  const std::string nDynamic = std::to_string(dynamicNames.size()) + " dynamic instance" + (dynamicNames.size() == 1 ? "" : "s");
  PassPlan plan;

  if (!s.lightmaps) decide(plan, Pass::LightmapBake, false, "lightmaps off");
  else if (!sunOn) decide(plan, Pass::LightmapBake, false, "the sun is off (intensity or colour 0)");
  else if (!staticInstances) decide(plan, Pass::LightmapBake, false, "no static geometry");
  else decide(plan, Pass::LightmapBake, true, std::to_string(staticInstances) + " static instances (once per scene, cached)");

  if (!s.staticShadows) decide(plan, Pass::ProxyShadowMap, false, "static shadows off");
  else if (!sunOn) decide(plan, Pass::ProxyShadowMap, false, "the sun is off");
  else if (dynamicNames.empty()) decide(plan, Pass::ProxyShadowMap, false, "no dynamic receivers");
  else if (!staticCasters) decide(plan, Pass::ProxyShadowMap, false, "no static casters");
  else decide(plan, Pass::ProxyShadowMap, true, std::to_string(staticCasters) + " static proxies onto " + nDynamic);

  if (!s.shadows) decide(plan, Pass::ShadowCascades, false, "shadows off");
  else if (!sunOn) decide(plan, Pass::ShadowCascades, false, "the sun is off");
  else if (dynamicNames.empty()) decide(plan, Pass::ShadowCascades, false, "no dynamic casters");
  else {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%d cascades to %.0f m: ", s.cascades.count, s.cascades.shadowDistanceM);
    decide(plan, Pass::ShadowCascades, true, buf + nDynamic + " (" + names(dynamicNames) + ")");
  }
  if (!plan.runs(Pass::ShadowCascades)) decide(plan, Pass::ShadowMask, false, "no cascades");
  else decide(plan, Pass::ShadowMask, true, s.fullResolutionMask ? "full resolution (reference)" : "1/16 resolution, edges per pixel");

  decide(plan, Pass::Rasterize, true, "always");
  if (!s.probes) decide(plan, Pass::ProbeLookup, false, scene.probes.enabled ? "no probes baked" : "the clip has no probes");
  else decide(plan, Pass::ProbeLookup, true, std::to_string(scene.probes.volumes.size()) + " volumes and the global probe");
  decide(plan, Pass::Shade, true, "always");
  decide(plan, Pass::Store, true, "always");
  decide(plan, Pass::Exposure, true, "always (adapts from frame to frame)");

  if (!s.post.motionBlur) decide(plan, Pass::MotionBlur, false, "motion blur off");
  else if (dynamicNames.empty()) decide(plan, Pass::MotionBlur, false, "no dynamic objects");
  else decide(plan, Pass::MotionBlur, true, nDynamic);
  decide(plan, Pass::Bloom, s.post.bloom, s.post.bloom ? "on (skipped in a frame without a pixel above the threshold)" : "bloom off");
  decide(plan, Pass::ToneMap, true, "the display image");
  decide(plan, Pass::ColorGrade, s.post.grade, s.post.grade ? std::to_string(s.post.lut.size) + "^3 LUT" : "grading off");
  decide(plan, Pass::Mlaa, s.post.mlaa, s.post.mlaa ? "on" : "mlaa off");
  decide(plan, Pass::TrueEyes, s.truth, s.truth ? "--truth" : "no --truth");
  return plan;
}

std::string explainPasses(const PassPlan& plan) {
  std::string out;
  for (std::size_t i = 0; i < kPassCount; ++i) {
    const PassDecision& d = plan.passes[i];
    char line[256];
    if (d.runs)
      std::snprintf(line, sizeof line, "  run   %-18s %8.2f ms  %s\n", passName(Pass(i)), d.ms, d.why.c_str());
    else
      std::snprintf(line, sizeof line, "  skip  %-18s %11s  %s\n", passName(Pass(i)), "", d.why.c_str());
    out += line;
  }
  return out;
}

}  // namespace s3d

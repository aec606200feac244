#include "render/frame/render_view.h"

#include <cassert>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "render/shade/shade.h"

namespace s3d {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

}  // namespace

void rasterizeView(RenderedView& out, std::span<const DrawItem> items, const Camera& cam, const ViewSettings& settings) {
  if (!(std::isfinite(settings.preExposure) && settings.preExposure > 0))
    throw std::invalid_argument("render: pre-exposure must be finite and > 0");
  out.times = {};
  const auto t = Clock::now();
  if (anyTranslucent(items))
    rasterize(out.gbuffer, out.scratch, cam, opaqueItems(items), settings.raster);
  else
    rasterize(out.gbuffer, out.scratch, cam, items, settings.raster);
  out.times.rasterMs = msSince(t);
}

void shadowMaskView(RenderedView& out, const ViewSettings& settings) {
  assert(settings.shadowing && settings.shadowing->cascades);
  const auto t = Clock::now();
  viewShadowMask(out.shadowing, out.gbuffer, *settings.shadowing);
  out.times.shadowMs += msSince(t);
}

void probeLookupView(RenderedView& out, const Scene& scene, const Camera& cam, const ViewSettings& settings) {
  assert(settings.probes && settings.probeFrame);
  const auto t = Clock::now();
  computeProbeLighting(out.probeLighting, out.gbuffer, cam, scene, *settings.probes, *settings.probeFrame);
  out.times.probeMs = msSince(t);
  out.times.shadeMs += out.times.probeMs;
}

void shadeView(RenderedView& out, const Scene& scene, const Camera& cam, const ViewSettings& settings) {
  ShadeLighting lighting;
  if (settings.shadowing) {
    const auto t = Clock::now();
    viewSunVisibility(out.shadowing, out.gbuffer, *settings.shadowing);
    out.times.shadowMs += msSince(t);
    if (!out.shadowing.sunVisibility.empty()) lighting.sunVisibility = &out.shadowing.sunVisibility;
    if (!out.shadowing.bounce.empty()) lighting.irradiance = &out.shadowing.bounce;
  }
  if (settings.probes) lighting.probes = &out.probeLighting;
  const auto t = Clock::now();
  shadeFrame(out.buffer, out.gbuffer, cam, scene, lighting);
  out.times.shadeMs += msSince(t);
}

void translucentView(RenderedView& out, const Scene& scene, std::span<const DrawItem> items, const Camera& cam,
                     const ViewSettings& settings) {
  const auto t = Clock::now();
  drawTranslucent(out.translucent, out.buffer, out.gbuffer.depth, scene, items, cam, settings.raster);
  out.times.translucentMs = msSince(t);
}

void storeView(RenderedView& out, const ViewSettings& settings) {
  const auto t = Clock::now();
  if (settings.preExposure != 1) out.buffer *= settings.preExposure;
  storeThroughFormat(out.buffer, settings.format);
  out.times.storeMs = msSince(t);
}

void renderView(RenderedView& out, const Scene& scene, std::span<const DrawItem> items, const Camera& cam,
                const ViewSettings& settings) {
  rasterizeView(out, items, cam, settings);
  if (settings.shadowing && settings.shadowing->cascades) shadowMaskView(out, settings);
  if (settings.probes) probeLookupView(out, scene, cam, settings);
  shadeView(out, scene, cam, settings);
  translucentView(out, scene, items, cam, settings);
  storeView(out, settings);
}

}  // namespace s3d

#include "render/frame/render_view.h"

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

void renderView(RenderedView& out, const Scene& scene, std::span<const DrawItem> items, const Camera& cam,
                const ViewSettings& settings) {
  if (!(std::isfinite(settings.preExposure) && settings.preExposure > 0))
    throw std::invalid_argument("render: pre-exposure must be finite and > 0");
  auto t = Clock::now();
  rasterize(out.gbuffer, out.scratch, cam, items, settings.raster);
  out.times.rasterMs = msSince(t);
  ShadeLighting lighting;
  out.times.shadowMs = 0;
  if (settings.shadowing) {
    t = Clock::now();
    shadowView(out.shadowing, out.gbuffer, *settings.shadowing);
    out.times.shadowMs = msSince(t);
    if (!out.shadowing.sunVisibility.empty()) lighting.sunVisibility = &out.shadowing.sunVisibility;
    if (!out.shadowing.bounce.empty()) lighting.irradiance = &out.shadowing.bounce;
  }
  t = Clock::now();
  if (settings.probes) computeProbeLighting(out.probeLighting, out.gbuffer, cam, scene, *settings.probes, *settings.probeFrame);
  out.times.probeMs = msSince(t);
  if (settings.probes) lighting.probes = &out.probeLighting;
  shadeFrame(out.buffer, out.gbuffer, cam, scene, lighting);
  out.times.shadeMs = msSince(t);
  t = Clock::now();
  if (settings.preExposure != 1) out.buffer *= settings.preExposure;
  storeThroughFormat(out.buffer, settings.format);
  out.times.storeMs = msSince(t);
}

}  // namespace s3d

#include "cli/pipeline/render_setup.h"

#include <cstdio>
#include <cstdlib>

#include "render/post/color_lut.h"
#include "render/probe/probe_cache.h"

namespace s3d::cli {

std::filesystem::path lightmapCacheDir(const std::string& option) {
  if (option == "none") return {};
  if (!option.empty()) return option;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::filesystem::path(xdg) / "s3d" / "lightmaps";
  if (const char* home = std::getenv("HOME"); home && *home) return std::filesystem::path(home) / ".cache" / "s3d" / "lightmaps";
  return {};
}

std::unique_ptr<RenderSetup> prepareRender(const Scene& scene, const SceneMeshes& meshes, const FrameSettings& base,
                                           const RenderSetupOptions& o) {
  auto setup = std::make_unique<RenderSetup>();
  FrameSettings& settings = setup->settings;
  settings = base;
  if (scene.probes.enabled) {
    BakeStats bake;
    setup->probes = loadOrBakeProbeField(scene, meshes, o.probeCache, &bake);
    settings.probes = &setup->probes;
    if (!o.quiet) {
      if (bake.fromCache)
        std::printf("probes: loaded from the cache in %.0f ms (%zu invalid replaced)\n", bake.ms, bake.invalid);
      else
        std::printf("probes: %zu cubemaps captured in %.0f ms (%zu invalid replaced)\n", bake.captured, bake.ms, bake.invalid);
    }
  }
  if (!o.grade.empty()) {
    settings.post.grade = true;
    if (o.grade == "warm") settings.post.lut = lookLut(1.1f, 1.1f, 1.0f);
    else if (o.grade == "cool") settings.post.lut = lookLut(1.05f, 0.9f, -1.0f);
    else settings.post.lut = readCubeLut(o.grade);
  }
  if (!o.noPost) applyClipEffects(settings, scene.effects);
  if (o.shadowDistanceM) settings.cascades.shadowDistanceM = *o.shadowDistanceM;
  setup->lighting = prepareSceneLighting(scene, meshes, settings, lightmapCacheDir(o.lightmapCache));
  return setup;
}

}  // namespace s3d::cli

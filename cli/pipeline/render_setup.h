#pragma once
// What every frame of a clip shares, made once before the first frame (s3d render, s3d report):
// the frame settings with the clip's effects and the command's choices applied, the light
// probes (captured, or read from the cache) and the scene lighting (lightmap, shadow proxies).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "render/frame/render_frame.h"
#include "render/probe/probe_field.h"
#include "render/scene/frame_scene.h"

namespace s3d::cli {

struct RenderSetupOptions {
  std::string probeCache;     // probe capture cache folder; empty: no cache
  std::string lightmapCache;  // lightmap cache folder; empty: the user's cache folder; "none": no cache
  std::string grade;          // "", "warm", "cool" or a .cube file
  std::optional<double> shadowDistanceM;
  bool noPost = false;        // ignore the clip's effects
  bool quiet = false;         // no line on what the probe capture did
};

struct RenderSetup {
  FrameSettings settings;  // settings.probes points at `probes`: a RenderSetup stays where it is made
  ProbeField probes;
  SceneLighting lighting;
};

// $XDG_CACHE_HOME/s3d/lightmaps, else ~/.cache/s3d/lightmaps, else none (for option ""); none
// for "none"; else the option.
std::filesystem::path lightmapCacheDir(const std::string& option);

// The setup of `scene` for frames rendered with `base`. Throws as loadOrBakeProbeField,
// readCubeLut and prepareSceneLighting do (naming the file).
std::unique_ptr<RenderSetup> prepareRender(const Scene& scene, const SceneMeshes& meshes, const FrameSettings& base,
                                           const RenderSetupOptions& o);

}  // namespace s3d::cli

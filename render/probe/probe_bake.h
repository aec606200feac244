#pragma once
// Baking a scene's probe field: capture every probe (render/probe/capture.h) of the static
// geometry, project to SH, add the overrides, pack the sun with its visibility, convolve to
// irradiance, dering, then detect invalid probes and replace them from their neighbours.

#include <cstddef>

#include "render/probe/probe_field.h"
#include "render/scene/frame_scene.h"
#include "render/scene/scene.h"

namespace s3d {

struct BakeStats {
  std::size_t captured = 0;  // cubemaps rendered (probes, a captured global probe, environments)
  std::size_t invalid = 0;   // probes found inside geometry and replaced
  bool fromCache = false;
  double ms = 0;
};

// The static draw items of the scene (what probes capture): the clip's first frame's, without
// the dynamic ones.
std::vector<DrawItem> staticDrawItems(const Scene& scene, const SceneMeshes& meshes);

// The irradiance SH pair {Indirect, WithSun} of a captured (or sky) radiance SH: indirect =
// radiance + overrides; with sun = that + the sun's exact projection times its visibility;
// both convolved and, if the scene says so, deringed.
std::array<Sh9, 2> probeIrradiance(const Sh9& radiance, const Scene& scene, const ProbeVolumeDesc* overrides,
                                   double sunVisibility);

// Bakes scene.probes (which must be enabled). Probes are captured in parallel, each from its
// own scratch, so the field is the same for any thread count.
ProbeField bakeProbeField(const Scene& scene, const SceneMeshes& meshes, BakeStats* stats = nullptr);

}  // namespace s3d

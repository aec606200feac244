#pragma once
// The baked light-probe field of a scene: the global probe and every irradiance volume's probe
// array (irradiance SH, already convolved and deringed), and the lookup that blends them at a
// world point. Each probe comes in two sets: `Indirect` (sky, bounce and overrides), what the
// shading lights every surface with (the sun is added as direct light, with its shadows), and
// `WithSun` (the sun packed in as SH, scaled by its visibility at the probe).

#include <array>
#include <cstdint>
#include <vector>

#include "render/probe/cubemap.h"
#include "render/probe/probe_desc.h"
#include "render/probe/sh.h"

namespace s3d {

enum class ProbeSet { Indirect = 0, WithSun = 1 };

struct BakedVolume {
  std::array<std::vector<Sh9>, 2> sh;   // by ProbeSet, probeIndex order (volume_grid.h)
  std::vector<std::uint8_t> valid;      // 0: was inside geometry, replaced from its neighbours
  std::vector<float> sunVisibility;     // [0, 1] per probe
};

struct ProbeField {
  std::array<Sh9, 2> global;              // by ProbeSet
  std::vector<ProbeVolumeDesc> volumes;   // as in the clip
  std::vector<BakedVolume> baked;         // index for index with volumes
  std::vector<Cubemap> environments;      // per volume; size 0 where it has none of its own
};

// The trilinear blend of one volume's probes at p (clamped to its box; no fade).
Sh9 trilinearProbes(const ProbeVolumeDesc& v, const std::vector<Sh9>& sh, const cv::Vec3d& p);

// Blends the volumes at p by their fade weights w_k: sum w_k SH_k / max(1, sum w_k), plus
// max(0, 1 - sum w_k) times the global probe, so that lighting is continuous across fades and
// overlaps (weights sum to 1).
Sh9 lookupProbeField(const ProbeField& field, const cv::Vec3d& p, ProbeSet set);

// The cubemap reflections at p use: that of the volume with the largest fade weight if that
// weight is >= 0.5 (the switch happens halfway through the fade), else null (the global
// environment, the sky).
const Cubemap* environmentAt(const ProbeField& field, const cv::Vec3d& p);

}  // namespace s3d

#include "render/probe/probe_field.h"

#include <algorithm>

#include "render/probe/volume_grid.h"

namespace s3d {

Sh9 trilinearProbes(const ProbeVolumeDesc& v, const std::vector<Sh9>& sh, const cv::Vec3d& p) {
  const ProbeCorners c = probeCorners(v, p);
  Sh9 out;
  for (int k = 0; k < 8; ++k)
    if (c.weight[size_t(k)] > 0) shAccumulate(out, sh[c.index[size_t(k)]], c.weight[size_t(k)]);
  return out;
}

Sh9 lookupProbeField(const ProbeField& field, const cv::Vec3d& p, ProbeSet set) {
  Sh9 sum;
  float total = 0;
  for (std::size_t v = 0; v < field.volumes.size(); ++v) {
    const ProbeVolumeDesc& d = field.volumes[v];
    const float w = volumeFadeWeight(d, p);
    if (w <= 0) continue;
    shAccumulate(sum, trilinearProbes(d, field.baked[v].sh[size_t(set)], p), w);
    total += w;
  }
  if (total > 1) return shScaled(sum, 1 / total);
  shAccumulate(sum, field.global[size_t(set)], 1 - total);
  return sum;
}

const Cubemap* environmentAt(const ProbeField& field, const cv::Vec3d& p) {
  float best = 0.5f;
  const Cubemap* env = nullptr;
  for (std::size_t v = 0; v < field.volumes.size(); ++v) {
    const ProbeVolumeDesc& d = field.volumes[v];
    if (!d.environment) continue;
    const float w = volumeFadeWeight(d, p);
    if (w >= best && field.environments[d.environmentOf].size > 0) {
      best = w;
      env = &field.environments[d.environmentOf];
    }
  }
  return env;
}

}  // namespace s3d

#include "render/probe/invalid_probes.h"

#include <cassert>

#include "render/probe/volume_grid.h"

namespace s3d {

void fillInvalidProbes(std::vector<Sh9>& sh, const std::vector<std::uint8_t>& valid, const ProbeVolumeDesc& v,
                       const Sh9& fallback) {
  assert(sh.size() == probeCount(v) && valid.size() == sh.size());
  std::vector<std::uint8_t> known = valid;
  bool any = false;
  for (std::uint8_t k : known) any = any || k;
  if (!any) {
    for (Sh9& s : sh) s = fallback;
    return;
  }
  const int n[3] = {v.probes[0], v.probes[1], v.probes[2]};
  for (bool missing = true; missing;) {
    missing = false;
    std::vector<std::uint8_t> next = known;
    std::vector<Sh9> out = sh;
    for (int z = 0; z < n[2]; ++z)
      for (int y = 0; y < n[1]; ++y)
        for (int x = 0; x < n[0]; ++x) {
          const std::size_t i = probeIndex(v, x, y, z);
          if (known[i]) continue;
          Sh9 sum;
          int count = 0;
          const int nb[6][3] = {{x - 1, y, z}, {x + 1, y, z}, {x, y - 1, z}, {x, y + 1, z}, {x, y, z - 1}, {x, y, z + 1}};
          for (const auto& q : nb) {
            if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= n[0] || q[1] >= n[1] || q[2] >= n[2]) continue;
            const std::size_t j = probeIndex(v, q[0], q[1], q[2]);
            if (!known[j]) continue;
            shAccumulate(sum, sh[j], 1);
            ++count;
          }
          if (count == 0) {
            missing = true;
            continue;
          }
          out[i] = shScaled(sum, 1.0f / float(count));
          next[i] = 1;
        }
    sh.swap(out);
    known.swap(next);
  }
}

}  // namespace s3d

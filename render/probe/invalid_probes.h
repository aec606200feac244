#pragma once
// Invalid probes: a probe inside geometry (it sees a high share of back faces in its capture)
// holds dark, wrong light that trilinear filtering would leak into free space (Kontkanen &
// Laine 2006). They are replaced from valid neighbours: each pass sets every still-missing
// probe with at least one known 6-neighbour to their mean (known = valid or set by an earlier
// pass), until none is missing; a volume without any valid probe takes `fallback` everywhere.
// (The cheap equivalent of K&L's least-squares fit, docs/renderer.md section 2.)

#include <cstdint>
#include <vector>

#include "render/probe/probe_desc.h"
#include "render/probe/sh.h"

namespace s3d {

// sh and valid are in probeIndex order (volume_grid.h), of probeCount(v) elements; sh of
// invalid probes is replaced, valid ones are left bit for bit. Independent of any ordering
// choice: each pass reads only the previous pass's values.
void fillInvalidProbes(std::vector<Sh9>& sh, const std::vector<std::uint8_t>& valid, const ProbeVolumeDesc& v,
                       const Sh9& fallback);

}  // namespace s3d

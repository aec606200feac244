#pragma once
// Time averaging of dynamic objects' probe lighting: each frame, a dynamic object's SH becomes
// (1 - share) * this frame's + share * last frame's (already averaged), which hides the steps
// of a fast object crossing probe cells. The first frame (no history) is taken as it is.

#include <cstdint>
#include <span>
#include <vector>

#include "render/probe/sh.h"

namespace s3d {

struct ProbeHistory {
  std::vector<Sh9> sh;            // last frame's (averaged) SH per object
  std::vector<std::uint8_t> has;  // 1 once the object has a history
};

// Averages sh[i] for every i with dynamic[i] and a history; then records every sh[i].
// share in [0, 1); 0 leaves sh unchanged.
void timeAverageObjects(std::span<Sh9> sh, std::span<const std::uint8_t> dynamic, double share, ProbeHistory& history);

}  // namespace s3d

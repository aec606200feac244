#pragma once
// The probe grid of an irradiance volume: a uniform grid of probes at the cell centers of an
// oriented box (N probes on an axis of length L sit at (i + 0.5) L / N, like a volume texture's
// texels, so that the box can reach down to the ground while its lowest probes stay above it),
// stored in one contiguous array (index x + nx (y + ny z)), looked up in O(1) by offset and
// blended trilinearly (docs/renderer.md section 2, with g = u N - 0.5 clamped to [0, N - 1]
// in place of u (N - 1) for probes on cell corners). Between the outermost probes and the box
// the lookup holds their values. An axis with one probe is one slice at the box's middle: 2D,
// 1D and single-point volumes are bilinear, linear and constant, with no division by N - 1 = 0.

#include <opencv2/core.hpp>

#include <array>
#include <cstddef>

#include "render/probe/probe_desc.h"

namespace s3d {

inline std::size_t probeCount(const ProbeVolumeDesc& v) {
  return std::size_t(v.probes[0]) * std::size_t(v.probes[1]) * std::size_t(v.probes[2]);
}
inline std::size_t probeIndex(const ProbeVolumeDesc& v, int x, int y, int z) {
  return std::size_t(x) + std::size_t(v.probes[0]) * (std::size_t(y) + std::size_t(v.probes[1]) * std::size_t(z));
}

// p' = R^T (p - c) / (size / 2): the box is [-1, 1]^3 in local coordinates.
cv::Vec3d volumeLocal(const ProbeVolumeDesc& v, const cv::Vec3d& world);

// World position of probe (x, y, z).
cv::Vec3d probePosition(const ProbeVolumeDesc& v, int x, int y, int z);

// The 8 probes (indices, repeated along single-slice axes) and trilinear weights (sum 1) at a
// world point; outside the box the nearest face's values (clamped).
struct ProbeCorners {
  std::array<std::size_t, 8> index;
  std::array<float, 8> weight;
};
ProbeCorners probeCorners(const ProbeVolumeDesc& v, const cv::Vec3d& world);

// The fade weight of a point: 1 inside the inner box (the outer box shrunk by `fade` per
// axis), 0 on and outside the outer box, smoothstep in between per axis (product over axes);
// an axis with fade 0 is a hard edge there.
float volumeFadeWeight(const ProbeVolumeDesc& v, const cv::Vec3d& world);

}  // namespace s3d

// Depth decoding of every kind (z, distance, zbuffer in each convention, inverse, disparity)
// with near/far, scale, code range, sentinel and rig taken from the input, and any depth
// values. Checks the contract of stereo/depth.h: finite parallax within the clamps, ordered
// keys, depth out never NaN, invalid values flagged, and the same answer with and without
// flags (the z kind takes a hand-vectorized path without them).
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "fuzz/fuzz_input.h"

using namespace s3d;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::Input in{data, size};
  const std::optional<DepthEncoding> enc = fuzz::encodingFrom(in);
  const std::optional<StereoRig> rig = fuzz::rigFrom(in);
  if (!enc || !rig) return -1;  // outside what the command line admits: not worth keeping
  const int n = 1 + in.byte() % 64;
  const int srcHeight = 1 + in.byte() % 64;
  const int y = in.byte() % srcHeight;
  std::vector<float> depth(static_cast<size_t>(n));
  for (float& v : depth) v = in.sample();

  std::vector<float> d(n), key(n), z(n), d2(n), key2(n), z2(n);
  std::vector<uint8_t> flags(n);
  decodeDepthRow({d.data(), key.data(), z.data(), flags.data()}, depth.data(), n, y, n, srcHeight, *enc, *rig);
  decodeDepthRow({d2.data(), key2.data(), z2.data(), nullptr}, depth.data(), n, y, n, srcHeight, *enc, *rig);

  const bool metric = enc->kind != DepthKind::Disparity;
  const float back = float(std::min(rig->dBackPx, 1e7)), front = float(std::min(rig->dFrontPx, 1e7));
  for (int x = 0; x < n; ++x) {
    const float v = depth[x];
    S3D_FUZZ_CHECK(std::isfinite(d[x]), "x=%d v=%g d=%g", x, v, d[x]);
    S3D_FUZZ_CHECK(d[x] <= back && d[x] >= -front, "x=%d v=%g d=%g outside [-%g, %g]", x, v, d[x], front, back);
    S3D_FUZZ_CHECK(!std::isnan(key[x]), "x=%d v=%g key NaN", x, v);
    S3D_FUZZ_CHECK(!std::isnan(z[x]), "x=%d v=%g depth out NaN", x, v);
    S3D_FUZZ_CHECK((flags[x] & ~0xF) == 0, "x=%d flags %d", x, flags[x]);
    const bool invalid = flags[x] & kFlagInvalid;
    S3D_FUZZ_CHECK(!std::isnan(v) || invalid, "x=%d NaN not flagged invalid", x);
    S3D_FUZZ_CHECK(!(enc->invalidValue && v == float(*enc->invalidValue)) || invalid,
                   "x=%d sentinel %g not flagged invalid", x, v);
    if (metric) {
      S3D_FUZZ_CHECK(std::isfinite(key[x]) && key[x] <= 0.f, "x=%d v=%g key %g", x, v, key[x]);
      S3D_FUZZ_CHECK(z[x] > 0.f, "x=%d v=%g depth out %g", x, v, z[x]);
      S3D_FUZZ_CHECK(!invalid || (key[x] == 0.f && std::isinf(z[x])), "x=%d invalid not at infinity", x);
      S3D_FUZZ_CHECK(!(v <= 0.f) || invalid || enc->kind == DepthKind::ZBuffer || enc->kind == DepthKind::Inverse,
                     "x=%d v=%g <= 0 not invalid", x, v);
    } else {
      S3D_FUZZ_CHECK(std::isfinite(key[x]) || (key[x] > 0.f && invalid), "x=%d v=%g key %g", x, v, key[x]);
      S3D_FUZZ_CHECK(std::isfinite(z[x]), "x=%d disparity depth out %g", x, z[x]);
    }
    // Bit for bit: without flags the z kind takes its SSE path.
    S3D_FUZZ_CHECK(std::memcmp(&d[x], &d2[x], 4) == 0 && std::memcmp(&key[x], &key2[x], 4) == 0 &&
                       std::memcmp(&z[x], &z2[x], 4) == 0,
                   "x=%d v=%g flags change the result: d %g/%g key %g/%g z %g/%g", x, v, d[x], d2[x],
                   key[x], key2[x], z[x], z2[x]);
  }
  // Planar z: a farther valid value never gets a nearer key (the depth test's order).
  if (enc->kind == DepthKind::Z)
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        if (!(flags[a] & kFlagInvalid) && !(flags[b] & kFlagInvalid) && depth[a] < depth[b])
          S3D_FUZZ_CHECK(key[a] <= key[b], "z %g < %g but key %g > %g", depth[a], depth[b], key[a], key[b]);
  return 0;
}

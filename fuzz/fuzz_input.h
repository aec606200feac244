#pragma once
// Reads a fuzzer's bytes front to back into the values the targets need. Running out of
// bytes gives zeros, so every input is usable. fuzz/make_seeds.py writes seeds in this layout.
//
// value(): one selector byte; below kInteresting's size it picks that value (extremes a
// hand-written test would try: zero, denormals, 1e30, inf, NaN, ...), else the next 4 bytes
// are a raw float (any bit pattern).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>

#include "stereo/depth.h"
#include "stereo/rig.h"

namespace s3d::fuzz {

inline constexpr double kInteresting[] = {
    0.0, -0.0, 1e-45, 1e-40, 1.1754943508222875e-38, 1e-30, 1e-7, 1e-3, 0.01, 0.065, 0.1, 0.5,
    1.0, 2.0, 6.0, 10.0, 100.0, 1000.0, 1e4, 1e5, 1e7, 1e10, 1e30, 3.4028234663852886e38, 1e300,
    std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::quiet_NaN(), -1.0, -1e30, 1e-300, 255.0};
inline constexpr int kInterestingCount = int(sizeof(kInteresting) / sizeof(kInteresting[0]));

struct Input {
  const uint8_t* p;
  size_t n;

  uint8_t byte() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  float rawFloat() {
    uint8_t b[4] = {byte(), byte(), byte(), byte()};
    float f;
    std::memcpy(&f, b, 4);
    return f;
  }
  double value() {
    const uint8_t s = byte();
    return s < kInterestingCount ? kInteresting[s] : double(rawFloat());
  }
  // A depth or disparity sample: mostly a smooth range (surfaces), sometimes an extreme.
  float sample() {
    const uint8_t s = byte();
    if (s < kInterestingCount) return float(kInteresting[s]);
    if (s == 255) return rawFloat();
    return 0.05f + 0.1f * float(s - kInterestingCount);
  }
};

// A rig in the domain that `s3d convert` admits (cli/pipeline/stereo_options.cpp checks the
// same), or nullopt: inputs outside it are rejected by the command line before any decoding.
inline std::optional<StereoRig> rigFrom(Input& in) {
  StereoRig r;
  r.focalPx = in.value();
  r.interaxial = in.value();
  r.convergence = in.value();
  r.zMin = in.value();
  const uint8_t clamps = in.byte();
  r.dBackPx = clamps & 1 ? in.value() : kUnlimited;
  r.dFrontPx = clamps & 2 ? in.value() : kUnlimited;
  const bool ok = std::isfinite(r.focalPx) && r.focalPx > 0 && std::isfinite(r.interaxial) &&
                  r.interaxial >= 0 && r.convergence > 0 && std::isfinite(r.zMin) && r.zMin >= 0 &&
                  r.dBackPx >= 0 && r.dFrontPx >= 0;  // 0: the clamps-at-zero case
  return ok ? std::optional(r) : std::nullopt;
}

inline std::optional<DepthEncoding> encodingFrom(Input& in) {
  DepthEncoding e;
  e.kind = DepthKind(in.byte() % 5);
  e.zbuffer = ZBufferConvention(in.byte() % 3);
  constexpr double kCodeMax[] = {1.0, 255.0, 65535.0};  // float, 8-bit and 16-bit files
  e.codeMax = kCodeMax[in.byte() % 3];
  e.nearZ = in.value();
  e.farZ = in.value();
  e.disparityScale = in.value();
  if (in.byte() & 1) e.invalidValue = in.value();
  const bool planes = e.kind != DepthKind::ZBuffer && e.kind != DepthKind::Inverse;
  const bool ok = (planes || (std::isfinite(e.nearZ) && e.nearZ > 0 && e.farZ > e.nearZ)) &&
                  std::isfinite(e.disparityScale);
  if (planes) {  // unused by these kinds: keep the defaults
    e.nearZ = DepthEncoding{}.nearZ;
    e.farZ = DepthEncoding{}.farZ;
  }
  return ok ? std::optional(e) : std::nullopt;
}

// Aborts with a message: libFuzzer reports it as a crash and saves the input.
#define S3D_FUZZ_CHECK(cond, ...)                                                   \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "fuzz check failed: %s (%s:%d): ", #cond, __FILE__, __LINE__); \
      std::fprintf(stderr, __VA_ARGS__);                                            \
      std::fprintf(stderr, "\n");                                                   \
      std::abort();                                                                 \
    }                                                                               \
  } while (0)

}  // namespace s3d::fuzz

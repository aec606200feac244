#pragma once
// Depth decoding: every supported depth kind becomes, per source pixel, the rig's parallax
// (clamped), an order key for the depth test, flags, and the planar depth that each eye
// outputs. Invalid values and what each kind stores: docs/parallax.md, "Depth kinds".

#include <cstdint>
#include <optional>

#include "stereo/rig.h"

namespace s3d {

enum class DepthKind {
  Z,          // planar depth along the optical axis, scene units
  Distance,   // radial distance from the camera center, scene units
  ZBuffer,    // normalized depth buffer with near/far, see ZBufferConvention
  Inverse,    // normalized inverse depth in [0,1], larger is nearer: 1/z = v/near + (1-v)/far
  Disparity,  // parallax in pixels: d = disparityScale * value (positive behind the screen)
};

enum class ZBufferConvention {
  D3D,       // value in [0,1], 0 at near, 1 at far; also a GL depth buffer read back as [0,1]
  GL,        // GL NDC z in [-1,1] (clip z / w), -1 at near, +1 at far
  ReverseZ,  // value in [0,1], 1 at near, 0 at far (far may be infinite)
};

struct DepthEncoding {
  DepthKind kind = DepthKind::Z;
  ZBufferConvention zbuffer = ZBufferConvention::D3D;
  double nearZ = 0.1;         // zbuffer / inverse: planar depth of value "near", scene units
  double farZ = 1000.0;       // zbuffer / inverse: planar depth of value "far" (may be inf)
  double disparityScale = 1;  // disparity: d_px = scale * value
  double codeMax = 1.0;       // zbuffer / inverse: stored values are divided by this first
                              // (255 or 65535 for 8/16-bit files read as raw codes)
  std::optional<double> invalidValue;  // a sentinel stored value meaning "no depth"
};

// Per-pixel flags (bits), recorded where a clamp engaged or the depth was invalid.
enum DepthFlag : uint8_t {
  kFlagInvalid = 1,    // NaN, <= 0, sentinel: treated as background
  kFlagMinZ = 2,       // min-Z clamp engaged
  kFlagSepBack = 4,    // separation clamp behind the screen engaged
  kFlagSepFront = 8,   // separation clamp in front of the screen engaged
};

// Output of decoding one row. All arrays have n entries and are caller-owned.
struct ParallaxRow {
  float* dPx;      // full parallax after clamps, pixels; finite, or -inf/+inf/NaN never
  float* key;      // depth-test key: unclamped parallax, smaller is nearer; +inf = never scattered
  float* depthOut; // what the eye outputs as depth: planar z (scene units, +inf at infinity)
                   // for metric kinds, the parallax in pixels for the disparity kind
  uint8_t* flags;  // DepthFlag bits, or nullptr when the caller does not want them
};

// Decodes n depth values of source row y. srcWidth/srcHeight give the principal point
// (the image center) for the radial-distance kind; the focal length is rig.focalPx.
// Invalid pixels (NaN, <= 0 for metric kinds, the sentinel) are placed at infinity for the
// metric kinds and are not scattered at all for the disparity kind (key = +inf); both are
// flagged kFlagInvalid.
// True when decodeDepthRow never gives key = +inf for this kind: the metric kinds place
// invalid pixels at infinity (key -0, finite), only the disparity kind leaves them unscattered.
inline bool keysAlwaysFinite(DepthKind kind) { return kind != DepthKind::Disparity; }

void decodeDepthRow(const ParallaxRow& out, const float* depth, int n, int y, int srcWidth,
                    int srcHeight, const DepthEncoding& enc, const StereoRig& rig);

// decodeDepthRow, except that out.depthOut may be left (partly) unwritten: returns the row
// the eyes output as depth, which is out.depthOut, or `depth` itself where the two would be
// equal (planar z without flags and without an invalid value in the row: a copy saved).
const float* decodeDepthRowOrAlias(const ParallaxRow& out, const float* depth, int n, int y,
                                   int srcWidth, int srcHeight, const DepthEncoding& enc,
                                   const StereoRig& rig);

}  // namespace s3d

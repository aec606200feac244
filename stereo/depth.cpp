// Depth decoding. Metric kinds are reduced to inverse planar depth w = 1/z, in which
// every normalized kind is linear (a D3D depth buffer stores 1/z = (1-v)/near + v/far),
// so that z = inf is simply w = 0 and no division by a stored value can blow up.
// Parallax is then d = f*b*(1/z_c - w), min-Z clamps w <= 1/z_min, and the separation
// clamp bounds d. The depth-test key is -w (metric) or the unclamped parallax (disparity).
#include "stereo/depth.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>

#include "stereo/simd/dispatch.h"

namespace s3d {
// The z kind's constants, for its vector loop (depth_decode.inl).
struct DecodeZ {
  float sentinel, wMax, fb, invZc, dBack, dFront;
};
}  // namespace s3d

#define S3D_KERNEL_FILE "stereo/depth_decode.inl"
#include "stereo/simd/for_each_isa.h"

namespace s3d {
namespace {

// Parallax beyond this many pixels lands nowhere in any frame; bounding it keeps k*d
// finite even for k = 0 and w = inf (a denormal depth).
constexpr float kParallaxLimitPx = 1e7f;

struct Linear01 {  // w = a + v * c for a normalized value v
  float a, c;
};

Linear01 inverseDepthLine(const DepthEncoding& enc) {
  const double invNear = 1.0 / enc.nearZ;
  const double invFar = std::isinf(enc.farZ) ? 0.0 : 1.0 / enc.farZ;
  switch (enc.kind) {
    case DepthKind::ZBuffer:
      if (enc.zbuffer == ZBufferConvention::ReverseZ)
        return {float(invFar), float(invNear - invFar)};
      return {float(invNear), float(invFar - invNear)};  // D3D and GL (after remapping)
    case DepthKind::Inverse:
      return {float(invFar), float(invNear - invFar)};
    default:
      return {0.f, 0.f};
  }
}

// Inverse planar depth of one stored value, and whether the value is valid. Written without
// branches (the division runs on invalid values too, harmlessly: the result is masked), so
// that the loops vectorize; a conditional division stops GCC's if-conversion.
template <DepthKind Kind>
inline float inverseDepth(float v, int x, float rayY2, float gl, const Linear01& line,
                          float invCodeMax, float cx, float invF, bool& valid) {
  if constexpr (Kind == DepthKind::Z) {
    valid = v > 0.f;  // NaN fails
    return 1.f / v;
  } else if constexpr (Kind == DepthKind::Distance) {
    const float rx = (float(x) + 0.5f - cx) * invF;
    valid = v > 0.f;
    return std::sqrt(1.f + rx * rx + rayY2) / v;
  } else {  // ZBuffer, Inverse: linear in the normalized value u (GL NDC remapped first)
    const float u0 = v * invCodeMax;
    const float u = u0 + gl * (0.5f - 0.5f * u0);  // gl = 1: u = (u0 + 1) / 2
    valid = (u >= 0.f) & (u <= 1.f);
    return line.a + u * line.c;
  }
}


// Branch-free per pixel (selects only), so that GCC vectorizes the common kinds. Lazy: the
// z kind's vector loop leaves depthOut unwritten while no value is invalid, and returns
// true when the whole row is valid (depthOut is then the stored row itself, unwritten).
template <DepthKind Kind, bool Flags, bool Lazy = false>
bool decodeMetric(const ParallaxRow& out, const float* depth, int n, int y, int srcWidth,
                  int srcHeight, const DepthEncoding& enc, const StereoRig& rig) {
  // Both factors kept finite: f*b can overflow a float and 1/z_c is inf for a denormal z_c,
  // and 0 * inf (b = 0 or z = z_c) would be a NaN parallax. Finite factors give a finite or
  // infinite product, which the separation bound below makes finite.
  const float fb = float(std::min(rig.focalPx * rig.interaxial, double(FLT_MAX)));
  const float invZc = float(std::min(1.0 / rig.convergence, double(FLT_MAX)));
  const float invF = float(1.0 / rig.focalPx);
  const float cx = 0.5f * float(srcWidth);
  const float ry = (float(y) + 0.5f - 0.5f * float(srcHeight)) * invF;
  const float rayY2 = ry * ry;
  const Linear01 line = inverseDepthLine(enc);
  const float invCodeMax = float(1.0 / enc.codeMax);
  const float wMax = rig.zMin > 0 ? float(1.0 / rig.zMin) : FLT_MAX;
  const float dBack = float(std::min<double>(rig.dBackPx, kParallaxLimitPx));
  const float dFront = float(std::min<double>(rig.dFrontPx, kParallaxLimitPx));
  // No sentinel: NaN, which equals nothing.
  const float sentinel = enc.invalidValue ? float(*enc.invalidValue) : std::nanf("");
  const float gl = Kind == DepthKind::ZBuffer && enc.zbuffer == ZBufferConvention::GL ? 1.f : 0.f;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  int x = 0;
  bool lazyTail = false;  // Lazy and every value valid
  if constexpr (Kind == DepthKind::Z && !Flags) {
    // The common kind by hand: GCC's if-conversion of the loop below costs twice as much.
    const DecodeZ p{sentinel, wMax, fb, invZc, dBack, dFront};
    bool vectorInvalid = false;
    const auto kernel = Lazy ? pickKernel(sse2::decodeZLazy, avx2::decodeZLazy, avx512::decodeZLazy)
                             : pickKernel(sse2::decodeZStored, avx2::decodeZStored, avx512::decodeZStored);
    x = kernel(out.dPx, out.key, out.depthOut, depth, n, p, vectorInvalid);
    if constexpr (Lazy) {
      bool tailInvalid = false;
      for (int q = x; q < n; ++q) tailInvalid |= (depth[q] == sentinel) | !(depth[q] > 0.f);
      if (!vectorInvalid && !tailInvalid) {
        lazyTail = true;  // the scalar loop below still writes the tail: harmless
      } else {
        for (int q = 0; q < x; ++q) {  // the vector loop's select, as it would have stored it
          const float v = depth[q];
          out.depthOut[q] = (v == sentinel) | !(v > 0.f) ? kInf : v;
        }
      }
    }
  }
  for (; x < n; ++x) {
    const float v = depth[x];
    bool valid;
    const float wRaw = inverseDepth<Kind>(v, x, rayY2, gl, line, invCodeMax, cx, invF, valid);
    const bool invalid = !(valid & (wRaw >= 0.f)) | (v == sentinel);
    // Invalid: background at infinity. w = inf (denormal z) is kept finite and ordered.
    const float w = invalid ? 0.f : std::min(wRaw, FLT_MAX);
    const float wc = std::min(w, wMax);
    const float dRaw = fb * (invZc - wc);
    const float d = std::max(std::min(dRaw, dBack), -dFront);
    out.dPx[x] = d;
    out.key[x] = -w;
    // Planar z: the stored value itself for the z kind (no second division).
    const float z = 1.f / w;  // w = 0 (invalid, infinity) gives +inf
    out.depthOut[x] = Kind == DepthKind::Z ? (invalid ? kInf : v) : z;
    if constexpr (Flags)
      out.flags[x] = uint8_t((invalid ? kFlagInvalid : 0) | (wc < w ? kFlagMinZ : 0) |
                             (dRaw > dBack ? kFlagSepBack : 0) | (dRaw < -dFront ? kFlagSepFront : 0));
  }
  return lazyTail;
}

template <DepthKind Kind>
void decodeMetric(const ParallaxRow& out, const float* depth, int n, int y, int srcWidth,
                  int srcHeight, const DepthEncoding& enc, const StereoRig& rig) {
  if (out.flags)
    decodeMetric<Kind, true>(out, depth, n, y, srcWidth, srcHeight, enc, rig);
  else
    decodeMetric<Kind, false>(out, depth, n, y, srcWidth, srcHeight, enc, rig);
}

void decodeDisparity(const ParallaxRow& out, const float* depth, int n,
                     const DepthEncoding& enc, const StereoRig& rig) {
  const float scale = float(enc.disparityScale);
  const float dBack = float(std::min<double>(rig.dBackPx, kParallaxLimitPx));
  const float dFront = float(std::min<double>(rig.dFrontPx, kParallaxLimitPx));
  const float sentinel = enc.invalidValue ? float(*enc.invalidValue) : std::nanf("");
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (int x = 0; x < n; ++x) {
    const float v = depth[x];
    const float raw = scale * v;
    const bool invalid = !(std::fabs(raw) <= FLT_MAX) | (v == sentinel);  // NaN, inf, sentinel
    const float dRaw = invalid ? 0.f : std::clamp(raw, -kParallaxLimitPx, kParallaxLimitPx);
    const float d = std::max(std::min(dRaw, dBack), -dFront);
    out.dPx[x] = d;
    out.key[x] = invalid ? kInf : dRaw;  // invalid: never scattered
    out.depthOut[x] = d;
    if (out.flags)
      out.flags[x] = uint8_t((invalid ? kFlagInvalid : 0) | (dRaw > dBack ? kFlagSepBack : 0) |
                             (dRaw < -dFront ? kFlagSepFront : 0));
  }
}

}  // namespace

const float* decodeDepthRowOrAlias(const ParallaxRow& out, const float* depth, int n, int y,
                                   int srcWidth, int srcHeight, const DepthEncoding& enc,
                                   const StereoRig& rig) {
  if (enc.kind == DepthKind::Z && !out.flags)
    return decodeMetric<DepthKind::Z, false, true>(out, depth, n, y, srcWidth, srcHeight, enc, rig)
               ? depth
               : out.depthOut;
  decodeDepthRow(out, depth, n, y, srcWidth, srcHeight, enc, rig);
  return out.depthOut;
}

void decodeDepthRow(const ParallaxRow& out, const float* depth, int n, int y, int srcWidth,
                    int srcHeight, const DepthEncoding& enc, const StereoRig& rig) {
  switch (enc.kind) {
    case DepthKind::Z: return decodeMetric<DepthKind::Z>(out, depth, n, y, srcWidth, srcHeight, enc, rig);
    case DepthKind::Distance:
      return decodeMetric<DepthKind::Distance>(out, depth, n, y, srcWidth, srcHeight, enc, rig);
    case DepthKind::ZBuffer:
      return decodeMetric<DepthKind::ZBuffer>(out, depth, n, y, srcWidth, srcHeight, enc, rig);
    case DepthKind::Inverse:
      return decodeMetric<DepthKind::Inverse>(out, depth, n, y, srcWidth, srcHeight, enc, rig);
    case DepthKind::Disparity: return decodeDisparity(out, depth, n, enc, rig);
  }
}

}  // namespace s3d

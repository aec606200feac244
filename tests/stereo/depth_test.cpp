// Depth decoding: every kind gives the planar depth it encodes; invalid values are flagged.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "stereo/depth.h"

namespace s3d {
namespace {

struct Decoded {
  std::vector<float> d, key, z;
  std::vector<uint8_t> flags;
};

Decoded decode(const std::vector<float>& values, const DepthEncoding& enc, const StereoRig& rig,
               int y = 0, int srcWidth = 0, int srcHeight = 1) {
  const int n = int(values.size());
  Decoded r{std::vector<float>(n), std::vector<float>(n), std::vector<float>(n), std::vector<uint8_t>(n)};
  decodeDepthRow({r.d.data(), r.key.data(), r.z.data(), r.flags.data()}, values.data(), n, y,
                 srcWidth > 0 ? srcWidth : n, srcHeight, enc, rig);
  return r;
}

StereoRig testRig() {
  StereoRig rig;
  rig.focalPx = 800;
  rig.interaxial = 0.06;
  rig.convergence = 5;
  return rig;
}

TEST(DepthDecode, PlanarZGivesTheParallaxModel) {
  const StereoRig rig = testRig();
  Decoded r = decode({1.f, 5.f, 20.f}, {}, rig);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.d[i], parallaxPx(rig, r.z[i]), 1e-4);
    EXPECT_EQ(r.flags[i], 0);
  }
  EXPECT_NEAR(r.d[1], 0.f, 1e-5) << "the convergence plane has zero parallax";
  EXPECT_LT(r.key[0], r.key[2]) << "nearer has the smaller key";
}

TEST(DepthDecode, InfinityIsAtInfinityAndValid) {
  const StereoRig rig = testRig();
  Decoded r = decode({std::numeric_limits<float>::infinity()}, {}, rig);
  EXPECT_NEAR(r.d[0], rig.focalPx * rig.interaxial / rig.convergence, 1e-3);
  EXPECT_TRUE(std::isinf(r.z[0]));
  EXPECT_EQ(r.flags[0], 0);
}

TEST(DepthDecode, NanZeroNegativeAndSentinelAreInvalidBackground) {
  DepthEncoding enc;
  enc.invalidValue = 1234.0;
  const StereoRig rig = testRig();
  Decoded r = decode({std::nanf(""), 0.f, -3.f, 1234.f}, enc, rig);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(r.flags[i], kFlagInvalid) << i;
    EXPECT_NEAR(r.d[i], rig.focalPx * rig.interaxial / rig.convergence, 1e-3) << "at infinity";
    EXPECT_TRUE(std::isfinite(r.d[i]));
  }
}

TEST(DepthDecode, RadialDistanceIsConvertedWithThePixelRay) {
  StereoRig rig = testRig();
  rig.focalPx = 100;
  // Pixel x = 150 of a 200-wide row 0 of a 1-high image: ray (1, 0, 1) -> z = dist / sqrt(2).
  std::vector<float> v(200, 10.f);
  DepthEncoding enc;
  enc.kind = DepthKind::Distance;
  Decoded r = decode(v, enc, rig, 0, 200, 1);
  EXPECT_NEAR(r.z[150 - 1], 10.0 / std::sqrt(1.0 + std::pow((149.5 - 100.0) / 100.0, 2)), 1e-4);
  EXPECT_NEAR(r.z[99], 10.0 / std::sqrt(1.0 + std::pow(0.5 / 100.0, 2)), 1e-4);
}

TEST(DepthDecode, ZBufferConventionsRecoverPlanarDepth) {
  const double n = 0.5, f = 100;
  DepthEncoding enc;
  enc.kind = DepthKind::ZBuffer;
  enc.nearZ = n;
  enc.farZ = f;
  for (double z : {0.5, 1.0, 3.0, 40.0, 100.0}) {
    const double d3d = f / (f - n) * (1 - n / z);  // D3D projection, [0,1]
    const double glNdc = 2 * d3d - 1;
    const double rev = 1 - d3d;
    enc.zbuffer = ZBufferConvention::D3D;
    EXPECT_NEAR(decode({float(d3d)}, enc, testRig()).z[0], z, z * 1e-4) << "d3d " << z;
    enc.zbuffer = ZBufferConvention::GL;
    EXPECT_NEAR(decode({float(glNdc)}, enc, testRig()).z[0], z, z * 1e-4) << "gl " << z;
    enc.zbuffer = ZBufferConvention::ReverseZ;
    EXPECT_NEAR(decode({float(rev)}, enc, testRig()).z[0], z, z * 1e-3) << "reverse " << z;
  }
}

TEST(DepthDecode, ReverseZWithInfiniteFarReachesInfinityAtZero) {
  DepthEncoding enc;
  enc.kind = DepthKind::ZBuffer;
  enc.zbuffer = ZBufferConvention::ReverseZ;
  enc.nearZ = 0.1;
  enc.farZ = std::numeric_limits<double>::infinity();
  Decoded r = decode({0.f, 0.01f, 1.f}, enc, testRig());
  EXPECT_TRUE(std::isinf(r.z[0]));
  EXPECT_NEAR(r.z[1], 10.0, 1e-3);
  EXPECT_NEAR(r.z[2], 0.1, 1e-6);
  EXPECT_EQ(r.flags[0], 0);
}

TEST(DepthDecode, IntegerCodesAreNormalizedByCodeMax) {
  DepthEncoding enc;
  enc.kind = DepthKind::Inverse;
  enc.nearZ = 1;
  enc.farZ = 10;
  enc.codeMax = 255;
  Decoded r = decode({255.f, 0.f, 300.f}, enc, testRig());
  EXPECT_NEAR(r.z[0], 1.0, 1e-5);
  EXPECT_NEAR(r.z[1], 10.0, 1e-4);
  EXPECT_EQ(r.flags[2], kFlagInvalid) << "out of the code range";
}

TEST(DepthDecode, DisparityIsScaledAndInvalidIsNeverScattered) {
  DepthEncoding enc;
  enc.kind = DepthKind::Disparity;
  enc.disparityScale = -0.25;
  enc.invalidValue = 0;
  Decoded r = decode({40.f, 0.f, std::nanf("")}, enc, testRig());
  EXPECT_FLOAT_EQ(r.d[0], -10.f);
  EXPECT_TRUE(std::isinf(r.key[1]) && r.key[1] > 0);
  EXPECT_EQ(r.flags[1], kFlagInvalid);
  EXPECT_EQ(r.flags[2], kFlagInvalid);
  EXPECT_TRUE(std::isfinite(r.d[2]));
}

TEST(DepthDecode, DenormalAndHugeDepthsStayFiniteAndOrdered) {
  const StereoRig rig = testRig();
  Decoded r = decode({1e-40f, 1e30f, std::numeric_limits<float>::max()}, {}, rig);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isfinite(r.d[i])) << i;
    EXPECT_FALSE(std::isnan(r.key[i])) << i;
  }
  EXPECT_LT(r.key[0], r.key[1]);
  EXPECT_LE(r.key[1], r.key[2]);
}

// The scatter skips its never-scattered test for the kinds keysAlwaysFinite names: every
// such kind must keep every key finite, on invalid and extreme values, with and without flags.
TEST(DepthDecode, MetricKindsNeverGiveAnInfiniteKey) {
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> values = {std::nanf(""), 0.f, -0.f, -3.f, inf, -inf, 1e-40f, 1e-30f, 0.5f,
                                     1.f, 1e30f, std::numeric_limits<float>::max(), 1234.f, 2.f, 7.f};
  for (const DepthKind kind : {DepthKind::Z, DepthKind::Distance, DepthKind::ZBuffer,
                               DepthKind::Inverse, DepthKind::Disparity}) {
    DepthEncoding enc;
    enc.kind = kind;
    enc.invalidValue = 1234.0;
    const int n = int(values.size());
    std::vector<float> d(n), key(n), z(n);
    std::vector<uint8_t> flags(n);
    for (const bool withFlags : {false, true}) {
      decodeDepthRow({d.data(), key.data(), z.data(), withFlags ? flags.data() : nullptr},
                     values.data(), n, 0, n, 1, enc, testRig());
      bool allFinite = true;
      for (int i = 0; i < n; ++i) allFinite = allFinite && key[size_t(i)] < inf;
      EXPECT_EQ(allFinite, keysAlwaysFinite(kind)) << int(kind) << " flags " << withFlags;
    }
  }
}

// Without flags the common kinds take other loops (vectorized by hand): bit-identical
// output to the flagged decode, on every stiff value, with and without clamps and sentinel.
TEST(DepthDecode, WithoutFlagsIsBitIdenticalToWithFlags) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::vector<float> values = {0.f, -0.f, 1e-45f, 1e-38f, std::nanf(""), kInf, -kInf, -1.f,
                               1e-6f, 0.05f, 0.3f, 1.f, 4.999f, 5.f, 5.001f, 77.f, 3e38f, 7.f};
  for (int i = 0; i < 45; ++i) values.push_back(0.01f * float(i * i) + 0.001f);
  for (const bool clamps : {false, true}) {
    for (const bool sentinel : {false, true}) {
      StereoRig rig = testRig();
      if (clamps) {
        rig.zMin = 0.5;
        rig.dBackPx = 3;
        rig.dFrontPx = 0;  // -0 and +0 meet at the front limit
      }
      DepthEncoding enc;
      if (sentinel) enc.invalidValue = 7.0;
      const Decoded flagged = decode(values, enc, rig);
      const size_t n = values.size();
      std::vector<float> d(n), key(n), z(n);
      decodeDepthRow({d.data(), key.data(), z.data(), nullptr}, values.data(), int(n), 0, int(n), 1, enc, rig);
      for (size_t i = 0; i < n; ++i) {
        EXPECT_EQ(std::memcmp(&d[i], &flagged.d[i], 4), 0) << "value " << values[i] << " clamps " << clamps;
        EXPECT_EQ(std::memcmp(&key[i], &flagged.key[i], 4), 0) << "value " << values[i];
        EXPECT_EQ(std::memcmp(&z[i], &flagged.z[i], 4), 0) << "value " << values[i];
      }
    }
  }
}

// The kernel's decode leaves the output depth unwritten where it is the stored row itself:
// whatever row it hands back holds, bit for bit, what decodeDepthRow writes as depthOut,
// with and without invalid values (at the start, inside the vector loop, in the scalar
// tail), at every length around the vector width, for every kind.
TEST(DepthDecode, OutputDepthOrItsAliasIsBitIdenticalToDepthOut) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const std::vector<float> bad = {0.f, -0.f, std::nanf(""), -1.f, 7.f /* sentinel */, -kInf};
  for (const DepthKind kind : {DepthKind::Z, DepthKind::Distance, DepthKind::Disparity}) {
    for (int n = 1; n <= 13; ++n) {
      for (int badAt = -1; badAt < n; ++badAt) {
        for (const float b : bad) {
          std::vector<float> values(static_cast<size_t>(n));
          for (int i = 0; i < n; ++i) values[size_t(i)] = 0.7f + 0.37f * float(i * i);
          values[0] = 1e-40f;  // denormal: valid, w = inf kept finite
          if (badAt >= 0) values[size_t(badAt)] = b;
          DepthEncoding enc;
          enc.kind = kind;
          enc.invalidValue = 7.0;
          const size_t len = static_cast<size_t>(n);
          std::vector<float> d(len), key(len), z(len), zLazy(len, -5.f);
          decodeDepthRow({d.data(), key.data(), z.data(), nullptr}, values.data(), n, 0, n, 1, enc, testRig());
          const float* row = decodeDepthRowOrAlias({d.data(), key.data(), zLazy.data(), nullptr},
                                                   values.data(), n, 0, n, 1, enc, testRig());
          ASSERT_TRUE(row == zLazy.data() || row == values.data());
          if (badAt >= 0 && !std::isnan(b) && b > 0.f && b != 7.f) continue;  // not invalid
          if (badAt >= 0) {
            EXPECT_EQ(row, zLazy.data()) << "an invalid value must be replaced";
          }
          for (int i = 0; i < n; ++i)
            ASSERT_EQ(std::memcmp(&row[i], &z[size_t(i)], 4), 0)
                << "kind " << int(kind) << " n " << n << " invalid at " << badAt << " value " << b;
        }
      }
    }
  }
}

// Found by fuzz/fuzz_depth_decode: f*b overflowing a float (inf) times a zero 1/z_c - 1/z, or a
// zero interaxial times the inf of 1/z_c for a denormal z_c, was 0 * inf = NaN parallax. Both
// rigs pass the command line's checks (finite > 0 focal, finite >= 0 interaxial, z_c > 0).
TEST(DepthDecode, OverflowingRigFactorsGiveFiniteParallax) {
  const float inf = std::numeric_limits<float>::infinity();
  StereoRig huge;  // f*b = 1e600: inf as a float; z_c = z_min = 1e300: 1/z_c = 1/z_min = 0
  huge.focalPx = 1e300;
  huge.interaxial = 1e300;
  huge.convergence = 1e300;
  huge.zMin = 1e300;
  StereoRig flat;  // b = 0 with 1/z_c = inf
  flat.focalPx = 1e-38;
  flat.interaxial = 0;
  flat.convergence = 8e-40;
  for (const StereoRig& rig : {huge, flat}) {
    for (const DepthKind kind : {DepthKind::Z, DepthKind::Distance, DepthKind::ZBuffer, DepthKind::Inverse}) {
      DepthEncoding enc;
      enc.kind = kind;
      const std::vector<float> values = {0.f, 0.5f, 1.f, 10.f, 1e30f, inf, std::nanf(""), 1e-40f};
      for (const bool withFlags : {false, true}) {  // the z kind has a vectorized path without
        const int n = int(values.size());
        std::vector<float> d(n), key(n), z(n);
        std::vector<uint8_t> flags(n);
        decodeDepthRow({d.data(), key.data(), z.data(), withFlags ? flags.data() : nullptr}, values.data(), n, 0, n,
                       1, enc, rig);
        for (int i = 0; i < n; ++i) {
          EXPECT_TRUE(std::isfinite(d[size_t(i)])) << "kind " << int(kind) << " value " << values[size_t(i)];
          EXPECT_LE(std::fabs(d[size_t(i)]), 1e7f);
        }
      }
    }
  }
}

}  // namespace
}  // namespace s3d

// Irradiance volumes: the probe grid's trilinear lookup, degenerate (2D, 1D, single-point)
// volumes, fade weights, overlapping volumes, invalid-probe replacement and time averaging.
#include "render/probe/invalid_probes.h"
#include "render/probe/probe_field.h"
#include "render/probe/time_average.h"
#include "render/probe/volume_grid.h"
#include "render/scene/transform.h"

#include <gtest/gtest.h>

#include <cmath>

namespace s3d {
namespace {

ProbeVolumeDesc rotatedVolume(cv::Vec3i probes) {
  ProbeVolumeDesc v;
  v.name = "v";
  v.center = {3, -2, 1.5};
  Transform t;
  t.yawDeg = 30;
  t.pitchDeg = 10;
  t.rollDeg = -20;
  v.rotation = rotationOf(t);
  v.size = {10, 6, 4};
  v.probes = probes;
  return v;
}

// Probe i holds the constant irradiance (i, 2i, 1): distinct and linear in nothing in particular.
std::vector<Sh9> numberedProbes(const ProbeVolumeDesc& v) {
  std::vector<Sh9> sh(probeCount(v));
  for (std::size_t i = 0; i < sh.size(); ++i) sh[i].c[0] = cv::Vec3f(float(i), float(2 * i), 1);
  return sh;
}

// Probes holding a linear function of their world position in c[0][0].
std::vector<Sh9> linearProbes(const ProbeVolumeDesc& v, const cv::Vec3d& g) {
  std::vector<Sh9> sh(probeCount(v));
  for (int z = 0; z < v.probes[2]; ++z)
    for (int y = 0; y < v.probes[1]; ++y)
      for (int x = 0; x < v.probes[0]; ++x) sh[probeIndex(v, x, y, z)].c[0][0] = float(g.dot(probePosition(v, x, y, z)));
  return sh;
}

TEST(ProbeVolume, TrilinearIsExactAtProbePositions) {
  const ProbeVolumeDesc v = rotatedVolume({4, 3, 2});
  const std::vector<Sh9> sh = numberedProbes(v);
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x) {
        const Sh9 s = trilinearProbes(v, sh, probePosition(v, x, y, z));
        EXPECT_NEAR(s.c[0][0], float(probeIndex(v, x, y, z)), 1e-4) << x << y << z;
      }
}

TEST(ProbeVolume, TrilinearIsLinearAlongEdgesAndInside) {
  const ProbeVolumeDesc v = rotatedVolume({4, 3, 2});
  const cv::Vec3d g(0.3, -1.1, 0.7);
  const std::vector<Sh9> sh = linearProbes(v, g);
  const cv::Vec3d a = probePosition(v, 1, 2, 0), b = probePosition(v, 2, 2, 0);
  for (double t = 0; t <= 1; t += 0.125) {
    const cv::Vec3d p = a + t * (b - a);
    EXPECT_NEAR(trilinearProbes(v, sh, p).c[0][0], g.dot(p), 1e-4) << t;
  }
  // Trilinear interpolation reproduces any linear function inside the box.
  cv::RNG rng(3);
  for (int k = 0; k < 100; ++k) {
    // Inside the probe lattice (cell centers: +-3.75, +-2, +-1 for 4 x 3 x 2 probes in 10 x 6 x 4 m).
    const cv::Vec3d local(rng.uniform(-3.75, 3.75), rng.uniform(-2.0, 2.0), rng.uniform(-1.0, 1.0));
    const cv::Vec3d p = v.center + v.rotation * local;
    EXPECT_NEAR(trilinearProbes(v, sh, p).c[0][0], g.dot(p), 1e-4);
  }
}

TEST(ProbeVolume, ProbesSitAtCellCenters) {
  const ProbeVolumeDesc v = rotatedVolume({4, 3, 1});
  const cv::Vec3d l = volumeLocal(v, probePosition(v, 0, 2, 0));
  EXPECT_NEAR(l[0], -0.75, 1e-12);  // cell 0 of 4: center at (0.5 / 4) of the axis
  EXPECT_NEAR(l[1], 2.0 / 3, 1e-12);
  EXPECT_NEAR(l[2], 0, 1e-12);
}

TEST(ProbeVolume, OutsideTheBoxClampsToTheNearestFace) {
  const ProbeVolumeDesc v = rotatedVolume({4, 3, 2});
  const std::vector<Sh9> sh = numberedProbes(v);
  const cv::Vec3d corner = probePosition(v, 3, 2, 1);
  const cv::Vec3d beyond = corner + v.rotation * cv::Vec3d(7, 4, 9);
  EXPECT_NEAR(trilinearProbes(v, sh, beyond).c[0][0], float(probeIndex(v, 3, 2, 1)), 1e-4);
}

TEST(ProbeVolume, TwoDimensionalVolumeIsBilinearAndConstantAcrossItsSlice) {
  const ProbeVolumeDesc v = rotatedVolume({3, 4, 1});
  const cv::Vec3d g(1.0, 0.5, -0.25);
  const std::vector<Sh9> sh = linearProbes(v, g);
  // The slice sits at the box's middle on z.
  EXPECT_NEAR(volumeLocal(v, probePosition(v, 1, 2, 0))[2], 0, 1e-12);
  for (double lz : {-1.9, 0.0, 1.9}) {
    const cv::Vec3d onSlice = v.center + v.rotation * cv::Vec3d(1.3, -0.7, 0);
    const cv::Vec3d p = v.center + v.rotation * cv::Vec3d(1.3, -0.7, lz);
    const float s = trilinearProbes(v, sh, p).c[0][0];
    EXPECT_TRUE(std::isfinite(s));
    EXPECT_NEAR(s, g.dot(onSlice), 1e-4) << lz;
  }
}

TEST(ProbeVolume, OneDimensionalVolumeIsLinearAlongItsAxis) {
  const ProbeVolumeDesc v = rotatedVolume({5, 1, 1});
  const cv::Vec3d g(2.0, -1.0, 0.5);
  const std::vector<Sh9> sh = linearProbes(v, g);
  for (double lx = -4; lx <= 4; lx += 0.5) {  // 5 probes in 10 m: at -4, -2, 0, 2, 4
    const cv::Vec3d axis = v.center + v.rotation * cv::Vec3d(lx, 0, 0);
    const cv::Vec3d off = v.center + v.rotation * cv::Vec3d(lx, 2.5, -1.5);
    EXPECT_NEAR(trilinearProbes(v, sh, off).c[0][0], g.dot(axis), 1e-4) << lx;
  }
}

TEST(ProbeVolume, SinglePointVolumeIsConstantEverywhere) {
  ProbeVolumeDesc v = rotatedVolume({1, 1, 1});
  EXPECT_EQ(probeCount(v), 1u);
  EXPECT_NEAR(cv::norm(probePosition(v, 0, 0, 0) - v.center), 0, 1e-12);
  std::vector<Sh9> sh(1);
  sh[0].c[0] = {0.25f, 0.5f, 4};
  sh[0].c[5] = {-1, 2, 3};
  for (const cv::Vec3d& p : {cv::Vec3d(0, 0, 0), cv::Vec3d(1e4, -1e4, 3), v.center}) {
    const Sh9 s = trilinearProbes(v, sh, p);
    EXPECT_EQ(s.c[0], sh[0].c[0]);
    EXPECT_EQ(s.c[5], sh[0].c[5]);
  }
}

TEST(ProbeVolume, FadeWeightIsOneInsideZeroAtTheOuterBoxAndContinuous) {
  ProbeVolumeDesc v = rotatedVolume({2, 2, 2});
  v.fade = {2, 1, 0.5};
  auto at = [&](double lx, double ly, double lz) { return volumeFadeWeight(v, v.center + v.rotation * cv::Vec3d(lx, ly, lz)); };
  EXPECT_FLOAT_EQ(at(0, 0, 0), 1);
  EXPECT_FLOAT_EQ(at(2.99, 1.99, 1.49), 1);  // on the inner box
  EXPECT_FLOAT_EQ(at(5, 0, 0), 0);           // on the outer box
  EXPECT_FLOAT_EQ(at(0, -3, 0), 0);
  EXPECT_FLOAT_EQ(at(0, 0, 2.5), 0);         // outside
  float prev = at(0, 0, 0), maxStep = 0;
  for (double lx = 0; lx <= 6; lx += 0.001) {
    const float w = at(lx, 0.3, -0.2);
    EXPECT_LE(w, prev + 1e-6);  // never rises going out
    maxStep = std::max(maxStep, prev - w);
    prev = w;
  }
  EXPECT_LT(maxStep, 0.002f);  // no jump: smoothstep's slope is at most 1.5 / fade
}

ProbeField fieldWithConstants(const std::vector<ProbeVolumeDesc>& vols, const std::vector<float>& values, float global) {
  ProbeField f;
  f.volumes = vols;
  f.baked.resize(vols.size());
  f.environments.resize(vols.size());
  for (std::size_t v = 0; v < vols.size(); ++v)
    for (auto& s : f.baked[v].sh) {
      s.assign(probeCount(vols[v]), Sh9{});
      for (Sh9& p : s) p.c[0] = cv::Vec3f::all(values[v]);
    }
  for (Sh9& g : f.global) g.c[0] = cv::Vec3f::all(global);
  return f;
}

TEST(ProbeVolume, OverlappingVolumesBlendByFadeWeightsWithoutPop) {
  ProbeVolumeDesc a, b;
  a.name = "a";
  a.center = {0, 0, 0};
  a.size = {10, 10, 10};
  a.fade = {2, 2, 2};
  b = a;
  b.name = "b";
  b.center = {6, 0, 0};
  const ProbeField f = fieldWithConstants({a, b}, {1.0f, 5.0f}, 100.0f);
  auto value = [&](double x) { return lookupProbeField(f, {x, 0, 0}, ProbeSet::Indirect).c[0][0]; };
  EXPECT_FLOAT_EQ(value(-1), 1);      // inside a's inner box only
  EXPECT_FLOAT_EQ(value(7), 5);       // inside b's inner box only
  EXPECT_FLOAT_EQ(value(-40), 100);   // outside both: the global probe
  float prev = value(-8), maxStep = 0;
  for (double x = -8; x <= 14; x += 0.001) {
    const float v = value(x);
    maxStep = std::max(maxStep, std::abs(v - prev));
    prev = v;
  }
  EXPECT_LT(maxStep, 0.1f);  // continuous: 1 mm moves it by at most (100 - 1) * 0.75 / 1000
  EXPECT_FLOAT_EQ(value(3), 3);  // both at full weight: the mean
}

TEST(InvalidProbes, AProbeInsideIsReplacedByItsValidNeighboursMean) {
  ProbeVolumeDesc v = rotatedVolume({3, 3, 3});
  const cv::Vec3d g(0.5, 1.5, -2);
  std::vector<Sh9> sh = linearProbes(v, g);
  const std::vector<Sh9> truth = sh;
  std::vector<std::uint8_t> valid(sh.size(), 1);
  const std::size_t center = probeIndex(v, 1, 1, 1), corner = probeIndex(v, 0, 0, 0);
  valid[center] = valid[corner] = 0;
  sh[center].c[0][0] = sh[corner].c[0][0] = -1000;  // what a probe inside a wall sees
  fillInvalidProbes(sh, valid, v, Sh9{});
  for (std::size_t i = 0; i < sh.size(); ++i) {
    if (valid[i]) {
      EXPECT_EQ(sh[i].c[0][0], truth[i].c[0][0]);
    }
  }
  EXPECT_NEAR(sh[center].c[0][0], truth[center].c[0][0], 1e-4);  // 6 valid neighbours of a linear field
  const float cornerMean = (truth[probeIndex(v, 1, 0, 0)].c[0][0] + truth[probeIndex(v, 0, 1, 0)].c[0][0] +
                            truth[probeIndex(v, 0, 0, 1)].c[0][0]) / 3;
  EXPECT_NEAR(sh[corner].c[0][0], cornerMean, 1e-4);
}

TEST(InvalidProbes, FillsFromFarNeighboursAndFallsBackWhenNoneIsValid) {
  ProbeVolumeDesc v = rotatedVolume({5, 1, 1});
  std::vector<Sh9> sh(5);
  for (int i = 0; i < 5; ++i) sh[size_t(i)].c[0][0] = float(i == 4 ? 8 : -99);
  std::vector<std::uint8_t> valid = {0, 0, 0, 0, 1};
  fillInvalidProbes(sh, valid, v, Sh9{});
  for (const Sh9& s : sh) EXPECT_EQ(s.c[0][0], 8);  // passes spread the one valid value
  Sh9 fallback;
  fallback.c[0][1] = 7;
  std::vector<std::uint8_t> none(5, 0);
  fillInvalidProbes(sh, none, v, fallback);
  for (const Sh9& s : sh) EXPECT_EQ(s.c[0][1], 7);
}

TEST(TimeAveraging, SkipsTheFirstFrameAndConvergesToASteadyInput) {
  const std::vector<std::uint8_t> dynamic = {1, 0};
  ProbeHistory h;
  const double share = 0.75;
  std::vector<Sh9> sh(2);
  sh[0].c[0][0] = sh[1].c[0][0] = 10;
  timeAverageObjects(sh, dynamic, share, h);
  EXPECT_EQ(sh[0].c[0][0], 10);  // first frame: as looked up
  double expected = 10;
  for (int frame = 1; frame <= 40; ++frame) {
    sh[0].c[0][0] = sh[1].c[0][0] = 2;
    timeAverageObjects(sh, dynamic, share, h);
    expected = (1 - share) * 2 + share * expected;
    EXPECT_NEAR(sh[0].c[0][0], expected, 1e-4) << frame;
    EXPECT_EQ(sh[1].c[0][0], 2);  // static objects are not averaged
  }
  EXPECT_NEAR(sh[0].c[0][0], 2, 1e-3);  // converged: 8 * 0.75^40 ~ 1e-4
}

}  // namespace
}  // namespace s3d

namespace s3d {
namespace {

TEST(ProbeEnvironment, VolumeCubemapInsideGlobalOutsideSwitchedHalfwayThroughTheFade) {
  ProbeVolumeDesc a;
  a.name = "a";
  a.size = {10, 10, 10};
  a.fade = {4, 4, 4};
  ProbeVolumeDesc b = a;  // overlaps a, shares its cubemap
  b.name = "b";
  b.center = {20, 0, 0};
  b.environmentOf = 0;
  ProbeField f = fieldWithConstants({a, b}, {1, 2}, 0);
  allocateCubemap(f.environments[0], 2);
  EXPECT_EQ(environmentAt(f, {0, 0, 0}), &f.environments[0]);
  EXPECT_EQ(environmentAt(f, {20, 0, 0}), &f.environments[0]);  // b uses a's
  EXPECT_EQ(environmentAt(f, {50, 0, 0}), nullptr);              // outside: the global (sky)
  // Along x out of a: the switch is where a's weight crosses 0.5 (smoothstep(0.5) = 0.5 at 2 m into the 4 m fade).
  EXPECT_EQ(environmentAt(f, {2.9, 0, 0}), &f.environments[0]);
  EXPECT_EQ(environmentAt(f, {3.1, 0, 0}), nullptr);
}

}  // namespace
}  // namespace s3d

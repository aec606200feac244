// The sample scene, ray-cast exactly: every camera ray is intersected analytically with an
// infinite ground plane, a finite back wall and a few spheres; sky at +inf elsewhere.
// Color: samplesPerAxis^2 stratified samples per pixel, box-filtered. Depth: the planar z of
// the pixel-center ray's first hit (the ray's direction has z = 1, so its parameter is z).
// Textures are continuous functions of the world point (soft checker and stripes, value
// noise) so that two views of the same point agree up to rounding, not up to a coin flip.
#include "render/sample_scene.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace s3d {
namespace {

using V3 = cv::Vec3d;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// Resting spheres at 10 and 16 m; the convergence sphere sits on the optical axis so that its
// depth at the image center is exactly z - r; the near one floats in front of the screen.
const std::array<SampleSphere, 4> kSpheres{{
    {{-1.15, -0.45, 3.0}, 0.4, {0.80, 0.22, 0.16}},
    {{0.0, 0.0, 6.0}, 0.75, {0.25, 0.62, 0.30}},
    {{2.7, -0.4, 10.0}, 1.2, {0.22, 0.36, 0.85}},
    {{-4.6, 0.2, 16.0}, 1.8, {0.85, 0.72, 0.25}},
}};

const V3 kSunDir = cv::normalize(V3(-0.45, 0.75, -0.55));  // toward the sun
const V3 kSunColor(1.25, 1.15, 1.0);                       // irradiance on a facing surface
const V3 kAmbient(0.22, 0.26, 0.34);                       // constant sky fill
const V3 kSkyHorizon(0.78, 0.86, 0.98), kSkyZenith(0.22, 0.42, 0.85);

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }
V3 mix(const V3& a, const V3& b, double t) { return a * (1 - t) + b * t; }

// Hash of a lattice point to [0, 1) (integer mixing after Chris Wellons' "lowbias32").
double lattice(int64_t x, int64_t y, int64_t z) {
  uint32_t h = uint32_t(x) * 0x8da6b343u ^ uint32_t(y) * 0xd8163841u ^ uint32_t(z) * 0xcb1ab31fu;
  h ^= h >> 16, h *= 0x7feb352du, h ^= h >> 15, h *= 0x846ca68bu, h ^= h >> 16;
  return h * (1.0 / 4294967296.0);
}

// Value noise in [0, 1): trilinear over the lattice with smoothstep weights (C1 continuous).
double valueNoise(const V3& p) {
  const double fx = std::floor(p[0]), fy = std::floor(p[1]), fz = std::floor(p[2]);
  const auto ix = int64_t(fx), iy = int64_t(fy), iz = int64_t(fz);
  auto s = [](double t) { return t * t * (3 - 2 * t); };
  const double u = s(p[0] - fx), v = s(p[1] - fy), w = s(p[2] - fz);
  double acc = 0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = c >> 2;
    acc += (dx ? u : 1 - u) * (dy ? v : 1 - v) * (dz ? w : 1 - w) *
           lattice(ix + dx, iy + dy, iz + dz);
  }
  return acc;
}

// Two octaves of value noise, mean ~0.5.
double fbm(const V3& p) {
  return 0.65 * valueNoise(p) + 0.35 * valueNoise(p * 2.03 + V3(17, 5, 11));
}

// A checker with edges softened over a few percent of a cell: 0 or 1 inside cells, continuous.
double softChecker(double u, double v) {
  return 0.5 + 0.5 * std::clamp(8 * std::sin(kPi * u) * std::sin(kPi * v), -1.0, 1.0);
}

struct Hit {
  double t = kInf;   // ray parameter = planar depth
  int object = -1;   // -1 sky, 0..3 sphere, kGround, kWall
};
constexpr int kGround = 100, kWall = 101;

// Nearest root t > 0 of |o + t d - c| = r, or inf.
double hitSphere(const SampleSphere& s, const V3& o, const V3& d) {
  const V3 oc = o - s.center;
  const double a = d.dot(d), b = d.dot(oc), c = oc.dot(oc) - s.radius * s.radius;
  const double disc = b * b - a * c;
  if (disc < 0) return kInf;
  const double t = (-b - std::sqrt(disc)) / a;
  return t > 0 ? t : kInf;
}

Hit intersect(const SampleRay& r) {
  Hit hit;
  if (r.dir[1] < 0) hit = {(kSampleGroundY - r.origin[1]) / r.dir[1], kGround};
  const double tWall = (kSampleWallZ - r.origin[2]) / r.dir[2];
  const V3 w = r.origin + r.dir * tWall;
  if (tWall < hit.t && std::abs(w[0]) <= kSampleWallHalfWidth && w[1] >= kSampleGroundY &&
      w[1] <= kSampleWallTopY)
    hit = {tWall, kWall};
  for (int i = 0; i < int(kSpheres.size()); ++i)
    if (const double t = hitSphere(kSpheres[i], r.origin, r.dir); t < hit.t) hit = {t, i};
  return hit;
}

// 1 when the sun reaches p, 0 when a sphere other than `self` blocks it. Only spheres can
// cast: the sun is above the ground and on the camera's side of the wall.
double sunVisibility(const V3& p, int self) {
  for (int i = 0; i < int(kSpheres.size()); ++i) {
    if (i == self) continue;
    const V3 pc = p - kSpheres[i].center;
    const double b = kSunDir.dot(pc), c = pc.dot(pc) - kSpheres[i].radius * kSpheres[i].radius;
    if (c > 0 && b < 0 && b * b > c) return 0;
  }
  return 1;
}

V3 skyColor(const V3& dir) {
  return mix(kSkyHorizon, kSkyZenith, std::sqrt(clamp01(cv::normalize(dir)[1])));
}

V3 groundAlbedo(const V3& p) {
  // Fade contrast toward the horizon, where a 1 m checker shrinks below a pixel.
  const double far = clamp01((p[2] - 40) / 120);
  const double check = softChecker(p[0], p[2]) * (1 - far) + 0.5 * far;
  const double grain = far < 1 ? (1 - far) * (fbm(V3(p[0], 0, p[2]) * 14) - 0.5) : 0;
  return mix(V3(0.30, 0.27, 0.22), V3(0.62, 0.60, 0.55), check) * (1 + 0.7 * grain);
}

V3 wallAlbedo(const V3& p) {
  const double stripe = 0.5 + 0.5 * std::sin(2 * kPi * p[0] / 0.9);
  const double grain = fbm(V3(p[0], p[1], 0) * 9) - 0.5;
  return mix(V3(0.55, 0.42, 0.36), V3(0.78, 0.74, 0.66), stripe) * (1 + 0.6 * grain);
}

// Soft bands along an axis tilted differently per sphere, plus 3D noise, both in the sphere's
// own frame (`local` on the unit sphere).
V3 sphereAlbedo(const SampleSphere& s, const V3& local) {
  const V3 axis = cv::normalize(V3(std::sin(s.center[2]), 1.5, std::cos(s.center[2])));
  const double band = std::clamp(3 * std::sin(12 * local.dot(axis)), -1.0, 1.0);
  const double grain = fbm(local * 14 + s.center) - 0.5;
  return s.albedo * ((0.75 + 0.25 * band) * (1 + 0.6 * grain));
}

V3 shade(const SampleRay& r) {
  const Hit hit = intersect(r);
  if (hit.object < 0) return skyColor(r.dir);
  const V3 p = r.origin + r.dir * hit.t;
  V3 n, albedo;
  if (hit.object == kGround) {
    n = V3(0, 1, 0), albedo = groundAlbedo(p);
  } else if (hit.object == kWall) {
    n = V3(0, 0, -1), albedo = wallAlbedo(p);
  } else {
    const SampleSphere& s = kSpheres[hit.object];
    n = (p - s.center) / s.radius, albedo = sphereAlbedo(s, n);
  }
  const double cosSun = std::max(0.0, n.dot(kSunDir));
  const double sun = cosSun > 0 ? cosSun * sunVisibility(p, hit.object) : 0;
  const V3 light = kSunColor * sun + kAmbient;
  return albedo.mul(light);
}

void validate(const SampleCamera& c) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("sample scene camera: ") + what);
  };
  require(c.width >= 1 && c.height >= 1, "width and height must be at least 1 pixel");
  require(c.overscanPx >= 0, "overscan must be >= 0 pixels");
  require(c.fovDeg > 0 && c.fovDeg < 180, "field of view must be in (0, 180) degrees");
  require(std::isfinite(c.interaxial), "interaxial must be finite");
  require(c.convergence > 0, "convergence must be > 0 (inf for a parallel rig)");
  require(std::isfinite(c.eyeK), "eye offset must be finite");
  require(c.samplesPerAxis >= 1 && c.samplesPerAxis <= 64, "samples per axis must be in [1, 64]");
}

// One eye of the rig; rays are addressed by offsets from the image center in pixels, so an
// overscanned render computes its central columns with the very same arithmetic.
struct Eye {
  double f, originX, shiftPx;
  explicit Eye(const SampleCamera& c)
      : f(0.5 * c.width / std::tan(0.5 * c.fovDeg * kPi / 180)),
        originX(c.eyeK * c.interaxial),
        shiftPx(f * c.eyeK * c.interaxial / c.convergence) {}
  SampleRay ray(double xRel, double yRel) const {
    return {V3(originX, 0, 0), V3((xRel - shiftPx) / f, -yRel / f, 1)};
  }
};

}  // namespace

std::span<const SampleSphere> sampleSpheres() { return kSpheres; }

SampleRay sampleCameraRay(const SampleCamera& cam, double xPx, double yPx) {
  validate(cam);
  return Eye(cam).ray(xPx - cam.overscanPx - 0.5 * cam.width, yPx - 0.5 * cam.height);
}

SampleFrame renderSampleScene(const SampleCamera& cam) {
  validate(cam);
  const int fullWidth = cam.width + 2 * cam.overscanPx, n = cam.samplesPerAxis;
  SampleFrame frame{cv::Mat(cam.height, fullWidth, CV_32FC4),
                    cv::Mat(cam.height, fullWidth, CV_32F)};
  const Eye eye(cam);
  auto renderRows = [&](const tbb::blocked_range<int>& rows) {
    for (int py = rows.begin(); py != rows.end(); ++py) {
      auto* rgba = frame.color.ptr<cv::Vec4f>(py);
      auto* depth = frame.depth.ptr<float>(py);
      const double y0 = py - 0.5 * cam.height;  // pixel's top edge relative to cy
      for (int px = 0; px < fullWidth; ++px) {
        const double x0 = (px - cam.overscanPx) - 0.5 * cam.width;
        depth[px] = float(intersect(eye.ray(x0 + 0.5, y0 + 0.5)).t);
        V3 sum(0, 0, 0);
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i)
            sum += shade(eye.ray(x0 + (i + 0.5) / n, y0 + (j + 0.5) / n));
        sum /= double(n * n);
        rgba[px] = cv::Vec4f(float(sum[0]), float(sum[1]), float(sum[2]), 1.f);
      }
    }
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, cam.height), renderRows);
  return frame;
}

}  // namespace s3d

// Cubemap texel geometry and SH projection (Filament libs/ibl CubemapUtils.cpp solidAngle and
// CubemapSH.cpp computeSH; D3DX SHProjectCubeMap normalises by the summed approximate solid
// angle instead; docs/renderer.md section 1).
#include "render/probe/cubemap.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace s3d {
namespace {

const std::array<CubeFace, 6> kFaces = {{
    {{1, 0, 0}, {0, 0, 1}},
    {{-1, 0, 0}, {0, 0, 1}},
    {{0, 1, 0}, {0, 0, 1}},
    {{0, -1, 0}, {0, 0, 1}},
    {{0, 0, 1}, {0, 1, 0}},
    {{0, 0, -1}, {0, 1, 0}},
}};

double cornerArea(double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1)); }

cv::Vec3d rightOf(const CubeFace& f) { return f.forward.cross(f.up); }

}  // namespace

const CubeFace& cubeFace(int face) {
  assert(face >= 0 && face < 6);
  return kFaces[size_t(face)];
}

void allocateCubemap(Cubemap& c, int size) {
  c.size = size;
  for (cv::Mat& f : c.faces) f.create(size, size, CV_32FC3);
}

cv::Vec3f cubeTexelDirection(int face, int size, int i, int j) {
  const CubeFace& f = cubeFace(face);
  const double s = 2 * (i + 0.5) / size - 1, t = 2 * (j + 0.5) / size - 1;
  return cv::Vec3f(cv::normalize(f.forward + s * rightOf(f) - t * f.up));
}

double cubeTexelSolidAngle(int size, int i, int j) {
  const double h = 1.0 / size;
  const double s = 2 * (i + 0.5) / size - 1, t = 2 * (j + 0.5) / size - 1;
  return cornerArea(s - h, t - h) - cornerArea(s - h, t + h) - cornerArea(s + h, t - h) + cornerArea(s + h, t + h);
}

CubeTexel cubeTexelOf(int size, const cv::Vec3f& d) {
  const float ax = std::abs(d[0]), ay = std::abs(d[1]), az = std::abs(d[2]);
  const int face = (ax >= ay && ax >= az) ? (d[0] >= 0 ? 0 : 1) : (ay >= az ? (d[1] >= 0 ? 2 : 3) : (d[2] >= 0 ? 4 : 5));
  const CubeFace& f = cubeFace(face);
  const cv::Vec3d dd(d);
  const double along = dd.dot(f.forward);
  const double s = dd.dot(rightOf(f)) / along, t = -dd.dot(f.up) / along;
  const int i = std::clamp(int(std::floor((s + 1) * 0.5 * size)), 0, size - 1);
  const int j = std::clamp(int(std::floor((t + 1) * 0.5 * size)), 0, size - 1);
  return {face, i, j};
}

cv::Vec3f sampleCubemap(const Cubemap& c, const cv::Vec3f& d) {
  const CubeTexel t = cubeTexelOf(c.size, d);
  return c.faces[size_t(t.face)].at<cv::Vec3f>(t.j, t.i);
}

Sh9 projectCubemap(const Cubemap& c) {
  std::array<std::array<cv::Vec3d, 9>, 6> perFace{};
  tbb::parallel_for(0, 6, [&](int face) {
    std::array<cv::Vec3d, 9>& acc = perFace[size_t(face)];
    float y[kShCount];
    for (int j = 0; j < c.size; ++j) {
      const cv::Vec3f* row = c.faces[size_t(face)].ptr<cv::Vec3f>(j);
      for (int i = 0; i < c.size; ++i) {
        shBasis(y, cubeTexelDirection(face, c.size, i, j));
        const cv::Vec3d l = cv::Vec3d(row[i]) * cubeTexelSolidAngle(c.size, i, j);
        for (int k = 0; k < kShCount; ++k) acc[size_t(k)] += l * double(y[k]);
      }
    }
  });
  Sh9 r;
  for (int k = 0; k < kShCount; ++k) {
    cv::Vec3d s(0, 0, 0);
    for (int face = 0; face < 6; ++face) s += perFace[size_t(face)][size_t(k)];
    r.c[size_t(k)] = cv::Vec3f(s);
  }
  return r;
}

Sh9 projectCubemapReference(const Cubemap& c, int steps) {
  std::array<cv::Vec3d, 9> acc{};
  const double dz = 2.0 / steps, dphi = CV_PI / steps;  // 2 steps cells around
  float y[kShCount];
  for (int a = 0; a < steps; ++a) {
    const double z = -1 + (a + 0.5) * dz, r = std::sqrt(std::max(0.0, 1 - z * z));
    for (int b = 0; b < 2 * steps; ++b) {
      const double phi = (b + 0.5) * dphi;
      const cv::Vec3f d(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
      shBasis(y, d);
      const cv::Vec3d l = cv::Vec3d(sampleCubemap(c, d)) * (dz * dphi);
      for (int k = 0; k < kShCount; ++k) acc[size_t(k)] += l * double(y[k]);
    }
  }
  Sh9 out;
  for (int k = 0; k < kShCount; ++k) out.c[size_t(k)] = cv::Vec3f(acc[size_t(k)]);
  return out;
}

}  // namespace s3d

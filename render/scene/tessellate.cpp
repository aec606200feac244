#include "render/scene/tessellate.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>

namespace s3d {
namespace {

int cellsFor(double length, double cellM) { return std::max(1, int(std::ceil(length / cellM - 1e-9))); }

// Grid coordinates -h .. +h in n steps; the ends are set exactly so that faces sharing an edge
// compute the same floats.
std::vector<float> gridCoords(double size, int n) {
  std::vector<float> c(n + 1);
  for (int i = 0; i <= n; ++i) c[i] = float(-0.5 * size + size * i / n);
  c[0] = float(-0.5 * size);
  c[n] = float(0.5 * size);
  return c;
}

std::uint32_t addVertex(Mesh& m, const cv::Vec3f& p, const cv::Vec3f& n, const cv::Vec2f& uv) {
  m.positions.push_back(p);
  m.normals.push_back(n);
  m.uvs.push_back(uv);
  return std::uint32_t(m.positions.size() - 1);
}

void addTri(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m.indices.insert(m.indices.end(), {a, b, c});
}

// A face of a box (or the plane) perpendicular to axis `a` at coordinate `at`, spanned by axes
// b and c with e_b x e_c = normal: then (i,j) -> (i+1,j) -> (i+1,j+1) is counter-clockwise
// seen from the normal's side.
void addGridFace(Mesh& m, int a, float at, float normalSign, int b, const std::vector<float>& cb, int c,
                 const std::vector<float>& cc) {
  cv::Vec3f normal(0, 0, 0);
  normal[a] = normalSign;
  const auto base = std::uint32_t(m.positions.size());
  const auto nb = std::uint32_t(cb.size()), nc = std::uint32_t(cc.size());
  for (std::uint32_t j = 0; j < nc; ++j)
    for (std::uint32_t i = 0; i < nb; ++i) {
      cv::Vec3f p;
      p[a] = at;
      p[b] = cb[i];
      p[c] = cc[j];
      addVertex(m, p, normal, {cb[i], cc[j]});
    }
  for (std::uint32_t j = 0; j + 1 < nc; ++j)
    for (std::uint32_t i = 0; i + 1 < nb; ++i) {
      const std::uint32_t v00 = base + j * nb + i, v10 = v00 + 1, v01 = v00 + nb, v11 = v01 + 1;
      addTri(m, v00, v10, v11);
      addTri(m, v00, v11, v01);
    }
}

int autoSegments(double radius, int segments) {
  if (segments > 0) return segments;
  return std::clamp(int(std::ceil(2 * CV_PI * radius / 1.0)), 12, 48);
}

}  // namespace

Mesh tessellatePlane(const PlanePrim& p) {
  assert(p.size[0] > 0 && p.size[1] > 0 && p.cellM > 0);
  Mesh m;
  addGridFace(m, 2, 0.0f, 1.0f, 0, gridCoords(p.size[0], cellsFor(p.size[0], p.cellM)), 1,
              gridCoords(p.size[1], cellsFor(p.size[1], p.cellM)));
  return m;
}

Mesh tessellateBox(const BoxPrim& b) {
  assert(b.size[0] > 0 && b.size[1] > 0 && b.size[2] > 0 && b.cellM > 0);
  std::vector<float> c[3];
  for (int k = 0; k < 3; ++k) c[k] = gridCoords(b.size[k], cellsFor(b.size[k], b.cellM));
  const auto h = [&](int k) { return c[k].back(); };
  Mesh m;
  // (b, c) per face with e_b x e_c = +-e_a: x: (y,z) / (z,y); y: (z,x) / (x,z); z: (x,y) / (y,x).
  addGridFace(m, 0, h(0), 1, 1, c[1], 2, c[2]);
  addGridFace(m, 0, -h(0), -1, 2, c[2], 1, c[1]);
  addGridFace(m, 1, h(1), 1, 2, c[2], 0, c[0]);
  addGridFace(m, 1, -h(1), -1, 0, c[0], 2, c[2]);
  addGridFace(m, 2, h(2), 1, 0, c[0], 1, c[1]);
  addGridFace(m, 2, -h(2), -1, 1, c[1], 0, c[0]);
  return m;
}

Mesh tessellateSphere(const SpherePrim& s) {
  assert(s.radius > 0);
  const int n = autoSegments(s.radius, s.segments), rings = std::max(3, n / 2);
  const auto r = float(s.radius);
  std::vector<float> cosP(n), sinP(n);
  for (int k = 0; k < n; ++k) {
    cosP[k] = float(std::cos(2 * CV_PI * k / n));
    sinP[k] = float(std::sin(2 * CV_PI * k / n));
  }
  Mesh m;
  // Ring 0 is the north pole, ring `rings` the south pole; column n repeats column 0's position
  // with u = 2*pi*r (the texture seam), and each pole has one vertex per column.
  const auto cols = std::uint32_t(n + 1);
  for (int i = 0; i <= rings; ++i) {
    const double th = CV_PI * i / rings;
    const float st = i == 0 || i == rings ? 0.0f : float(std::sin(th));
    const float ct = i == 0 ? 1.0f : i == rings ? -1.0f : float(std::cos(th));
    for (int k = 0; k <= n; ++k) {
      const cv::Vec3f dir(st * cosP[k % n], st * sinP[k % n], ct);
      addVertex(m, r * dir, dir, {float(2 * CV_PI * s.radius * k / n), float(s.radius * (CV_PI - th))});
    }
  }
  for (std::uint32_t i = 0; i < std::uint32_t(rings); ++i)
    for (std::uint32_t k = 0; k < std::uint32_t(n); ++k) {
      const std::uint32_t a = i * cols + k, b = a + cols, c = b + 1, d = a + 1;  // a top-left, b below it
      if (i + 1 < std::uint32_t(rings)) addTri(m, a, b, c);
      if (i > 0) addTri(m, a, c, d);
    }
  return m;
}

Mesh tessellateCylinder(const CylinderPrim& c) {
  assert(c.radius > 0 && c.height > 0);
  const int n = autoSegments(c.radius, c.segments);
  const std::vector<float> zs = gridCoords(c.height, cellsFor(c.height, 4.0));
  const auto r = float(c.radius);
  std::vector<cv::Vec3f> ring(n);
  for (int k = 0; k < n; ++k)
    ring[k] = {float(std::cos(2 * CV_PI * k / n)), float(std::sin(2 * CV_PI * k / n)), 0.0f};
  Mesh m;
  const auto cols = std::uint32_t(n + 1);
  for (std::size_t j = 0; j < zs.size(); ++j)
    for (int k = 0; k <= n; ++k) {
      const cv::Vec3f& d = ring[k % n];
      addVertex(m, {r * d[0], r * d[1], zs[j]}, d, {float(2 * CV_PI * c.radius * k / n), zs[j]});
    }
  for (std::uint32_t j = 0; j + 1 < zs.size(); ++j)
    for (std::uint32_t k = 0; k < std::uint32_t(n); ++k) {
      const std::uint32_t bl = j * cols + k, br = bl + 1, tl = bl + cols, tr = tl + 1;
      addTri(m, bl, br, tr);
      addTri(m, bl, tr, tl);
    }
  for (int side = 0; side < 2; ++side) {
    const float z = side ? zs.back() : zs.front(), nz = side ? 1.0f : -1.0f;
    const std::uint32_t center = addVertex(m, {0, 0, z}, {0, 0, nz}, {0, 0});
    const auto first = std::uint32_t(m.positions.size());
    for (int k = 0; k < n; ++k) addVertex(m, {r * ring[k][0], r * ring[k][1], z}, {0, 0, nz}, {r * ring[k][0], r * ring[k][1]});
    for (std::uint32_t k = 0; k < std::uint32_t(n); ++k) {
      const std::uint32_t a = first + k, b = first + (k + 1) % std::uint32_t(n);
      if (side) addTri(m, center, a, b);  // counter-clockwise seen from +z
      else addTri(m, center, b, a);
    }
  }
  return m;
}

void appendMesh(Mesh& dst, const Mesh& src, const cv::Matx44d& m) {
  const cv::Matx33d a(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2));
  const cv::Matx33d nrm = a.inv().t();
  const auto base = std::uint32_t(dst.positions.size());
  for (std::size_t i = 0; i < src.positions.size(); ++i) {
    const cv::Vec3d p(src.positions[i]), n(src.normals[i]);
    const cv::Vec3d q = a * p + cv::Vec3d(m(0, 3), m(1, 3), m(2, 3));
    dst.positions.push_back(cv::Vec3f(q));
    dst.normals.push_back(cv::Vec3f(cv::normalize(nrm * n)));
    dst.uvs.push_back(src.uvs[i]);
  }
  // A mirroring transform would flip the winding: keep faces front-facing.
  const bool flip = cv::determinant(a) < 0;
  for (std::size_t i = 0; i < src.indices.size(); i += 3) {
    if (flip) addTri(dst, base + src.indices[i], base + src.indices[i + 2], base + src.indices[i + 1]);
    else addTri(dst, base + src.indices[i], base + src.indices[i + 1], base + src.indices[i + 2]);
  }
}

Mesh tessellateCar(const CarPrim& c) {
  assert(c.length > 4 * c.wheelRadius && c.height > 2 * c.wheelRadius && c.width > 0);
  const auto translate = [](double x, double y, double z) {
    cv::Matx44d t = cv::Matx44d::eye();
    t(0, 3) = x, t(1, 3) = y, t(2, 3) = z;
    return t;
  };
  Mesh m;
  // Body from 0.6 wheel radius above the ground to 55% of the height; cabin on top of it,
  // shorter, narrower and set back a little.
  const double bodyBottom = 0.6 * c.wheelRadius, bodyTop = std::max(bodyBottom + 0.2, 0.55 * c.height);
  appendMesh(m, tessellateBox({{c.width, c.length, bodyTop - bodyBottom}, 4.0}),
             translate(0, 0, 0.5 * (bodyBottom + bodyTop)));
  appendMesh(m, tessellateBox({{0.82 * c.width, 0.5 * c.length, c.height - bodyTop}, 4.0}),
             translate(0, -0.08 * c.length, 0.5 * (bodyTop + c.height)));
  // Wheels: cylinders turned onto the x axis (Ry(90 deg): z -> x), poking out of the body sides.
  const double wheelW = 0.12 * c.width;
  const Mesh wheel = tessellateCylinder({c.wheelRadius, wheelW, 12});
  for (int sx = -1; sx <= 1; sx += 2)
    for (int sy = -1; sy <= 1; sy += 2) {
      cv::Matx44d t = translate(sx * (0.5 * c.width - 0.3 * wheelW), sy * 0.32 * c.length, c.wheelRadius);
      const cv::Matx44d ry(0, 0, 1, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 0, 1);
      appendMesh(m, wheel, t * ry);
    }
  return m;
}

Mesh tessellate(const Primitive& prim, const std::vector<SplineCurve>& curves) {
  struct Visitor {
    const std::vector<SplineCurve>& curves;
    Mesh operator()(const PlanePrim& p) const { return tessellatePlane(p); }
    Mesh operator()(const BoxPrim& p) const { return tessellateBox(p); }
    Mesh operator()(const SpherePrim& p) const { return tessellateSphere(p); }
    Mesh operator()(const CylinderPrim& p) const { return tessellateCylinder(p); }
    Mesh operator()(const CarPrim& p) const { return tessellateCar(p); }
    Mesh operator()(const RibbonPrim& p) const { return tessellateRibbon(p, curves.at(p.splineIndex)); }
    Mesh operator()(const WallPrim& p) const { return tessellateWall(p, curves.at(p.splineIndex)); }
  };
  return std::visit(Visitor{curves}, prim);
}

}  // namespace s3d

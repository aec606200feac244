// The spline-swept primitives of render/scene/tessellate.h: the road ribbon and the walls
// (barriers) along it. Both sample the curve at equal arc-length steps of at most segmentM and
// build each ring in the curve's frame (right = tangent x z, up = right x tangent); a closed
// curve's last ring reuses the first ring's positions, so the sweep closes without a crack.
#include "render/scene/tessellate.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>

namespace s3d {
namespace {

struct Ring {
  cv::Vec3d position, tangent, right, up;
  double s;
};

std::vector<Ring> sampleRings(const SplineCurve& curve, double segmentM) {
  assert(segmentM > 0 && curve.length > 0);
  const int n = std::max(1, int(std::ceil(curve.length / segmentM - 1e-9)));
  std::vector<Ring> rings(n + 1);
  for (int i = 0; i <= n; ++i) {
    const double s = curve.length * i / n;
    const cv::Matx44d f = splineFrame(curve, curve.closed && i == n ? 0.0 : s, 0.0);
    Ring& r = rings[i];
    r.right = {f(0, 0), f(1, 0), f(2, 0)};
    r.tangent = {f(0, 1), f(1, 1), f(2, 1)};
    r.up = {f(0, 2), f(1, 2), f(2, 2)};
    r.position = {f(0, 3), f(1, 3), f(2, 3)};
    r.s = s;
  }
  return rings;
}

cv::Vec3f at(const Ring& r, double across, double height) {
  return cv::Vec3f(r.position + across * r.right + height * r.up);
}

std::uint32_t addVertex(Mesh& m, const cv::Vec3f& p, const cv::Vec3d& n, const cv::Vec2f& uv) {
  m.positions.push_back(p);
  m.normals.push_back(cv::Vec3f(n));
  m.uvs.push_back(uv);
  return std::uint32_t(m.positions.size() - 1);
}

// A strip of quads between rings i and i+1, columns j and j+1 of `cols` vertices per ring,
// laid out ring-major from `base`. Counter-clockwise seen from the side that
// (column direction) x tangent points to.
void addStrip(Mesh& m, std::uint32_t base, std::uint32_t rings, std::uint32_t cols) {
  for (std::uint32_t i = 0; i + 1 < rings; ++i)
    for (std::uint32_t j = 0; j + 1 < cols; ++j) {
      const std::uint32_t a = base + i * cols + j, b = a + 1, c = a + cols + 1, d = a + cols;
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
}

}  // namespace

Mesh tessellateRibbon(const RibbonPrim& r, const SplineCurve& curve) {
  assert(r.width > 0);
  const std::vector<Ring> rings = sampleRings(curve, r.segmentM);
  const int across = std::max(1, int(std::ceil(r.width / 4.0 - 1e-9)));
  Mesh m;
  for (const Ring& ring : rings)
    for (int j = 0; j <= across; ++j) {
      const double a = r.width * (double(j) / across - 0.5);
      addVertex(m, at(ring, a, 0), ring.up, {float(a), float(ring.s)});
    }
  // Columns run left to right: right x tangent = up, the front side.
  addStrip(m, 0, std::uint32_t(rings.size()), std::uint32_t(across + 1));
  return m;
}

Mesh tessellateWall(const WallPrim& w, const SplineCurve& curve) {
  assert(w.width > 0 && w.height > 0);
  const std::vector<Ring> rings = sampleRings(curve, w.segmentM);
  // Profile corners in (across, height), walked so that each edge direction x tangent is the
  // outward normal: top-left -> top-right (top, +up), -> bottom-right (outer side, +right),
  // -> bottom-left (bottom, -up), -> top-left (inner side, -right).
  const double l = w.offset - 0.5 * w.width, r = w.offset + 0.5 * w.width, h = w.height;
  const double corners[5][2] = {{l, h}, {r, h}, {r, 0}, {l, 0}, {l, h}};
  Mesh m;
  double around = 0;
  for (int e = 0; e < 4; ++e) {
    const double a0 = corners[e][0], h0 = corners[e][1], a1 = corners[e + 1][0], h1 = corners[e + 1][1];
    const double len = std::abs(a1 - a0) + std::abs(h1 - h0);
    const auto base = std::uint32_t(m.positions.size());
    for (const Ring& ring : rings) {
      const cv::Vec3d n = e == 0 ? ring.up : e == 1 ? ring.right : e == 2 ? -ring.up : -ring.right;
      addVertex(m, at(ring, a0, h0), n, {float(ring.s), float(around)});
      addVertex(m, at(ring, a1, h1), n, {float(ring.s), float(around + len)});
    }
    addStrip(m, base, std::uint32_t(rings.size()), 2);
    around += len;
  }
  if (!curve.closed) {
    for (int end = 0; end < 2; ++end) {
      const Ring& ring = end ? rings.back() : rings.front();
      const cv::Vec3d n = end ? ring.tangent : -ring.tangent;
      const auto base = std::uint32_t(m.positions.size());
      for (int k = 0; k < 4; ++k)
        addVertex(m, at(ring, corners[k][0], corners[k][1]), n,
                  {float(corners[k][0] - w.offset), float(corners[k][1])});
      // TL, TR, BR, BL turn clockwise in (right, up), whose normal right x up is -tangent: that
      // order faces +tangent (the end cap), the reverse faces -tangent (the start cap).
      if (end) m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
      else m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
    }
  }
  return m;
}

}  // namespace s3d

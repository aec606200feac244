#include "render/shadow/shadow_map.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

namespace s3d {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A caster triangle in texel coordinates (x right, y down) with its light depths.
struct MapTri {
  double x[3], y[3], d[3];
  double area;  // E(v0, v1, v2), non-zero
  int x0, y0, x1, y1;  // texels whose centers may be covered, inclusive, clipped to the map
};

cv::Vec3d worldPoint(const cv::Matx44d& m, const cv::Vec3f& q) {
  return {m(0, 0) * q[0] + m(0, 1) * q[1] + m(0, 2) * q[2] + m(0, 3), m(1, 0) * q[0] + m(1, 1) * q[1] + m(1, 2) * q[2] + m(1, 3),
          m(2, 0) * q[0] + m(2, 1) * q[1] + m(2, 2) * q[2] + m(2, 3)};
}

double edge(double ax, double ay, double bx, double by, double px, double py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

std::vector<MapTri> setupCasters(const ShadowMap& map, std::span<const DrawItem> casters) {
  const int size = map.depth.cols;
  const LightBasis& b = map.basis;
  std::vector<MapTri> tris;
  std::vector<cv::Vec3d> light;  // per vertex: x, y (texels), d
  for (const DrawItem& item : casters) {
    assert(item.mesh);
    light.resize(item.mesh->positions.size());
    for (std::size_t i = 0; i < light.size(); ++i) {
      const cv::Vec3d p = worldPoint(item.modelToWorld, item.mesh->positions[i]);
      light[i] = {(p.dot(b.right) - map.u0) / map.texelM, (map.v0 - p.dot(b.up)) / map.texelM, -p.dot(b.toSun)};
    }
    const std::vector<std::uint32_t>& idx = item.mesh->indices;
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
      MapTri tri;
      for (int k = 0; k < 3; ++k) {
        const cv::Vec3d& v = light[idx[t + k]];
        tri.x[k] = v[0];
        tri.y[k] = v[1];
        tri.d[k] = v[2];
      }
      tri.area = edge(tri.x[0], tri.y[0], tri.x[1], tri.y[1], tri.x[2], tri.y[2]);
      if (!(std::abs(tri.area) > 1e-12)) continue;  // degenerate seen from the sun (or NaN)
      const double minX = std::min({tri.x[0], tri.x[1], tri.x[2]}), maxX = std::max({tri.x[0], tri.x[1], tri.x[2]});
      const double minY = std::min({tri.y[0], tri.y[1], tri.y[2]}), maxY = std::max({tri.y[0], tri.y[1], tri.y[2]});
      if (maxX < 0 || maxY < 0 || minX > size || minY > size) continue;
      // Centers i + 0.5 in [minX, maxX].
      tri.x0 = std::max(0, int(std::ceil(minX - 0.5)));
      tri.x1 = std::min(size - 1, int(std::floor(maxX - 0.5)));
      tri.y0 = std::max(0, int(std::ceil(minY - 0.5)));
      tri.y1 = std::min(size - 1, int(std::floor(maxY - 0.5)));
      if (tri.x0 > tri.x1 || tri.y0 > tri.y1) continue;
      tris.push_back(tri);
    }
  }
  return tris;
}

void drawBand(cv::Mat& depth, const std::vector<MapTri>& tris, int rowBegin, int rowEnd) {
  for (const MapTri& t : tris) {
    const int y0 = std::max(t.y0, rowBegin), y1 = std::min(t.y1, rowEnd - 1);
    if (y0 > y1) continue;
    const double inv = 1.0 / t.area;
    for (int y = y0; y <= y1; ++y) {
      float* row = depth.ptr<float>(y);
      const double py = y + 0.5;
      for (int x = t.x0; x <= t.x1; ++x) {
        const double px = x + 0.5;
        const double l0 = edge(t.x[1], t.y[1], t.x[2], t.y[2], px, py) * inv;
        const double l1 = edge(t.x[2], t.y[2], t.x[0], t.y[0], px, py) * inv;
        const double l2 = 1.0 - l0 - l1;
        if (l0 < 0 || l1 < 0 || l2 < 0) continue;
        const float d = float(l0 * t.d[0] + l1 * t.d[1] + l2 * t.d[2]);
        row[x] = std::min(row[x], d);
      }
    }
  }
}

}  // namespace

LightBasis lightBasis(const cv::Vec3d& toSun) {
  LightBasis b;
  b.toSun = cv::normalize(toSun);
  // Any axis far from toSun gives a well-conditioned cross product.
  const cv::Vec3d helper = std::abs(b.toSun[2]) < 0.9 ? cv::Vec3d(0, 0, 1) : cv::Vec3d(1, 0, 0);
  b.right = cv::normalize(helper.cross(b.toSun));
  b.up = b.toSun.cross(b.right);
  return b;
}

void fitShadowMap(ShadowMap& m, const LightBasis& basis, const cv::Vec3d& center, double radiusM, int size) {
  assert(size >= 1 && radiusM > 0);
  m.basis = basis;
  m.texelM = 2 * radiusM / size;
  m.u0 = std::floor((center.dot(basis.right) - radiusM) / m.texelM) * m.texelM;
  m.v0 = std::ceil((center.dot(basis.up) + radiusM) / m.texelM) * m.texelM;
  m.depth.create(size, size, CV_32F);
}

void renderShadowMap(ShadowMap& map, std::span<const DrawItem> casters) {
  assert(!map.depth.empty() && map.depth.type() == CV_32F);
  map.depth.setTo(kInf);
  const std::vector<MapTri> tris = setupCasters(map, casters);
  if (tris.empty()) return;
  constexpr int kBand = 16;
  const int bands = (map.depth.rows + kBand - 1) / kBand;
  tbb::parallel_for(0, bands, [&](int b) { drawBand(map.depth, tris, b * kBand, std::min(map.depth.rows, (b + 1) * kBand)); });
}

bool renderCasterShadowMap(ShadowMap& map, const LightBasis& basis, std::span<const DrawItem> casters, double marginM,
                           int size) {
  constexpr double kInfD = std::numeric_limits<double>::infinity();  // the empty bounds' start
  double lo[2] = {kInfD, kInfD}, hi[2] = {-kInfD, -kInfD};
  for (const DrawItem& d : casters)
    for (const cv::Vec3f& q : d.mesh->positions) {
      const cv::Vec3d p = worldPoint(d.modelToWorld, q);
      const double u = p.dot(basis.right), v = p.dot(basis.up);
      lo[0] = std::min(lo[0], u), hi[0] = std::max(hi[0], u);
      lo[1] = std::min(lo[1], v), hi[1] = std::max(hi[1], v);
    }
  if (!(lo[0] <= hi[0])) return false;
  const double cu = 0.5 * (lo[0] + hi[0]), cv_ = 0.5 * (lo[1] + hi[1]);
  const double radius = 0.5 * std::max(hi[0] - lo[0], hi[1] - lo[1]) + marginM;
  fitShadowMap(map, basis, cu * basis.right + cv_ * basis.up, radius, size);
  renderShadowMap(map, casters);
  return true;
}

float shadowBiasM(const ShadowBias& b, float cosTheta) {
  const double c = std::clamp(double(cosTheta), 0.0, 1.0);
  if (c <= 1e-6) return float(b.maxBiasM);
  const double tanTheta = std::sqrt(std::max(0.0, 1.0 - c * c)) / c;
  return float(std::min(b.maxBiasM, b.constantM + b.slopeM * tanTheta));
}

float shadowVisibility(const ShadowMap& map, const cv::Vec3f& p, const cv::Vec3f& n, const ShadowBias& bias) {
  const LightBasis& b = map.basis;
  const float cosTheta = float(n[0] * b.toSun[0] + n[1] * b.toSun[1] + n[2] * b.toSun[2]);
  const double off = bias.normalOffsetTexels * map.texelM;
  const cv::Vec3d q(p[0] + off * n[0], p[1] + off * n[1], p[2] + off * n[2]);
  // Texel coordinates relative to texel centers.
  const double fx = (q.dot(b.right) - map.u0) / map.texelM - 0.5, fy = (map.v0 - q.dot(b.up)) / map.texelM - 0.5;
  const int size = map.depth.cols;
  if (!(fx > -1 && fy > -1 && fx < size && fy < size)) return 1;  // also catches NaN
  const double dr = -q.dot(b.toSun) - shadowBiasM(bias, cosTheta);
  const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
  const double tx = fx - x0, ty = fy - y0;
  double lit = 0;
  int litTaps = 0;
  for (int k = 0; k < 4; ++k) {
    const int x = x0 + (k & 1), y = y0 + (k >> 1);
    const double w = ((k & 1) ? tx : 1 - tx) * ((k >> 1) ? ty : 1 - ty);
    const bool inside = x >= 0 && y >= 0 && x < size && y < size;
    if (!inside || dr <= map.depth.at<float>(y, x)) {
      lit += w;
      ++litTaps;
    }
  }
  // Exactly 0 or 1 when the taps agree (the mask's block test compares exactly).
  return litTaps == 4 ? 1.0f : litTaps == 0 ? 0.0f : float(std::clamp(lit, 0.0, 1.0));
}

}  // namespace s3d

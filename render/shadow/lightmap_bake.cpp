// Baking and sampling the lightmap (lightmap.h).
#include "render/shadow/lightmap.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <variant>

namespace s3d {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();  // the empty bounds' start
constexpr double kCasterMarginM = 1.0;  // around the casters in the bake map: PCF taps at their outline stay inside it
// The ground's sun visibility for the bounce: the center and kGroundRing points within kGroundRadiusM
// (lightmap.h: the lower hemisphere seen as a uniformly lit diffuse plane).
constexpr int kGroundRing = 8;
constexpr float kGroundRadiusM = 3.0f;
constexpr double kMinUvArea = 1e-12;  // twice the uv area, m^2: below it a triangle is degenerate in uv

cv::Vec3d apply(const cv::Matx44d& m, const cv::Vec3f& p) {
  return {m(0, 0) * p[0] + m(0, 1) * p[1] + m(0, 2) * p[2] + m(0, 3), m(1, 0) * p[0] + m(1, 1) * p[1] + m(1, 2) * p[2] + m(1, 3),
          m(2, 0) * p[0] + m(2, 1) * p[1] + m(2, 2) * p[2] + m(2, 3)};
}

cv::Vec3f applyNormal(const cv::Matx33d& invT, const cv::Vec3f& n) {
  const cv::Vec3d r = invT * cv::Vec3d(n[0], n[1], n[2]);
  const double len = cv::norm(r);
  return len > 0 ? cv::Vec3f(cv::Vec3d(r / len)) : cv::Vec3f(0, 0, 1);
}

// One static instance in world space.
struct WorldMesh {
  int objectId = 0;
  std::vector<cv::Vec3d> positions;
  std::vector<cv::Vec3f> normals;
  const Mesh* mesh = nullptr;
};

WorldMesh toWorld(const Mesh& mesh, const cv::Matx44d& m, int objectId) {
  WorldMesh w;
  w.objectId = objectId;
  w.mesh = &mesh;
  const cv::Matx33d linear(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2));
  const cv::Matx33d invT = linear.inv().t();
  for (const cv::Vec3f& p : mesh.positions) w.positions.push_back(apply(m, p));
  for (const cv::Vec3f& n : mesh.normals) w.normals.push_back(applyNormal(invT, n));
  return w;
}

struct ChartTri {
  const WorldMesh* mesh;
  std::size_t first;  // index of the triangle's first index
};

struct ChartBuild {
  LightmapChart chart;
  std::vector<ChartTri> tris;
  float uMin = float(kInf), vMin = float(kInf), uMax = -float(kInf), vMax = -float(kInf);
  std::vector<cv::Vec3f> position, normal;  // per texel, for the bake
};

double uvEdge(const cv::Vec2f& a, const cv::Vec2f& b, double px, double py) {
  return (double(b[0]) - a[0]) * (py - a[1]) - (double(b[1]) - a[1]) * (px - a[0]);
}

void rasterizeChart(ChartBuild& cb) {
  LightmapChart& c = cb.chart;
  const std::size_t n = std::size_t(c.width) * c.height;
  cb.position.assign(n, cv::Vec3f(0, 0, 0));
  cb.normal.assign(n, cv::Vec3f(0, 0, 1));
  c.covered.assign(n, 0);
  for (const ChartTri& t : cb.tris) {
    const Mesh& m = *t.mesh->mesh;
    const std::uint32_t i0 = m.indices[t.first], i1 = m.indices[t.first + 1], i2 = m.indices[t.first + 2];
    const cv::Vec2f a = m.uvs[i0], b = m.uvs[i1], d = m.uvs[i2];
    const double area = uvEdge(a, b, d[0], d[1]);
    if (!(std::abs(area) > kMinUvArea)) continue;
    const float lo0 = std::min({a[0], b[0], d[0]}), hi0 = std::max({a[0], b[0], d[0]});
    const float lo1 = std::min({a[1], b[1], d[1]}), hi1 = std::max({a[1], b[1], d[1]});
    const int x0 = std::max(0, int(std::ceil((lo0 - c.u0) / c.texelM - 0.5)));
    const int x1 = std::min(c.width - 1, int(std::floor((hi0 - c.u0) / c.texelM - 0.5)));
    const int y0 = std::max(0, int(std::ceil((lo1 - c.v0) / c.texelM - 0.5)));
    const int y1 = std::min(c.height - 1, int(std::floor((hi1 - c.v0) / c.texelM - 0.5)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double pu = c.u0 + (x + 0.5) * c.texelM, pv = c.v0 + (y + 0.5) * c.texelM;
        const double l0 = uvEdge(b, d, pu, pv) / area, l1 = uvEdge(d, a, pu, pv) / area, l2 = 1 - l0 - l1;
        if (l0 < 0 || l1 < 0 || l2 < 0) continue;
        const std::size_t k = std::size_t(y) * c.width + x;
        const cv::Vec3d p = l0 * t.mesh->positions[i0] + l1 * t.mesh->positions[i1] + l2 * t.mesh->positions[i2];
        const cv::Vec3f nn = float(l0) * t.mesh->normals[i0] + float(l1) * t.mesh->normals[i1] + float(l2) * t.mesh->normals[i2];
        cb.position[k] = cv::Vec3f(p);
        cb.normal[k] = cv::norm(nn) > 0 ? cv::normalize(nn) : cv::Vec3f(0, 0, 1);
        c.covered[k] = 1;
      }
  }
  // One texel of dilation, so that a lookup at a triangle's border finds bilinear partners.
  std::vector<std::uint8_t> was = c.covered;
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      const std::size_t k = std::size_t(y) * c.width + x;
      if (was[k]) continue;
      const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
      for (int j = 0; j < 4; ++j) {
        if (nx[j] < 0 || ny[j] < 0 || nx[j] >= c.width || ny[j] >= c.height) continue;
        const std::size_t q = std::size_t(ny[j]) * c.width + nx[j];
        if (!was[q]) continue;
        cb.position[k] = cb.position[q];
        cb.normal[k] = cb.normal[q];
        c.covered[k] = 1;
        break;
      }
    }
}

void fnv(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
}
template <class T>
void fnvValue(std::uint64_t& h, const T& v) { fnv(h, &v, sizeof v); }

// The static instances in world space, the casters among them (everything but planes and
// ribbons) and the ground's area-weighted albedo and lowest height.
struct StaticScene {
  std::vector<WorldMesh> world;
  std::vector<DrawItem> casters;
  double groundArea = 0;
  double groundZ = 0;  // metres; 0 without ground (then unused: no bounce)
  cv::Vec3d groundAlbedo{0, 0, 0};
};

StaticScene staticScene(const Scene& scene, const SceneMeshes& meshes) {
  StaticScene st;
  double groundZ = kInf;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const SceneInstance& inst = scene.instances[i];
    if (inst.dynamic || isTranslucent(scene, inst)) continue;
    const Mesh& mesh = meshes.meshes[meshes.instanceMesh[i]];
    const cv::Matx44d m = instanceToWorld(scene, meshes, i, 0.0);
    st.world.push_back(toWorld(mesh, m, int(i) + 1));
    if (!isGroundPrimitive(inst.primitive)) {
      DrawItem d;
      d.mesh = &mesh;
      d.modelToWorld = m;
      st.casters.push_back(d);
      continue;
    }
    const WorldMesh& w = st.world.back();
    double area = 0;
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      const cv::Vec3d a = w.positions[mesh.indices[t]], b = w.positions[mesh.indices[t + 1]], c = w.positions[mesh.indices[t + 2]];
      area += 0.5 * cv::norm((b - a).cross(c - a));
    }
    for (const cv::Vec3d& p : w.positions) groundZ = std::min(groundZ, p[2]);
    const ProceduralTexture& tex = scene.materials[inst.materialIndex].albedo;
    st.groundAlbedo += area * 0.5 * cv::Vec3d(tex.colorA + tex.colorB);
    st.groundArea += area;
  }
  if (st.groundArea > 0) st.groundAlbedo /= st.groundArea;
  if (groundZ != kInf) st.groundZ = groundZ;
  return st;
}

// The static casters' map, fitted to their light-space bounds with a margin of
// kCasterMarginM; `have` false (and no map) without casters.
struct CasterMap {
  ShadowMap map;
  bool have = false;
};

CasterMap casterMap(const std::vector<DrawItem>& casters, const LightBasis& basis, const LightmapSettings& s) {
  CasterMap out;
  out.have = renderCasterShadowMap(out.map, basis, casters, kCasterMarginM, s.bakeShadowResolution);
  return out;
}

// Charts: (object, axis) -> the triangles with a vertex normal on that axis, and their uv bounds.
std::map<std::pair<int, int>, ChartBuild> chartBuilds(const std::vector<WorldMesh>& world) {
  std::map<std::pair<int, int>, ChartBuild> builds;
  for (const WorldMesh& w : world) {
    const Mesh& m = *w.mesh;
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      bool axes[6] = {};
      for (int k = 0; k < 3; ++k) axes[normalAxis(w.normals[m.indices[t + k]])] = true;
      for (int a = 0; a < 6; ++a) {
        if (!axes[a]) continue;
        ChartBuild& cb = builds[{w.objectId, a}];
        cb.tris.push_back({&w, t});
        for (int k = 0; k < 3; ++k) {
          const cv::Vec2f uv = m.uvs[m.indices[t + k]];
          cb.uMin = std::min(cb.uMin, uv[0]), cb.uMax = std::max(cb.uMax, uv[0]);
          cb.vMin = std::min(cb.vMin, uv[1]), cb.vMax = std::max(cb.vMax, uv[1]);
        }
      }
    }
  }
  return builds;
}

// Each chart's texel size (larger past maxTexelsPerChart) and extent, with a border of one texel
// on every side; the charts in key order.
std::vector<ChartBuild*> sizeCharts(std::map<std::pair<int, int>, ChartBuild>& builds, const LightmapSettings& s) {
  std::vector<ChartBuild*> order;
  for (auto& [id, cb] : builds) {
    LightmapChart& c = cb.chart;
    c.objectId = id.first;
    c.axis = id.second;
    const double du = double(cb.uMax) - cb.uMin, dv = double(cb.vMax) - cb.vMin;
    double t = s.texelM;
    const double texels = (du / t + 2) * (dv / t + 2);
    if (texels > s.maxTexelsPerChart) t *= std::sqrt(texels / s.maxTexelsPerChart);
    c.texelM = float(t);
    c.u0 = float(cb.uMin - t);
    c.v0 = float(cb.vMin - t);
    c.width = std::max(1, int(std::ceil(du / t)) + 2);
    c.height = std::max(1, int(std::ceil(dv / t)) + 2);
    order.push_back(&cb);
  }
  return order;
}

// What every chart's texels are baked from.
struct ChartLight {
  const CasterMap& casters;
  const ShadowBias& bias;
  bool bounce = false;           // there is ground to bounce off
  float groundZ = 0;             // metres
  cv::Vec3f bounceScale{0, 0, 0};  // rho * E_sun * cos(sun)
};

ChartLight chartLight(const Scene& scene, const StaticScene& st, const CasterMap& casters, const LightBasis& basis,
                      const LightmapSettings& s) {
  const float cosSun = float(std::max(0.0, basis.toSun[2]));
  const cv::Vec3f sunE = scene.sun.color * scene.sun.intensity;
  return {casters, s.bias, st.groundArea > 0, float(st.groundZ), cv::Vec3f(cv::Vec3d(st.groundAlbedo)).mul(sunE) * cosSun};
}

// The sun's visibility of the ground around and below p: the center and kGroundRing points on a
// circle of kGroundRadiusM, at the ground's height.
float groundVisibility(const ChartLight& l, const cv::Vec3f& p) {
  const cv::Vec3f up(0, 0, 1);
  float v = 0;
  for (int j = 0; j <= kGroundRing; ++j) {
    const float ang = float(j) * float(2 * CV_PI / kGroundRing), r = j == kGroundRing ? 0.0f : kGroundRadiusM;
    const cv::Vec3f g(p[0] + r * std::cos(ang), p[1] + r * std::sin(ang), l.groundZ);
    v += l.casters.have ? shadowVisibility(l.casters.map, g, up, l.bias) : 1.0f;
  }
  return v / float(kGroundRing + 1);
}

// Rasterizes one chart and bakes its covered texels (lightmap.h: sunVisibility, bounce).
void bakeChart(ChartBuild& cb, const ChartLight& l) {
  rasterizeChart(cb);
  LightmapChart& c = cb.chart;
  const std::size_t n = c.covered.size();
  c.sunVisibility.assign(n, 1.0f);
  c.bounce.assign(n, cv::Vec3f(0, 0, 0));
  for (std::size_t k = 0; k < n; ++k) {
    if (!c.covered[k]) continue;
    const cv::Vec3f& p = cb.position[k];
    const cv::Vec3f& nrm = cb.normal[k];
    if (l.casters.have) c.sunVisibility[k] = shadowVisibility(l.casters.map, p, nrm, l.bias);
    if (!l.bounce || nrm[2] >= 1) continue;  // facing straight up: no view of the ground
    c.bounce[k] = l.bounceScale * groundVisibility(l, p) * (0.5f * (1.0f - nrm[2]));
  }
}

}  // namespace

int normalAxis(const cv::Vec3f& n) {
  const float ax = std::abs(n[0]), ay = std::abs(n[1]), az = std::abs(n[2]);
  if (ax >= ay && ax >= az) return n[0] >= 0 ? 0 : 1;
  if (ay >= az) return n[1] >= 0 ? 2 : 3;
  return n[2] >= 0 ? 4 : 5;
}

std::uint64_t lightmapKey(const Scene& scene, const SceneMeshes& meshes, const LightmapSettings& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const char version[] = "s3d-lightmap-1";
  fnv(h, version, sizeof version);
  fnvValue(h, s.texelM);
  fnvValue(h, s.maxTexelsPerChart);
  fnvValue(h, s.bakeShadowResolution);
  fnvValue(h, s.bias);
  fnvValue(h, scene.sun.direction);
  fnvValue(h, scene.sun.color);
  fnvValue(h, scene.sun.intensity);
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const SceneInstance& inst = scene.instances[i];
    if (inst.dynamic || isTranslucent(scene, inst)) continue;
    fnvValue(h, i);
    const ProceduralTexture& t = scene.materials[inst.materialIndex].albedo;
    fnvValue(h, t.colorA);
    fnvValue(h, t.colorB);
    const cv::Matx44d m = instanceToWorld(scene, meshes, i, 0.0);
    fnvValue(h, m);
    const Mesh& mesh = meshes.meshes[meshes.instanceMesh[i]];
    fnv(h, mesh.positions.data(), mesh.positions.size() * sizeof(cv::Vec3f));
    fnv(h, mesh.normals.data(), mesh.normals.size() * sizeof(cv::Vec3f));
    fnv(h, mesh.uvs.data(), mesh.uvs.size() * sizeof(cv::Vec2f));
    fnv(h, mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
  }
  return h;
}

Lightmap bakeLightmap(const Scene& scene, const SceneMeshes& meshes, const LightmapSettings& s) {
  Lightmap lm;
  lm.key = lightmapKey(scene, meshes, s);
  const LightBasis basis = lightBasis(scene.sun.direction);
  const StaticScene st = staticScene(scene, meshes);
  const CasterMap casters = casterMap(st.casters, basis, s);
  std::map<std::pair<int, int>, ChartBuild> builds = chartBuilds(st.world);
  const std::vector<ChartBuild*> order = sizeCharts(builds, s);

  const ChartLight light = chartLight(scene, st, casters, basis, s);
  tbb::parallel_for(std::size_t(0), order.size(), [&](std::size_t i) { bakeChart(*order[i], light); });

  int maxId = 0;
  for (ChartBuild* cb : order) maxId = std::max(maxId, cb->chart.objectId);
  lm.chartOf.assign(std::size_t(maxId + 1) * 6, -1);
  for (ChartBuild* cb : order) {
    lm.chartOf[std::size_t(cb->chart.objectId) * 6 + std::size_t(cb->chart.axis)] = int(lm.charts.size());
    lm.charts.push_back(std::move(cb->chart));
  }
  return lm;
}

LightmapSample sampleLightmap(const Lightmap& lm, int objectId, const cv::Vec3f& n, const cv::Vec2f& uv) {
  LightmapSample out;
  const std::size_t slot = std::size_t(objectId) * 6 + std::size_t(normalAxis(n));
  if (objectId < 0 || slot >= lm.chartOf.size() || lm.chartOf[slot] < 0) return out;
  const LightmapChart& c = lm.charts[std::size_t(lm.chartOf[slot])];
  const double fx = (uv[0] - c.u0) / c.texelM - 0.5, fy = (uv[1] - c.v0) / c.texelM - 0.5;
  if (!(fx > -1 && fy > -1 && fx < c.width && fy < c.height)) return out;
  const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
  const float tx = float(fx - x0), ty = float(fy - y0);
  float wsum = 0, vis = 0;
  cv::Vec3f bounce(0, 0, 0);
  for (int k = 0; k < 4; ++k) {
    const int x = x0 + (k & 1), y = y0 + (k >> 1);
    if (x < 0 || y < 0 || x >= c.width || y >= c.height) continue;
    const std::size_t i = std::size_t(y) * c.width + x;
    if (!c.covered[i]) continue;
    const float w = ((k & 1) ? tx : 1 - tx) * ((k >> 1) ? ty : 1 - ty);
    wsum += w;
    vis += w * c.sunVisibility[i];
    bounce += w * c.bounce[i];
  }
  if (!(wsum > 1e-6f)) return out;
  out.found = true;
  out.sunVisibility = std::clamp(vis / wsum, 0.0f, 1.0f);
  out.bounce = bounce / wsum;
  return out;
}

}  // namespace s3d

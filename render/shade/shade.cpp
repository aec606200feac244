#include "render/shade/shade.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include "render/probe/probe_lighting.h"
#include "render/raster/tile_grid.h"
#include "render/scene/texture.h"

namespace s3d {
namespace {

// The camera's world axes and image mapping, for rays through pixel centers.
struct RayFrame {
  cv::Vec3d right, up, forward;
  double f, cx, cy, shiftPx;
};

RayFrame rayFrame(const Camera& cam) {
  const cv::Matx44d v = worldToView(cam);
  RayFrame r;
  r.right = {v(0, 0), v(0, 1), v(0, 2)};
  r.up = {v(1, 0), v(1, 1), v(1, 2)};
  r.forward = {v(2, 0), v(2, 1), v(2, 2)};
  r.f = focalPx(cam);
  r.cx = 0.5 * fullWidth(cam);
  r.cy = 0.5 * cam.height;
  r.shiftPx = std::isinf(cam.convergence) ? 0.0 : r.f * cam.eyeK * cam.interaxial / cam.convergence;
  return r;
}

cv::Vec3f rayDirection(const RayFrame& r, int px, int py) {
  // Inverse of x = cx + f*x/z + shift, y = cy - f*y/z at z = 1.
  const double x = (px + 0.5 - r.cx - r.shiftPx) / r.f, y = -(py + 0.5 - r.cy) / r.f;
  const cv::Vec3d d = r.forward + x * r.right + y * r.up;
  return cv::Vec3f(cv::normalize(d));
}

// x^n for a non-negative integer n by squaring: the Blinn-Phong exponents of a scene are
// integers in practice, and this is a handful of multiplies against powf's ~50 instructions.
inline float powInt(float x, unsigned n) {
  float r = 1;
  for (; n; n >>= 1, x *= x)
    if (n & 1u) r *= x;
  return r;
}

// The pixel loop's 3-vectors: plain floats, layout-compatible with cv::Vec3f rows (cv::Vec's
// generic Matx arithmetic cost about 100 instructions a pixel here).
struct V3 {
  float x, y, z;
};
static_assert(sizeof(V3) == sizeof(cv::Vec3f));
inline V3 v3(const cv::Vec3f& v) { return {v[0], v[1], v[2]}; }
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(float s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline float dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Per-material constants of the pixel loop, computed once per frame.
struct MaterialConsts {
  const Material* m;
  V3 colorA, colorB, emissive;
  bool specular, reflective, textured;
  unsigned powN;  // shininess as an integer exponent, 0 if it is not one (then std::pow)
};

std::vector<MaterialConsts> materialConsts(const Scene& scene) {
  std::vector<MaterialConsts> out;
  out.reserve(scene.materials.size());
  for (const Material& m : scene.materials) {
    const bool integral = m.shininess >= 1 && m.shininess <= 4096 && m.shininess == std::floor(m.shininess);
    out.push_back({&m, v3(m.albedo.colorA), v3(m.albedo.colorB), v3(m.emissive), m.specular > 0, m.reflective > 0, m.albedo.kind != TextureKind::Solid,
                   integral ? unsigned(m.shininess) : 0u});
  }
  return out;
}

}  // namespace

cv::Vec3f pixelRayDirection(const Camera& cam, int px, int py) { return rayDirection(rayFrame(cam), px, py); }

void shadeFrame(cv::Mat& radiance, const GBuffer& g, const Camera& cam, const Scene& scene, const ShadeLighting& lighting) {
  const ProbeLighting* probes = lighting.probes;
  radiance.create(g.depth.size(), CV_32FC3);
  const RayFrame rays = rayFrame(cam);
  const std::vector<MaterialConsts> materials = materialConsts(scene);
  const V3 eye = v3(cv::Vec3f(eyePosition(cam)));
  const V3 toSun = v3(cv::Vec3f(cv::normalize(scene.sun.direction)));
  const V3 sunE = v3(scene.sun.color * scene.sun.intensity);  // irradiance facing the sun
  const float invF = float(1.0 / rays.f);
  const float invPi = float(1.0 / CV_PI);
  // The sky's radiance along a unit direction d is skyBase + skySlope * clamp(d.z, 0, 1)
  // (skyRadiance, sky.h); its irradiance on a normal n is skyIrradiance, inlined below with
  // the same terms: pi * I * (up * (horizon + (zenith - horizon) * max(n.z, 0)) + (1 - up) * horizon / 4).
  const SkyLight& sky = scene.sky;
  const V3 skyBase = v3(sky.horizon * sky.intensity), skySlope = v3((sky.zenith - sky.horizon) * sky.intensity);
  const float piI = float(CV_PI) * sky.intensity;
  const V3 horizon = v3(sky.horizon), skyDelta = v3(sky.zenith - sky.horizon), ground = v3(0.25f * sky.horizon);
  // Sky rays in float: d = forward + x * right + y * up; the sky needs only d.z / |d|.
  const V3 rayRight = v3(cv::Vec3f(rays.right)), rayUp = v3(cv::Vec3f(rays.up)), rayForward = v3(cv::Vec3f(rays.forward));
  const float rayX0 = float((0.5 - rays.cx - rays.shiftPx) / rays.f), rayY0 = float(-(0.5 - rays.cy) / rays.f);
  const TileGrid grid = makeTileGrid(g.depth.size(), 64, 32);
  parallelForTiles(grid, [&](int, const cv::Rect& tile) {
    for (int y = tile.y; y < tile.y + tile.height; ++y) {
      const float* depth = g.depth.ptr<float>(y);
      const V3* normal = g.normal.ptr<V3>(y);
      const V3* position = g.position.ptr<V3>(y);
      const cv::Vec2f* uv = g.uv.ptr<cv::Vec2f>(y);
      const int* object = g.objectId.ptr<int>(y);
      const int* material = g.materialId.ptr<int>(y);
      V3* out = radiance.ptr<V3>(y);
      const V3* probeIrr = probes ? probes->irradiance.ptr<V3>(y) : nullptr;
      const float* probeSun = probes ? probes->sunWeight.ptr<float>(y) : nullptr;
      const V3* probeRefl = probes ? probes->reflection.ptr<V3>(y) : nullptr;
      const float* sunVis = lighting.sunVisibility ? lighting.sunVisibility->ptr<float>(y) : nullptr;
      const V3* extraE = lighting.irradiance ? lighting.irradiance->ptr<V3>(y) : nullptr;
      // Per row, not per tile: a pixel's value must not depend on where its tile starts.
      const V3 rowRay = rayForward + (rayY0 - float(y) * invF) * rayUp;
      for (int x = tile.x; x < tile.x + tile.width; ++x) {
        if (object[x] == 0) {
          const V3 d = rowRay + (rayX0 + float(x) * invF) * rayRight;
          const float t = std::clamp(d.z / std::sqrt(dot(d, d)), 0.0f, 1.0f);
          out[x] = skyBase + t * skySlope;
          continue;
        }
        assert(size_t(material[x]) < materials.size());
        const MaterialConsts& mc = materials[size_t(material[x])];
        const Material& m = *mc.m;
        const V3 n = normal[x];
        const V3 e = eye - position[x];
        const float eyeDist = std::sqrt(dot(e, e));
        V3 albedo = mc.colorA;
        if (mc.textured) {
          // The pixel's footprint on the surface: z/f wide facing the camera, stretched at
          // grazing angles (capped at cos 0.2 so a surface seen edge-on is not blurred to its average).
          // cos = |n.e| / |e|, so z / (f cos) = z |e| / (f |n.e|): one division.
          const float footprint = depth[x] * invF * eyeDist / std::max(std::abs(dot(n, e)), 0.2f * eyeDist);
          const float t = textureMix(m.albedo, uv[x], footprint);
          albedo = (1 - t) * mc.colorA + t * mc.colorB;  // albedoAt
        }
        const float nDotL = std::max(dot(n, toSun), 0.0f) * (sunVis ? sunVis[x] : 1.0f);  // shadowed sun
        const float up = std::clamp(0.5f + 0.5f * n.z, 0.0f, 1.0f);
        const V3 skyE = piI * (up * (horizon + std::max(n.z, 0.0f) * skyDelta) + (1.0f - up) * ground);
        const V3 irr = probeIrr ? (probeSun[x] * nDotL) * sunE + probeIrr[x]
                       : extraE ? nDotL * sunE + skyE + extraE[x]
                                : nDotL * sunE + skyE;
        V3 c{albedo.x * irr.x * invPi, albedo.y * irr.y * invPi, albedo.z * irr.z * invPi};
        if (mc.specular || mc.reflective) {
          const V3 toEye = (1.0f / eyeDist) * e;
          if (mc.specular && nDotL > 0) {
            const V3 hv = toSun + toEye;
            // (toEye = -toSun would make hv zero: no highlight rather than 0 / 0.)
            const float nDotH = std::max(dot(n, hv), 0.0f) / std::max(std::sqrt(dot(hv, hv)), 1e-20f);
            const float s = mc.powN ? powInt(nDotH, mc.powN) : std::pow(nDotH, m.shininess);
            c = c + (m.specular * s * nDotL) * sunE;
          }
          if (mc.reflective) {
            const float rz = 2.0f * dot(n, toEye) * n.z - toEye.z;  // the mirror ray's z: all the sky needs
            const V3 env = probeRefl ? probeRefl[x] : skyBase + std::clamp(rz, 0.0f, 1.0f) * skySlope;
            c = (1.0f - m.reflective) * c + m.reflective * env;
          }
        }
        out[x] = c + mc.emissive;
      }
    }
  });
}

}  // namespace s3d

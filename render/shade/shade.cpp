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
// integers in practice, and a few multiplies cost far less than powf.
inline float powInt(float x, unsigned n) {
  float r = 1;
  for (; n; n >>= 1, x *= x)
    if (n & 1u) r *= x;
  return r;
}

// The pixel loop's 3-vectors: plain floats, layout-compatible with cv::Vec3f rows (cv::Vec's
// generic Matx arithmetic does not compile to straight-line float code).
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

// What the pixel loop reads, computed once per frame.
struct ShadeConsts {
  std::vector<MaterialConsts> materials;
  V3 eye, toSun, sunE;  // sunE: irradiance facing the sun
  float invF, invPi;
  // The sky's radiance along a unit direction d is skyBase + skySlope * clamp(d.z, 0, 1)
  // (skyRadiance, sky.h); its irradiance on a normal n is skyIrradiance, inlined in shadeSurface
  // with the same terms: pi * I * (up * (horizon + (zenith - horizon) * max(n.z, 0)) + (1 - up) * horizon / 4).
  V3 skyBase, skySlope;
  float piI;
  V3 horizon, skyDelta, ground;
  // Sky rays in float: d = forward + x * right + y * up; the sky needs only d.z / |d|.
  V3 rayRight, rayUp, rayForward;
  float rayX0, rayY0;
};

ShadeConsts shadeConsts(const Camera& cam, const Scene& scene) {
  const RayFrame rays = rayFrame(cam);
  const SkyLight& sky = scene.sky;
  ShadeConsts k;
  k.materials = materialConsts(scene);
  k.eye = v3(cv::Vec3f(eyePosition(cam)));
  k.toSun = v3(cv::Vec3f(cv::normalize(scene.sun.direction)));
  k.sunE = v3(scene.sun.color * scene.sun.intensity);
  k.invF = float(1.0 / rays.f);
  k.invPi = float(1.0 / CV_PI);
  k.skyBase = v3(sky.horizon * sky.intensity);
  k.skySlope = v3((sky.zenith - sky.horizon) * sky.intensity);
  k.piI = float(CV_PI) * sky.intensity;
  k.horizon = v3(sky.horizon);
  k.skyDelta = v3(sky.zenith - sky.horizon);
  k.ground = v3(0.25f * sky.horizon);
  k.rayRight = v3(cv::Vec3f(rays.right));
  k.rayUp = v3(cv::Vec3f(rays.up));
  k.rayForward = v3(cv::Vec3f(rays.forward));
  k.rayX0 = float((0.5 - rays.cx - rays.shiftPx) / rays.f);
  k.rayY0 = float(-(0.5 - rays.cy) / rays.f);
  return k;
}

// One row of the G-buffer, the lighting planes (null where absent) and the output.
struct ShadeRow {
  const float* depth;
  const V3 *normal, *position;
  const cv::Vec2f* uv;
  const int *object, *material;
  V3* out;
  const V3* probeIrr;
  const V3* probeRefl;
  const float* sunVis;
  const V3* extraE;
};

ShadeRow shadeRow(cv::Mat& radiance, const GBuffer& g, const ShadeLighting& lighting, int y) {
  const ProbeLighting* probes = lighting.probes;
  return {g.depth.ptr<float>(y),
          g.normal.ptr<V3>(y),
          g.position.ptr<V3>(y),
          g.uv.ptr<cv::Vec2f>(y),
          g.objectId.ptr<int>(y),
          g.materialId.ptr<int>(y),
          radiance.ptr<V3>(y),
          probes ? probes->irradiance.ptr<V3>(y) : nullptr,
          probes ? probes->reflection.ptr<V3>(y) : nullptr,
          lighting.sunVisibility ? lighting.sunVisibility->ptr<float>(y) : nullptr,
          lighting.irradiance ? lighting.irradiance->ptr<V3>(y) : nullptr};
}

// The radiance leaving surface pixel x of a row towards the eye: albedo (textured by the
// pixel's footprint) times sun, sky or probe irradiance, Blinn-Phong highlight, mirror term,
// emission. Inlined into the pixel loop, which keeps the row's pointers in registers.
[[gnu::always_inline]] inline V3 shadeSurface(const ShadeConsts& k, const ShadeRow& row, int x) {
  assert(size_t(row.material[x]) < k.materials.size());
  const MaterialConsts& mc = k.materials[size_t(row.material[x])];
  const Material& m = *mc.m;
  const V3 n = row.normal[x];
  const V3 e = k.eye - row.position[x];
  const float eyeDist = std::sqrt(dot(e, e));
  V3 albedo = mc.colorA;
  if (mc.textured) {
    // The pixel's footprint on the surface: z/f wide facing the camera, stretched at
    // grazing angles (capped at cos 0.2 so a surface seen edge-on is not blurred to its average).
    // cos = |n.e| / |e|, so z / (f cos) = z |e| / (f |n.e|): one division.
    const float footprint = row.depth[x] * k.invF * eyeDist / std::max(std::abs(dot(n, e)), 0.2f * eyeDist);
    const float t = textureMix(m.albedo, row.uv[x], footprint);
    albedo = (1 - t) * mc.colorA + t * mc.colorB;  // albedoAt
  }
  const float nDotL = std::max(dot(n, k.toSun), 0.0f) * (row.sunVis ? row.sunVis[x] : 1.0f);  // shadowed sun
  const float up = std::clamp(0.5f + 0.5f * n.z, 0.0f, 1.0f);
  const V3 skyE = k.piI * (up * (k.horizon + std::max(n.z, 0.0f) * k.skyDelta) + (1.0f - up) * k.ground);
  const V3 irr = row.probeIrr ? nDotL * k.sunE + row.probeIrr[x]
                 : row.extraE ? nDotL * k.sunE + skyE + row.extraE[x]
                              : nDotL * k.sunE + skyE;
  V3 c{albedo.x * irr.x * k.invPi, albedo.y * irr.y * k.invPi, albedo.z * irr.z * k.invPi};
  if (mc.specular || mc.reflective) {
    const V3 toEye = (1.0f / eyeDist) * e;
    if (mc.specular && nDotL > 0) {
      const V3 hv = k.toSun + toEye;
      // (toEye = -toSun would make hv zero: no highlight rather than 0 / 0.)
      const float nDotH = std::max(dot(n, hv), 0.0f) / std::max(std::sqrt(dot(hv, hv)), 1e-20f);
      const float s = mc.powN ? powInt(nDotH, mc.powN) : std::pow(nDotH, m.shininess);
      c = c + (m.specular * s * nDotL) * k.sunE;
    }
    if (mc.reflective) {
      const float rz = 2.0f * dot(n, toEye) * n.z - toEye.z;  // the mirror ray's z: all the sky needs
      const V3 env = row.probeRefl ? row.probeRefl[x] : k.skyBase + std::clamp(rz, 0.0f, 1.0f) * k.skySlope;
      c = (1.0f - m.reflective) * c + m.reflective * env;
    }
  }
  return c + mc.emissive;
}

}  // namespace

cv::Vec3f pixelRayDirection(const Camera& cam, int px, int py) { return rayDirection(rayFrame(cam), px, py); }

void shadeFrame(cv::Mat& radiance, const GBuffer& g, const Camera& cam, const Scene& scene, const ShadeLighting& lighting) {
  radiance.create(g.depth.size(), CV_32FC3);
  const ShadeConsts k = shadeConsts(cam, scene);
  const TileGrid grid = makeTileGrid(g.depth.size(), 64, 32);
  parallelForTiles(grid, [&](int, const cv::Rect& tile) {
    for (int y = tile.y; y < tile.y + tile.height; ++y) {
      const ShadeRow row = shadeRow(radiance, g, lighting, y);
      // Per row, not per tile: a pixel's value must not depend on where its tile starts.
      const V3 rowRay = k.rayForward + (k.rayY0 - float(y) * k.invF) * k.rayUp;
      for (int x = tile.x; x < tile.x + tile.width; ++x) {
        if (row.object[x] == 0) {
          const V3 d = rowRay + (k.rayX0 + float(x) * k.invF) * k.rayRight;
          const float t = std::clamp(d.z / std::sqrt(dot(d, d)), 0.0f, 1.0f);
          row.out[x] = k.skyBase + t * k.skySlope;
          continue;
        }
        row.out[x] = shadeSurface(k, row, x);
      }
    }
  });
}

}  // namespace s3d

// With probes on, a dynamic object's diffuse sun is shadowed like its highlight: by the proxy
// map of the static casters and by the cascades of the dynamic ones. The probes here are the
// global probe only (the sky and an unshadowed sun), so whatever darkens a receiver comes from
// the shadow maps, not from the probes.
#include <gtest/gtest.h>

#include "render/probe/probe_bake.h"
#include "render/probe/probe_lighting.h"
#include "small_clip.h"

namespace s3d {
namespace {

// A static roof over a dynamic box (id 3), a dynamic box in the open (id 4) and a dynamic slab
// floating over a third dynamic box (ids 5 over 6). All boxes are 1 m cubes with their tops
// at z = 1; "m" is a grey Lambert material (no highlight).
const char* kInstances = R"(
  {"name": "ground", "primitive": {"type": "plane", "size": [40, 40]}, "material": "m"},
  {"name": "roof", "primitive": {"type": "box", "size": [6, 6, 0.3]}, "material": "m", "transform": {"translate": [-1, 0.5, 4]}},
  {"name": "under_roof", "primitive": {"type": "box", "size": [1, 1, 1]}, "material": "m", "dynamic": true,
   "transform": {"translate": [-1.6, 0.9, 0.5]}},
  {"name": "in_the_open", "primitive": {"type": "box", "size": [1, 1, 1]}, "material": "m", "dynamic": true,
   "transform": {"translate": [4, -3, 0.5]}},
  {"name": "slab", "primitive": {"type": "box", "size": [3, 3, 0.2]}, "material": "m", "dynamic": true,
   "transform": {"translate": [4.6, 3.4, 3]}},
  {"name": "under_slab", "primitive": {"type": "box", "size": [1, 1, 1]}, "material": "m", "dynamic": true,
   "transform": {"translate": [4, 3.8, 0.5]}})";

constexpr int kUnderRoof = 3, kInTheOpen = 4, kUnderSlab = 6;

struct Render {
  Scene scene;
  SceneMeshes meshes;
  ProbeField field;
  RenderedFrame frame;
};

Render render() {
  Render r;
  r.scene = testing::smallClip(kInstances, R"("probes": {"faceSize": 8})");
  r.meshes = buildMeshes(r.scene);
  r.field = bakeProbeField(r.scene, r.meshes);
  FrameSettings s;
  s.width = 192;
  s.height = 108;
  s.shadows = s.staticShadows = true;
  s.probes = &r.field;
  s.probeLookup = ProbeLookup::Pixel;
  const SceneLighting lighting = prepareSceneLighting(r.scene, r.meshes, s, {});
  AdaptationState a;
  renderFrame(r.frame, r.scene, r.meshes, 0, s, a, &lighting);  // frame 0: no pre-exposure
  return r;
}

// The top faces (normal up) of object `id`: mean green radiance, mean sun visibility, and the
// largest relative difference from the Lambert radiance albedo * (E_probes + v * E_sun * cos) / pi
// with E_probes the probes' irradiance at the pixel and v its sun visibility.
struct Top {
  int pixels = 0;
  double radiance = 0, visibility = 0, worstRelError = 0;
};

Top topOf(const Render& r, int id) {
  const GBuffer& g = r.frame.center.gbuffer;
  const cv::Mat& vis = r.frame.center.shadowing.sunVisibility;
  const cv::Vec3f toSun(cv::normalize(r.scene.sun.direction));
  const float sunE = r.scene.sun.intensity * r.scene.sun.color[1], albedo = r.scene.materials[0].albedo.colorA[1];
  Top t;
  for (int y = 0; y < g.depth.rows; ++y)
    for (int x = 0; x < g.depth.cols; ++x) {
      const cv::Vec3f n = g.normal.at<cv::Vec3f>(y, x);
      if (g.objectId.at<int>(y, x) != id || n[2] < 0.999f) continue;
      const float v = vis.at<float>(y, x);
      const Sh9 sh = lookupProbeField(r.field, cv::Vec3d(g.position.at<cv::Vec3f>(y, x)), ProbeSet::Indirect);
      const float expected = albedo * (shEvaluate(sh, n)[1] + v * sunE * n.dot(toSun)) / float(CV_PI);
      const float got = r.frame.center.buffer.at<cv::Vec3f>(y, x)[1];
      ++t.pixels;
      t.radiance += got;
      t.visibility += v;
      t.worstRelError = std::max(t.worstRelError, double(std::abs(got - expected) / expected));
    }
  if (t.pixels) t.radiance /= t.pixels, t.visibility /= t.pixels;
  return t;
}

// Unshadowed, an up-facing top gets E_sky + E_sun cos; in full shadow E_sky alone. The global
// probe's sky (green: horizon 0.8, zenith 0.4, radiance h + (z - h) cos from the zenith) gives
// E_sky = pi h + 2 pi / 3 (z - h) = 1.68, the sun 3 * 0.94 = 2.82: a share of 1.68 / 4.50 = 0.37
// (0.38 measured: the SH's lower lobes). Before the diffuse sun of dynamic receivers followed
// their shadows, both tops were equally bright (share 1).
constexpr double kShadowedShareMax = 0.45;

TEST(ProbeSunShadow, DynamicObjectUnderAStaticCasterIsDarkerInDiffuse) {
  const Render r = render();
  ASSERT_TRUE(r.frame.passes.runs(Pass::ProxyShadowMap));
  const Top shadowed = topOf(r, kUnderRoof), lit = topOf(r, kInTheOpen);
  ASSERT_GT(shadowed.pixels, 20);
  ASSERT_GT(lit.pixels, 20);
  EXPECT_EQ(shadowed.visibility, 0);  // the proxy map shadows the whole top
  EXPECT_GT(lit.visibility, 0.95);  // (PCF at the top's own outline)
  EXPECT_LT(shadowed.radiance, kShadowedShareMax * lit.radiance);
  EXPECT_LT(shadowed.worstRelError, 2e-3);  // the 16F store: 2^-11 relative, plus float sums
  EXPECT_LT(lit.worstRelError, 2e-3);
}

TEST(ProbeSunShadow, DynamicObjectUnderADynamicCasterIsDarkerInDiffuse) {
  const Render r = render();
  ASSERT_TRUE(r.frame.passes.runs(Pass::ShadowMask));
  const Top shadowed = topOf(r, kUnderSlab), lit = topOf(r, kInTheOpen);
  ASSERT_GT(shadowed.pixels, 20);
  EXPECT_LT(shadowed.visibility, 0.05);  // the mask: blurred only at its edges
  EXPECT_LT(shadowed.radiance, kShadowedShareMax * lit.radiance);
  EXPECT_LT(shadowed.worstRelError, 2e-3);
}

}  // namespace
}  // namespace s3d

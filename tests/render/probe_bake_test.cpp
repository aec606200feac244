// Probe capture, baking, the disk cache and the frame's probe lighting, on a small scene: a
// ground plane, a closed block with two probes inside it, and a car driving around it.
#include "render/frame/render_frame.h"
#include "render/probe/capture.h"
#include "render/probe/probe_cache.h"
#include "render/probe/probe_lighting.h"
#include "render/probe/sh_window.h"
#include "render/probe/volume_grid.h"
#include "render/scene/clip_parser.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "tests/temp_path.h"

namespace s3d {
namespace {

using nlohmann::json;

json blockClip() {
  return json::parse(R"({
    "frames": {"first": 0, "last": 3, "fps": 24},
    "render": {"width": 96, "height": 54},
    "camera": {"fov": 60, "near": 0.1, "far": 500, "path": {"type": "fixed", "position": [0, -12, 4], "lookAt": [0, 0, 1]}},
    "sun": {"direction": [0.3, -0.5, 0.8], "color": [1, 0.9, 0.8], "intensity": 3},
    "sky": {"zenith": [0.2, 0.4, 0.8], "horizon": [0.7, 0.8, 0.9], "intensity": 1},
    "materials": [{"name": "grey", "albedo": [0.5, 0.5, 0.5]},
                  {"name": "paint", "albedo": [0.8, 0.1, 0.1], "reflective": 0.5, "specular": 0.3}],
    "splines": [{"name": "loop", "closed": true, "points": [[-6, -6, 0], [6, -6, 0], [6, 6, 0], [-6, 6, 0]]}],
    "instances": [
      {"name": "ground", "primitive": {"type": "plane", "size": [40, 40]}, "material": "grey"},
      {"name": "block", "primitive": {"type": "box", "size": [2, 2, 2]}, "material": "grey", "transform": {"translate": [0, 0, 1]}},
      {"name": "car", "primitive": {"type": "car"}, "material": "paint", "animation": {"follow": "loop", "speed": 10, "start": 4}}
    ],
    "probes": {"faceSize": 8, "timeAveraging": 0.5,
               "volumes": [{"name": "v", "center": [0, 0, 1.5], "size": [4, 4, 3.3], "probes": [3, 3, 3], "fade": 0.5},
                           {"name": "road", "center": [0, -6, 1], "size": [10, 4, 2], "probes": [4, 2, 2], "fade": 1,
                            "environment": "v"}]}
  })");
}

struct Baked {
  Scene scene;
  SceneMeshes meshes;
  ProbeField field;
  BakeStats stats;
};

const Baked& baked() {
  static const Baked b = [] {
    Baked out;
    out.scene = parseClip(blockClip().dump(), "block.json");
    out.meshes = buildMeshes(out.scene);
    out.field = bakeProbeField(out.scene, out.meshes, &out.stats);
    return out;
  }();
  return b;
}

std::filesystem::path freshDir(const std::string& name) {
  const std::filesystem::path d = test::tempPath("s3d_probe_" + name);
  std::filesystem::remove_all(d);
  return d;
}

bool sameBits(const Sh9& a, const Sh9& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool sameField(const ProbeField& a, const ProbeField& b) {
  if (!sameBits(a.global[0], b.global[0]) || !sameBits(a.global[1], b.global[1]) || a.baked.size() != b.baked.size())
    return false;
  for (std::size_t v = 0; v < a.baked.size(); ++v) {
    for (int s = 0; s < 2; ++s)
      for (std::size_t i = 0; i < a.baked[v].sh[s].size(); ++i)
        if (!sameBits(a.baked[v].sh[s][i], b.baked[v].sh[s][i])) return false;
    if (a.baked[v].valid != b.baked[v].valid || a.baked[v].sunVisibility != b.baked[v].sunVisibility) return false;
    if (cv::norm(a.environments[v].faces[0], b.environments[v].faces[0], cv::NORM_INF) != 0) return false;
  }
  return true;
}

TEST(ProbeCapture, UniformSkyRenderedThroughSixteenFloatGivesIrradiancePiL) {
  Scene scene = baked().scene;
  scene.sky.zenith = scene.sky.horizon = {0.3f, 0.6f, 0.9f};
  ProbeCapture cap;
  CaptureScratch scratch;
  captureProbe(cap, scratch, scene, {}, {0, 0, 5}, {});
  const Sh9 e = shIrradianceFromRadiance(projectCubemap(cap.radiance));
  for (const cv::Vec3f& n : {cv::Vec3f(0, 0, 1), cv::Vec3f(1, 0, 0), cv::Vec3f(0, -0.6f, -0.8f)})
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(shEvaluate(e, n)[k], CV_PI * scene.sky.zenith[k], 1e-3);
  EXPECT_EQ(cap.backFaceShare, 0);
  EXPECT_EQ(cap.sunVisibility, 1);
}

TEST(ProbeCapture, ProbeInsideABoxSeesBackFacesAndNoSun) {
  const Baked& b = baked();
  const std::vector<DrawItem> items = staticDrawItems(b.scene, b.meshes);
  ProbeCapture cap;
  CaptureScratch scratch;
  captureProbe(cap, scratch, b.scene, items, {0, 0, 1}, {8, 0.05, 500});
  EXPECT_GT(cap.backFaceShare, 0.8);  // 5 of 6 faces: looking down it sees the ground through the box's bottom
  EXPECT_EQ(cap.sunVisibility, 0);
  captureProbe(cap, scratch, b.scene, items, {5, -5, 1}, {8, 0.05, 500});  // outside, on the sun's side
  EXPECT_LT(cap.backFaceShare, 0.01);
  EXPECT_EQ(cap.sunVisibility, 1);
}

TEST(ProbeBake, ProbesInsideTheBlockAreInvalidAndReplacedFromNeighbours) {
  const Baked& b = baked();
  const ProbeVolumeDesc& v = b.field.volumes[0];
  const BakedVolume& bv = b.field.baked[0];
  EXPECT_EQ(b.stats.invalid, 2u);
  EXPECT_EQ(b.stats.captured, 27u + 1u + 16u);  // the probes and one environment (shared by "road")
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) EXPECT_EQ(bv.valid[probeIndex(v, x, y, z)], !(x == 1 && y == 1 && z < 2)) << x << y << z;
  // (1,1,0): its valid neighbours are the four beside it (the one above is invalid too).
  for (int s = 0; s < 2; ++s) {
    Sh9 mean;
    for (auto [x, y] : {std::pair{0, 1}, {2, 1}, {1, 0}, {1, 2}}) shAccumulate(mean, bv.sh[s][probeIndex(v, x, y, 0)], 0.25f);
    const Sh9& got = bv.sh[s][probeIndex(v, 1, 1, 0)];
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(cv::norm(got.c[i] - mean.c[i]), 0, 1e-4) << s << " " << i;
  }
}

TEST(ProbeBake, SunIsPackedWithItsVisibilityAtTheProbe) {
  const Baked& b = baked();
  const ProbeVolumeDesc& v = b.field.volumes[0];
  const BakedVolume& bv = b.field.baked[0];
  const std::size_t shadowed = probeIndex(v, 1, 2, 0), lit = probeIndex(v, 0, 0, 2);  // behind the block / above it
  EXPECT_LT(bv.sunVisibility[shadowed], 0.5);  // the block's top edge is near its sun ray: partly hidden
  EXPECT_EQ(bv.sunVisibility[lit], 1);
  const cv::Vec3f toSun(cv::normalize(b.scene.sun.direction));
  auto sunPart = [&](std::size_t i) { return shEvaluate(bv.sh[1][i], toSun)[0] - shEvaluate(bv.sh[0][i], toSun)[0]; };
  EXPECT_GT(sunPart(lit), 0.9 * b.scene.sun.intensity);  // ~17/16 E_perp after deringing
  EXPECT_NEAR(sunPart(shadowed), bv.sunVisibility[shadowed] * sunPart(lit), 0.1 * sunPart(lit));
  for (int s = 0; s < 2; ++s)
    for (const Sh9& sh : bv.sh[s]) EXPECT_GE(shMinimum(sh)[0], -1e-4);  // deringed
}

TEST(ProbeBake, SameFieldForAnyThreadCount) {
  const Baked& b = baked();
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  EXPECT_TRUE(sameField(bakeProbeField(b.scene, b.meshes), b.field));
}

TEST(ProbeCache, SecondRenderLoadsInsteadOfCapturing) {
  const Baked& b = baked();
  const std::filesystem::path dir = freshDir("cache");
  BakeStats first, second;
  const ProbeField a = loadOrBakeProbeField(b.scene, b.meshes, dir, &first);
  EXPECT_FALSE(first.fromCache);
  EXPECT_EQ(first.captured, 44u);
  const ProbeField c = loadOrBakeProbeField(b.scene, b.meshes, dir, &second);
  EXPECT_TRUE(second.fromCache);
  EXPECT_EQ(second.captured, 0u);
  EXPECT_EQ(second.invalid, 2u);
  EXPECT_TRUE(sameField(a, c));
  EXPECT_TRUE(sameField(a, b.field));
  std::filesystem::remove_all(dir);
}

TEST(ProbeCache, KeyChangesWithTheSceneContentOnly) {
  const Baked& b = baked();
  const std::vector<DrawItem> items = staticDrawItems(b.scene, b.meshes);
  const std::uint64_t key = probeBakeKey(b.scene, items);
  Scene s = b.scene;
  s.camera.path = FixedCamera{{1, 2, 3}, {0, 0, 0}};  // the camera does not change what probes see
  s.frames.last = 40;
  EXPECT_EQ(probeBakeKey(s, items), key);
  s.sun.intensity = 2.5f;
  EXPECT_NE(probeBakeKey(s, items), key);
  s = b.scene;
  s.probes.volumes[0].probes[0] = 4;
  EXPECT_NE(probeBakeKey(s, items), key);
  s = b.scene;
  s.materials[0].albedo.colorA[1] = 0.51f;
  EXPECT_NE(probeBakeKey(s, items), key);
}

TEST(ProbeCache, StaleOrCorruptFileIsBakedAgain) {
  const Baked& b = baked();
  const std::filesystem::path dir = freshDir("corrupt");
  const std::uint64_t key = probeBakeKey(b.scene, staticDrawItems(b.scene, b.meshes));
  std::filesystem::create_directories(dir);
  { std::ofstream(probeCacheFile(dir, key)) << "S3DPROB1 but then nothing useful"; }
  BakeStats stats;
  const ProbeField f = loadOrBakeProbeField(b.scene, b.meshes, dir, &stats);
  EXPECT_FALSE(stats.fromCache);
  EXPECT_TRUE(sameField(f, b.field));
  ProbeField again;
  EXPECT_TRUE(readProbeCache(again, probeCacheFile(dir, key), key, b.scene));  // rewritten whole
  EXPECT_FALSE(readProbeCache(again, probeCacheFile(dir, key), key + 1, b.scene));
  std::filesystem::remove_all(dir);
}

RenderedFrame renderWithProbes(ProbeLookup lookup, int frames = 1) {
  const Baked& b = baked();
  FrameSettings s;
  s.probes = &b.field;
  s.probeLookup = lookup;
  AdaptationState adaptation;
  RenderedFrame rf;
  for (int f = 0; f < frames; ++f) renderFrame(rf, b.scene, b.meshes, f, s, adaptation);
  return rf;
}

TEST(ProbeLighting, PixelLookupIsTheIndirectFieldAtThePixelForStaticAndDynamicObjects) {
  const Baked& b = baked();
  const RenderedFrame rf = renderWithProbes(ProbeLookup::Pixel);
  const GBuffer& g = rf.center.gbuffer;
  const ProbeLighting& l = rf.center.probeLighting;
  int dynamicPixels = 0, checked = 0;
  for (int y = 0; y < g.depth.rows; y += 3)
    for (int x = 0; x < g.depth.cols; x += 3) {
      const int id = g.objectId.at<int>(y, x);
      if (id == 0) continue;
      const bool dyn = rf.pose.items[size_t(id - 1)].dynamic;
      dynamicPixels += dyn;
      const Sh9 sh = lookupProbeField(b.field, cv::Vec3d(g.position.at<cv::Vec3f>(y, x)), ProbeSet::Indirect);
      const cv::Vec3f e = shEvaluate(sh, g.normal.at<cv::Vec3f>(y, x));
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(l.irradiance.at<cv::Vec3f>(y, x)[k], std::max(e[k], 0.0f), 1e-5);
      ++checked;
    }
  EXPECT_GT(dynamicPixels, 0);
  EXPECT_GT(checked, 100);
  EXPECT_TRUE(cv::checkRange(rf.center.buffer));
}

TEST(ProbeLighting, ObjectLookupIsOneShPerObjectAtItsMeshCenter) {
  const Baked& b = baked();
  const RenderedFrame rf = renderWithProbes(ProbeLookup::Object);
  for (std::size_t i = 0; i < rf.pose.items.size(); ++i) {
    const Sh9 expected = lookupProbeField(b.field, meshCenterWorld(rf.pose.items[i]), ProbeSet::Indirect);
    EXPECT_TRUE(sameBits(rf.probeFrame.objectSh[i], expected)) << i;  // first frame: no averaging
  }
  const RenderedFrame later = renderWithProbes(ProbeLookup::Object, 3);
  const std::size_t car = 2;
  ASSERT_GT(volumeFadeWeight(b.field.volumes[1], meshCenterWorld(later.pose.items[car])), 0);
  const Sh9 now = lookupProbeField(b.field, meshCenterWorld(later.pose.items[car]), ProbeSet::Indirect);
  EXPECT_FALSE(sameBits(later.probeFrame.objectSh[car], now));  // averaged with the frames before
}

TEST(ProbeLighting, VertexLookupMatchesPixelLookupWhereTheFieldIsLinearAcrossTriangles) {
  // Inside one probe cell on the ground the field is bilinear; on a triangle spanning a whole
  // cell face vertex and pixel lookups differ, but both are finite and close to each other.
  const RenderedFrame v = renderWithProbes(ProbeLookup::Vertex), p = renderWithProbes(ProbeLookup::Pixel);
  EXPECT_TRUE(cv::checkRange(v.center.probeLighting.irradiance));
  const double diff = cv::norm(v.center.probeLighting.irradiance, p.center.probeLighting.irradiance, cv::NORM_L1) /
                      std::max(1.0, cv::norm(p.center.probeLighting.irradiance, cv::NORM_L1));
  EXPECT_LT(diff, 0.25);
  EXPECT_GT(diff, 0);
}

TEST(ProbeLighting, SameBitsForAnyThreadCount) {
  for (ProbeLookup m : {ProbeLookup::Object, ProbeLookup::Vertex, ProbeLookup::Pixel}) {
    const RenderedFrame all = renderWithProbes(m, 2);
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    const RenderedFrame single = renderWithProbes(m, 2);
    EXPECT_EQ(cv::norm(all.center.buffer, single.center.buffer, cv::NORM_INF), 0) << int(m);
  }
}

}  // namespace
}  // namespace s3d

namespace s3d {
namespace {

TEST(ProbeBake, LightingOverridesAddTheirIrradianceInsideTheVolume) {
  Scene scene = baked().scene;
  scene.probes.dering = false;
  ProbeVolumeDesc v;
  v.ambient = {0.1f, 0.2f, 0.4f};
  v.directional.push_back({cv::Vec3d(0, 0, -1), {1, 1, 1}, 2});
  const Sh9 radiance = shConstant({0.5f, 0.5f, 0.5f});
  const std::array<Sh9, 2> plain = probeIrradiance(radiance, scene, nullptr, 1);
  const std::array<Sh9, 2> over = probeIrradiance(radiance, scene, &v, 1);
  for (int s = 0; s < 2; ++s) {
    // Facing up: the ambient's pi L and the downward light's back lobe 3/32 - 1/2 + 15/32 = 1/16 of 2.
    const cv::Vec3f up = shEvaluate(over[s], {0, 0, 1}) - shEvaluate(plain[s], {0, 0, 1});
    // Facing down, towards the light: pi L + 17/16 * 2.
    const cv::Vec3f down = shEvaluate(over[s], {0, 0, -1}) - shEvaluate(plain[s], {0, 0, -1});
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(up[k], CV_PI * v.ambient[k] + 2.0 / 16, 1e-4) << s;
      EXPECT_NEAR(down[k], CV_PI * v.ambient[k] + 2.0 * 17 / 16, 1e-4) << s;
    }
  }
}

}  // namespace
}  // namespace s3d

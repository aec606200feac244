// The deferred 1/16 shadow mask against the full-resolution one: exact where the shadow is
// wider than a block, the blur confined to re-evaluated pixels, a measured share of them,
// the same mask for any thread count and raster tile size, and the documented failure on
// shadows thinner than a block.
#include "render/shadow/shadow_mask.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>

#include "shadow_test_scene.h"

namespace s3d {
namespace {

Cascades cascadesFor(const testing::ShadowScene& s) {
  Cascades c;
  CascadeSettings cs;
  cs.shadowDistanceM = 40;
  cs.resolution = 512;
  buildCascades(c, s.cam, s.toSun, s.casters(), cs);
  return c;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

TEST(ShadowMask, WithoutBlurEqualsTheFullResolutionMaskForABlockWideShadow) {
  testing::ShadowScene s;
  const GBuffer g = s.gbuffer();
  const Cascades c = cascadesFor(s);
  cv::Mat full, mask, edge;
  fullResolutionShadowMask(full, g, c);
  ShadowMaskSettings ms;
  ms.blur = false;
  const ShadowMaskStats st = deferredShadowMask(mask, edge, g, c, ms);
  ASSERT_GT(cv::countNonZero(full < 0.5f), 100) << "the scene must have a shadow to test";
  const ShadowMaskError e = compareShadowMasks(mask, full);
  EXPECT_EQ(e.maxAbs, 0.0);
  EXPECT_GT(st.edgeBlocks, 0);
  EXPECT_LT(st.reevaluatedShare(), 0.5) << "most blocks are accepted";
  EXPECT_EQ(st.reevaluatedPixels, cv::countNonZero(edge));
  EXPECT_EQ(st.pixels, (long long)g.depth.total());
}

TEST(ShadowMask, BlurChangesOnlyReevaluatedPixelsAndStaysInRange) {
  testing::ShadowScene s;
  const GBuffer g = s.gbuffer();
  const Cascades c = cascadesFor(s);
  cv::Mat sharp, soft, e1, e2;
  ShadowMaskSettings off;
  off.blur = false;
  deferredShadowMask(sharp, e1, g, c, off);
  deferredShadowMask(soft, e2, g, c, {});
  ASSERT_TRUE(same(e1, e2));
  const cv::Mat changed = sharp != soft;
  EXPECT_GT(cv::countNonZero(changed), 0) << "the blur must do something at the shadow's edge";
  EXPECT_EQ(cv::countNonZero(changed & (e1 == 0)), 0);
  double lo, hi;
  cv::minMaxLoc(soft, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
  EXPECT_LT(compareShadowMasks(soft, sharp).meanAbs, 0.02);
}

TEST(ShadowMask, IsIdenticalForAnyThreadCountAndTileSize) {
  testing::ShadowScene s;
  const Cascades c = cascadesFor(s);
  cv::Mat ref, refEdge;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    deferredShadowMask(ref, refEdge, s.gbuffer(), c);
  }
  for (int threads : {2, 3})
    for (cv::Size tile : {cv::Size(64, 32), cv::Size(7, 5)}) {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
      RasterSettings r;
      r.tileWidth = tile.width;
      r.tileHeight = tile.height;
      cv::Mat m, e;
      deferredShadowMask(m, e, s.gbuffer(r), c);
      EXPECT_TRUE(same(m, ref)) << threads << " threads, tile " << tile;
      EXPECT_TRUE(same(e, refEdge));
    }
}

TEST(ShadowMask, SkyAndFarPixelsAreLitAndAcceptedWithoutCasters) {
  testing::ShadowScene s;
  const GBuffer g = s.gbuffer();
  Cascades c;
  CascadeSettings cs;
  cs.resolution = 64;
  buildCascades(c, s.cam, s.toSun, {}, cs);  // no casters at all
  cv::Mat mask, edge;
  const ShadowMaskStats st = deferredShadowMask(mask, edge, g, c);
  // Lit everywhere the sun faces; only depth-spread or cascade-crossing blocks are re-evaluated.
  EXPECT_EQ(cv::countNonZero(mask != 1.0f), 0);
  EXPECT_LT(st.reevaluatedShare(), 0.25);
}

TEST(ShadowMask, AShadowThinnerThanABlockBetweenBlockCentersIsMissedAndMeasured) {
  // A 5 cm rod: its shadow is about a pixel wide, so the 1/16 samples mostly miss it; the
  // comparison with the full-resolution mask is how this failure is found.
  testing::ShadowScene s({0.05, 30, 0.05}, {0.7, 0, 1.0});
  const GBuffer g = s.gbuffer();
  const Cascades c = cascadesFor(s);
  cv::Mat full, mask, edge;
  fullResolutionShadowMask(full, g, c);
  ASSERT_GT(cv::countNonZero(full < 0.5f), 10);
  deferredShadowMask(mask, edge, g, c);
  const ShadowMaskError e = compareShadowMasks(mask, full);
  EXPECT_GT(e.differingShare, 0.0);
  EXPECT_GT(e.maxAbs, 0.5);
}

TEST(ShadowMask, SunBehindASurfaceShadowsIt) {
  testing::ShadowScene s;
  s.toSun = cv::normalize(cv::Vec3d(0.2, 0.1, -1));  // under the ground
  const GBuffer g = s.gbuffer();
  const Cascades c = cascadesFor(s);
  cv::Mat mask, edge;
  deferredShadowMask(mask, edge, g, c);
  const cv::Mat ground = g.objectId == 1;
  EXPECT_EQ(cv::countNonZero((mask != 0.0f) & ground), 0);
}

}  // namespace
}  // namespace s3d

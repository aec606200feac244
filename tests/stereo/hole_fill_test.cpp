// Item-buffer hole classification on hand-built rows.
#include <gtest/gtest.h>

#include "stereo/hole_fill.h"
#include "stereo/item_buffer.h"
#include "stereo/raster.h"

namespace s3d {
namespace {

// Places an item for output pixel x (bin x + 1).
void put(ItemBuffer& it, int x, float newX, float oldX, float key, float shift = 0.f) {
  const int j = x + 1;
  it.newX[j] = newX;
  it.oldX[j] = oldX;
  it.key[j] = key;
  it.shift[j] = shift;
}

PixelClass cls(const ItemBuffer& it, int x) { return binClass(it, x + 1); }

TEST(HoleFill, GapBetweenAdjacentSourcePixelsIsARoundingHole) {
  ItemBuffer it;
  clearItems(it, 8);
  put(it, 2, 2.3f, 10.5f, 1.f);
  put(it, 4, 4.1f, 11.5f, 1.f);  // neighbouring source pixel, same depth: magnification
  resolveHoles(it, HoleFill::Stretch);
  EXPECT_EQ(cls(it, 3), PixelClass::Rounding);
  EXPECT_NEAR(it.oldX[4], 10.5f + (3.5f - 2.3f) / (4.1f - 2.3f), 1e-6);
  EXPECT_EQ(it.link[3], 1);
  EXPECT_EQ(it.link[4], 1);
}

TEST(HoleFill, GapAcrossADepthEdgeIsADisocclusionFilledFromTheFarSide) {
  ItemBuffer it;
  clearItems(it, 10);
  put(it, 2, 2.5f, 20.5f, -0.5f);  // near foreground edge
  put(it, 6, 6.5f, 30.5f, -0.05f); // far background
  resolveHoles(it, HoleFill::Stretch);
  for (int x = 3; x <= 5; ++x) {
    EXPECT_EQ(cls(it, x), PixelClass::Disocclusion) << x;
    EXPECT_FLOAT_EQ(it.oldX[x + 1], 30.5f) << "stretched from the background item";
  }
  EXPECT_EQ(it.link[3], 0) << "never linked to the foreground";
  EXPECT_EQ(it.link[6], 1) << "linked to the background";
}

TEST(HoleFill, ShiftDiscontinuityBetweenAdjacentPixelsIsNotRounding) {
  ItemBuffer it;
  clearItems(it, 10);
  put(it, 2, 2.5f, 20.5f, -0.5f, 0.f);
  put(it, 5, 5.5f, 21.5f, -0.1f, 3.f);  // adjacent in the source, but the shift jumps 3 px
  resolveHoles(it, HoleFill::Stretch);
  EXPECT_EQ(cls(it, 3), PixelClass::Disocclusion);
}

TEST(HoleFill, RunsTouchingTheGuardBinsAreScreenEdgeHoles) {
  ItemBuffer it;
  clearItems(it, 10);
  put(it, 4, 4.5f, 3.5f, 0.f);
  put(it, 5, 5.5f, 4.5f, 0.f);
  resolveHoles(it, HoleFill::Stretch);
  for (int x = -1; x <= 3; ++x) EXPECT_EQ(cls(it, x), PixelClass::ScreenEdge) << x;
  for (int x = 6; x <= 10; ++x) EXPECT_EQ(cls(it, x), PixelClass::ScreenEdge) << x;
  EXPECT_FLOAT_EQ(it.oldX[0 + 1], 3.5f);
  EXPECT_FLOAT_EQ(it.oldX[9 + 1], 4.5f);
}

TEST(HoleFill, EmptyRowStaysEmpty) {
  ItemBuffer it;
  clearItems(it, 5);
  resolveHoles(it, HoleFill::Stretch);
  for (int x = -1; x <= 5; ++x) EXPECT_EQ(cls(it, x), PixelClass::Empty);
}

TEST(HoleFill, CrackOfBackgroundInsideStretchedForegroundIsRemoved) {
  ItemBuffer it;
  clearItems(it, 10);
  put(it, 3, 3.2f, 10.5f, -1.f, -0.2f);
  put(it, 4, 4.6f, 40.5f, -0.1f, 0.5f);  // background leaking through
  put(it, 5, 5.8f, 11.5f, -1.f, -0.3f);  // next foreground source pixel
  linkItems(it);
  removeCracks(it);
  EXPECT_EQ(cls(it, 4), PixelClass::Empty);
  fillHoles(it, HoleFill::Stretch);
  EXPECT_EQ(cls(it, 4), PixelClass::Rounding);
}

TEST(HoleFill, FartherItemBetweenUnrelatedItemsIsKept) {
  ItemBuffer it;
  clearItems(it, 10);
  put(it, 3, 3.2f, 10.5f, -1.f);
  put(it, 4, 4.6f, 40.5f, -0.1f);
  put(it, 5, 5.8f, 14.5f, -1.f);  // not the neighbour of source pixel 10
  linkItems(it);
  removeCracks(it);
  EXPECT_EQ(cls(it, 4), PixelClass::Source);
}

TEST(Raster, InterpolatesAcrossLinksAndExtrapolatesAtEdges) {
  ItemBuffer it;
  clearItems(it, 6);
  put(it, 0, 0.25f, 5.f, -1.f);
  put(it, 1, 1.25f, 6.f, -1.f);
  put(it, 2, 2.75f, 7.f, -1.f);
  put(it, 3, 3.75f, 20.f, -0.1f);  // depth edge between 2 and 3
  put(it, 4, 4.25f, 21.f, -0.1f);
  put(it, 5, 5.25f, 22.f, -0.1f);
  resolveHoles(it, HoleFill::Stretch);
  RasterRow row;
  rasterPositions(row, it, true);
  EXPECT_NEAR(row.srcX[0], 5.25f, 1e-6);  // between 0.25 and 1.25
  EXPECT_NEAR(row.srcX[1], 6.f + 0.25f / 1.5f, 1e-6);
  // Pixel 2 (center 2.5) lies between items 1 and 2, which are linked: interpolate.
  EXPECT_NEAR(row.srcX[2], 6.f + 1.25f / 1.5f, 1e-6);
  // Pixel 3 (center 3.5) lies between items 2 and 3 across the depth edge: its own item
  // (at 3.75, footprint covers 3.5) extrapolated with slope 1, not the foreground.
  EXPECT_NEAR(row.srcX[3], 19.75f, 1e-6);
}

}  // namespace
}  // namespace s3d

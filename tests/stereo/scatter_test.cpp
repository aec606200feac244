// The scatter puts in each bin what a plain depth-tested scatter would, writes the same links
// as linkItems computes from the scattered items, and empties every bin no pixel lands in.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "stereo/hole_fill.h"
#include "stereo/implied_chains.h"
#include "stereo/item_buffer.h"
#include "tests/stereo/vector_widths.h"

namespace s3d {
namespace {

// The scatter's definition, pixel by pixel into emptied bins: pixel i lands in bin
// floor(i + 0.5 - margin + k * d) + 1 if that is one of the W + 2 bins, and wins it if its
// key is smaller (ties keep the leftmost; a key of +inf never wins).
ItemBuffer plainScatter(const std::vector<float>& d, const std::vector<float>& key, int margin,
                        int outW, float k) {
  ItemBuffer it;
  clearItems(it, outW);
  for (int i = 0; i < int(d.size()); ++i) {
    const float s = k * d[size_t(i)];
    const float x = float(i) + (0.5f - float(margin)) + s;
    if (!(x >= -1.f && x < float(outW) + 1.f)) continue;
    const size_t b = size_t(std::floor(x) + 1.f);
    if (key[size_t(i)] < it.key[b]) {
      it.key[b] = key[size_t(i)];
      it.newX[b] = x;
      it.oldX[b] = float(i) + 0.5f;
      it.shift[b] = s;
    }
  }
  return it;
}

// Random rows: flat and sloped runs, depth edges both ways (overlaps the depth test decides),
// parallax beyond the frame, pixels never scattered, widths that are not multiples of 4;
// scattered with the vector loop of one width (stereo/simd/isa.h).
void scatterRandomRows() {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> segLen(1, 30), level(-80, 80), slope(-3, 3), roll(0, 9);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  int links = 0, sames = 0, pairs = 0;
  ItemBuffer reused;  // never cleared: the scatter must empty what earlier rows left
  for (int trial = 0; trial < 300; ++trial) {
    const int srcW = 1 + trial % 101, margin = trial % 3 == 0 && srcW > 4 ? 2 : 0;
    const int outW = srcW - 2 * margin;
    std::vector<float> d(static_cast<size_t>(srcW)), key(static_cast<size_t>(srcW));
    for (int x = 0; x < srcW;) {
      const int n = segLen(rng);
      const float base = 0.25f * float(level(rng)), s = 0.125f * float(slope(rng));
      const bool never = roll(rng) == 0;
      for (int q = 0; q < n && x < srcW; ++q, ++x) {
        d[size_t(x)] = base + s * float(q);
        key[size_t(x)] = never ? kInf : d[size_t(x)];
      }
    }
    for (const float k : {-0.5f, 0.5f, 1.f}) {
      ItemBuffer it;
      clearItems(it, outW);
      scatterItems(it, d.data(), key.data(), srcW, margin, k);
      ASSERT_EQ(validateItems(it, key, margin), "") << "trial " << trial << " k " << k;
      const std::vector<float> link = it.link, same = it.same;
      const int bins = outW + 2;
      const ItemBuffer ref = plainScatter(d, key, margin, outW, k);
      for (int j = 0; j < bins; ++j) {
        const size_t b = size_t(j);
        ASSERT_EQ(it.key[b], ref.key[b]) << "trial " << trial << " k " << k << " bin " << j;
        if (!(ref.key[b] < kInf)) continue;
        ASSERT_EQ(it.newX[b], ref.newX[b]) << "trial " << trial << " k " << k << " bin " << j;
        ASSERT_EQ(it.oldX[b], ref.oldX[b]) << "trial " << trial << " k " << k << " bin " << j;
        ASSERT_EQ(it.shift[b], ref.shift[b]) << "trial " << trial << " k " << k << " bin " << j;
      }
      sizeItems(reused, outW);
      scatterItems(reused, d.data(), key.data(), srcW, margin, k);
      for (int j = 0; j < bins; ++j) {
        const size_t b = size_t(j);
        ASSERT_EQ(reused.key[b], it.key[b]) << "trial " << trial << " bin " << j;
        ASSERT_EQ(reused.link[b], it.link[b]) << "trial " << trial << " bin " << j;
        ASSERT_EQ(reused.same[b], it.same[b]) << "trial " << trial << " bin " << j;
        if (!(it.key[b] < kInf)) continue;
        ASSERT_EQ(binClass(reused, j), PixelClass::Source) << "trial " << trial << " bin " << j;
        ASSERT_EQ(reused.newX[b], it.newX[b]);
        ASSERT_EQ(reused.oldX[b], it.oldX[b]);
        ASSERT_EQ(reused.shift[b], it.shift[b]);
      }
      // A row without never-scattered pixels: the scatter told so skips the test, same result.
      std::vector<float> finiteKey = key;
      for (size_t q = 0; q < finiteKey.size(); ++q)
        if (!(finiteKey[q] < kInf)) finiteKey[q] = -0.f;
      ItemBuffer plain, told;
      sizeItems(plain, outW);
      sizeItems(told, outW);
      scatterItems(plain, d.data(), finiteKey.data(), srcW, margin, k);
      scatterItems(told, d.data(), finiteKey.data(), srcW, margin, k, true);
      for (int j = 0; j < bins; ++j) {
        const size_t b = size_t(j);
        ASSERT_EQ(told.key[b], plain.key[b]) << "trial " << trial << " bin " << j;
        ASSERT_EQ(told.link[b], plain.link[b]) << "trial " << trial << " bin " << j;
        ASSERT_EQ(told.same[b], plain.same[b]) << "trial " << trial << " bin " << j;
        if (!(plain.key[b] < kInf)) continue;
        ASSERT_EQ(told.newX[b], plain.newX[b]);
        ASSERT_EQ(told.oldX[b], plain.oldX[b]);
        ASSERT_EQ(told.shift[b], plain.shift[b]);
      }
      resolveHoles(reused, HoleFill::Stretch);  // leaves fill classes behind for the next row
      linkItems(it);
      for (int j = 0; j + 1 < bins; ++j) {
        ASSERT_EQ(link[size_t(j)], it.link[size_t(j)]) << "trial " << trial << " k " << k << " pair " << j;
        ASSERT_EQ(same[size_t(j)], it.same[size_t(j)]) << "trial " << trial << " k " << k << " pair " << j;
        links += link[size_t(j)] != 0.f;
        sames += same[size_t(j)] != 0.f;
        ++pairs;
      }
    }
  }
  // The rows exercise both values of both flags.
  EXPECT_GT(links, pairs / 4);
  EXPECT_LT(links, pairs);
  EXPECT_GT(sames, pairs / 20);
  EXPECT_LT(sames, links);
}

// At every vector width the CPU has.
TEST(Scatter, PlacesWhatAPlainScatterDoesWithTheLinksThatLinkItemsComputes) {
  test::atEveryVectorWidth(scatterRandomRows);
}

}  // namespace
}  // namespace s3d

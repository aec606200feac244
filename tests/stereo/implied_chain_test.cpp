// The long chains of one shift that the scatter leaves implied (ItemBuffer::implied) change
// nothing: written out they are the bins a full scatter writes, and the hole pass and raster,
// which skip them, give every output bit of the row (diagnostics included) that they give
// after a full scatter. validateItems holds after every scatter and finds a broken chain.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "stereo/hole_fill.h"
#include "stereo/implied_chains.h"
#include "stereo/item_buffer.h"
#include "stereo/raster.h"
#include "tests/stereo/vector_widths.h"

namespace s3d {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

struct Row {
  int srcW = 0, margin = 0, outW = 0;
  std::vector<float> d, key;
};

// Mostly long flat runs (what the scatter implies) between short and sloped ones, parallax
// jumps both ways (overlaps deep into earlier chains, wide gaps), runs of parallax 0, runs of
// one parallax whose keys still differ (as clamps make them), never-scattered pixels
// (withNever) and overscan.
Row randomRow(std::mt19937& rng, int trial, bool withNever) {
  std::uniform_real_distribution<float> u(0.f, 1.f);
  Row r;
  r.srcW = 40 + (trial * 97) % 700;
  r.margin = trial % 4 == 3 ? 6 : 0;
  r.outW = r.srcW - 2 * r.margin;
  r.d.resize(size_t(r.srcW));
  r.key.resize(size_t(r.srcW));
  for (int x = 0; x < r.srcW;) {
    const bool flat = u(rng) < 0.75f;
    const int n = flat ? 20 + int(u(rng) * 200) : 1 + int(u(rng) * 12);
    const float level = u(rng) < 0.15f ? 0.f : 0.25f * float(int(u(rng) * 320) - 160);
    const float slope = flat ? 0.f : 0.125f * float(int(u(rng) * 7) - 3);
    const bool keysVary = u(rng) < 0.2f, never = withNever && u(rng) < 0.05f;
    for (int q = 0; q < n && x < r.srcW; ++q, ++x) {
      r.d[size_t(x)] = level + slope * float(q);
      r.key[size_t(x)] = never ? kInf : 100.f - r.d[size_t(x)] + (keysVary ? 0.01f * float(q % 5) : 0.f);
    }
  }
  return r;
}

TEST(ImpliedChains, WrittenOutAreTheBinsAFullScatterWrites) {
  test::atEveryVectorWidth([] {
    std::mt19937 rng(11);
    long impliedBins = 0, allBins = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const bool keysFinite = trial % 2 == 0;
      const Row r = randomRow(rng, trial, !keysFinite);
      for (const float k : {-0.5f, 0.5f, 1.f, -1.25f}) {
        ItemBuffer full, lazy;
        sizeItems(full, r.outW);
        sizeItems(lazy, r.outW);
        scatterItems(full, r.d.data(), r.key.data(), r.srcW, r.margin, k, keysFinite, false);
        scatterItems(lazy, r.d.data(), r.key.data(), r.srcW, r.margin, k, keysFinite, true);
        ASSERT_TRUE(full.implied.empty());
        ASSERT_EQ(validateItems(full, r.key, r.margin), "") << "trial " << trial << " k " << k;
        ASSERT_EQ(validateItems(lazy, r.key, r.margin), "") << "trial " << trial << " k " << k;
        for (const ImpliedChain& c : lazy.implied) impliedBins += c.last - c.first + 1;
        allBins += r.outW + 2;
        writeImpliedChains(lazy, r.key.data(), r.margin);
        ASSERT_TRUE(lazy.implied.empty());
        const int bins = r.outW + 2;
        for (int j = 0; j < bins; ++j) {
          const size_t b = size_t(j);
          ASSERT_EQ(lazy.key[b], full.key[b]) << "trial " << trial << " k " << k << " bin " << j;
          if (j + 1 < bins) {
            ASSERT_EQ(lazy.link[b], full.link[b]) << "trial " << trial << " k " << k << " pair " << j;
            ASSERT_EQ(lazy.same[b], full.same[b]) << "trial " << trial << " k " << k << " pair " << j;
          }
          if (!(full.key[b] < kInf)) continue;
          ASSERT_EQ(binClass(lazy, j), binClass(full, j)) << "trial " << trial << " bin " << j;
          ASSERT_EQ(lazy.newX[b], full.newX[b]) << "trial " << trial << " k " << k << " bin " << j;
          ASSERT_EQ(lazy.oldX[b], full.oldX[b]) << "trial " << trial << " k " << k << " bin " << j;
          ASSERT_EQ(lazy.shift[b], full.shift[b]) << "trial " << trial << " k " << k << " bin " << j;
        }
      }
    }
    // The rows are what the scatter implies: a good part of all bins went implied.
    EXPECT_GT(impliedBins, allBins / 4);
  });
}

// One parallax whose landing positions carry into the next integer only past x = 1024 (the
// exact fraction is 1 - 3 * 2^-16: below the rounding step of [512, 1024), above that of
// [1024, 2048)): a full scatter skips one bin there, so no implied chain may span it.
TEST(ImpliedChains, EndWhereRoundingSkipsABin) {
  test::atEveryVectorWidth([] {
    Row r;
    r.srcW = r.outW = 1600;
    const float d = 1.f - 3.f * 0x1p-15f;  // k * d + 0.5 = 1 - 3 * 2^-16
    r.d.assign(size_t(r.srcW), d);
    r.key.assign(size_t(r.srcW), 1.f);
    ItemBuffer full, lazy;
    sizeItems(full, r.outW);
    sizeItems(lazy, r.outW);
    scatterItems(full, r.d.data(), r.key.data(), r.srcW, 0, 0.5f, true, false);
    scatterItems(lazy, r.d.data(), r.key.data(), r.srcW, 0, 0.5f, true, true);
    int skipped = 0;  // the bin the full scatter left empty
    for (int j = 1; j < r.outW; ++j)
      if (!(full.key[size_t(j)] < kInf)) skipped = j;
    ASSERT_GT(skipped, 1000);
    ASSERT_LT(skipped, 1100);
    ASSERT_FALSE(lazy.implied.empty());
    for (const ImpliedChain& c : lazy.implied) EXPECT_TRUE(c.last < skipped || c.first > skipped);
    writeImpliedChains(lazy, r.key.data(), 0);
    for (int j = 0; j < r.outW + 2; ++j) {
      ASSERT_EQ(lazy.key[size_t(j)], full.key[size_t(j)]) << "bin " << j;
      ASSERT_EQ(lazy.link[size_t(j)], full.link[size_t(j)]) << "pair " << j;
      if (full.key[size_t(j)] < kInf) {
        ASSERT_EQ(lazy.newX[size_t(j)], full.newX[size_t(j)]) << "bin " << j;
      }
    }
  });
}

// A run whose parallax is +0 and -0 (one value to the scatter, two shifts' signs) is one
// chain: the buffer is valid, and written out it holds the full scatter's values.
TEST(ImpliedChains, SpanParallaxZerosOfBothSigns) {
  test::atEveryVectorWidth([] {
    Row r;
    r.srcW = r.outW = 300;
    for (int x = 0; x < r.srcW; ++x) {
      r.d.push_back(x % 3 == 0 ? -0.f : 0.f);
      r.key.push_back(1.f);
    }
    for (const float k : {0.5f, -0.5f}) {
      ItemBuffer full, lazy;
      sizeItems(full, r.outW);
      sizeItems(lazy, r.outW);
      scatterItems(full, r.d.data(), r.key.data(), r.srcW, 0, k, true, false);
      scatterItems(lazy, r.d.data(), r.key.data(), r.srcW, 0, k, true, true);
      ASSERT_FALSE(lazy.implied.empty());
      EXPECT_EQ(validateItems(lazy, r.key, 0), "");
      writeImpliedChains(lazy, r.key.data(), 0);
      for (int j = 0; j < r.outW + 2; ++j) {
        ASSERT_EQ(lazy.key[size_t(j)], full.key[size_t(j)]) << "bin " << j;
        ASSERT_EQ(lazy.same[size_t(j)], full.same[size_t(j)]) << "pair " << j;
        if (full.key[size_t(j)] < kEmptyKey) {
          ASSERT_EQ(lazy.shift[size_t(j)], full.shift[size_t(j)]) << "bin " << j;
          ASSERT_EQ(lazy.newX[size_t(j)], full.newX[size_t(j)]) << "bin " << j;
        }
      }
    }
  });
}

// validateItems finds each way a chain can break: a margin bin changed (every array of an
// item), a margin pair unlinked, the chain's shift or extent changed, chains overlapping, and
// a written pair's flags that its bins do not give.
TEST(ImpliedChains, ValidatorFindsABrokenChain) {
  test::atEveryVectorWidth([] {
    Row r;
    r.srcW = r.outW = 400;
    r.d.resize(size_t(r.srcW));
    r.key.resize(size_t(r.srcW));
    for (int x = 0; x < r.srcW; ++x) {  // two long runs of one parallax, a depth edge between them
      r.d[size_t(x)] = x < 200 ? 2.f : 6.f;
      r.key[size_t(x)] = -r.d[size_t(x)];
    }
    ItemBuffer good;
    sizeItems(good, r.outW);
    scatterItems(good, r.d.data(), r.key.data(), r.srcW, 0, 0.5f, true, true);
    ASSERT_EQ(good.implied.size(), 2u);
    ASSERT_EQ(validateItems(good, r.key, 0), "");
    const ImpliedChain c = good.implied[0];
    const size_t left = size_t(c.first - 3), right = size_t(c.last + kChainMargin);  // margin bins
    auto broken = [&](auto&& breakIt) {
      ItemBuffer it = good;
      breakIt(it);
      return validateItems(it, r.key, 0);
    };
    EXPECT_NE(broken([&](ItemBuffer& it) { it.key[left] = -1.f; }), "");
    EXPECT_NE(broken([&](ItemBuffer& it) { it.newX[right] += 0x1p-10f; }), "");
    EXPECT_NE(broken([&](ItemBuffer& it) { it.oldX[left] += 1.f; }), "");
    EXPECT_NE(broken([&](ItemBuffer& it) { it.shift[right] = -it.shift[right]; }), "");
    EXPECT_NE(broken([&](ItemBuffer& it) { it.cls[left] = uint8_t(PixelClass::Rounding); }), "");
    EXPECT_NE(broken([&](ItemBuffer& it) { it.key[right] = kEmptyKey; }), "");
    EXPECT_NE(broken([&](ItemBuffer& it) { it.link[size_t(c.first - 2)] = it.same[size_t(c.first - 2)] = 0.f; }), "");
    EXPECT_NE(broken([&](ItemBuffer& it) { it.same[size_t(c.last)] = 0.f; }), "");
    EXPECT_NE(broken([&](ItemBuffer& it) { it.implied[0].shift += 0.25f; }), "");
    EXPECT_NE(broken([&](ItemBuffer& it) { it.implied[0].src += 1; }), "");
    // Either chain grown until a margin reaches the empty bin at the depth edge.
    int gap = c.last;
    while (good.key[size_t(gap)] < kEmptyKey) ++gap;
    ASSERT_LT(gap, good.implied[1].first);
    EXPECT_NE(broken([&](ItemBuffer& it) { it.implied[0].last = gap - kChainMargin; }), "");
    EXPECT_NE(broken([&](ItemBuffer& it) { it.implied[1].first = gap + kChainMargin; }), "");
    EXPECT_NE(broken([&](ItemBuffer& it) { it.implied[1].first = it.implied[0].last + kChainMargin; }), "");
    EXPECT_NE(broken([&](ItemBuffer& it) { std::swap(it.implied[0], it.implied[1]); }), "");
    EXPECT_NE(broken([&](ItemBuffer& it) { it.link[5] = 0.f; }), "");  // away from the chains
    EXPECT_NE(broken([&](ItemBuffer& it) { it.same[size_t(r.outW + 1)] = 1.f; }), "");  // the last pair
  });
}

// One row through scatter, hole pass and the fused raster, with or without implied chains.
struct RowOutput {
  std::vector<float> color, depth, srcX, shift;
  std::vector<uint8_t> cls;
  bool hasEmpty = false;
};

RowOutput convertRow(const Row& r, const std::vector<float>& src, const std::vector<float>& depthSrc,
                     int ch, float k, HoleFill fill, Filter filter, bool diagnostics, bool imply,
                     size_t* implied) {
  ItemBuffer it;
  sizeItems(it, r.outW);
  scatterItems(it, r.d.data(), r.key.data(), r.srcW, r.margin, k, true, imply);
  if (implied) *implied += it.implied.size();
  resolveScatteredHoles(it, fill);
  RowOutput out;
  out.color.assign(size_t(r.outW * ch), 0.f);
  out.depth.assign(size_t(r.outW), 0.f);
  RasterRow row;
  rasterSampleRow(out.color.data(), out.depth.data(), row, it, src.data(), depthSrc.data(), ch,
                  r.srcW, r.margin, filter, {}, diagnostics, false);
  out.hasEmpty = row.hasEmpty;
  if (diagnostics) {
    out.srcX.assign(row.srcX.begin(), row.srcX.begin() + r.outW);
    out.shift = row.shift;
  }
  if (diagnostics || row.hasEmpty) out.cls = row.cls;
  return out;
}

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  // memcmp of an empty vector's data() (null) would be undefined.
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

TEST(ImpliedChains, ChangeNoOutputBitOfARow) {
  test::atEveryVectorWidth([] {
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    size_t implied = 0;
    for (int trial = 0; trial < 80; ++trial) {
      const Row r = randomRow(rng, trial, false);
      const int ch = trial % 3 == 0 ? 3 : 4;
      std::vector<float> src(size_t(r.srcW * ch)), depthSrc(size_t(r.srcW));
      for (float& v : src) v = u(rng);
      for (float& v : depthSrc) v = 1.f + u(rng);
      for (const float k : {-0.5f, 0.5f, -1.25f})
        for (const HoleFill fill : {HoleFill::Stretch, HoleFill::Mirror, HoleFill::None})
          for (const Filter filter : {Filter::Nearest, Filter::Linear, Filter::Cubic})
            for (const bool diagnostics : {false, true}) {
              SCOPED_TRACE(testing::Message() << "trial " << trial << " k " << k << " fill " << int(fill)
                                              << " filter " << int(filter) << " diagnostics " << diagnostics);
              const RowOutput full = convertRow(r, src, depthSrc, ch, k, fill, filter, diagnostics, false, nullptr);
              const RowOutput lazy = convertRow(r, src, depthSrc, ch, k, fill, filter, diagnostics, true, &implied);
              ASSERT_TRUE(sameBits(lazy.color, full.color));
              ASSERT_TRUE(sameBits(lazy.depth, full.depth));
              ASSERT_TRUE(sameBits(lazy.srcX, full.srcX));
              ASSERT_TRUE(sameBits(lazy.shift, full.shift));
              ASSERT_EQ(lazy.cls, full.cls);
              ASSERT_EQ(lazy.hasEmpty, full.hasEmpty);
            }
    }
    EXPECT_GT(implied, 1000u);  // the rows had chains to imply
  });
}

}  // namespace
}  // namespace s3d

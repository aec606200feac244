#include "io/sequence.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace s3d {
namespace {

using Frames = std::vector<int>;

TEST(ParseFrames, ParsesOneFrame) { EXPECT_EQ(parseFrames("7"), Frames({7})); }

TEST(ParseFrames, ParsesAnInclusiveRange) {
  const Frames f = parseFrames("1-48");
  ASSERT_EQ(f.size(), 48u);
  EXPECT_EQ(f.front(), 1);
  EXPECT_EQ(f.back(), 48);
}

TEST(ParseFrames, ParsesARangeWithAStep) {
  EXPECT_EQ(parseFrames("1-10x3"), Frames({1, 4, 7, 10}));
  const Frames f = parseFrames("1-48x2");
  ASSERT_EQ(f.size(), 24u);
  EXPECT_EQ(f.back(), 47);
}

TEST(ParseFrames, ParsesACommaListInOrder) {
  Frames expected = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 20, 30, 35, 40};
  EXPECT_EQ(parseFrames("1-10,20,30-40x5"), expected);
  EXPECT_EQ(parseFrames("20, 1-2"), Frames({20, 1, 2}));
}

TEST(ParseFrames, ParsesNegativeFrames) {
  EXPECT_EQ(parseFrames("-2"), Frames({-2}));
  EXPECT_EQ(parseFrames("-3--1"), Frames({-3, -2, -1}));
  EXPECT_EQ(parseFrames("-1-1"), Frames({-1, 0, 1}));
}

TEST(ParseFrames, RejectsMalformedTextNamingIt) {
  for (const char* bad : {"", " ", "a", "1-", "1-x2", "1-10x", "1-10x0", "1-10x-2", "10-1", "1,,2",
                          "1,", "1.5", "1-2-3", "1 2", "99999999999"}) {
    try {
      parseFrames(bad);
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("\"" + std::string(bad) + "\""), std::string::npos)
          << e.what();
    }
  }
}

TEST(FormatFrames, WritesStepRunsThatParseFramesReadsBack) {
  const std::vector<std::pair<Frames, std::string>> cases = {
      {{7}, "7"},
      {{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 14}, "1-12,14"},
      {{1, 3, 5, 7, 8}, "1-7x2,8"},
      {{1, 3}, "1,3"},
      {{5, 4, 3}, "5,4,3"},
      {{-3, -2, -1}, "-3--1"},
      {{1, 1, 2}, "1,1-2"},
      {{std::numeric_limits<int>::min(), 0, std::numeric_limits<int>::max()}, "-2147483648,0,2147483647"},
  };
  for (const auto& [frames, text] : cases) {
    EXPECT_EQ(formatFrames(frames), text);
    EXPECT_EQ(parseFrames(formatFrames(frames)), frames) << text;
  }
  EXPECT_EQ(formatFrames({}), "");
}

TEST(ExpandPattern, PadsEachHashRunToItsLength) {
  EXPECT_EQ(expandPattern("beauty.####.exr", 7), "beauty.0007.exr");
  EXPECT_EQ(expandPattern("beauty.#.exr", 7), "beauty.7.exr");
  EXPECT_EQ(expandPattern("beauty.#.exr", 123), "beauty.123.exr");
  EXPECT_EQ(expandPattern("a.##.b.####", 12345), "a.12345.b.12345");
}

TEST(ExpandPattern, ExpandsPrintfFrameFields) {
  EXPECT_EQ(expandPattern("f.%d.png", 42), "f.42.png");
  EXPECT_EQ(expandPattern("f.%04d.png", 42), "f.0042.png");
  EXPECT_EQ(expandPattern("f.%06d.png", 42), "f.000042.png");
}

TEST(ExpandPattern, WritesNegativeFramesWithALeadingMinus) {
  EXPECT_EQ(expandPattern("f.####.exr", -5), "f.-0005.exr");
  EXPECT_EQ(expandPattern("f.%04d.exr", -5), "f.-0005.exr");
  EXPECT_EQ(expandPattern("f.%d.exr", -5), "f.-5.exr");
}

TEST(ExpandPattern, ExpandsViewNameAndLetter) {
  EXPECT_EQ(expandPattern("shot_%V.####.exr", 1, "left"), "shot_left.0001.exr");
  EXPECT_EQ(expandPattern("shot_%v.%04d.exr", 1, "right"), "shot_r.0001.exr");
  EXPECT_EQ(expandPattern("%V/%v/img.exr", 3, "left"), "left/l/img.exr");
}

TEST(ExpandPattern, KeepsOtherPercentSignsLiteral) {
  EXPECT_EQ(expandPattern("mix50%.#.png", 1), "mix50%.1.png");
  EXPECT_EQ(expandPattern("a%s%4d%0d.png", 1), "a%s%4d%0d.png");
  EXPECT_EQ(expandPattern("a%%d.png", 1), "a%d.png");
}

TEST(ExpandPattern, RejectsAViewFieldWithoutAView) {
  EXPECT_THROW(expandPattern("shot_%V.exr", 1), std::invalid_argument);
  EXPECT_EQ(expandPattern("shot.exr", 1), "shot.exr");  // no field, no view needed
}

TEST(PatternFields, DetectFrameFields) {
  EXPECT_TRUE(hasFrameField("a.####.exr"));
  EXPECT_TRUE(hasFrameField("a.#.exr"));
  EXPECT_TRUE(hasFrameField("a.%d.exr"));
  EXPECT_TRUE(hasFrameField("a.%04d.exr"));
  EXPECT_FALSE(hasFrameField("a.exr"));
  EXPECT_FALSE(hasFrameField("a.%V.exr"));
  EXPECT_FALSE(hasFrameField("a%%d.exr"));
}

TEST(PatternFields, DetectViewFields) {
  EXPECT_TRUE(hasViewField("a_%V.exr"));
  EXPECT_TRUE(hasViewField("a_%v.exr"));
  EXPECT_FALSE(hasViewField("a.####.exr"));
  EXPECT_FALSE(hasViewField("a%%V.exr"));
}

}  // namespace
}  // namespace s3d

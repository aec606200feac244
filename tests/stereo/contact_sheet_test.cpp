#include "stereo/contact_sheet.h"

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/stereo/image_checks.h"

namespace s3d {
namespace {

constexpr int kGap = kContactGapPx;

cv::Mat flat(int rows, int cols, cv::Vec3b c) {
  return cv::Mat(rows, cols, CV_8UC3, cv::Scalar(c[0], c[1], c[2]));
}

using test::allEqual;
int brightPixels(const cv::Mat& rgb) { return test::countTextPixels(rgb); }

TEST(ContactSheet, SizeFollowsTheGridOfLabelledTiles) {
  const cv::Mat img = flat(10, 20, {200, 0, 0});  // 2:1, scaled to 40 x 20
  const cv::Mat sheet = contactSheet({{"a", img}, {"b", img}, {"c", img}}, 2, 40);
  const int band = contactLabelBandPx(40);
  EXPECT_EQ(band, 16);
  ASSERT_EQ(sheet.type(), CV_8UC3);
  EXPECT_EQ(sheet.cols, 2 * 40 + 3 * kGap);
  EXPECT_EQ(sheet.rows, 2 * (band + 20) + 3 * kGap);
  // Third tile: second grid row, first column. Its image sits below its label band.
  const int y = kGap + band + 20 + kGap;
  EXPECT_TRUE(allEqual(sheet(cv::Rect(kGap, y + band, 40, 20)), {200, 0, 0}));
  // The empty slot right of it is background.
  EXPECT_TRUE(allEqual(sheet(cv::Rect(2 * kGap + 40, y, 40, band + 20)), kContactBackground));
}

TEST(ContactSheet, FewerTilesThanColumnsNarrowsTheSheet) {
  const cv::Mat sheet = contactSheet({{"only", flat(4, 4, {1, 2, 3})}}, 5, 16);
  EXPECT_EQ(sheet.cols, 16 + 2 * kGap);
  EXPECT_EQ(sheet.rows, contactLabelBandPx(16) + 16 + 2 * kGap);
}

TEST(ContactSheet, TallestTileSetsTheRowHeight) {
  const cv::Mat sheet = contactSheet({{"", flat(10, 10, {9, 9, 9})}, {"", flat(20, 10, {7, 7, 7})}}, 2, 10);
  const int band = contactLabelBandPx(10);
  EXPECT_EQ(sheet.rows, band + 20 + 2 * kGap);
  // Below the shorter tile: background.
  EXPECT_TRUE(allEqual(sheet(cv::Rect(kGap, kGap + band + 10, 10, 10)), kContactBackground));
  EXPECT_TRUE(allEqual(sheet(cv::Rect(2 * kGap + 10, kGap + band, 10, 20)), {7, 7, 7}));
}

TEST(ContactSheet, LabelBandAboveEachTileHoldsItsText) {
  const cv::Mat img = flat(30, 60, {0, 0, 0});
  const cv::Mat sheet = contactSheet({{"parallax", img}, {"", img}}, 2, 60);
  const int band = contactLabelBandPx(60);
  const cv::Mat labelled = sheet(cv::Rect(kGap, kGap, 60, band));
  const cv::Mat unlabelled = sheet(cv::Rect(2 * kGap + 60, kGap, 60, band));
  EXPECT_GT(brightPixels(labelled), 20);
  EXPECT_TRUE(allEqual(unlabelled, {0, 0, 0}));  // documented: a black band
  // A label longer than the tile stays inside its cell: the gap column right of it is clean.
  const cv::Mat longSheet = contactSheet({{"a very long label indeed, much wider", img}, {"", img}}, 2, 60);
  EXPECT_TRUE(allEqual(longSheet(cv::Rect(kGap + 60, 0, kGap, longSheet.rows)), kContactBackground));
}

TEST(ContactSheet, EnlargesByNearestKeepingFlatColorsExact) {
  cv::Mat img(1, 2, CV_8UC3);
  img.at<cv::Vec3b>(0, 0) = {255, 0, 0};
  img.at<cv::Vec3b>(0, 1) = {0, 0, 255};
  const cv::Mat sheet = contactSheet({{"", img}}, 1, 8);  // 8 x 4
  const int top = kGap + contactLabelBandPx(8);
  EXPECT_TRUE(allEqual(sheet(cv::Rect(kGap, top, 4, 4)), {255, 0, 0}));
  EXPECT_TRUE(allEqual(sheet(cv::Rect(kGap + 4, top, 4, 4)), {0, 0, 255}));
}

TEST(ContactSheet, ShrinksByAreaAverage) {
  cv::Mat img(2, 4, CV_8UC1);
  for (int x = 0; x < 4; ++x) img.col(x).setTo(x % 2 ? 200 : 0);  // stripes average to 100
  const cv::Mat sheet = contactSheet({{"", img}}, 1, 2);          // 2 x 1
  EXPECT_TRUE(allEqual(sheet(cv::Rect(kGap, kGap + contactLabelBandPx(2), 2, 1)), {100, 100, 100}));
}

TEST(ContactSheet, TileConversionClampsFloatsMakesGreyAndDropsAlpha) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat f4(1, 3, CV_32FC4);
  f4.at<cv::Vec4f>(0, 0) = {1, 0.25f, -1, 0.3f};
  f4.at<cv::Vec4f>(0, 1) = {nan, 2, 0.5f, 1};
  f4.at<cv::Vec4f>(0, 2) = {0, 0, 0, 0};
  const cv::Mat rgb = contactTileRgb(f4);
  ASSERT_EQ(rgb.type(), CV_8UC3);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 64, 0));   // 0.25 * 255 = 63.75
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 255, 128));  // NaN -> 0, 2 -> 1, 127.5 -> 128
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 2), cv::Vec3b(0, 0, 0));      // alpha 0 is not applied
  EXPECT_EQ(contactTileRgb(cv::Mat(1, 1, CV_32F, cv::Scalar(0.5))).at<cv::Vec3b>(0, 0),
            cv::Vec3b(128, 128, 128));
  EXPECT_EQ(contactTileRgb(cv::Mat(1, 1, CV_8U, cv::Scalar(77))).at<cv::Vec3b>(0, 0),
            cv::Vec3b(77, 77, 77));
  EXPECT_EQ(contactTileRgb(cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3))).at<cv::Vec3b>(0, 0),
            cv::Vec3b(1, 2, 3));  // RGB order kept, no BGR swap
}

TEST(ContactSheet, RejectsBadInputNamingTheTile) {
  const cv::Mat ok = flat(2, 2, {0, 0, 0});
  EXPECT_THROW(contactSheet({}, 2, 10), std::invalid_argument);
  EXPECT_THROW(contactSheet({{"a", ok}}, 0, 10), std::invalid_argument);
  EXPECT_THROW(contactSheet({{"a", ok}}, 1, 0), std::invalid_argument);
  EXPECT_THROW(contactSheet({{"a", cv::Mat()}}, 1, 10), std::invalid_argument);
  EXPECT_THROW(contactSheet({{"a", cv::Mat(2, 2, CV_16UC3)}}, 1, 10), std::invalid_argument);
  try {
    contactSheet({{"a", ok}, {"depth", cv::Mat(2, 2, CV_32FC2)}}, 2, 10);
    ADD_FAILURE() << "a 2-channel tile was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("depth"), std::string::npos) << e.what();
  }
}

TEST(ContactSheet, OnePixelTilesDoNotCrash) {
  const cv::Mat px(1, 1, CV_32FC3, cv::Scalar(1, 0, 0));
  const cv::Mat tiny = contactSheet({{"source", px}}, 1, 1);
  EXPECT_EQ(tiny.size(), cv::Size(1 + 2 * kGap, contactLabelBandPx(1) + 1 + 2 * kGap));
  EXPECT_EQ(tiny.at<cv::Vec3b>(kGap + contactLabelBandPx(1), kGap), cv::Vec3b(255, 0, 0));
  const cv::Mat big = contactSheet({{"source", px}, {"depth", cv::Mat(1, 1, CV_8U, cv::Scalar(9))}}, 2, 64);
  EXPECT_EQ(big.size(), cv::Size(2 * 64 + 3 * kGap, contactLabelBandPx(64) + 64 + 2 * kGap));
  EXPECT_TRUE(allEqual(big(cv::Rect(2 * kGap + 64, kGap + contactLabelBandPx(64), 64, 64)), {9, 9, 9}));
}

}  // namespace
}  // namespace s3d

// Colour grading through a 3D LUT: the identity LUT is the identity, trilinear
// interpolation reproduces an affine grade exactly between nodes, an image is graded as its
// pixels one by one, and bad .cube files are errors that name the file and the line.
#include "render/post/color_lut.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>
#include <random>

#include "tests/temp_path.h"

namespace s3d {
namespace {

TEST(ColorLut, IdentityLutIsTheIdentity) {
  const ColorLut lut = identityLut(16);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  for (int i = 0; i < 2000; ++i) {
    const cv::Vec3f c(u(rng), u(rng), u(rng));
    const cv::Vec3f o = applyLut(lut, c);
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(o[k], c[k], 2e-6f) << c;
  }
  for (float e : {0.0f, 1.0f}) EXPECT_EQ(applyLut(lut, {e, e, e}), cv::Vec3f(e, e, e));
}

TEST(ColorLut, AnAffineGradeIsReproducedExactlyBetweenNodes) {
  ColorLut lut = identityLut(16);
  auto grade = [](cv::Vec3f c) { return cv::Vec3f(0.5f * c[0] + 0.2f * c[2], 0.1f + 0.8f * c[1], 0.3f * c[0] + 0.6f * c[1]); };
  for (cv::Vec3f& v : lut.table) v = grade(v);
  for (cv::Vec3f c : {cv::Vec3f(0.03f, 0.51f, 0.97f), cv::Vec3f(0.5f, 0.5f, 0.5f), cv::Vec3f(0.77f, 0.12f, 0.33f)}) {
    const cv::Vec3f o = applyLut(lut, c), want = grade(c);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(o[k], want[k], 1e-5f);
  }
}

TEST(ColorLut, OutOfRangeAndNaNInputsAreClampedNotPropagated) {
  const ColorLut lut = lookLut(1.2f, 0.8f, 0.5f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (cv::Vec3f c : {cv::Vec3f(-5, 2, 0.5f), cv::Vec3f(nan, 0.5f, std::numeric_limits<float>::infinity())}) {
    const cv::Vec3f o = applyLut(lut, c);
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(o[k] >= 0 && o[k] <= 1) << o;
  }
}

TEST(ColorLut, AnImageIsGradedExactlyAsItsPixelsOneByOne) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-0.2f, 1.2f);
  const float specials[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(), 0.0f, 1.0f, -0.0f, 1e-40f};
  for (const ColorLut& lut : {lookLut(1.2f, 0.8f, 0.5f, 33), identityLut(2), lookLut(0.9f, 1.3f, -1.0f, 5)}) {
    cv::Mat img(7, 61, CV_32FC3);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x)
        for (int k = 0; k < 3; ++k)
          img.at<cv::Vec3f>(y, x)[k] = (x + 3 * y + k) % 9 == 0 ? specials[(x + y + k) % 7] : u(rng);
    cv::Mat graded = img.clone();
    applyLut(graded, lut);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const cv::Vec3f want = applyLut(lut, img.at<cv::Vec3f>(y, x)), got = graded.at<cv::Vec3f>(y, x);
        for (int k = 0; k < 3; ++k)
          ASSERT_EQ(got[k], want[k]) << "size " << lut.size << " pixel " << x << "," << y << " input " << img.at<cv::Vec3f>(y, x);
      }
  }
}

TEST(ColorLut, CubeFileWithTooFewEntriesNamesTheFileAndLine) {
  const std::filesystem::path f = test::tempPath("s3d_lut", ".cube");
  {
    std::ofstream o(f);
    o << "TITLE \"x\"\nLUT_3D_SIZE 2\n0 0 0\n1 0 0\n0 1 0\n";
  }
  try {
    readCubeLut(f);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected 8 entries, got 3"), std::string::npos) << e.what();
  }
  {
    std::ofstream o(f);
    o << "LUT_3D_SIZE 2\n0 0 0\n1 0 zero\n";
  }
  try {
    readCubeLut(f);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  std::filesystem::remove(f);
}

TEST(ColorLut, CubeFileOfTheIdentityReadsAsTheIdentity) {
  const std::filesystem::path f = test::tempPath("s3d_lut_id", ".cube");
  {
    std::ofstream o(f);
    o << "# identity\nLUT_3D_SIZE 3\n";
    for (int b = 0; b < 3; ++b)
      for (int g = 0; g < 3; ++g)
        for (int r = 0; r < 3; ++r) o << r / 2.0 << " " << g / 2.0 << " " << b / 2.0 << "\n";
  }
  const ColorLut lut = readCubeLut(f);
  std::filesystem::remove(f);
  EXPECT_EQ(lut.size, 3);
  const cv::Vec3f o = applyLut(lut, {0.3f, 0.6f, 0.9f});
  EXPECT_NEAR(o[0], 0.3f, 1e-6f);
  EXPECT_NEAR(o[1], 0.6f, 1e-6f);
  EXPECT_NEAR(o[2], 0.9f, 1e-6f);
}

}  // namespace
}  // namespace s3d

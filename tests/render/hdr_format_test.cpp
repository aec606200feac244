// Whole-image HDR formats: names, stored types, agreement with the scalar codecs, in-place
// store, clamping of hostile values, and bit-identical results for 1 and 2 threads.
#include "render/hdr/hdr_format.h"

#include "render/hdr/float7e3.h"
#include "render/hdr/half16.h"
#include "render/hdr/luv.h"
#include "render/hdr/r11g11b10.h"
#include "render/hdr/rgbm.h"
#include "render/hdr/srgb8.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace s3d {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool sameBits(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  return true;
}

// Deterministic values spread over [1e-4, 1e3] per channel, log-uniform.
cv::Mat testImage(int w, int h) {
  cv::Mat img(h, w, CV_32FC3);
  std::uint32_t state = 12345;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        state = state * 1664525u + 1013904223u;
        img.at<cv::Vec3f>(y, x)[c] = static_cast<float>(1e-4 * std::pow(1e7, (state >> 8) / double(1 << 24)));
      }
  return img;
}

// Every finite value, plus NaN, inf, negatives, zeros, float denormals and huge values, in mixed channels.
cv::Mat hostileImage() {
  const float specials[] = {kNaN, kInf, -kInf, -1.0f, -0.0f, 0.0f, std::numeric_limits<float>::denorm_min(),
                            1e-30f, 31.9f, 70000.0f, 1e30f, FLT_MAX, 0.5f, 3.0f};
  constexpr int n = sizeof(specials) / sizeof(specials[0]);
  cv::Mat img(n, n * n, CV_32FC3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n * n; ++x) img.at<cv::Vec3f>(y, x) = cv::Vec3f(specials[y], specials[x / n], specials[x % n]);
  return img;
}

TEST(HdrFormat, NamesEveryFormatAsTheCliSpellsIt) {
  ASSERT_EQ(allHdrFormats().size(), 8u);
  const char* expected[] = {"float", "srgb8", "7e3", "r11g11b10", "16f", "rgbm", "logluv", "ps3luv"};
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(hdrFormatName(allHdrFormats()[i]), expected[i]);
}

TEST(HdrFormat, EncodesToTheDocumentedStoredTypes) {
  const cv::Mat img = testImage(5, 3);
  const std::pair<HdrFormat, int> expected[] = {
      {HdrFormat::Float32, CV_32FC3}, {HdrFormat::Srgb8, CV_8UC3}, {HdrFormat::Xbox7e3, CV_32SC1},
      {HdrFormat::R11G11B10, CV_32SC1}, {HdrFormat::Half16, CV_16UC3}, {HdrFormat::Rgbm, CV_8UC4},
      {HdrFormat::LogLuv, CV_8UC4}, {HdrFormat::Ps3Luv, CV_8UC4}};
  for (const auto& [format, type] : expected) {
    EXPECT_EQ(hdrStoredType(format), type) << hdrFormatName(format);
    const cv::Mat stored = encodeImage(img, format);
    EXPECT_EQ(stored.type(), type) << hdrFormatName(format);
    EXPECT_EQ(stored.size(), img.size());
    const cv::Mat back = decodeImage(stored, format);
    EXPECT_EQ(back.type(), CV_32FC3);
    EXPECT_EQ(back.size(), img.size());
  }
}

TEST(HdrFormat, ImagePixelsEqualTheScalarCodecs) {
  const cv::Mat img = testImage(7, 4);
  const cv::Mat e7 = encodeImage(img, HdrFormat::Xbox7e3), e11 = encodeImage(img, HdrFormat::R11G11B10),
                eh = encodeImage(img, HdrFormat::Half16), es = encodeImage(img, HdrFormat::Srgb8),
                em = encodeImage(img, HdrFormat::Rgbm), el = encodeImage(img, HdrFormat::LogLuv),
                ep = encodeImage(img, HdrFormat::Ps3Luv);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3f c = img.at<cv::Vec3f>(y, x);
      EXPECT_EQ(static_cast<std::uint32_t>(e7.at<std::int32_t>(y, x)), pack7e3(c));
      EXPECT_EQ(static_cast<std::uint32_t>(e11.at<std::int32_t>(y, x)), packR11G11B10(c));
      EXPECT_EQ(eh.at<cv::Vec3w>(y, x), cv::Vec3w(encodeHalf(c[0]), encodeHalf(c[1]), encodeHalf(c[2])));
      EXPECT_EQ(es.at<cv::Vec3b>(y, x), cv::Vec3b(encodeSrgb8(c[0]), encodeSrgb8(c[1]), encodeSrgb8(c[2])));
      EXPECT_EQ(em.at<cv::Vec4b>(y, x), encodeRgbm(c));
      EXPECT_EQ(el.at<cv::Vec4b>(y, x), encodeLogLuv(c));
      EXPECT_EQ(ep.at<cv::Vec4b>(y, x), encodePs3Luv(c));
    }
  EXPECT_TRUE(sameBits(encodeImage(img, HdrFormat::Float32), img));
}

TEST(HdrFormat, MaxLuminanceIsTheBrightestStoredWhite) {
  EXPECT_EQ(hdrFormatMaxLuminance(HdrFormat::Float32), std::numeric_limits<double>::infinity());
  EXPECT_NEAR(hdrFormatMaxLuminance(HdrFormat::Srgb8), 1.0, 1e-6);
  EXPECT_NEAR(hdrFormatMaxLuminance(HdrFormat::Xbox7e3), 31.875, 31.875 * 1e-6);
  EXPECT_NEAR(hdrFormatMaxLuminance(HdrFormat::R11G11B10), 0.9278 * 65024 + 0.0722 * 64512, 1e-2);
  EXPECT_NEAR(hdrFormatMaxLuminance(HdrFormat::Half16), 65504, 65504 * 1e-6);
  EXPECT_NEAR(hdrFormatMaxLuminance(HdrFormat::Rgbm), 6, 6e-6);
  EXPECT_NEAR(hdrFormatMaxLuminance(HdrFormat::Ps3Luv), 56.6, 1.0);  // 63.998 / 1.13, with the chroma cast
  EXPECT_GT(hdrFormatMaxLuminance(HdrFormat::LogLuv), 1e19);
}

TEST(HdrFormat, StoreThroughFormatEqualsDecodeOfEncode) {
  const cv::Mat img = testImage(31, 9);
  for (HdrFormat f : allHdrFormats()) {
    cv::Mat inPlace = img.clone();
    storeThroughFormat(inPlace, f);
    EXPECT_TRUE(sameBits(inPlace, decodeImage(encodeImage(img, f), f))) << hdrFormatName(f);
  }
  cv::Mat same = img.clone();
  storeThroughFormat(same, HdrFormat::Float32);
  EXPECT_TRUE(sameBits(same, img));
}

TEST(HdrFormat, StoresOnlyTheRoiOfASubImage) {
  cv::Mat big = testImage(20, 10);
  const cv::Mat original = big.clone();
  cv::Mat roi = big(cv::Rect(3, 2, 9, 5));
  storeThroughFormat(roi, HdrFormat::Xbox7e3);
  cv::Mat expected = original(cv::Rect(3, 2, 9, 5)).clone();
  storeThroughFormat(expected, HdrFormat::Xbox7e3);
  EXPECT_TRUE(sameBits(roi, expected));
  EXPECT_TRUE(sameBits(big.row(0), original.row(0)));  // outside the ROI untouched
}

// Above-range, negative, NaN and inf inputs: every format's output is finite, non-negative
// (half keeps the sign) and above-range values store the format's maximum, never 0.
TEST(HdrFormat, ClampsHostileValuesWithoutNaNOrWrap) {
  const cv::Mat img = hostileImage();
  const float maxOf[] = {0, 1.0f, k7e3Max, kFloat11Max, kHalfMax, kRgbmRange, 0, 0};
  for (HdrFormat f : allHdrFormats()) {
    if (f == HdrFormat::Float32) continue;
    cv::Mat out = img.clone();
    storeThroughFormat(out, f);
    for (int y = 0; y < out.rows; ++y)
      for (int x = 0; x < out.cols; ++x) {
        const cv::Vec3f in = img.at<cv::Vec3f>(y, x), o = out.at<cv::Vec3f>(y, x);
        for (int c = 0; c < 3; ++c) {
          ASSERT_TRUE(std::isfinite(o[c])) << hdrFormatName(f) << " input " << in;
          if (f != HdrFormat::Half16) {
            ASSERT_GE(o[c], 0.0f) << hdrFormatName(f) << " input " << in;
          }
          const float m = maxOf[static_cast<int>(f)];
          if (m > 0 && in[c] >= 70000.0f) {  // beyond every format's range
            const float expectMax = (f == HdrFormat::R11G11B10 && c == 2) ? kFloat10Max : m;
            ASSERT_EQ(o[c], expectMax) << hdrFormatName(f) << " channel " << c << " input " << in;
          }
        }
      }
  }
  cv::Mat half = img.clone();
  storeThroughFormat(half, HdrFormat::Half16);
  EXPECT_EQ(half.at<cv::Vec3f>(3, 0)[0], -1.0f);  // row 3 = -1: half keeps negatives
  EXPECT_EQ(half.at<cv::Vec3f>(2, 0)[0], -kHalfMax);  // -inf clamps to -65504
}

TEST(HdrFormat, IsBitIdenticalForOneAndTwoThreads) {
  const cv::Mat img = testImage(301, 97);
  for (HdrFormat f : allHdrFormats()) {
    cv::Mat enc1, enc2, st1 = img.clone(), st2 = img.clone();
    {
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      enc1 = encodeImage(img, f);
      storeThroughFormat(st1, f);
    }
    {
      tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
      enc2 = encodeImage(img, f);
      storeThroughFormat(st2, f);
    }
    EXPECT_TRUE(sameBits(enc1, enc2)) << hdrFormatName(f);
    EXPECT_TRUE(sameBits(st1, st2)) << hdrFormatName(f);
  }
}

TEST(HdrFormat, RejectsBadImages) {
  EXPECT_THROW(encodeImage(cv::Mat(), HdrFormat::Xbox7e3), std::invalid_argument);
  EXPECT_THROW(encodeImage(cv::Mat(4, 4, CV_32FC4, cv::Scalar::all(0)), HdrFormat::Xbox7e3), std::invalid_argument);
  EXPECT_THROW(encodeImage(cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(0)), HdrFormat::Float32), std::invalid_argument);
  const cv::Mat words = encodeImage(testImage(4, 4), HdrFormat::Xbox7e3);
  EXPECT_NO_THROW(decodeImage(words, HdrFormat::R11G11B10));  // same stored type: decodes (differently)
  EXPECT_THROW(decodeImage(words, HdrFormat::Rgbm), std::invalid_argument);
  EXPECT_THROW(decodeImage(cv::Mat(), HdrFormat::Rgbm), std::invalid_argument);
  cv::Mat wrong(4, 4, CV_32FC1, cv::Scalar::all(0));
  EXPECT_THROW(storeThroughFormat(wrong, HdrFormat::Half16), std::invalid_argument);
  try {
    decodeImage(words, HdrFormat::LogLuv);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("logluv"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace s3d

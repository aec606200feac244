// Y'CbCr <-> R'G'B' in one pass: the matrices' known codes, the ranges, chroma siting, deeper
// samples, clamping, and round trips within the codes' quantization.
#include "io/yuv_conversion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace s3d {
namespace {

// Owned planes for a picture of w x h with a format's chroma size.
struct Planes {
  std::vector<uint16_t> y, u, v;  // deeper formats
  std::vector<uint8_t> y8, u8, v8;  // 8-bit formats
  int w, h, cw, ch, bits;
  YuvPlanes view;
  Planes(int width, int height, const YuvFormat& f) : w(width), h(height), bits(f.bits) {
    cw = (w + (1 << f.chromaShiftX) - 1) >> f.chromaShiftX;
    ch = (h + (1 << f.chromaShiftY) - 1) >> f.chromaShiftY;
    if (bits == 8) {
      y8.assign(size_t(w * h), 0);
      u8.assign(size_t(cw * ch), 0);
      v8.assign(size_t(cw * ch), 0);
      view.data = {y8.data(), u8.data(), v8.data()};
      view.stride = {w, cw, cw};
    } else {
      y.assign(size_t(w * h), 0);
      u.assign(size_t(cw * ch), 0);
      v.assign(size_t(cw * ch), 0);
      view.data = {reinterpret_cast<uint8_t*>(y.data()), reinterpret_cast<uint8_t*>(u.data()),
                   reinterpret_cast<uint8_t*>(v.data())};
      view.stride = {2 * w, 2 * cw, 2 * cw};
    }
  }
  int Y(int x, int yy) const { return bits == 8 ? y8[size_t(yy * w + x)] : y[size_t(yy * w + x)]; }
  int U(int j, int i) const { return bits == 8 ? u8[size_t(i * cw + j)] : u[size_t(i * cw + j)]; }
  int V(int j, int i) const { return bits == 8 ? v8[size_t(i * cw + j)] : v[size_t(i * cw + j)]; }
  static void set(std::vector<uint8_t>& a, std::vector<uint16_t>& b, size_t i, int bits, int c) {
    if (bits == 8)
      a[i] = uint8_t(c);
    else
      b[i] = uint16_t(c);
  }
  void setY(int x, int yy, int c) { set(y8, y, size_t(yy * w + x), bits, c); }
  void setU(int j, int i, int c) { set(u8, u, size_t(i * cw + j), bits, c); }
  void setV(int j, int i, int c) { set(v8, v, size_t(i * cw + j), bits, c); }
};

YuvFormat format444(int bits = 8) {
  YuvFormat f;
  f.bits = bits;
  f.chromaShiftX = f.chromaShiftY = 0;
  return f;
}

cv::Mat solid(int w, int h, cv::Vec3f rgb) { return cv::Mat(h, w, CV_32FC3, cv::Scalar(rgb[0], rgb[1], rgb[2])); }

TEST(YuvConversion, Bt709PrimariesGiveTheirKnownLimitedRangeCodes) {
  const YuvFormat f = format444();
  const YuvCoding bt709;  // 0.2126, 0.0722, limited
  // (Y, Cb, Cr) of 100% red, green, blue, white and black in BT.709 limited range.
  const std::vector<std::pair<cv::Vec3f, cv::Vec3i>> cases = {
      {{1, 0, 0}, {63, 102, 240}}, {{0, 1, 0}, {173, 42, 26}}, {{0, 0, 1}, {32, 240, 118}},
      {{1, 1, 1}, {235, 128, 128}}, {{0, 0, 0}, {16, 128, 128}}};
  for (const auto& [rgb, codes] : cases) {
    Planes p(4, 2, f);
    rgbToYuv(solid(4, 2, rgb), f, bt709, p.view);
    EXPECT_EQ(p.Y(1, 1), codes[0]) << rgb;
    EXPECT_EQ(p.U(1, 1), codes[1]) << rgb;
    EXPECT_EQ(p.V(1, 1), codes[2]) << rgb;
  }
}

TEST(YuvConversion, FullRangeSpansAllCodes) {
  const YuvFormat f = format444();
  YuvCoding full;
  full.fullRange = true;
  Planes p(2, 2, f);
  rgbToYuv(solid(2, 2, {1, 1, 1}), f, full, p.view);
  EXPECT_EQ(p.Y(0, 0), 255);
  rgbToYuv(solid(2, 2, {0, 0, 1}), f, full, p.view);
  EXPECT_EQ(p.U(0, 0), 255);  // 128 + 255 * 0.5, clamped to the top code
  cv::Mat back;
  rgbToYuv(solid(2, 2, {0.5f, 0.5f, 0.5f}), f, full, p.view);
  EXPECT_EQ(p.Y(0, 0), 128);
  yuvToRgb(p.view, {2, 2}, f, full, back);
  EXPECT_NEAR(back.at<cv::Vec3f>(0, 0)[1], 128.f / 255.f, 1e-6);
}

TEST(YuvConversion, NanAndOutOfRangeValuesAreClampedFirst) {
  const YuvFormat f = format444();
  Planes p(2, 1, f);
  cv::Mat rgb(1, 2, CV_32FC3);
  rgb.at<cv::Vec3f>(0, 0) = {NAN, NAN, NAN};
  rgb.at<cv::Vec3f>(0, 1) = {7.f, 7.f, 7.f};
  rgbToYuv(rgb, f, YuvCoding{}, p.view);
  EXPECT_EQ(p.Y(0, 0), 16);
  EXPECT_EQ(p.Y(1, 0), 235);
  EXPECT_EQ(p.U(0, 0), 128);
  EXPECT_EQ(p.U(1, 0), 128);
}

// Decoding never leaves [0, 1] (a code outside the nominal range is clamped) and gives grey
// exactly for neutral chroma.
TEST(YuvConversion, DecodedValuesStayInTheUnitRange) {
  const YuvFormat f = format444();
  Planes p(3, 1, f);
  const int ys[] = {0, 126, 255};
  for (int x = 0; x < 3; ++x) {
    p.setY(x, 0, ys[x]);
    p.setU(x, 0, x == 1 ? 128 : 255);
    p.setV(x, 0, x == 1 ? 128 : 0);
  }
  cv::Mat rgb;
  yuvToRgb(p.view, {3, 1}, f, YuvCoding{}, rgb);
  for (int x = 0; x < 3; ++x)
    for (int c = 0; c < 3; ++c) {
      const float v = rgb.at<cv::Vec3f>(0, x)[c];
      EXPECT_GE(v, 0.f);
      EXPECT_LE(v, 1.f);
    }
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(rgb.at<cv::Vec3f>(0, 1)[c], (126.f - 16.f) / 219.f, 1e-6);
}

// A round trip without subsampling is within the quantization of the codes: half a luma code
// plus the chroma's half code through the largest matrix weight (2 (1 - kb) for blue).
TEST(YuvConversion, RoundTripIsWithinTheCodesQuantization) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.02f, 0.98f);
  cv::Mat rgb(16, 32, CV_32FC3);
  for (int y = 0; y < rgb.rows; ++y)
    for (int x = 0; x < rgb.cols; ++x) rgb.at<cv::Vec3f>(y, x) = {u(rng), u(rng), u(rng)};
  for (const int bits : {8, 10, 16}) {
    const YuvFormat f = format444(bits);
    const double unit = std::ldexp(1.0, bits - 8);
    const double bound = 0.5 / (219 * unit) + 2 * (1 - 0.0722) * 0.5 / (224 * unit) + 1e-6;
    Planes p(32, 16, f);
    rgbToYuv(rgb, f, YuvCoding{}, p.view);
    cv::Mat back;
    yuvToRgb(p.view, {32, 16}, f, YuvCoding{}, back);
    EXPECT_LE(cv::norm(back, rgb, cv::NORM_INF), bound) << bits << " bits";
    EXPECT_GT(cv::norm(back, rgb, cv::NORM_INF), bound / 20) << bits << " bits: codes are quantized";
  }
}

// 4:2:0 cosited (video's default): luma column 2j shows chroma sample j, column 2j + 1 the
// mean of samples j and j + 1; down, chroma sits midway between rows 2i and 2i + 1, so row
// 2i + 1 weighs sample i by 3/4 and i + 1 by 1/4. Blue carries Cb alone: B = Y + 2 (1 - kb) Cb.
TEST(YuvConversion, SubsampledChromaIsInterpolatedAtItsSiting) {
  YuvFormat f;  // 4:2:0, cosited across, centred down
  Planes p(8, 4, f);
  for (int yy = 0; yy < 4; ++yy)
    for (int x = 0; x < 8; ++x) p.setY(x, yy, 16);  // black luma: B is the chroma term alone
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 4; ++j) {
      p.setU(j, i, 128 + 20 * j + 40 * i);
      p.setV(j, i, 128);
    }
  cv::Mat rgb;
  yuvToRgb(p.view, {8, 4}, f, YuvCoding{}, rgb);
  auto blueOf = [](double cbCode) { return std::clamp(2 * (1 - 0.0722) * (cbCode - 128) / 224, 0.0, 1.0); };
  auto cbAt = [&](double j, double i) {  // bilinear in the chroma samples, clamped indices
    auto s = [&](int jj, int ii) { return double(p.U(std::clamp(jj, 0, 3), std::clamp(ii, 0, 1))); };
    const int j0 = int(std::floor(j)), i0 = int(std::floor(i));
    const double tj = j - j0, ti = i - i0;
    return (1 - ti) * ((1 - tj) * s(j0, i0) + tj * s(j0 + 1, i0)) + ti * ((1 - tj) * s(j0, i0 + 1) + tj * s(j0 + 1, i0 + 1));
  };
  for (int yy = 0; yy < 4; ++yy)
    for (int x = 0; x < 8; ++x) {
      const double i = std::max(0.0, yy / 2.0 - 0.25), j = x / 2.0;
      EXPECT_NEAR(rgb.at<cv::Vec3f>(yy, x)[2], blueOf(cbAt(j, i)), 2e-6) << x << ", " << yy;
    }
  // Centred across (JPEG): column 2j sits a quarter sample left of sample j.
  f.cositedX = false;
  yuvToRgb(p.view, {8, 4}, f, YuvCoding{}, rgb);
  for (int x = 1; x < 7; ++x)
    EXPECT_NEAR(rgb.at<cv::Vec3f>(0, x)[2], blueOf(cbAt(x / 2.0 - 0.25, 0)), 2e-6) << x;
}

// Encoding 4:2:0 cosited weighs columns 2j-1, 2j, 2j+1 by 1/4, 1/2, 1/4 and rows 2i, 2i+1 by
// halves: a blue column at x = 3 (odd) reaches samples 1 and 2 at a quarter each, no other.
TEST(YuvConversion, SubsampledChromaIsTheMeanOverItsFootprint) {
  const YuvFormat f;  // 4:2:0 cosited
  cv::Mat rgb = solid(8, 2, {0, 0, 0});
  for (int y = 0; y < 2; ++y) rgb.at<cv::Vec3f>(y, 3) = {0, 0, 1};  // column 3: between samples 1 and 2
  Planes p(8, 2, f);
  rgbToYuv(rgb, f, YuvCoding{}, p.view);
  const double cbBlue = (1 - 0.0722) / (2 * (1 - 0.0722));  // Cb of pure blue: 0.5
  auto code = [](double cb) { return int(std::floor(128 + 224 * cb + 0.5)); };
  EXPECT_EQ(p.U(0, 0), 128);
  EXPECT_EQ(p.U(1, 0), code(0.25 * cbBlue));  // column 3 is 2j + 1 of sample 1
  EXPECT_EQ(p.U(2, 0), code(0.25 * cbBlue));  // and 2j - 1 of sample 2
  EXPECT_EQ(p.U(3, 0), 128);
}

TEST(YuvConversion, TenBitCodesAreFourTimesTheEightBitOnes) {
  const YuvFormat f8 = format444(8), f10 = format444(10);
  Planes p8(2, 1, f8), p10(2, 1, f10);
  rgbToYuv(solid(2, 1, {1, 1, 1}), f10, YuvCoding{}, p10.view);
  EXPECT_EQ(p10.Y(0, 0), 940);
  EXPECT_EQ(p10.U(0, 0), 512);
  rgbToYuv(solid(2, 1, {0, 0, 0}), f10, YuvCoding{}, p10.view);
  EXPECT_EQ(p10.Y(0, 0), 64);
}

}  // namespace
}  // namespace s3d

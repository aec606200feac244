// The 16F store that follows shading: roundTripHalf (the vectorized path of
// storeThroughFormat) gives decodeHalf(encodeHalf(x)) bit for bit, and decodeHalf is exact.
#include "render/hdr/half16.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>

#include "render/hdr/hdr_format.h"

namespace s3d {
namespace {

std::uint32_t bits(float f) { return std::bit_cast<std::uint32_t>(f); }

TEST(ShadeHalfStore, DecodeIsExactForEveryCode) {
  for (std::uint32_t h = 0; h < 0x10000u; ++h) {
    const int e = (h >> 10) & 0x1F, m = h & 0x3FF;
    const float got = decodeHalf(std::uint16_t(h));
    if (e == 31) {
      EXPECT_TRUE(m == 0 ? std::isinf(got) : std::isnan(got)) << h;
      continue;
    }
    const double mag = e == 0 ? std::ldexp(double(m), -24) : std::ldexp(1.0 + m / 1024.0, e - 15);
    ASSERT_EQ(bits(got), bits(float((h & 0x8000u) ? -mag : mag))) << "half " << h;
  }
}

TEST(ShadeHalfStore, RoundTripMatchesEncodeDecodeBitForBit) {
  // Every 2^32 float pattern would take a minute; a stride prime to every bit field covers all
  // exponents and both signs, plus the boundaries where the rounding paths meet.
  std::vector<float> values;
  for (std::uint64_t u = 0; u < (1ull << 32); u += 4099) values.push_back(std::bit_cast<float>(std::uint32_t(u)));
  for (std::uint32_t edge : {0x33000000u, 0x38800000u, 0x477FE000u, 0x477FF000u, 0x7F800000u})
    for (std::uint32_t d = 0; d < 64; ++d)
      for (std::uint32_t sign : {0u, 0x80000000u}) {
        values.push_back(std::bit_cast<float>((edge - 32 + d) | sign));
        values.push_back(std::bit_cast<float>(((edge & ~0x1FFFu) + 0x1000u) | sign));  // ties
      }
  values.push_back(std::numeric_limits<float>::quiet_NaN());
  values.push_back(-std::numeric_limits<float>::quiet_NaN());
  std::vector<float> got = values;
  roundTripHalf(got.data(), got.size());
  std::vector<float> tail = values;  // lengths that are not a multiple of 4 end in the scalar path
  for (std::size_t i = 0; i + 3 <= tail.size(); i += 3) roundTripHalf(tail.data() + i, 3);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const float want = decodeHalf(encodeHalf(values[i]));
    ASSERT_EQ(bits(got[i]), bits(want)) << std::hex << "float bits " << bits(values[i]);
    if (i + 3 <= tail.size() - tail.size() % 3) {
      ASSERT_EQ(bits(tail[i]), bits(want)) << std::hex << bits(values[i]);
    }
  }
}

TEST(ShadeHalfStore, StoreThroughFormatUsesTheSameBits) {
  cv::Mat img(3, 7, CV_32FC3);  // 21 floats a row: vector body and scalar tail
  cv::randn(img, 0, 3e4);
  img.at<cv::Vec3f>(1, 2) = {std::numeric_limits<float>::infinity(), 1e-7f, -70000.0f};
  cv::Mat stored = img.clone();
  storeThroughFormat(stored, HdrFormat::Half16);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols * 3; ++x)
      ASSERT_EQ(bits(stored.ptr<float>(y)[x]), bits(decodeHalf(encodeHalf(img.ptr<float>(y)[x])))) << y << "," << x;
}

}  // namespace
}  // namespace s3d

// Whole-image encode/decode: one row kernel templated on a per-format codec (the pixel
// functions of the format files), dispatched once per image, rows in parallel.
#include "render/hdr/hdr_format.h"

#include "render/hdr/exposure.h"
#include "render/hdr/float7e3.h"
#include "render/hdr/half16.h"
#include "render/hdr/luv.h"
#include "render/hdr/r11g11b10.h"
#include "render/hdr/rgbm.h"
#include "render/hdr/srgb8.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cfloat>
#include <limits>
#include <stdexcept>
#include <string>

namespace s3d {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr std::array<HdrFormat, 8> kFormats = {HdrFormat::Float32, HdrFormat::Srgb8,     HdrFormat::Xbox7e3,
                                               HdrFormat::R11G11B10, HdrFormat::Half16, HdrFormat::Rgbm,
                                               HdrFormat::LogLuv,  HdrFormat::Ps3Luv};
constexpr std::array<std::string_view, 8> kNames = {"float", "srgb8", "7e3",    "r11g11b10",
                                                    "16f",   "rgbm",  "logluv", "ps3luv"};

struct Float32Codec {
  using Stored = cv::Vec3f;
  static constexpr int kType = CV_32FC3;
  static Stored encode(const cv::Vec3f& c) { return c; }
  static cv::Vec3f decode(const Stored& s) { return s; }
};
struct Srgb8Codec {
  using Stored = cv::Vec3b;
  static constexpr int kType = CV_8UC3;
  static Stored encode(const cv::Vec3f& c) { return {encodeSrgb8(c[0]), encodeSrgb8(c[1]), encodeSrgb8(c[2])}; }
  static cv::Vec3f decode(const Stored& s) { return {decodeSrgb8(s[0]), decodeSrgb8(s[1]), decodeSrgb8(s[2])}; }
};
struct Xbox7e3Codec {
  using Stored = std::int32_t;
  static constexpr int kType = CV_32SC1;
  static Stored encode(const cv::Vec3f& c) { return static_cast<std::int32_t>(pack7e3(c)); }
  static cv::Vec3f decode(Stored s) { return unpack7e3(static_cast<std::uint32_t>(s)); }
};
struct R11G11B10Codec {
  using Stored = std::int32_t;
  static constexpr int kType = CV_32SC1;
  static Stored encode(const cv::Vec3f& c) { return static_cast<std::int32_t>(packR11G11B10(c)); }
  static cv::Vec3f decode(Stored s) { return unpackR11G11B10(static_cast<std::uint32_t>(s)); }
};
struct Half16Codec {
  using Stored = cv::Vec3w;
  static constexpr int kType = CV_16UC3;
  static Stored encode(const cv::Vec3f& c) { return {encodeHalf(c[0]), encodeHalf(c[1]), encodeHalf(c[2])}; }
  static cv::Vec3f decode(const Stored& s) { return {decodeHalf(s[0]), decodeHalf(s[1]), decodeHalf(s[2])}; }
};
struct RgbmCodec {
  using Stored = cv::Vec4b;
  static constexpr int kType = CV_8UC4;
  static Stored encode(const cv::Vec3f& c) { return encodeRgbm(c); }
  static cv::Vec3f decode(const Stored& s) { return decodeRgbm(s); }
};
struct LogLuvCodec {
  using Stored = cv::Vec4b;
  static constexpr int kType = CV_8UC4;
  static Stored encode(const cv::Vec3f& c) { return encodeLogLuv(c); }
  static cv::Vec3f decode(const Stored& s) { return decodeLogLuv(s); }
};
struct Ps3LuvCodec {
  using Stored = cv::Vec4b;
  static constexpr int kType = CV_8UC4;
  static Stored encode(const cv::Vec3f& c) { return encodePs3Luv(c); }
  static cv::Vec3f decode(const Stored& s) { return decodePs3Luv(s); }
};

template <class Fn>
decltype(auto) withCodec(HdrFormat format, Fn&& fn) {
  switch (format) {
    case HdrFormat::Float32: return fn(Float32Codec{});
    case HdrFormat::Srgb8: return fn(Srgb8Codec{});
    case HdrFormat::Xbox7e3: return fn(Xbox7e3Codec{});
    case HdrFormat::R11G11B10: return fn(R11G11B10Codec{});
    case HdrFormat::Half16: return fn(Half16Codec{});
    case HdrFormat::Rgbm: return fn(RgbmCodec{});
    case HdrFormat::LogLuv: return fn(LogLuvCodec{});
    case HdrFormat::Ps3Luv: return fn(Ps3LuvCodec{});
  }
  throw std::invalid_argument("unknown HdrFormat value " + std::to_string(static_cast<int>(format)));
}

// Applies rowFn(y) to every row, rows in parallel (each row is independent).
template <class RowFn>
void forEachRow(int rows, const RowFn& rowFn) {
  tbb::parallel_for(tbb::blocked_range<int>(0, rows), [&](const tbb::blocked_range<int>& range) {
    for (int y = range.begin(); y != range.end(); ++y) rowFn(y);
  });
}

void requireLinearRgb(const cv::Mat& image, const char* what) {
  if (image.empty()) throw std::invalid_argument(std::string(what) + ": the image is empty");
  if (image.type() != CV_32FC3)
    throw std::invalid_argument(std::string(what) + ": expected a CV_32FC3 linear RGB image, got type " +
                                cv::typeToString(image.type()));
}

}  // namespace

std::span<const HdrFormat> allHdrFormats() { return kFormats; }

std::string_view hdrFormatName(HdrFormat format) {
  for (std::size_t i = 0; i < kFormats.size(); ++i)
    if (kFormats[i] == format) return kNames[i];
  throw std::invalid_argument("unknown HdrFormat value " + std::to_string(static_cast<int>(format)));
}

int hdrStoredType(HdrFormat format) {
  return withCodec(format, []<class Codec>(Codec) { return Codec::kType; });
}

double hdrFormatMaxLuminance(HdrFormat format) {
  if (format == HdrFormat::Float32) return kInf;
  return withCodec(format, []<class Codec>(Codec) {
    return luminance(Codec::decode(Codec::encode(cv::Vec3f(FLT_MAX, FLT_MAX, FLT_MAX))));
  });
}

cv::Mat encodeImage(const cv::Mat& linearRgb, HdrFormat format) {
  requireLinearRgb(linearRgb, "encodeImage");
  return withCodec(format, [&]<class Codec>(Codec) {
    cv::Mat stored(linearRgb.size(), Codec::kType);
    forEachRow(linearRgb.rows, [&](int y) {
      const auto* src = linearRgb.ptr<cv::Vec3f>(y);
      auto* dst = stored.ptr<typename Codec::Stored>(y);
      for (int x = 0; x < linearRgb.cols; ++x) dst[x] = Codec::encode(src[x]);
    });
    return stored;
  });
}

cv::Mat decodeImage(const cv::Mat& stored, HdrFormat format) {
  if (stored.empty()) throw std::invalid_argument("decodeImage: the stored image is empty");
  return withCodec(format, [&]<class Codec>(Codec) {
    if (stored.type() != Codec::kType)
      throw std::invalid_argument("decodeImage: format " + std::string(hdrFormatName(format)) + " is stored as " +
                                  cv::typeToString(Codec::kType) + ", got " + cv::typeToString(stored.type()));
    cv::Mat linear(stored.size(), CV_32FC3);
    forEachRow(stored.rows, [&](int y) {
      const auto* src = stored.ptr<typename Codec::Stored>(y);
      auto* dst = linear.ptr<cv::Vec3f>(y);
      for (int x = 0; x < stored.cols; ++x) dst[x] = Codec::decode(src[x]);
    });
    return linear;
  });
}

void storeThroughFormat(cv::Mat& linearRgb, HdrFormat format) {
  requireLinearRgb(linearRgb, "storeThroughFormat");
  if (format == HdrFormat::Float32) return;
  if (format == HdrFormat::Half16) {  // the default target: a vectorized round trip, same bits
    forEachRow(linearRgb.rows, [&](int y) { roundTripHalf(linearRgb.ptr<float>(y), std::size_t(linearRgb.cols) * 3); });
    return;
  }
  withCodec(format, [&]<class Codec>(Codec) {
    forEachRow(linearRgb.rows, [&](int y) {
      auto* row = linearRgb.ptr<cv::Vec3f>(y);
      for (int x = 0; x < linearRgb.cols; ++x) row[x] = Codec::decode(Codec::encode(row[x]));
    });
  });
}

}  // namespace s3d

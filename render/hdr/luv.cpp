// LogLuv 32 (Ward's LogLuv with Ericson's folded matrix and split-byte log luminance) and the
// Cars 2 talk's PS3Luv (same chroma, sqrt luminance in 3.13 fixed point). Computed in double,
// stored as a UNORM8 target stores (round to nearest, saturate).
#include "render/hdr/luv.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace s3d {

namespace {

struct Folded {
  double xHat, y, dHat;
};

double sanitize(float c) { return c > 0 ? std::min(double(c), double(FLT_MAX)) : 0.0; }  // NaN -> 0

// Ward's RGB->XYZ with u' = 4X/(X+15Y+3Z), v' = 9Y/(X+15Y+3Z) and the /0.62 folded in.
Folded toFolded(const cv::Vec3f& rgb) {
  const double r = sanitize(rgb[0]), g = sanitize(rgb[1]), b = sanitize(rgb[2]);
  const auto& m = kLuvFolded;
  return {m[0][0] * r + m[0][1] * g + m[0][2] * b, m[1][0] * r + m[1][1] * g + m[1][2] * b,
          m[2][0] * r + m[2][1] * g + m[2][2] * b};
}

cv::Vec3f fromFolded(double xHat, double y, double dHat) {
  const auto& m = kLuvFoldedInverse;
  const double r = m[0][0] * xHat + m[0][1] * y + m[0][2] * dHat;
  const double g = m[1][0] * xHat + m[1][1] * y + m[1][2] * dHat;
  const double b = m[2][0] * xHat + m[2][1] * y + m[2][2] * dHat;
  return {static_cast<float>(std::max(r, 0.0)), static_cast<float>(std::max(g, 0.0)),
          static_cast<float>(std::max(b, 0.0))};
}

std::uint8_t unorm8(double v) { return static_cast<std::uint8_t>(std::floor(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5)); }

// (u, v) bytes of the chroma, after clamping X^, Y, D^ to >= 1e-6.
void encodeChroma(const Folded& f, std::uint8_t& u, std::uint8_t& v) {
  const double xHat = std::max(f.xHat, 1e-6), y = std::max(f.y, 1e-6), dHat = std::max(f.dHat, 1e-6);
  u = unorm8(xHat / dHat);
  v = unorm8(y / dHat);
}

// Y and the chroma bytes back to RGB: D^ = Y/v, X^ = u*D^.
cv::Vec3f decodeChroma(double y, std::uint8_t uCode, std::uint8_t vCode) {
  if (vCode == 0) return {0, 0, 0};
  const double dHat = y / (vCode / 255.0);
  return fromFolded((uCode / 255.0) * dHat, y, dHat);
}

}  // namespace

double wardLuminance(const cv::Vec3f& rgb) { return toFolded(rgb).y; }

cv::Vec4b encodeLogLuv(const cv::Vec3f& rgb) {
  const Folded f = toFolded(rgb);
  cv::Vec4b out;
  encodeChroma(f, out[0], out[1]);
  // Le below 256 keeps z <= 1; the largest Le stored is 256 (bytes 255, 255), Y = 2^64.5.
  const double le = std::min(2.0 * std::log2(std::max(f.y, 1e-6)) + 127.0, 256.0 - 1e-9);
  const double w = le - std::floor(le);
  const double z = (le - std::floor(255.0 * w) / 255.0) / 255.0;
  out[2] = unorm8(z);
  out[3] = unorm8(w);
  return out;
}

double logLuvLuminance(const cv::Vec4b& luv) {
  const double le = luv[2] + luv[3] / 255.0;  // 255*z + w with z = z8/255, w = w8/255
  return std::exp2((le - 127.0) / 2.0);
}

cv::Vec3f decodeLogLuv(const cv::Vec4b& luv) { return decodeChroma(logLuvLuminance(luv), luv[0], luv[1]); }

cv::Vec4b encodePs3Luv(const cv::Vec3f& rgb) {
  const Folded f = toFolded(rgb);
  cv::Vec4b out;
  encodeChroma(f, out[0], out[1]);
  const double q = std::min(65535.0, std::floor(8192.0 * std::sqrt(f.y) + 0.5));
  const auto qi = static_cast<unsigned>(q);
  out[2] = static_cast<std::uint8_t>(qi >> 8);
  out[3] = static_cast<std::uint8_t>(qi & 0xFFu);
  return out;
}

double ps3LuvLuminance(const cv::Vec4b& luv) {
  const double sqrtY = (luv[2] * 256.0 + luv[3]) / 8192.0;
  return sqrtY * sqrtY;
}

cv::Vec3f decodePs3Luv(const cv::Vec4b& luv) { return decodeChroma(ps3LuvLuminance(luv), luv[0], luv[1]); }

}  // namespace s3d

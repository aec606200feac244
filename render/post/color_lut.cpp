#include "render/post/color_lut.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace s3d {

ColorLut identityLut(int size) {
  ColorLut lut;
  lut.size = size;
  lut.table.resize(std::size_t(size) * size * size);
  const float inv = 1.0f / float(size - 1);
  for (int b = 0; b < size; ++b)
    for (int g = 0; g < size; ++g)
      for (int r = 0; r < size; ++r) lut.table[std::size_t(r + size * (g + size * b))] = {r * inv, g * inv, b * inv};
  return lut;
}

ColorLut lookLut(float contrast, float saturation, float warmth, int size) {
  ColorLut lut = identityLut(size);
  for (cv::Vec3f& c : lut.table) {
    const float luma = 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2];
    cv::Vec3f o;
    for (int k = 0; k < 3; ++k) o[k] = luma + saturation * (c[k] - luma);
    for (int k = 0; k < 3; ++k) o[k] = 0.5f + contrast * (o[k] - 0.5f);
    o[0] += 0.05f * warmth;
    o[2] -= 0.05f * warmth;
    for (int k = 0; k < 3; ++k) c[k] = std::clamp(o[k], 0.0f, 1.0f);
  }
  return lut;
}

ColorLut readCubeLut(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the LUT file");
  ColorLut lut;
  lut.size = 0;
  std::string line;
  int lineNo = 0;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(file.string() + ": line " + std::to_string(lineNo) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++lineNo;
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word) || word[0] == '#') continue;
    if (word == "TITLE" || word == "DOMAIN_MIN" || word == "DOMAIN_MAX") continue;
    if (word == "LUT_1D_SIZE") fail("a 1D LUT; expected LUT_3D_SIZE");
    if (word == "LUT_3D_SIZE") {
      if (!(ls >> lut.size) || lut.size < 2 || lut.size > 256) fail("LUT_3D_SIZE must be in [2, 256]");
      continue;
    }
    if (lut.size == 0) fail("data before LUT_3D_SIZE");
    cv::Vec3f v;
    std::istringstream vs(line);
    if (!(vs >> v[0] >> v[1] >> v[2]) || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
      fail("expected three numbers");
    lut.table.push_back(v);
  }
  if (lut.size == 0) fail("no LUT_3D_SIZE");
  if (lut.table.size() != std::size_t(lut.size) * lut.size * lut.size)
    fail("expected " + std::to_string(lut.size * lut.size * lut.size) + " entries, got " + std::to_string(lut.table.size()));
  return lut;
}

cv::Vec3f applyLut(const ColorLut& lut, cv::Vec3f c) {
  const int n = lut.size;
  int i0[3];
  float t[3];
  for (int k = 0; k < 3; ++k) {
    const float v = std::isnan(c[k]) ? 0.0f : std::clamp(c[k], 0.0f, 1.0f) * float(n - 1);
    i0[k] = std::min(int(v), n - 2);
    t[k] = v - float(i0[k]);
  }
  auto at = [&](int dr, int dg, int db) -> const cv::Vec3f& {
    return lut.table[std::size_t((i0[0] + dr) + n * ((i0[1] + dg) + n * (i0[2] + db)))];
  };
  cv::Vec3f out(0, 0, 0);
  for (int k = 0; k < 8; ++k) {
    const int dr = k & 1, dg = (k >> 1) & 1, db = k >> 2;
    const float w = (dr ? t[0] : 1 - t[0]) * (dg ? t[1] : 1 - t[1]) * (db ? t[2] : 1 - t[2]);
    out += w * at(dr, dg, db);
  }
  return out;
}

void applyLut(cv::Mat& rgb, const ColorLut& lut) {
  CV_Assert(rgb.type() == CV_32FC3 && lut.size >= 2 && lut.table.size() == std::size_t(lut.size) * lut.size * lut.size);
  tbb::parallel_for(0, rgb.rows, [&](int y) {
    cv::Vec3f* p = rgb.ptr<cv::Vec3f>(y);
    for (int x = 0; x < rgb.cols; ++x) p[x] = applyLut(lut, p[x]);
  });
}

}  // namespace s3d

#include "render/post/color_lut.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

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

namespace {

// The cell of c (clamped to [0, 1], NaN as 0) in a LUT of n nodes an axis: the index of its
// first entry, and the weights along red, green and blue. scale = n - 1.
inline std::size_t cellOf(const cv::Vec3f& c, int n, float scale, float t[3]) {
  std::size_t i[3];
  for (int k = 0; k < 3; ++k) {
    float v = c[k] > 0.0f ? c[k] : 0.0f;  // NaN fails the test: 0
    v = (v < 1.0f ? v : 1.0f) * scale;
    const int f = int(v);
    const int i0 = f < n - 2 ? f : n - 2;
    i[k] = std::size_t(i0);
    t[k] = v - float(i0);
  }
  return i[0] + std::size_t(n) * (i[1] + std::size_t(n) * i[2]);
}

// Trilinear interpolation in the cell whose first entry is p (entries of r, g, b: cv::Vec3f,
// or the packed entries of the image loops) as seven lerps: four along red (neighbouring entries),
// two along green (gStep entries on), one along blue (bStep). The same operations per channel
// for either entry type, hence the same results.
template <class Entry>
inline Entry trilinear(const Entry* p, std::size_t gStep, std::size_t bStep, const float t[3]) {
  auto lerp = [](const Entry& a, const Entry& b, float w) { return a + w * (b - a); };
  const Entry c00 = lerp(p[0], p[1], t[0]), c10 = lerp(p[gStep], p[gStep + 1], t[0]);
  const Entry c01 = lerp(p[bStep], p[bStep + 1], t[0]), c11 = lerp(p[bStep + gStep], p[bStep + gStep + 1], t[0]);
  return lerp(lerp(c00, c10, t[1]), lerp(c01, c11, t[1]), t[2]);
}

}  // namespace

cv::Vec3f applyLut(const ColorLut& lut, cv::Vec3f c) {
  const std::size_t n = std::size_t(lut.size);
  float t[3];
  return trilinear(lut.table.data() + cellOf(c, lut.size, float(lut.size - 1), t), n, n * n, t);
}

PackedLut packLut(const ColorLut& lut) {
  CV_Assert(lut.size >= 2 && lut.table.size() == std::size_t(lut.size) * lut.size * lut.size);
  PackedLut packed;
  packed.size = lut.size;
  packed.table.resize(lut.table.size());
  for (std::size_t q = 0; q < lut.table.size(); ++q)
    packed.table[q] = PackedLut::Entry{lut.table[q][0], lut.table[q][1], lut.table[q][2], 0.0f};
  return packed;
}

void applyLutRow(const PackedLut& lut, cv::Vec3f* px, int n) {
  const int size = lut.size;
  const float scale = float(size - 1);
  const std::size_t gStep = std::size_t(size), bStep = gStep * gStep;
  for (int x = 0; x < n; ++x) {
    float t[3];
    const PackedLut::Entry o = trilinear(lut.table.data() + cellOf(px[x], size, scale, t), gStep, bStep, t);
    px[x] = cv::Vec3f(o[0], o[1], o[2]);
  }
}

void applyLut(cv::Mat& rgb, const ColorLut& lut) {
  CV_Assert(rgb.type() == CV_32FC3);
  const PackedLut packed = packLut(lut);
  tbb::parallel_for(0, rgb.rows, [&](int y) { applyLutRow(packed, rgb.ptr<cv::Vec3f>(y), rgb.cols); });
}

}  // namespace s3d

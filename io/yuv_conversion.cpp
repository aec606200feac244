#include "io/yuv_conversion.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/core/hal/hal.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace s3d {
namespace {

// The matrix as the per-channel weights both directions use, and the code scaling of the
// range: value = (code - offset) / scale.
struct Matrix {
  float kr, kg, kb;
  float crR, cbG, crG, cbB;  // R = Y + crR Cr, G = Y + cbG Cb + crG Cr, B = Y + cbB Cb
  float yOffset, yScale, cOffset, cScale, top;
};

Matrix matrixOf(const YuvCoding& c, int bits) {
  Matrix m{};
  m.kr = float(c.kr);
  m.kb = float(c.kb);
  m.kg = float(1.0 - c.kr - c.kb);
  m.crR = float(2.0 * (1.0 - c.kr));
  m.cbB = float(2.0 * (1.0 - c.kb));
  m.cbG = float(-2.0 * c.kb * (1.0 - c.kb) / (1.0 - c.kr - c.kb));
  m.crG = float(-2.0 * c.kr * (1.0 - c.kr) / (1.0 - c.kr - c.kb));
  const double unit = double(1 << (bits - 8)), top = double((1 << bits) - 1);
  m.top = float(top);
  m.cOffset = float(128.0 * unit);
  if (c.fullRange) {
    m.yOffset = 0;
    m.yScale = m.cScale = float(top);
  } else {
    m.yOffset = float(16.0 * unit);
    m.yScale = float(219.0 * unit);
    m.cScale = float(224.0 * unit);
  }
  return m;
}

template <typename T>
const T* rowOf(const uint8_t* plane, int stride, int y) {
  return reinterpret_cast<const T*>(plane + ptrdiff_t(stride) * y);
}

template <typename T>
T* rowOf(uint8_t* plane, int stride, int y) {
  return reinterpret_cast<T*>(plane + ptrdiff_t(stride) * y);
}

// The two chroma samples around a luma position and the weight of the second: position p in
// chroma samples, clamped to [0, n - 1].
struct Taps {
  int i0, i1;
  float t;
};
Taps tapsAt(double p, int n) {
  if (p <= 0) return {0, 0, 0.f};
  const int i0 = std::min(int(std::floor(p)), n - 1);
  return {i0, std::min(i0 + 1, n - 1), float(p - i0)};
}

// Chroma position (in chroma samples) of luma index x under a shift and siting (cosited: at
// the even luma indices, as top siting is down; else midway between 2j and 2j + 1).
double chromaPosition(int x, int shift, bool cosited) {
  if (shift == 0) return x;
  return cosited ? x / 2.0 : x / 2.0 - 0.25;
}

// [0, 1]; NaN -> 0 (the comparison order makes both selects min/max instructions).
inline float unit(float v) {
  const float low = 0.f < v ? v : 0.f;
  return low < 1.f ? low : 1.f;
}

// One chroma row at luma resolution across: cosited 2:1 takes sample j at column 2j and the
// midpoint at 2j + 1 (the last column its sample again); else the general taps. Both give
// a + t (b - a) for the taps a, b and weight t.
void upsampleAcross(const float* c, float* out, int w, int cw, int shift, bool cosited,
                    const std::vector<Taps>& taps) {
  if (shift == 1 && cosited) {
    const int pairs = std::min(cw - 1, w / 2);
    for (int j = 0; j < pairs; ++j) {
      out[2 * j] = c[j];
      out[2 * j + 1] = c[j] + 0.5f * (c[j + 1] - c[j]);
    }
    for (int x = 2 * pairs; x < w; ++x) out[x] = c[std::min(x / 2, cw - 1)];
    return;
  }
  for (int x = 0; x < w; ++x) {
    const Taps& t = taps[size_t(x)];
    out[x] = c[t.i0] + t.t * (c[t.i1] - c[t.i0]);
  }
}

// One row of R'G'B' from luma codes and chroma at luma resolution, into planar rows (the
// loop vectorizes; a three-way interleaved store does not), then interleaved.
template <typename T>
void rgbRow(const T* __restrict yr, const float* __restrict cb, const float* __restrict cr, float* __restrict r,
            float* __restrict g, float* __restrict b, float* o, int w, const Matrix& m) {
  const float ys = 1.f / m.yScale, yOffset = m.yOffset, crR = m.crR, cbG = m.cbG, crG = m.crG, cbB = m.cbB;
  for (int x = 0; x < w; ++x) {
    const float Y = (float(yr[x]) - yOffset) * ys;
    r[x] = unit(Y + crR * cr[x]);
    g[x] = unit(Y + cbG * cb[x] + crG * cr[x]);
    b[x] = unit(Y + cbB * cb[x]);
  }
  // OpenCV's 32-bit merge moves bits (its float entry point is the integer one).
  const int* planes[3] = {reinterpret_cast<const int*>(r), reinterpret_cast<const int*>(g),
                          reinterpret_cast<const int*>(b)};
  cv::hal::merge32s(planes, reinterpret_cast<int*>(o), w, 3);
}

template <typename T>
void toRgb(const YuvPlanes& in, cv::Size size, const YuvFormat& f, const Matrix& m, cv::Mat& out) {
  const int w = size.width, h = size.height;
  const int cw = (w + (1 << f.chromaShiftX) - 1) >> f.chromaShiftX;
  const int chH = (h + (1 << f.chromaShiftY) - 1) >> f.chromaShiftY;
  std::vector<Taps> across(size_t(w), Taps{0, 0, 0.f});
  for (int x = 0; x < w; ++x) across[size_t(x)] = tapsAt(chromaPosition(x, f.chromaShiftX, f.cositedX), cw);
  const float cs = 1.f / m.cScale;
  tbb::parallel_for(tbb::blocked_range<int>(0, h, 8), [&](const tbb::blocked_range<int>& rows) {
    std::vector<float> cb(size_t(cw), 0.f), cr(size_t(cw), 0.f), cbRow(size_t(w), 0.f), crRow(size_t(w), 0.f);
    std::vector<float> r(size_t(w), 0.f), g(size_t(w), 0.f), b(size_t(w), 0.f);
    for (int y = rows.begin(); y < rows.end(); ++y) {
      const Taps down = tapsAt(chromaPosition(y, f.chromaShiftY, f.topY), chH);
      const T* __restrict u0 = rowOf<T>(in.data[1], in.stride[1], down.i0);
      const T* __restrict u1 = rowOf<T>(in.data[1], in.stride[1], down.i1);
      const T* __restrict v0 = rowOf<T>(in.data[2], in.stride[2], down.i0);
      const T* __restrict v1 = rowOf<T>(in.data[2], in.stride[2], down.i1);
      const float wb = down.t, wa = 1.f - wb, cOffset = m.cOffset;  // locals: the loops vectorize
      float* __restrict cbp = cb.data();
      float* __restrict crp = cr.data();
      for (int j = 0; j < cw; ++j) {
        cbp[j] = (wa * float(u0[j]) + wb * float(u1[j]) - cOffset) * cs;
        crp[j] = (wa * float(v0[j]) + wb * float(v1[j]) - cOffset) * cs;
      }
      upsampleAcross(cbp, cbRow.data(), w, cw, f.chromaShiftX, f.cositedX, across);
      upsampleAcross(crp, crRow.data(), w, cw, f.chromaShiftX, f.cositedX, across);
      rgbRow(rowOf<T>(in.data[0], in.stride[0], y), cbRow.data(), crRow.data(), r.data(), g.data(), b.data(),
             out.ptr<float>(y), w, m);
    }
  });
}

// A code from a normalized value: offset + scale * v rounded, within [0, top].
inline int code(float v, float offset, float scale, float top) {
  const float c = offset + scale * v + 0.5f;
  const float low = 0.f < c ? c : 0.f;
  return int(low < top ? low : top);
}

// Luma codes of one row into `yo` and the row's Cb, Cr per pixel, from R'G'B' (N channels
// a pixel) split into the planar rows rgb[0..N-1] first (the planar loop vectorizes; the
// interleaved one costs more than scalar code).
template <typename T, int N>
void lumaRow(const float* p, float* const* rgb, T* __restrict yo, float* __restrict cb, float* __restrict cr,
             int w, const Matrix& m) {
  cv::hal::split32s(reinterpret_cast<const int*>(p), reinterpret_cast<int**>(const_cast<float**>(rgb)), w, N);
  const float* __restrict rr = rgb[0];
  const float* __restrict gg = rgb[1];
  const float* __restrict bb = rgb[2];
  const float icb = 1.f / m.cbB, icr = 1.f / m.crR;
  const float kr = m.kr, kg = m.kg, kb = m.kb, yOffset = m.yOffset, yScale = m.yScale, top = m.top;
  for (int x = 0; x < w; ++x) {
    const float r = unit(rr[x]), g = unit(gg[x]), b = unit(bb[x]);
    const float Y = kr * r + kg * g + kb * b;
    yo[x] = T(code(Y, yOffset, yScale, top));
    cb[x] = (b - Y) * icb;
    cr[x] = (r - Y) * icr;
  }
}

// One chroma row of codes from a row of per-pixel chroma: 2:1 across at the siting
// (rgbToYuv's weights), or one to one.
template <typename T>
void chromaCodes(const float* __restrict c, T* __restrict out, int w, int cw, int shift, bool cosited,
                 const Matrix& m) {
  const float offset = m.cOffset, scale = m.cScale, top = m.top;
  auto put = [&](int j, float v) { out[j] = T(code(v, offset, scale, top)); };
  if (shift == 0) {
    for (int j = 0; j < cw; ++j) put(j, c[j]);
    return;
  }
  auto at = [&](int x) { return c[std::clamp(x, 0, w - 1)]; };
  if (!cosited) {
    for (int j = 0; j < cw; ++j) put(j, 0.5f * (at(2 * j) + at(2 * j + 1)));
    return;
  }
  auto edge = [&](int j) { put(j, 0.25f * at(2 * j - 1) + 0.5f * at(2 * j) + 0.25f * at(2 * j + 1)); };
  edge(0);
  const int inner = std::min(cw, w / 2);  // samples whose three columns are all inside
  for (int j = 1; j < inner; ++j) put(j, 0.25f * c[2 * j - 1] + 0.5f * c[2 * j] + 0.25f * c[2 * j + 1]);
  for (int j = std::max(inner, 1); j < cw; ++j) edge(j);
}

template <typename T, int N>
void fromRgb(const cv::Mat& rgb, const YuvFormat& f, const Matrix& m, const YuvPlanes& out) {
  const int w = rgb.cols, h = rgb.rows;
  const int sx = f.chromaShiftX, sy = f.chromaShiftY;
  const int cw = (w + (1 << sx) - 1) >> sx, chH = (h + (1 << sy) - 1) >> sy;
  tbb::parallel_for(tbb::blocked_range<int>(0, chH, 4), [&](const tbb::blocked_range<int>& rows) {
    std::vector<float> cb0(size_t(w), 0.f), cr0(size_t(w), 0.f), cb1(size_t(w), 0.f), cr1(size_t(w), 0.f);
    std::vector<float> planar(size_t(w) * N, 0.f);
    float* rgbRows[N];
    for (int c = 0; c < N; ++c) rgbRows[c] = planar.data() + size_t(c) * size_t(w);
    for (int i = rows.begin(); i < rows.end(); ++i) {
      const int y0 = i << sy;
      lumaRow<T, N>(rgb.ptr<float>(y0), rgbRows, rowOf<T>(out.data[0], out.stride[0], y0), cb0.data(), cr0.data(),
                    w, m);
      if (sy && y0 + 1 < h) {
        lumaRow<T, N>(rgb.ptr<float>(y0 + 1), rgbRows, rowOf<T>(out.data[0], out.stride[0], y0 + 1), cb1.data(),
                      cr1.data(), w, m);
        const float second = f.topY ? 0.f : 0.5f;  // top siting: the even row alone
        float* __restrict a = cb0.data();
        float* __restrict b = cr0.data();
        const float* __restrict c = cb1.data();
        const float* __restrict d = cr1.data();
        for (int x = 0; x < w; ++x) {
          a[x] += second * (c[x] - a[x]);
          b[x] += second * (d[x] - b[x]);
        }
      }
      chromaCodes(cb0.data(), rowOf<T>(out.data[1], out.stride[1], i), w, cw, sx, f.cositedX, m);
      chromaCodes(cr0.data(), rowOf<T>(out.data[2], out.stride[2], i), w, cw, sx, f.cositedX, m);
    }
  });
}

}  // namespace

void yuvToRgb(const YuvPlanes& in, cv::Size size, const YuvFormat& format, const YuvCoding& coding,
              cv::Mat& out) {
  CV_Assert(format.bits >= 8 && format.bits <= 16);
  out.create(size, CV_32FC3);
  const Matrix m = matrixOf(coding, format.bits);
  if (format.bits == 8)
    toRgb<uint8_t>(in, size, format, m, out);
  else
    toRgb<uint16_t>(in, size, format, m, out);
}

void rgbToYuv(const cv::Mat& rgb, const YuvFormat& format, const YuvCoding& coding, const YuvPlanes& out) {
  CV_Assert(format.bits >= 8 && format.bits <= 16);
  CV_Assert(rgb.type() == CV_32FC3 || rgb.type() == CV_32FC4);
  const Matrix m = matrixOf(coding, format.bits);
  const bool four = rgb.channels() == 4;
  if (format.bits == 8)
    four ? fromRgb<uint8_t, 4>(rgb, format, m, out) : fromRgb<uint8_t, 3>(rgb, format, m, out);
  else
    four ? fromRgb<uint16_t, 4>(rgb, format, m, out) : fromRgb<uint16_t, 3>(rgb, format, m, out);
}

}  // namespace s3d

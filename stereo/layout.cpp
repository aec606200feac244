// Frame packing (side-by-side, top-bottom, full or half) and the Dubois anaglyph.
// E. Dubois, "A projection method to generate anaglyph stereo images", ICASSP 2001: the
// anaglyph is the least-squares projection, in a CIE XYZ metric, of the stereo pair onto
// what red-cyan glasses pass; for given filters and display primaries that projection is a
// pair of fixed 3x3 matrices on linear RGB (below: Dubois' published red-cyan pair).
#include "stereo/layout.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "stereo/squeeze.h"

namespace s3d {
namespace {

std::string describe(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows) + " " + cv::typeToString(m.type());
}

void requireEye(const cv::Mat& m, const char* what, const char* eye) {
  if (m.empty()) throw std::invalid_argument(std::string(what) + ": the " + eye + " eye is empty");
  if (m.depth() != CV_32F)
    throw std::invalid_argument(std::string(what) + ": the " + eye + " eye is " + describe(m) +
                                ", expected CV_32FC(n)");
}

void requirePair(const cv::Mat& left, const cv::Mat& right, const char* what) {
  requireEye(left, what, "left");
  requireEye(right, what, "right");
  if (left.size() != right.size() || left.type() != right.type())
    throw std::invalid_argument(std::string(what) + ": the eyes differ: left " + describe(left) +
                                ", right " + describe(right));
}

// Rows [r0, r1) of a parallel pass; the result does not depend on how rows are split.
template <typename RowFn>
void forRows(int rows, const RowFn& fn) {
  tbb::parallel_for(tbb::blocked_range<int>(0, rows, 16), [&](const tbb::blocked_range<int>& r) {
    for (int y = r.begin(); y < r.end(); ++y) fn(y);
  });
}

// dst (ceil(W/2) columns) = mean of column pairs of eye; an odd last column is copied.
void squeezeColumnsInto(const cv::Mat& eye, cv::Mat dst) {
  forRows(eye.rows, [&](int y) { squeezeColumnPairs(eye.ptr<float>(y), dst.ptr<float>(y), eye.cols, eye.channels()); });
}

// dst (ceil(H/2) rows) = mean of row pairs of eye; an odd last row is copied.
void squeezeRowsInto(const cv::Mat& eye, cv::Mat dst) {
  const int n = eye.cols * eye.channels();
  forRows(dst.rows, [&](int j) {
    const float* a = eye.ptr<float>(2 * j);
    float* out = dst.ptr<float>(j);
    if (2 * j + 1 == eye.rows)
      std::copy(a, a + n, out);
    else
      averageRows(a, eye.ptr<float>(2 * j + 1), out, n);
  });
}

// Dubois red-cyan matrices: rows are output R, G, B; columns input R, G, B.
constexpr float kDuboisLeft[3][3] = {
    {0.456100f, 0.500484f, 0.176381f},
    {-0.0400822f, -0.0378246f, -0.0157589f},
    {-0.0152161f, -0.0205971f, -0.00546856f}};
constexpr float kDuboisRight[3][3] = {
    {-0.0434706f, -0.0879388f, -0.00155529f},
    {0.378476f, 0.73364f, -0.0184503f},
    {-0.0721527f, -0.112961f, 1.2264f}};

void requireAnaglyphEye(const cv::Mat& m, const char* eye) {
  requireEye(m, "anaglyphDubois", eye);
  if (m.channels() == 2)
    throw std::invalid_argument(std::string("anaglyphDubois: the ") + eye + " eye is " +
                                describe(m) + ", expected 1 (grey) or at least 3 channels");
}

// Pixel x of an eye row as RGB: a grey eye (1 channel) is replicated.
inline void rgbAt(const float* row, int ch, int x, float rgb[3]) {
  const float* p = row + x * ch;
  rgb[0] = p[0];
  rgb[1] = ch == 1 ? p[0] : p[1];
  rgb[2] = ch == 1 ? p[0] : p[2];
}

// Clamps to [0, 1]; NaN (from inf - inf) becomes 0.
inline float clamp01(float v) { return v > 0 ? (v < 1 ? v : 1) : 0; }

}  // namespace

cv::Mat sideBySide(const cv::Mat& left, const cv::Mat& right, bool half, cv::Mat out) {
  requirePair(left, right, "sideBySide");
  if (!half) {
    cv::hconcat(left, right, out);
    return out;
  }
  const int w = squeezedWidth(left.cols);
  out.create(left.rows, 2 * w, left.type());
  squeezeColumnsInto(left, out.colRange(0, w));
  squeezeColumnsInto(right, out.colRange(w, 2 * w));
  return out;
}

cv::Mat topBottom(const cv::Mat& left, const cv::Mat& right, bool half, cv::Mat out) {
  requirePair(left, right, "topBottom");
  if (!half) {
    cv::vconcat(left, right, out);
    return out;
  }
  const int h = squeezedWidth(left.rows);
  out.create(2 * h, left.cols, left.type());
  squeezeRowsInto(left, out.rowRange(0, h));
  squeezeRowsInto(right, out.rowRange(h, 2 * h));
  return out;
}

cv::Mat anaglyphDubois(const cv::Mat& leftLinear, const cv::Mat& rightLinear) {
  requireAnaglyphEye(leftLinear, "left");
  requireAnaglyphEye(rightLinear, "right");
  if (leftLinear.size() != rightLinear.size())
    throw std::invalid_argument("anaglyphDubois: the eyes differ in size: left " +
                                describe(leftLinear) + ", right " + describe(rightLinear));
  const int lch = leftLinear.channels(), rch = rightLinear.channels();
  cv::Mat out(leftLinear.size(), CV_32FC3);
  forRows(out.rows, [&](int y) {
    const float* lrow = leftLinear.ptr<float>(y);
    const float* rrow = rightLinear.ptr<float>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < out.cols; ++x) {
      float l[3], r[3];
      rgbAt(lrow, lch, x, l);
      rgbAt(rrow, rch, x, r);
      for (int c = 0; c < 3; ++c) {
        const float v = kDuboisLeft[c][0] * l[0] + kDuboisLeft[c][1] * l[1] + kDuboisLeft[c][2] * l[2] +
                        kDuboisRight[c][0] * r[0] + kDuboisRight[c][1] * r[1] + kDuboisRight[c][2] * r[2];
        o[3 * x + c] = clamp01(v);
      }
    }
  });
  return out;
}

}  // namespace s3d

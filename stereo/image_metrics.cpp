// Image error measures (PSNR, SSIM after Wang et al. 2004, MAE, max error) and the error heat
// map; the definitions are in image_metrics.h.
//
// SSIM needs five windowed moments per channel (means of a, b, a^2, b^2, ab). The Gaussian
// window is separable and the image a rectangle, so the border-cut, renormalized 2D window
// is a horizontal pass then a vertical pass, each divided by its own in-image weight sum.
// Rows are done in bands: a band blurs its rows plus kSsimRadius halo rows horizontally into
// its own buffer, then reads the vertical sums off it; every output pixel is computed by the
// same operations in the same order whatever the band size or thread count.
#include "stereo/image_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace s3d {
namespace {

constexpr int kTaps = 2 * kSsimRadius + 1;
constexpr int kBandRows = 32;
constexpr int kChannels = 3;
constexpr int kMoments = 5;  // a, b, a^2, b^2, ab

std::array<double, kTaps> gaussianWindow() {
  std::array<double, kTaps> w{};
  double sum = 0;
  for (int i = 0; i < kTaps; ++i) {
    const double d = i - kSsimRadius;
    w[i] = std::exp(-d * d / (2 * kSsimSigma * kSsimSigma));
    sum += w[i];
  }
  for (double& v : w) v /= sum;
  return w;
}

void requireImage(const cv::Mat& m, const char* name) {
  if (m.empty()) throw std::invalid_argument(std::string("compareImages: image ") + name + " is empty");
  if (m.type() != CV_32FC3)
    throw std::invalid_argument(std::string("compareImages: image ") + name + " must be CV_32FC3, got " +
                                cv::typeToString(m.type()));
}

// Throws naming the first NaN of image `name`, if any.
void requireNoNaN(const cv::Mat& m, const char* name) {
  for (int y = 0; y < m.rows; ++y) {
    const float* row = m.ptr<float>(y);
    for (int i = 0; i < m.cols * kChannels; ++i)
      if (std::isnan(row[i]))
        throw std::invalid_argument(std::string("compareImages: image ") + name + " has NaN at pixel (" +
                                    std::to_string(i / kChannels) + ", " + std::to_string(y) + ")");
  }
}

// Normalized value in [0, 1] (inf clamps to its end).
inline double unit(float v, double peak) { return std::clamp(static_cast<double>(v) / peak, 0.0, 1.0); }

// Sum of the window weights whose taps land inside [0, n) around position p.
std::vector<double> inImageWeightSums(int n, const std::array<double, kTaps>& w) {
  std::vector<double> sums(static_cast<size_t>(n), 0.0);
  for (int p = 0; p < n; ++p)
    for (int i = 0; i < kTaps; ++i) {
      const int q = p + i - kSsimRadius;
      if (q >= 0 && q < n) sums[p] += w[i];
    }
  return sums;
}

struct SsimContext {
  const cv::Mat& a;
  const cv::Mat& b;
  double peak;
  std::array<double, kTaps> w;
  std::vector<double> colSums, rowSums;  // in-image weight sums per column / per row
};

// SSIM of rows [y0, y1), averaged over the channels, into ssim (CV_64F).
void ssimBand(const SsimContext& ctx, int y0, int y1, cv::Mat& ssim) {
  const int width = ctx.a.cols, height = ctx.a.rows;
  const int h0 = std::max(0, y0 - kSsimRadius), h1 = std::min(height, y1 + kSsimRadius);
  const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;  // on values normalized to [0, 1]
  // Horizontally blurred moments of rows [h0, h1): [row - h0][moment][x].
  std::vector<double> blurred(static_cast<size_t>(h1 - h0) * kMoments * width);
  std::vector<double> va(width), vb(width);
  for (int y = y0; y < y1; ++y) std::fill_n(ssim.ptr<double>(y), width, 0.0);

  for (int c = 0; c < kChannels; ++c) {
    for (int y = h0; y < h1; ++y) {
      const float* ra = ctx.a.ptr<float>(y);
      const float* rb = ctx.b.ptr<float>(y);
      for (int x = 0; x < width; ++x) {
        va[x] = unit(ra[x * kChannels + c], ctx.peak);
        vb[x] = unit(rb[x * kChannels + c], ctx.peak);
      }
      double* out = &blurred[static_cast<size_t>(y - h0) * kMoments * width];
      for (int x = 0; x < width; ++x) {
        double m[kMoments] = {0, 0, 0, 0, 0};
        const int i0 = std::max(0, kSsimRadius - x), i1 = std::min(kTaps, width - x + kSsimRadius);
        for (int i = i0; i < i1; ++i) {
          const double p = va[x + i - kSsimRadius], q = vb[x + i - kSsimRadius], wi = ctx.w[i];
          m[0] += wi * p;
          m[1] += wi * q;
          m[2] += wi * p * p;
          m[3] += wi * q * q;
          m[4] += wi * p * q;
        }
        for (int k = 0; k < kMoments; ++k) out[k * width + x] = m[k] / ctx.colSums[x];
      }
    }
    for (int y = y0; y < y1; ++y) {
      double* out = ssim.ptr<double>(y);
      const int j0 = std::max(0, kSsimRadius - y), j1 = std::min(kTaps, height - y + kSsimRadius);
      for (int x = 0; x < width; ++x) {
        double m[kMoments] = {0, 0, 0, 0, 0};
        for (int j = j0; j < j1; ++j) {
          const double* in = &blurred[static_cast<size_t>(y + j - kSsimRadius - h0) * kMoments * width];
          for (int k = 0; k < kMoments; ++k) m[k] += ctx.w[j] * in[k * width + x];
        }
        for (double& v : m) v /= ctx.rowSums[y];
        const double muA = m[0], muB = m[1];
        // Rounding can take E[x^2] - mu^2 a hair below zero on flat regions.
        const double varA = std::max(0.0, m[2] - muA * muA), varB = std::max(0.0, m[3] - muB * muB);
        const double cov = m[4] - muA * muB;
        const double s = ((2 * muA * muB + c1) * (2 * cov + c2)) /
                         ((muA * muA + muB * muB + c1) * (varA + varB + c2));
        out[x] += s / kChannels;
      }
    }
  }
}

std::string tickText(double v) {
  if (v == 0) return "0";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

ErrorMaps errorMaps(const cv::Mat& a, const cv::Mat& b, double peak) {
  requireImage(a, "a");
  requireImage(b, "b");
  if (a.size() != b.size())
    throw std::invalid_argument("compareImages: sizes differ (" + std::to_string(a.cols) + "x" +
                                std::to_string(a.rows) + " vs " + std::to_string(b.cols) + "x" +
                                std::to_string(b.rows) + ")");
  if (!(peak > 0) || !std::isfinite(peak))
    throw std::invalid_argument("compareImages: the peak must be finite and > 0, got " + std::to_string(peak));
  requireNoNaN(a, "a");
  requireNoNaN(b, "b");

  ErrorMaps maps;
  maps.peak = peak;
  maps.ssim.create(a.size(), CV_64F);
  maps.sqErr.create(a.size(), CV_64F);
  maps.absErr.create(a.size(), CV_64F);
  maps.maxErr.create(a.size(), CV_64F);
  const std::array<double, kTaps> w = gaussianWindow();
  const SsimContext ctx{a, b, peak, w, inImageWeightSums(a.cols, w), inImageWeightSums(a.rows, w)};

  const int bands = (a.rows + kBandRows - 1) / kBandRows;
  tbb::parallel_for(tbb::blocked_range<int>(0, bands), [&](const tbb::blocked_range<int>& r) {
    for (int band = r.begin(); band != r.end(); ++band) {
      const int y0 = band * kBandRows, y1 = std::min(a.rows, y0 + kBandRows);
      ssimBand(ctx, y0, y1, maps.ssim);
      for (int y = y0; y < y1; ++y) {
        const float* ra = a.ptr<float>(y);
        const float* rb = b.ptr<float>(y);
        double* sq = maps.sqErr.ptr<double>(y);
        double* ab = maps.absErr.ptr<double>(y);
        double* mx = maps.maxErr.ptr<double>(y);
        for (int x = 0; x < a.cols; ++x) {
          double s = 0, t = 0, m = 0;
          for (int c = 0; c < kChannels; ++c) {
            const double d = std::abs(unit(ra[x * kChannels + c], peak) - unit(rb[x * kChannels + c], peak));
            s += d * d;
            t += d * peak;
            m = std::max(m, d * peak);
          }
          sq[x] = s;
          ab[x] = t;
          mx[x] = m;
        }
      }
    }
  });
  return maps;
}

ErrorMetrics summarizeErrors(const ErrorMaps& maps, const cv::Mat& mask) {
  const cv::Size size = maps.ssim.size();
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != size))
    throw std::invalid_argument("summarizeErrors: the mask must be CV_8U " + std::to_string(size.width) +
                                "x" + std::to_string(size.height) + ", got " + cv::typeToString(mask.type()) +
                                " " + std::to_string(mask.cols) + "x" + std::to_string(mask.rows));
  struct RowSum {
    int64_t n = 0;
    double ssim = 0, sq = 0, abs = 0, max = 0;
  };
  // Per-row sums in parallel, then added in row order: the same total for any thread count.
  std::vector<RowSum> rows(static_cast<size_t>(size.height));
  tbb::parallel_for(tbb::blocked_range<int>(0, size.height), [&](const tbb::blocked_range<int>& r) {
    for (int y = r.begin(); y != r.end(); ++y) {
      const uint8_t* m = mask.empty() ? nullptr : mask.ptr<uint8_t>(y);
      const double* ss = maps.ssim.ptr<double>(y);
      const double* sq = maps.sqErr.ptr<double>(y);
      const double* ab = maps.absErr.ptr<double>(y);
      const double* mx = maps.maxErr.ptr<double>(y);
      RowSum& s = rows[y];
      for (int x = 0; x < size.width; ++x) {
        if (m && !m[x]) continue;
        ++s.n;
        s.ssim += ss[x];
        s.sq += sq[x];
        s.abs += ab[x];
        s.max = std::max(s.max, mx[x]);
      }
    }
  });
  RowSum total;
  for (const RowSum& s : rows) {
    total.n += s.n;
    total.ssim += s.ssim;
    total.sq += s.sq;
    total.abs += s.abs;
    total.max = std::max(total.max, s.max);
  }
  ErrorMetrics out;
  out.pixels = total.n;
  if (total.n == 0) return out;
  const double n = static_cast<double>(total.n);
  const double mse = total.sq / (n * kChannels);  // of values normalized by the peak
  // 10 log10(1 / mse) > cap exactly when mse < 10^(-cap / 10); mse = 0 is covered too.
  out.psnrDb = mse > std::pow(10.0, -kPsnrCapDb / 10) ? std::min(kPsnrCapDb, -10 * std::log10(mse)) : kPsnrCapDb;
  out.ssim = total.ssim / n;
  out.mae = total.abs / (n * kChannels);
  out.maxAbs = total.max;
  return out;
}

ErrorMetrics compareImages(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask, double peak) {
  return summarizeErrors(errorMaps(a, b, peak), mask);
}

cv::Vec3b errorColor(double e, double rangeE) {
  if (!std::isfinite(e)) return {255, 0, 255};
  const double t = std::clamp(e / rangeE, 0.0, 1.0) * 3;
  auto code = [](double f) { return static_cast<uint8_t>(std::lround(255.0 * std::clamp(f, 0.0, 1.0))); };
  if (t < 1) return {code(t), 0, 0};
  if (t < 2) return {255, code(t - 1), 0};
  return {255, 255, code(t - 2)};
}

cv::Mat errorHeatMap(const cv::Mat& maxErr, double rangeE, const std::string& title) {
  if (maxErr.empty()) throw std::invalid_argument("errorHeatMap: the error map is empty");
  if (maxErr.type() != CV_64FC1)
    throw std::invalid_argument("errorHeatMap: expected CV_64FC1, got " + cv::typeToString(maxErr.type()));
  double range = rangeE;
  if (!(range > 0) || !std::isfinite(range)) {
    range = 0;
    for (int y = 0; y < maxErr.rows; ++y) {
      const double* row = maxErr.ptr<double>(y);
      for (int x = 0; x < maxErr.cols; ++x)
        if (std::isfinite(row[x])) range = std::max(range, row[x]);
    }
    if (range == 0) range = 1;
  }
  cv::Mat rgb(maxErr.size(), CV_8UC3);
  for (int y = 0; y < rgb.rows; ++y) {
    const double* in = maxErr.ptr<double>(y);
    cv::Vec3b* out = rgb.ptr<cv::Vec3b>(y);
    for (int x = 0; x < rgb.cols; ++x) out[x] = errorColor(in[x], range);
  }
  const std::vector<LegendTick> ticks = {
      {0, "0"}, {0.5f, tickText(range / 2)}, {1, tickText(range)}};
  return withColorBarLegend(rgb, title, [range](float t) { return errorColor(t * range, range); }, ticks);
}

}  // namespace s3d

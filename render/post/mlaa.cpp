#include "render/post/mlaa.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace s3d {
namespace {

float luma(const cv::Vec3f& c) { return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]; }

// Signed area of h(x) over [a, b] for the piecewise-linear line of a run, split into the
// part above the edge (positive) and below (negative).
struct Areas {
  float above = 0, below = 0;
};
Areas areaOf(float h0, float h1) {  // h linear from h0 to h1 over a unit interval
  Areas r;
  if ((h0 >= 0) == (h1 >= 0)) {
    const float a = 0.5f * (h0 + h1);
    (a >= 0 ? r.above : r.below) = std::abs(a);
    return r;
  }
  const float t = h0 / (h0 - h1);  // where it crosses 0
  const float a0 = 0.5f * h0 * t, a1 = 0.5f * h1 * (1 - t);
  (h0 >= 0 ? r.above : r.below) += std::abs(a0);
  (h1 >= 0 ? r.above : r.below) += std::abs(a1);
  return r;
}

// The line height at position x in [0, len] along a run whose ends step by dl, dr (+1 toward
// the "before" side, -1 toward the "after" side, 0 none).
float lineHeight(int dl, int dr, float x, float len) {
  if (dl && dr && dl == dr) {  // U: two Ls meeting in the middle
    const float m = 0.5f * len;
    return x < m ? dl * 0.5f * (1 - x / m) : dr * 0.5f * ((x - m) / m);
  }
  if (dl && dr) return dl * 0.5f + (dr * 0.5f - dl * 0.5f) * (x / len);  // Z
  if (dl) return dl * 0.5f * (1 - x / len);
  return dr * 0.5f * (x / len);
}

// Edge flags and run processing along one axis. `edge(i, j)`: an edge before pixel i of line j
// (between line j-1 and j). `cross(i, j)`: a crossing edge at the start of position i in line j.
// Writes the weights wBefore(i) (pixel i of line j takes line j-1's colour) and wAfterPrev(i)
// (pixel i of line j-1 takes line j's colour).
template <class EdgeFn, class CrossFn, class BeforeFn, class AfterFn>
void runsOfLine(int j, int length, const MlaaSettings& s, EdgeFn edge, CrossFn cross, BeforeFn wBefore, AfterFn wAfterPrev) {
  int i = 0;
  while (i < length) {
    if (!edge(i, j)) {
      ++i;
      continue;
    }
    const int start = i;
    while (i < length && edge(i, j) && i - start < s.maxRun) ++i;
    const int end = i;  // run [start, end)
    const float len = float(end - start);
    // Crossing edge at the start: in the line before (j-1) -> the silhouette steps there (+1),
    // in this line (j) -> -1.
    const int dl = cross(start, j - 1) ? 1 : cross(start, j) ? -1 : 0;
    const int dr = cross(end, j - 1) ? 1 : cross(end, j) ? -1 : 0;
    if (!dl && !dr) continue;
    for (int k = start; k < end; ++k) {
      const Areas a = areaOf(lineHeight(dl, dr, float(k - start), len), lineHeight(dl, dr, float(k - start + 1), len));
      // Above the edge = in line j-1: that pixel takes the colour of line j by `above`.
      wAfterPrev(k) = std::max(wAfterPrev(k), a.above);
      wBefore(k) = std::max(wBefore(k), a.below);
    }
  }
}

}  // namespace

long long mlaa(cv::Mat& out, const cv::Mat& rgb, const MlaaSettings& s) {
  CV_Assert(rgb.type() == CV_32FC3 && out.data != rgb.data);
  const int w = rgb.cols, h = rgb.rows;
  // Edge flags: topE(y, x) between (x, y-1) and (x, y); leftE(y, x) between (x-1, y) and (x, y).
  cv::Mat L(h, w, CV_32F), topE(h, w, CV_8U), leftE(h, w, CV_8U);
  tbb::parallel_for(0, h, [&](int y) {
    const cv::Vec3f* c = rgb.ptr<cv::Vec3f>(y);
    float* l = L.ptr<float>(y);
    for (int x = 0; x < w; ++x) l[x] = luma(c[x]);
  });
  tbb::parallel_for(0, h, [&](int y) {
    const float* l = L.ptr<float>(y);
    const float* above = y > 0 ? L.ptr<float>(y - 1) : nullptr;
    std::uint8_t* t = topE.ptr<std::uint8_t>(y);
    std::uint8_t* le = leftE.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      t[x] = above && std::abs(l[x] - above[x]) >= s.threshold;
      le[x] = x > 0 && std::abs(l[x] - l[x - 1]) >= s.threshold;
    }
  });
  auto top = [&](int x, int y) { return y >= 0 && y < h && x >= 0 && x < w && topE.at<std::uint8_t>(y, x); };
  auto left = [&](int x, int y) { return x >= 0 && x < w && y >= 0 && y < h && leftE.at<std::uint8_t>(y, x); };
  // Weights: the share of a neighbour's colour each pixel takes (up, down, left, right).
  cv::Mat up = cv::Mat::zeros(h, w, CV_32F), down = cv::Mat::zeros(h, w, CV_32F);
  cv::Mat lw = cv::Mat::zeros(h, w, CV_32F), rw = cv::Mat::zeros(h, w, CV_32F);
  // Horizontal edges, line j = row y: row y writes up(row y) and down(row y-1): one writer per element.
  tbb::parallel_for(1, h, [&](int y) {
    runsOfLine(
        y, w, s, [&](int x, int yy) { return top(x, yy); }, [&](int x, int yy) { return left(x, yy); },
        [&](int x) -> float& { return up.at<float>(y, x); }, [&](int x) -> float& { return down.at<float>(y - 1, x); });
  });
  // Vertical edges, line j = column x: column x writes lw(column x) and rw(column x-1).
  tbb::parallel_for(1, w, [&](int x) {
    runsOfLine(
        x, h, s, [&](int y, int xx) { return left(xx, y); }, [&](int y, int xx) { return top(xx, y); },
        [&](int y) -> float& { return lw.at<float>(y, x); }, [&](int y) -> float& { return rw.at<float>(y, x - 1); });
  });
  out.create(h, w, CV_32FC3);
  std::vector<long long> changedRows(std::size_t(h), 0);
  tbb::parallel_for(0, h, [&](int y) {
    const cv::Vec3f* c = rgb.ptr<cv::Vec3f>(y);
    const cv::Vec3f* cu = rgb.ptr<cv::Vec3f>(std::max(0, y - 1));
    const cv::Vec3f* cd = rgb.ptr<cv::Vec3f>(std::min(h - 1, y + 1));
    const float *wu = up.ptr<float>(y), *wd = down.ptr<float>(y), *wl = lw.ptr<float>(y), *wr = rw.ptr<float>(y);
    cv::Vec3f* o = out.ptr<cv::Vec3f>(y);
    for (int x = 0; x < w; ++x) {
      cv::Vec3f v = c[x];
      const bool any = wu[x] > 0 || wd[x] > 0 || wl[x] > 0 || wr[x] > 0;
      if (any) {
        if (wu[x] > 0) v += wu[x] * (cu[x] - c[x]);
        if (wd[x] > 0) v += wd[x] * (cd[x] - c[x]);
        if (wl[x] > 0) v += wl[x] * (c[x - 1] - c[x]);
        if (wr[x] > 0) v += wr[x] * (c[x + 1] - c[x]);
        ++changedRows[std::size_t(y)];
      }
      o[x] = v;
    }
  });
  long long changed = 0;
  for (long long n : changedRows) changed += n;
  return changed;
}

}  // namespace s3d

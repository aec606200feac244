#include "render/post/mlaa.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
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
// Writes toward weights: wBefore[j][i] (pixel in line j blends with line j-1) and wAfter[j-1][i].
template <class EdgeFn, class CrossFn>
void runsOfLine(int j, int length, const MlaaSettings& s, EdgeFn edge, CrossFn cross, float* wBefore, float* wAfterPrev) {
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
      if (wAfterPrev) wAfterPrev[k] = std::max(wAfterPrev[k], a.above);
      wBefore[k] = std::max(wBefore[k], a.below);
    }
  }
}

}  // namespace

long long mlaa(cv::Mat& out, const cv::Mat& rgb, const MlaaSettings& s) {
  CV_Assert(rgb.type() == CV_32FC3 && out.data != rgb.data);
  const int w = rgb.cols, h = rgb.rows;
  cv::Mat L(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) L.at<float>(y, x) = luma(rgb.at<cv::Vec3f>(y, x));
  auto lumaAt = [&](int x, int y) { return L.at<float>(y, x); };
  // top(x, y): edge between (x, y-1) and (x, y); left(x, y): between (x-1, y) and (x, y).
  auto top = [&](int x, int y) { return y > 0 && y < h && x >= 0 && x < w && std::abs(lumaAt(x, y) - lumaAt(x, y - 1)) >= s.threshold; };
  auto left = [&](int x, int y) { return x > 0 && x < w && y >= 0 && y < h && std::abs(lumaAt(x, y) - lumaAt(x - 1, y)) >= s.threshold; };
  // Weights: up/down/leftW/rightW = share of the neighbour's colour each pixel takes.
  cv::Mat up = cv::Mat::zeros(h, w, CV_32F), down = cv::Mat::zeros(h, w, CV_32F);
  cv::Mat lw = cv::Mat::zeros(h, w, CV_32F), rw = cv::Mat::zeros(h, w, CV_32F);
  // Horizontal edges, line j = row y: row y writes up(row y) and down(row y-1): one writer per row.
  tbb::parallel_for(1, h, [&](int y) {
    runsOfLine(
        y, w, s, [&](int x, int yy) { return top(x, yy); }, [&](int x, int yy) { return left(x, yy); }, up.ptr<float>(y),
        down.ptr<float>(y - 1));
  });
  // Vertical edges, line j = column x: transpose into per-column buffers, then write back.
  std::vector<std::vector<float>> colBefore(std::size_t(w), std::vector<float>(std::size_t(h), 0.0f));
  std::vector<std::vector<float>> colAfter(std::size_t(w), std::vector<float>(std::size_t(h), 0.0f));
  tbb::parallel_for(1, w, [&](int x) {
    runsOfLine(
        x, h, s, [&](int y, int xx) { return left(xx, y); }, [&](int y, int xx) { return top(xx, y); },
        colBefore[std::size_t(x)].data(), colAfter[std::size_t(x - 1)].data());
  });
  for (int x = 0; x < w; ++x)
    for (int y = 0; y < h; ++y) {
      lw.at<float>(y, x) = colBefore[std::size_t(x)][std::size_t(y)];
      rw.at<float>(y, x) = colAfter[std::size_t(x)][std::size_t(y)];
    }
  out.create(h, w, CV_32FC3);
  long long changed = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const cv::Vec3f c = rgb.at<cv::Vec3f>(y, x);
      cv::Vec3f o = c;
      const float wu = up.at<float>(y, x), wd = down.at<float>(y, x), wl = lw.at<float>(y, x), wr = rw.at<float>(y, x);
      if (wu > 0) o += wu * (rgb.at<cv::Vec3f>(y - 1, x) - c);
      if (wd > 0) o += wd * (rgb.at<cv::Vec3f>(y + 1, x) - c);
      if (wl > 0) o += wl * (rgb.at<cv::Vec3f>(y, x - 1) - c);
      if (wr > 0) o += wr * (rgb.at<cv::Vec3f>(y, x + 1) - c);
      out.at<cv::Vec3f>(y, x) = o;
      changed += (wu > 0 || wd > 0 || wl > 0 || wr > 0);
    }
  return changed;
}

}  // namespace s3d

#include "cli/report/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace s3d::cli {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kMaxSpan = 4;  // quality units (dB) shown below the best point
// Colors in R, G, B order (the picture is RGB).
const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225), kFrontColor(30, 110, 200), kPoint(120, 120, 120),
    kDefaultColor(220, 30, 30);

// One axis: data range to pixels, linear or log10.
struct Axis {
  double lo = 0, hi = 1;
  bool log = false;
  int p0 = 0, p1 = 1;  // pixel of lo and of hi
  double at(double v) const {
    const double t = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) : (v - lo) / (hi - lo);
    return p0 + t * (p1 - p0);
  }
};

// Tick values: 1-2-5 steps inside [lo, hi] (linear), or 1-2-5 per decade (log).
std::vector<double> ticks(const Axis& a) {
  std::vector<double> out;
  if (a.log) {
    for (double decade = std::pow(10.0, std::floor(std::log10(a.lo))); decade <= a.hi; decade *= 10)
      for (double m : {1.0, 2.0, 5.0})
        if (m * decade >= a.lo && m * decade <= a.hi) out.push_back(m * decade);
    return out;
  }
  const double raw = (a.hi - a.lo) / 6;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 2 ? mag * 2 : raw / mag < 5 ? mag * 5 : mag * 10;
  for (double v = std::ceil(a.lo / step) * step; v <= a.hi + 1e-9 * step; v += step) out.push_back(v);
  return out;
}

std::string tickText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& color,
          int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, color, thickness, cv::LINE_AA);
}

cv::Size textSize(const std::string& s, double scale) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, 1, &base);
}

}  // namespace

cv::Mat errorTimePlot(const std::vector<PlotPoint>& points, const std::string& title, const std::string& xLabel,
                      const std::string& yLabel, int width, int height) {
  if (points.empty()) throw std::invalid_argument("errorTimePlot: no points");
  for (const PlotPoint& p : points)
    if (!(p.timeMs > 0) || !std::isfinite(p.timeMs) || !std::isfinite(p.quality))
      throw std::invalid_argument("errorTimePlot: point '" + p.label + "' has a time that is not finite and > 0 "
                                  "or a quality that is not finite");
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 90, right = 40, top = 70, bottom = 70;

  Axis x, y;
  auto [tMin, tMax] = std::minmax_element(points.begin(), points.end(),
                                          [](const PlotPoint& a, const PlotPoint& b) { return a.timeMs < b.timeMs; });
  auto [qMin, qMax] = std::minmax_element(points.begin(), points.end(),
                                          [](const PlotPoint& a, const PlotPoint& b) { return a.quality < b.quality; });
  x.log = tMax->timeMs > 4 * tMin->timeMs;
  if (x.log) {
    x.lo = tMin->timeMs / 1.25;
    x.hi = tMax->timeMs * 1.25;
  } else {
    const double pad = std::max(0.08 * (tMax->timeMs - tMin->timeMs), 0.05 * tMax->timeMs);
    x.lo = std::max(0.0, tMin->timeMs - pad);
    x.hi = tMax->timeMs + pad;
  }
  // Points far below the best (an unfilled hole fill, say) would squeeze the rest into a line:
  // the range ends kMaxSpan below the best, and such points sit on the bottom edge, marked.
  const double lowest = std::max(qMin->quality, qMax->quality - kMaxSpan);
  const double qPad = std::max(0.08 * (qMax->quality - lowest), 0.1);
  y.lo = lowest - qPad;
  y.hi = qMax->quality + qPad;
  x.p0 = left;
  x.p1 = width - right;
  y.p0 = height - bottom;
  y.p1 = top;

  for (double v : ticks(x)) {
    const int px = int(std::lround(x.at(v)));
    cv::line(img, {px, top}, {px, height - bottom}, kGrid);
    const std::string s = tickText(v);
    text(img, s, {px - textSize(s, 0.45).width / 2, height - bottom + 20}, 0.45, kInk);
  }
  for (double v : ticks(y)) {
    const int py = int(std::lround(y.at(v)));
    cv::line(img, {left, py}, {width - right, py}, kGrid);
    const std::string s = tickText(v);
    text(img, s, {left - 8 - textSize(s, 0.45).width, py + 5}, 0.45, kInk);
  }
  cv::rectangle(img, {left, top}, {width - right, height - bottom}, kInk);
  text(img, title, {left, 28}, 0.7, kInk, 2);
  text(img, xLabel + (x.log ? " (log scale)" : ""),
       {(left + width - right) / 2 - textSize(xLabel, 0.55).width / 2, height - 20}, 0.55, kInk);
  text(img, yLabel, {10, top - 6}, 0.45, kInk);

  std::vector<const PlotPoint*> front;
  for (const PlotPoint& p : points)
    if (p.onFront) front.push_back(&p);
  std::sort(front.begin(), front.end(), [](const PlotPoint* a, const PlotPoint* b) { return a->timeMs < b->timeMs; });
  auto pixel = [&](const PlotPoint& p) {
    return cv::Point(int(std::lround(x.at(p.timeMs))), int(std::lround(y.at(std::max(p.quality, y.lo)))));
  };
  for (size_t i = 1; i < front.size(); ++i)
    cv::line(img, pixel(*front[i - 1]), pixel(*front[i]), kFrontColor, 2, cv::LINE_AA);

  // Labels placed greedily where they overlap no label placed before (else the first spot).
  std::vector<cv::Rect> taken;
  const cv::Rect inside(left + 2, top + 2, width - right - left - 4, height - bottom - top - 4);
  for (const PlotPoint& p : points) {
    cv::Point c = pixel(p);
    const bool below = p.quality < y.lo;
    if (below) c.y = height - bottom - 8;
    if (below)
      cv::drawMarker(img, c, p.onFront ? kFrontColor : kPoint, cv::MARKER_TRIANGLE_DOWN, 12, 2, cv::LINE_AA);
    else
      cv::circle(img, c, 5, p.onFront ? kFrontColor : kPoint, cv::FILLED, cv::LINE_AA);
    if (p.isDefault) cv::circle(img, c, 10, kDefaultColor, 2, cv::LINE_AA);
    const std::string label = below ? p.label + " (" + tickText(std::round(p.quality * 10) / 10) + ")" : p.label;
    const cv::Size ts = textSize(label, 0.42);
    cv::Rect best;
    bool placed = false;
    for (int ring = 0; ring < 4 && !placed; ++ring)
      for (auto [dx, dy] : {std::pair{12, -6}, std::pair{12, 14}, std::pair{-12 - ts.width, -6},
                            std::pair{-12 - ts.width, 14}, std::pair{-ts.width / 2, -14}, std::pair{-ts.width / 2, 24}}) {
        const int ddy = dy + (dy < 0 ? -1 : 1) * 16 * ring;
        const cv::Rect r(c.x + dx, c.y + ddy - ts.height, ts.width, ts.height + 3);
        if ((r & inside) != r) continue;
        if (best.area() == 0) best = r;
        bool free = true;
        for (const cv::Rect& t : taken) free = free && (r & t).area() == 0;
        if (free) {
          best = r;
          placed = true;
          break;
        }
      }
    if (best.area() == 0) best = cv::Rect(c.x + 12, c.y - 6 - ts.height, ts.width, ts.height + 3);
    taken.push_back(best);
    text(img, label, {best.x, best.y + ts.height}, 0.42, p.isDefault ? kDefaultColor : kInk);
  }
  // Legend, in the top margin on the right.
  const int ly = top - 14;
  int lx = width - right - 400;
  cv::circle(img, {lx, ly}, 5, kFrontColor, cv::FILLED, cv::LINE_AA);
  text(img, "Pareto front", {lx + 12, ly + 5}, 0.45, kInk);
  lx += 130;
  cv::circle(img, {lx, ly}, 5, kPoint, cv::FILLED, cv::LINE_AA);
  text(img, "dominated", {lx + 12, ly + 5}, 0.45, kInk);
  lx += 115;
  cv::circle(img, {lx, ly}, 9, kDefaultColor, 2, cv::LINE_AA);
  text(img, "default setting", {lx + 14, ly + 5}, 0.45, kInk);
  return img;
}

}  // namespace s3d::cli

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

// The plot area's edges in the picture: margins for the tick values, title, labels and legend.
struct PlotArea {
  int left = 0, top = 0, right = 0, bottom = 0;
};

PlotArea plotArea(int width, int height) { return {90, 70, width - 40, height - 70}; }

void checkPoints(const std::vector<PlotPoint>& points) {
  if (points.empty()) throw std::invalid_argument("errorTimePlot: no points");
  for (const PlotPoint& p : points)
    if (!(p.timeMs > 0) || !std::isfinite(p.timeMs) || !std::isfinite(p.quality))
      throw std::invalid_argument("errorTimePlot: point '" + p.label + "' has a time that is not finite and > 0 "
                                  "or a quality that is not finite");
}

// x: logarithmic when the times span more than a factor 4, padded either way.
Axis timeAxis(const std::vector<PlotPoint>& points, const PlotArea& f) {
  auto [tMin, tMax] = std::minmax_element(points.begin(), points.end(),
                                          [](const PlotPoint& a, const PlotPoint& b) { return a.timeMs < b.timeMs; });
  Axis x;
  x.log = tMax->timeMs > 4 * tMin->timeMs;
  if (x.log) {
    x.lo = tMin->timeMs / 1.25;
    x.hi = tMax->timeMs * 1.25;
  } else {
    const double pad = std::max(0.08 * (tMax->timeMs - tMin->timeMs), 0.05 * tMax->timeMs);
    x.lo = std::max(0.0, tMin->timeMs - pad);
    x.hi = tMax->timeMs + pad;
  }
  x.p0 = f.left;
  x.p1 = f.right;
  return x;
}

// y: points far below the best (an unfilled hole fill, say) would squeeze the rest into a
// line, so the range ends kMaxSpan below the best; such points sit on the bottom edge.
Axis qualityAxis(const std::vector<PlotPoint>& points, const PlotArea& f) {
  auto [qMin, qMax] = std::minmax_element(points.begin(), points.end(),
                                          [](const PlotPoint& a, const PlotPoint& b) { return a.quality < b.quality; });
  Axis y;
  const double lowest = std::max(qMin->quality, qMax->quality - kMaxSpan);
  const double qPad = std::max(0.08 * (qMax->quality - lowest), 0.1);
  y.lo = lowest - qPad;
  y.hi = qMax->quality + qPad;
  y.p0 = f.bottom;
  y.p1 = f.top;
  return y;
}

// Grid lines with their tick values, the frame, the title and the axis labels.
void drawAxes(cv::Mat& img, const Axis& x, const Axis& y, const PlotArea& f, const std::string& title,
              const std::string& xLabel, const std::string& yLabel) {
  for (double v : ticks(x)) {
    const int px = int(std::lround(x.at(v)));
    cv::line(img, {px, f.top}, {px, f.bottom}, kGrid);
    const std::string s = tickText(v);
    text(img, s, {px - textSize(s, 0.45).width / 2, f.bottom + 20}, 0.45, kInk);
  }
  for (double v : ticks(y)) {
    const int py = int(std::lround(y.at(v)));
    cv::line(img, {f.left, py}, {f.right, py}, kGrid);
    const std::string s = tickText(v);
    text(img, s, {f.left - 8 - textSize(s, 0.45).width, py + 5}, 0.45, kInk);
  }
  cv::rectangle(img, {f.left, f.top}, {f.right, f.bottom}, kInk);
  text(img, title, {f.left, 28}, 0.7, kInk, 2);
  text(img, xLabel + (x.log ? " (log scale)" : ""),
       {(f.left + f.right) / 2 - textSize(xLabel, 0.55).width / 2, img.rows - 20}, 0.55, kInk);
  text(img, yLabel, {10, f.top - 6}, 0.45, kInk);
}

// A point's pixel; qualities below the axis are drawn at its bottom.
cv::Point pointPixel(const PlotPoint& p, const Axis& x, const Axis& y) {
  return cv::Point(int(std::lround(x.at(p.timeMs))), int(std::lround(y.at(std::max(p.quality, y.lo)))));
}

// The Pareto front's points joined in time order.
void drawFrontLine(cv::Mat& img, const std::vector<PlotPoint>& points, const Axis& x, const Axis& y) {
  std::vector<const PlotPoint*> front;
  for (const PlotPoint& p : points)
    if (p.onFront) front.push_back(&p);
  std::sort(front.begin(), front.end(), [](const PlotPoint* a, const PlotPoint* b) { return a->timeMs < b->timeMs; });
  for (size_t i = 1; i < front.size(); ++i)
    cv::line(img, pointPixel(*front[i - 1], x, y), pointPixel(*front[i], x, y), kFrontColor, 2, cv::LINE_AA);
}

// Where a label of `size` goes beside the point at `c`: the first of six spots around it,
// on up to four rings, that stays inside the plot and overlaps no label taken before; else
// the first spot inside; else right of the point.
cv::Rect placeLabel(cv::Point c, cv::Size size, const cv::Rect& inside, const std::vector<cv::Rect>& taken) {
  cv::Rect best;
  for (int ring = 0; ring < 4; ++ring)
    for (auto [dx, dy] : {std::pair{12, -6}, std::pair{12, 14}, std::pair{-12 - size.width, -6},
                          std::pair{-12 - size.width, 14}, std::pair{-size.width / 2, -14},
                          std::pair{-size.width / 2, 24}}) {
      const int ddy = dy + (dy < 0 ? -1 : 1) * 16 * ring;
      const cv::Rect r(c.x + dx, c.y + ddy - size.height, size.width, size.height + 3);
      if ((r & inside) != r) continue;
      if (best.area() == 0) best = r;
      bool free = true;
      for (const cv::Rect& t : taken) free = free && (r & t).area() == 0;
      if (free) return r;
    }
  if (best.area() == 0) best = cv::Rect(c.x + 12, c.y - 6 - size.height, size.width, size.height + 3);
  return best;
}

// Each point (a disc, or a triangle on the bottom edge with its value when below the axis),
// the default ringed, and its label.
void drawPoints(cv::Mat& img, const std::vector<PlotPoint>& points, const Axis& x, const Axis& y, const PlotArea& f) {
  std::vector<cv::Rect> taken;
  const cv::Rect inside(f.left + 2, f.top + 2, f.right - f.left - 4, f.bottom - f.top - 4);
  for (const PlotPoint& p : points) {
    cv::Point c = pointPixel(p, x, y);
    const bool below = p.quality < y.lo;
    if (below) c.y = f.bottom - 8;
    if (below)
      cv::drawMarker(img, c, p.onFront ? kFrontColor : kPoint, cv::MARKER_TRIANGLE_DOWN, 12, 2, cv::LINE_AA);
    else
      cv::circle(img, c, 5, p.onFront ? kFrontColor : kPoint, cv::FILLED, cv::LINE_AA);
    if (p.isDefault) cv::circle(img, c, 10, kDefaultColor, 2, cv::LINE_AA);
    const std::string label = below ? p.label + " (" + tickText(std::round(p.quality * 10) / 10) + ")" : p.label;
    const cv::Size ts = textSize(label, 0.42);
    const cv::Rect spot = placeLabel(c, ts, inside, taken);
    taken.push_back(spot);
    text(img, label, {spot.x, spot.y + ts.height}, 0.42, p.isDefault ? kDefaultColor : kInk);
  }
}

// The legend, in the top margin on the right.
void drawLegend(cv::Mat& img, const PlotArea& f) {
  const int ly = f.top - 14;
  int lx = f.right - 400;
  cv::circle(img, {lx, ly}, 5, kFrontColor, cv::FILLED, cv::LINE_AA);
  text(img, "Pareto front", {lx + 12, ly + 5}, 0.45, kInk);
  lx += 130;
  cv::circle(img, {lx, ly}, 5, kPoint, cv::FILLED, cv::LINE_AA);
  text(img, "dominated", {lx + 12, ly + 5}, 0.45, kInk);
  lx += 115;
  cv::circle(img, {lx, ly}, 9, kDefaultColor, 2, cv::LINE_AA);
  text(img, "default setting", {lx + 14, ly + 5}, 0.45, kInk);
}

}  // namespace

cv::Mat errorTimePlot(const std::vector<PlotPoint>& points, const std::string& title, const std::string& xLabel,
                      const std::string& yLabel, int width, int height) {
  checkPoints(points);
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const PlotArea f = plotArea(width, height);
  const Axis x = timeAxis(points, f), y = qualityAxis(points, f);
  drawAxes(img, x, y, f, title, xLabel, yLabel);
  drawFrontLine(img, points, x, y);
  drawPoints(img, points, x, y, f);
  drawLegend(img, f);
  return img;
}

}  // namespace s3d::cli

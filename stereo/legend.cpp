// Legend strips below diagnostics images; see legend.h for the layout contract.
#include "stereo/legend.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace s3d {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.4;  // per unit: about 9 px capitals at unit 1

// Geometry of both strips, in units (multiplied by legendUnit).
constexpr int kMargin = 4;
constexpr int kSwatch = 10;
constexpr int kSwatchGap = 4;    // swatch to its text
constexpr int kEntryGap = 12;    // text to the next swatch
constexpr int kBarHeight = 12;
constexpr int kTickLength = 4;

void requireRgb8(const cv::Mat& rgb, const char* what) {
  if (rgb.empty() || rgb.type() != CV_8UC3)
    throw std::invalid_argument(std::string(what) + ": expected a non-empty CV_8UC3 image, got " +
                                (rgb.empty() ? "an empty one" : "type " + cv::typeToString(rgb.type())));
}

int canvasWidth(int imageCols) { return std::max(imageCols, kLegendMinWidthPx); }

// The canvas for an image with a strip of stripHeight rows below; `strip` views that strip.
cv::Mat makeCanvas(const cv::Mat& rgb, int stripHeight, cv::Mat& strip) {
  cv::Mat canvas(rgb.rows + stripHeight, canvasWidth(rgb.cols), CV_8UC3, kLegendBackground);
  rgb.copyTo(canvas(cv::Rect(0, 0, rgb.cols, rgb.rows)));
  strip = canvas.rowRange(rgb.rows, canvas.rows);
  return canvas;
}

// Top-left corner of each entry's swatch (strip coordinates) and the number of lines.
struct SwatchLayout {
  std::vector<cv::Point> swatchTopLeft;
  int lines = 1;
};

SwatchLayout layoutSwatches(int canvasW, std::span<const LegendEntry> entries) {
  const int u = legendUnit(canvasW), line = legendLineHeightPx(u);
  SwatchLayout layout;
  int x = kMargin * u, y = kMargin * u;
  for (const LegendEntry& e : entries) {
    const int w = (kSwatch + kSwatchGap) * u + legendTextWidthPx(e.text, u);
    if (x > kMargin * u && x + w > canvasW - kMargin * u) {  // wrap, unless first on its line
      x = kMargin * u;
      y += line;
      ++layout.lines;
    }
    layout.swatchTopLeft.emplace_back(x, y + (line - kSwatch * u) / 2);
    x += w + kEntryGap * u;
  }
  return layout;
}

}  // namespace

int legendUnit(int widthPx) { return std::max(1, widthPx / 640); }

int legendLineHeightPx(int unit) { return 16 * unit; }

void drawLegendText(cv::Mat& rgb, const std::string& text, cv::Point topLeft, int unit,
                    cv::Vec3b color) {
  // The baseline sits 12 units below the top: 9-unit capitals with room for descenders.
  cv::putText(rgb, text, topLeft + cv::Point(0, 12 * unit), kFont, kFontScale * unit,
              cv::Scalar(color[0], color[1], color[2]), unit, cv::LINE_AA);
}

int legendTextWidthPx(const std::string& text, int unit) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, kFontScale * unit, unit, &baseline).width;
}

int swatchLegendHeightPx(int canvasWidthPx, std::span<const LegendEntry> entries) {
  const int u = legendUnit(canvasWidthPx);
  return 2 * kMargin * u + layoutSwatches(canvasWidthPx, entries).lines * legendLineHeightPx(u);
}

cv::Mat withSwatchLegend(const cv::Mat& rgb, std::span<const LegendEntry> entries) {
  requireRgb8(rgb, "withSwatchLegend");
  const int w = canvasWidth(rgb.cols), u = legendUnit(w), line = legendLineHeightPx(u);
  cv::Mat strip;
  cv::Mat canvas = makeCanvas(rgb, swatchLegendHeightPx(w, entries), strip);
  const SwatchLayout layout = layoutSwatches(w, entries);
  for (size_t i = 0; i < entries.size(); ++i) {
    const cv::Point p = layout.swatchTopLeft[i];
    const cv::Vec3b c = entries[i].color;
    strip(cv::Rect(p.x, p.y, kSwatch * u, kSwatch * u) & cv::Rect(0, 0, strip.cols, strip.rows))
        .setTo(cv::Scalar(c[0], c[1], c[2]));
    const int textTop = p.y - (line - kSwatch * u) / 2;
    drawLegendText(strip, entries[i].text, {p.x + (kSwatch + kSwatchGap) * u, textTop}, u);
  }
  return canvas;
}

int colorBarLegendHeightPx(int canvasWidthPx) {
  const int u = legendUnit(canvasWidthPx);
  return (2 * kMargin + kBarHeight + kTickLength) * u + 2 * legendLineHeightPx(u);
}

cv::Rect colorBarRect(int canvasWidthPx) {
  const int u = legendUnit(canvasWidthPx);
  return {kMargin * u, kMargin * u + legendLineHeightPx(u), canvasWidthPx - 2 * kMargin * u,
          kBarHeight * u};
}

cv::Mat withColorBarLegend(const cv::Mat& rgb, const std::string& title,
                           const std::function<cv::Vec3b(float t)>& colorAt,
                           std::span<const LegendTick> ticks) {
  requireRgb8(rgb, "withColorBarLegend");
  const int w = canvasWidth(rgb.cols), u = legendUnit(w);
  cv::Mat strip;
  cv::Mat canvas = makeCanvas(rgb, colorBarLegendHeightPx(w), strip);
  drawLegendText(strip, title, {kMargin * u, kMargin * u}, u);

  const cv::Rect bar = colorBarRect(w);
  for (int x = 0; x < bar.width; ++x) {
    const cv::Vec3b c = colorAt((static_cast<float>(x) + 0.5f) / static_cast<float>(bar.width));
    strip(cv::Rect(bar.x + x, bar.y, 1, bar.height)).setTo(cv::Scalar(c[0], c[1], c[2]));
  }
  const int tickTop = bar.y + bar.height, labelTop = tickTop + kTickLength * u;
  for (const LegendTick& tick : ticks) {
    const float t = std::clamp(tick.t, 0.0f, 1.0f);
    const int x = std::min(bar.x + static_cast<int>(std::lround(t * bar.width)), bar.br().x - 1);
    strip(cv::Rect(std::max(0, x - u / 2), tickTop, u, kTickLength * u))
        .setTo(cv::Scalar(kLegendText[0], kLegendText[1], kLegendText[2]));
    // Centre the label on its tick but keep it inside the canvas.
    const int tw = legendTextWidthPx(tick.text, u);
    const int left = std::clamp(x - tw / 2, 0, std::max(0, w - tw));
    drawLegendText(strip, tick.text, {left, labelTop}, u);
  }
  return canvas;
}

}  // namespace s3d

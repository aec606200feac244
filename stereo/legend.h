#pragma once
// Legend strips and labels for the diagnostics images (pixel classes, parallax heat map,
// clamp masks) and the contact sheet. All images are CV_8UC3 in R, G, B order.
//
// A legend strip goes below the image. The canvas is max(image width, kLegendMinWidthPx)
// wide, so that a legend stays legible below an image as small as 1x1: a narrower image
// sits at the top-left and the rest of the canvas is kLegendBackground. Text and swatches
// scale by an integer unit (legendUnit) so that they stay readable on a 4K frame viewed
// scaled down.

#include <functional>
#include <span>
#include <string>

#include <opencv2/core.hpp>

namespace s3d {

inline constexpr int kLegendMinWidthPx = 240;
inline const cv::Vec3b kLegendBackground{0, 0, 0};
inline const cv::Vec3b kLegendText{255, 255, 255};

// One swatch of a categorical legend: a flat color and what it means.
struct LegendEntry {
  cv::Vec3b color;
  std::string text;
};

// A labelled tick under a color bar; t in [0, 1] from the bar's left end to its right end.
struct LegendTick {
  float t = 0;
  std::string text;
};

// Integer scale of legend text, swatches and margins for a canvas widthPx wide:
// 1 below 1280 px, widthPx / 640 from there (3 for a 1920-wide frame).
int legendUnit(int widthPx);

// Height in pixels of one line of legend text at `unit` (16 * unit).
int legendLineHeightPx(int unit);

// Draws `text` in `rgb` (CV_8UC3) with its top-left corner at `topLeft`, in the small
// font at `unit`. The text is clipped to `rgb`: draw into an ROI to clip it to a cell.
void drawLegendText(cv::Mat& rgb, const std::string& text, cv::Point topLeft, int unit,
                    cv::Vec3b color = kLegendText);

// Width in pixels of `text` drawn by drawLegendText at `unit`.
int legendTextWidthPx(const std::string& text, int unit);

// Returns rgb (CV_8UC3, not empty) with a strip below holding one swatch and text per
// entry, flowed left to right and wrapped into as many lines as the width needs.
// Size: max(rgb.cols, kLegendMinWidthPx) wide, rgb.rows + swatchLegendHeightPx(...) high.
cv::Mat withSwatchLegend(const cv::Mat& rgb, std::span<const LegendEntry> entries);

// Height of the strip withSwatchLegend appends for these entries on a canvas this wide.
int swatchLegendHeightPx(int canvasWidthPx, std::span<const LegendEntry> entries);

// Returns rgb (CV_8UC3, not empty) with a strip below holding a title line, a color bar
// (colorAt(t) for t from 0 at its left end to 1 at its right end) and the ticks' labels
// under it. Size: max(rgb.cols, kLegendMinWidthPx) wide, rgb.rows + colorBarLegendHeightPx.
cv::Mat withColorBarLegend(const cv::Mat& rgb, const std::string& title,
                           const std::function<cv::Vec3b(float t)>& colorAt,
                           std::span<const LegendTick> ticks);

// Height of the strip withColorBarLegend appends on a canvas this wide.
int colorBarLegendHeightPx(int canvasWidthPx);

// Where the color bar lies inside a color-bar legend strip (strip coordinates, so add the
// image's rows for canvas coordinates), for a canvas this wide. Column x of the bar shows
// colorAt((x - rect.x + 0.5) / rect.width).
cv::Rect colorBarRect(int canvasWidthPx);

}  // namespace s3d

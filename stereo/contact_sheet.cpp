// Contact sheet: labelled tiles on a grid (layout contract in contact_sheet.h).
#include "stereo/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "stereo/legend.h"

namespace s3d {
namespace {

// Display value in [0, 1] to 8 bits; NaN becomes 0.
inline uint8_t toByte(float v) {
  const float c = v > 0 ? (v < 1 ? v : 1) : 0;
  return static_cast<uint8_t>(std::lround(c * 255.0f));
}

int scaledHeight(const cv::Mat& image, int tileWidth) {
  const double h = static_cast<double>(tileWidth) * image.rows / image.cols;
  return std::max(1, static_cast<int>(std::lround(h)));
}

}  // namespace

int contactLabelBandPx(int tileWidth) { return legendLineHeightPx(legendUnit(tileWidth)); }

cv::Mat contactTileRgb(const cv::Mat& image) {
  const int ch = image.channels(), depth = image.depth();
  if (image.empty() || ch == 2 || ch > 4 || (depth != CV_8U && depth != CV_32F))
    throw std::invalid_argument(
        "contactTileRgb: expected a non-empty CV_8UC1/3/4 or CV_32FC1/3/4 image, got " +
        (image.empty() ? std::string("an empty one") : cv::typeToString(image.type())));
  cv::Mat rgb(image.size(), CV_8UC3);
  for (int y = 0; y < image.rows; ++y) {
    cv::Vec3b* out = rgb.ptr<cv::Vec3b>(y);
    for (int x = 0; x < image.cols; ++x) {
      // Grey is channel 0 three times; RGB(A) takes channels 0, 1, 2.
      for (int c = 0; c < 3; ++c) {
        const int src = x * ch + (ch == 1 ? 0 : c);
        out[x][c] = depth == CV_8U ? image.ptr<uint8_t>(y)[src] : toByte(image.ptr<float>(y)[src]);
      }
    }
  }
  return rgb;
}

cv::Mat contactSheet(const std::vector<ContactTile>& tiles, int columns, int tileWidth) {
  if (tiles.empty()) throw std::invalid_argument("contactSheet: no tiles");
  if (columns < 1 || tileWidth < 1)
    throw std::invalid_argument("contactSheet: columns (" + std::to_string(columns) +
                                ") and tile width (" + std::to_string(tileWidth) +
                                ") must be at least 1");
  const int n = static_cast<int>(tiles.size());
  const int cols = std::min(columns, n), gridRows = (n + cols - 1) / cols;
  const int band = contactLabelBandPx(tileWidth), gap = kContactGapPx;

  std::vector<cv::Mat> scaled(n);
  for (int i = 0; i < n; ++i) {
    cv::Mat rgb;
    try {
      rgb = contactTileRgb(tiles[i].image);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("contactSheet: tile \"" + tiles[i].label + "\": " + e.what());
    }
    const cv::Size size(tileWidth, scaledHeight(rgb, tileWidth));
    if (size == rgb.size()) {
      scaled[i] = rgb;
    } else {
      // Nearest when enlarging keeps class colors exact; area averaging when shrinking.
      const bool shrink = size.width < rgb.cols;
      cv::resize(rgb, scaled[i], size, 0, 0, shrink ? cv::INTER_AREA : cv::INTER_NEAREST);
    }
  }

  std::vector<int> rowTop(gridRows + 1, gap);  // top of each grid row; last = sheet height
  for (int r = 0; r < gridRows; ++r) {
    int tallest = 0;
    for (int i = r * cols; i < std::min(n, (r + 1) * cols); ++i) tallest = std::max(tallest, scaled[i].rows);
    rowTop[r + 1] = rowTop[r] + band + tallest + gap;
  }

  const int width = cols * tileWidth + (cols + 1) * gap;
  const cv::Vec3b bg = kContactBackground;
  cv::Mat sheet(rowTop[gridRows], width, CV_8UC3, cv::Scalar(bg[0], bg[1], bg[2]));
  const int u = legendUnit(tileWidth);
  for (int i = 0; i < n; ++i) {
    const int x = gap + (i % cols) * (tileWidth + gap), y = rowTop[i / cols];
    cv::Mat label = sheet(cv::Rect(x, y, tileWidth, band));
    const cv::Vec3b lb = kLegendBackground;
    label.setTo(cv::Scalar(lb[0], lb[1], lb[2]));
    drawLegendText(label, tiles[i].label, {2 * u, 0}, u);  // clipped to the cell
    scaled[i].copyTo(sheet(cv::Rect(x, y + band, tileWidth, scaled[i].rows)));
  }
  return sheet;
}

}  // namespace s3d

#pragma once
// A contact sheet: labelled images in a grid, one PNG that shows a frame's inspection at a
// glance (`s3d inspect`: source, depth, parallax heat map, hole classes, left, right,
// anaglyph). CV_8UC3 in R, G, B order. Pure image math, no I/O.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace s3d {

struct ContactTile {
  std::string label;  // drawn above the image, clipped to the tile's width
  cv::Mat image;      // display values: CV_8UC1/3/4 or CV_32FC1/3/4 in [0, 1] (see contactTileRgb)
};

inline constexpr int kContactGapPx = 4;                // between cells and around the sheet
inline const cv::Vec3b kContactBackground{32, 32, 32}; // gaps and below shorter tiles

// Height in pixels of the label band above each tile for tiles this wide (one legend text
// line, stereo/legend.h: 16 px below 1280 px).
int contactLabelBandPx(int tileWidth);

// The display conversion contactSheet applies to a tile image, to CV_8UC3 RGB at its size:
// 8-bit as is; float clamped to [0, 1] (NaN to 0) and scaled by 255, rounded; one channel
// is grey (R = G = B); a fourth channel (alpha) and any beyond it are dropped. Other types
// (2 channels, other depths) and empty images throw std::invalid_argument.
cv::Mat contactTileRgb(const cv::Mat& image);

// Tiles in reading order on a grid of min(columns, tiles.size()) columns. Each cell is
// tileWidth wide: a label band (contactLabelBandPx, black, white text) above the image
// scaled to tileWidth x max(1, round(tileWidth * rows / cols)) (area average when
// shrinking; nearest when enlarging, so that small diagnostics stay crisp and their flat
// colors exact). A grid row is as tall as its tallest cell; cells sit at the top-left of
// their slot, separated and surrounded by kContactGapPx of kContactBackground:
//   width  = C * tileWidth + (C + 1) * kContactGapPx, C = min(columns, tiles.size())
//   height = sum over grid rows of (band + tallest image) + (rows + 1) * kContactGapPx.
// Throws std::invalid_argument for no tiles, columns < 1, tileWidth < 1, or a tile that
// contactTileRgb rejects (naming its label).
cv::Mat contactSheet(const std::vector<ContactTile>& tiles, int columns, int tileWidth);

}  // namespace s3d

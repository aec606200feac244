#pragma once
// Colour grading through a 3D LUT (16^3 by default) with trilinear interpolation, applied to
// display-encoded (sRGB) values in [0, 1], as grading tools author LUTs.

#include <opencv2/core.hpp>

#include <filesystem>
#include <vector>

namespace s3d {

struct ColorLut {
  int size = 16;                   // nodes per axis (>= 2)
  std::vector<cv::Vec3f> table;    // size^3 outputs, index r + size * (g + size * b)
};

// Node (r, g, b) holds (r, g, b) / (size - 1).
ColorLut identityLut(int size = 16);

// A look: contrast about mid-grey, saturation about the luma, and a warm/cool tint
// (+ warm), baked into a LUT. Outputs clamped to [0, 1].
ColorLut lookLut(float contrast, float saturation, float warmth, int size = 16);

// Reads an Adobe/Resolve .cube file (LUT_3D_SIZE N, then N^3 lines "r g b", red fastest).
// Throws std::runtime_error naming the file and line for a bad file.
ColorLut readCubeLut(const std::filesystem::path& file);

// Trilinear lookup of c (clamped to [0, 1]; NaN as 0).
cv::Vec3f applyLut(const ColorLut& lut, cv::Vec3f c);

// applyLut on every pixel of `rgb` (CV_32FC3, in place). Rows in parallel, deterministic.
void applyLut(cv::Mat& rgb, const ColorLut& lut);

// The LUT laid out for image loops: four floats an entry (the fourth unused), so that each tap
// is one vector load and the lerps run on r, g, b at once.
struct PackedLut {
  typedef float Entry __attribute__((vector_size(16)));
  int size = 0;
  std::vector<Entry> table;
};
PackedLut packLut(const ColorLut& lut);

// applyLut on the n pixels at px, in place: the same results as applyLut(lut, c) on each.
void applyLutRow(const PackedLut& lut, cv::Vec3f* px, int n);

}  // namespace s3d

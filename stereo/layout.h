#pragma once
// Packing two eyes into one frame for delivery or preview. Pure image math, no I/O.
// All inputs are CV_32FC(n) with channels in R, G, B(, A, ...) order. Bad input (empty
// eyes, other depths than float, eyes of different size or type) throws
// std::invalid_argument naming the function and both sizes/types.

#include <opencv2/core.hpp>

namespace s3d {

// Left | right, both eyes of the same size and type; the output has their type.
// full (half = false): 2W x H.
// half: each eye squeezed to ceil(W/2) columns, column j the mean of columns 2j and 2j+1;
// for an odd W the last column has no partner and is copied unaveraged. The output is
// 2 * ceil(W/2) x H: one eye's width for an even W, W + 1 for an odd W (so that each eye
// is exactly one half of the frame, as side-by-side decoders split it).
// `out`: a buffer to write into when it has the output's size and type (else a new one);
// it must not share memory with the eyes.
cv::Mat sideBySide(const cv::Mat& left, const cv::Mat& right, bool half, cv::Mat out = {});

// Left above right, as sideBySide with rows for columns: full W x 2H; half W x 2*ceil(H/2),
// row j of each eye the mean of rows 2j and 2j+1, an odd last row copied.
cv::Mat topBottom(const cv::Mat& left, const cv::Mat& right, bool half, cv::Mat out = {});

// Red-cyan anaglyph by Dubois' least-squares projection (E. Dubois, "A projection method to
// generate anaglyph stereo images", ICASSP 2001): out = clamp(ML * left + MR * right, 0, 1)
// per pixel with Dubois' red-cyan matrices (layout.cpp). Inputs are linear RGB, same size,
// CV_32FC(n): n >= 3 (channels past the third, e.g. alpha, are ignored) or n = 1 (grey,
// replicated to R = G = B); the two eyes may differ in n. Output is CV_32FC3 linear RGB in
// [0, 1]; a NaN result becomes 0.
cv::Mat anaglyphDubois(const cv::Mat& leftLinear, const cv::Mat& rightLinear);

}  // namespace s3d

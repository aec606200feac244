#pragma once
// What `s3d compare` reads: the two images brought to one comparable scale, the synthesized
// eye's pixel classes from its diagnostics image, and a visibility mask.

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "io/image_io.h"

namespace s3d::cli {

// The scale images are compared on. Display: what a viewer sees, values in [0, 1]: integer
// (sRGB) files as their codes / code max; float (linear, scene-referred) files tone-mapped
// with Reinhard x / (1 + x) at an exposure, then sRGB-encoded (without quantizing to 8 bits).
// Linear: linear light (integer files sRGB-decoded) divided by a stated peak, clamped to [0, 1].
enum class CompareScale { Display, Linear };

// An image file's color as stored: CV_32FC3 R, G, B (channels found by name; a one-channel
// image is replicated as grey; otherwise the first three channels), its transfer and, for
// float files that carry it, the s3d:exposure header value (s3d render writes it).
struct ComparedFile {
  cv::Mat rgb;
  Transfer transfer = Transfer::Linear;
  std::optional<double> exposure;
};

// Reads `path` for frame `frame`. wantExposure: also look up s3d:exposure (a float file with a
// depth channel only; io returns header attributes with a frame's depth). Throws IoError
// naming the file and frame (missing, unreadable, two channels).
ComparedFile readComparedFile(const std::string& path, int frame, bool wantExposure);

// f.rgb on `scale` (values in [0, 1]): exposure is the display tone map's (finite, > 0),
// peakLinear the linear peak (finite, > 0). A NaN in linear mode throws IoError naming the
// file and frame (display mode's tone map takes NaN to 0). Allocates the result.
cv::Mat toCompareScale(const ComparedFile& f, CompareScale scale, double exposure, double peakLinear,
                       const std::string& path, int frame);

// The synthesized eye's PixelClass plane (CV_8U, eyeSize) from a pixel-class image that
// `s3d convert --diagnostics` writes (<view>.holes.png): the eye at the top-left in the flat
// class colors (stereo/diagnostics.h), the legend strip below and (for narrow eyes) right of
// it ignored. Throws IoError naming the file and frame for an image smaller than the eye, with
// fewer than three channels, or with a color that is no class's (its pixel and value named).
cv::Mat readPixelClasses(const std::string& path, cv::Size eyeSize, int frame);

// CV_8U 255 where the mask image (eyeSize, any channel count) is white (first channel above
// one half: Middlebury's occl.png is 0 / 255), else 0. Throws IoError naming the file and
// frame for a missing file or another size.
cv::Mat readVisibleMask(const std::string& path, cv::Size eyeSize, int frame);

}  // namespace s3d::cli

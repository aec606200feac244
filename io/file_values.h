#pragma once
// Preparing an ImageToWrite for a file: channel names and the values to store in the file's
// convention (float/half files linear, 8/16-bit files sRGB). Internal to io/.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "io/image_io.h"

namespace s3d {

// image.channels, or defaultChannelNames when empty. Throws IoError when the count differs.
std::vector<std::string> channelNamesOf(const ImageToWrite& image, const std::string& path,
                                        int frame);

// A new CV_32FC(n) image of the values to store with pixel type t: converted to the file's
// transfer (alpha untouched), clamped to [0,1] for integer types and to the half range for
// half. CV_8U pixels are display codes (sRGB) whatever image.transfer says. Throws IoError
// for other pixel depths.
cv::Mat fileValues(const ImageToWrite& image, const std::vector<std::string>& names, PixelType t,
                   const std::string& path, int frame);

}  // namespace s3d

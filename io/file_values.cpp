#include "io/file_values.h"

#include "io/channel_names.h"
#include "io/io_error.h"
#include "io/transfer.h"

namespace s3d {

std::vector<std::string> channelNamesOf(const ImageToWrite& image, const std::string& path,
                                        int frame) {
  const int n = image.pixels.channels();
  if (image.channels.empty()) return defaultChannelNames(n);
  if (int(image.channels.size()) != n)
    throw ioError(path, frame,
                  std::to_string(image.channels.size()) + " channel names for " +
                      std::to_string(n) + " channels");
  return image.channels;
}

cv::Mat fileValues(const ImageToWrite& image, const std::vector<std::string>& names, PixelType t,
                   const std::string& path, int frame) {
  cv::Mat values;
  Transfer transfer = image.transfer;
  if (image.pixels.depth() == CV_8U) {
    image.pixels.convertTo(values, CV_32F, 1.0 / 255.0);
    transfer = Transfer::SRGB;
  } else if (image.pixels.depth() == CV_32F) {
    values = image.pixels.clone();
  } else {
    throw ioError(path, frame, "pixels must be CV_32F or CV_8U");
  }
  convertTransfer(values, names, transfer, isIntegerType(t) ? Transfer::SRGB : Transfer::Linear);
  if (isIntegerType(t)) clampUnit(values);
  if (t == PixelType::Half) clampHalfRange(values);
  return values;
}

}  // namespace s3d

// Reading images and frames (color + depth) through the OpenImageIO module (io/oiio/). Every
// file is read as float in one call; 8/16-bit values arrive normalized to [0,1] (OIIO's
// convention), and depth from integer files is scaled back to its integer codes, because integer
// depth (a disparity PNG, a 16-bit depth map) is a code whose meaning the depth kind defines.

#include "io/image_io.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

#include "io/channel_names.h"
#include "io/data_window.h"
#include "io/io_error.h"
#include "io/oiio_module.h"

namespace s3d {
namespace {

using Attributes = std::vector<std::pair<std::string, std::string>>;

cv::Mat readPixels(const oiio::Module& module, oiio::Reader* reader, const oiio::StoredHeader& h,
                   const std::string& path, int frame) {
  if (h.depth > 1) throw ioError(path, frame, "volume images are not supported");
  if (h.channels < 1 || h.channels > CV_CN_MAX)
    throw ioError(path, frame,
                  std::to_string(h.channels) + " channels (s3d reads 1 to " +
                      std::to_string(CV_CN_MAX) + ")");
  cv::Mat data(h.height, h.width, CV_32FC(h.channels));
  std::string problem;
  if (!module.readPixels(reader, reinterpret_cast<float*>(data.data), &problem))
    throw ioError(path, frame, problem);
  const bool hasDisplayWindow = h.fullWidth > 0 && h.fullHeight > 0;
  if (!hasDisplayWindow) return data;
  return placeInDisplayWindow(data, cv::Rect(h.x, h.y, h.width, h.height),
                              cv::Rect(h.fullX, h.fullY, h.fullWidth, h.fullHeight));
}

Image readImageAndAttributes(const std::string& path, int frame, Attributes* attributes) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ioError(path, frame, "file not found");
  const oiio::Module& module = oiioModuleFor(path, frame);
  oiio::StoredHeader header;
  std::string problem;
  const std::unique_ptr<oiio::Reader, void (*)(oiio::Reader*)> reader(
      module.open(path.c_str(), &header, &problem), module.close);
  if (!reader) throw ioError(path, frame, problem);
  Image image;
  image.pixels = readPixels(module, reader.get(), header, path, frame);
  image.channels = header.channelNames;
  image.codeMax = header.codeMax;
  image.transfer = image.codeMax == 1.0 ? Transfer::Linear : Transfer::SRGB;
  if (attributes) *attributes = header.attributes;
  return image;
}

int findChannel(const std::vector<std::string>& channels, const std::string& name) {
  for (size_t c = 0; c < channels.size(); ++c)
    if (channels[c] == name) return int(c);
  return -1;
}

// The index of the depth channel: the requested one, else "Z", else "depth.Z", else (a
// separate depth file only) the first channel.
int findDepthChannel(const std::vector<std::string>& channels, const std::string& requested,
                     bool separateFile, const std::string& path, int frame) {
  const std::string has = "file has " + joinNames(channels);
  if (!requested.empty()) {
    const int c = findChannel(channels, requested);
    if (c < 0) throw ioError(path, frame, "no depth channel \"" + requested + "\" (" + has + ")");
    return c;
  }
  for (const char* name : {"Z", "depth.Z"})
    if (const int c = findChannel(channels, name); c >= 0) return c;
  if (separateFile) return 0;
  throw ioError(path, frame, "no depth channel (looked for \"Z\", \"depth.Z\"; " + has + ")");
}

// Channels `keep` of src, in that order, as one CV_32FC(keep.size()) image.
cv::Mat selectChannels(const cv::Mat& src, const std::vector<int>& keep) {
  cv::Mat dst(src.size(), CV_32FC(int(keep.size())));
  std::vector<int> fromTo;
  for (size_t i = 0; i < keep.size(); ++i) {
    fromTo.push_back(keep[i]);
    fromTo.push_back(int(i));
  }
  cv::mixChannels(&src, 1, &dst, 1, fromTo.data(), keep.size());
  return dst;
}

// Depth channel c of image: float values as stored, integer codes for integer files.
cv::Mat depthPlane(const Image& image, int c) {
  cv::Mat depth = selectChannels(image.pixels, {c});
  if (image.codeMax != 1.0)
    depth.forEach<float>([&](float& v, const int*) { v = std::round(v * float(image.codeMax)); });
  return depth;
}

std::string sizeText(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

void takeDepthFromColorFile(const FrameSource& src, const Image& color, Frame& out) {
  const int z = findDepthChannel(color.channels, src.depthChannel, false, src.colorPath, src.frame);
  out.depth = depthPlane(color, z);
  out.depthCodeMax = color.codeMax;
  std::vector<int> keep;
  for (int c = 0; c < int(color.channels.size()); ++c)
    if (c != z) keep.push_back(c);
  if (keep.empty())
    throw ioError(src.colorPath, src.frame,
                  "no color channels besides the depth channel \"" + color.channels[z] + "\"");
  out.color = selectChannels(color.pixels, keep);
  for (int c : keep) out.colorChannels.push_back(color.channels[c]);
}

void takeDepthFromDepthFile(const FrameSource& src, const Image& color, Frame& out) {
  const Image depth = readImage(src.depthPath, src.frame);
  const int z = findDepthChannel(depth.channels, src.depthChannel, true, src.depthPath, src.frame);
  if (depth.pixels.size() != color.pixels.size())
    throw ioError(src.depthPath, src.frame,
                  "color is " + sizeText(color.pixels) + ", depth is " + sizeText(depth.pixels) +
                      " (color file " + src.colorPath + ")");
  out.depth = depthPlane(depth, z);
  out.depthCodeMax = depth.codeMax;
  out.color = color.pixels;
  out.colorChannels = color.channels;
}

}  // namespace

Image readImage(const std::string& path, int frame) {
  return readImageAndAttributes(path, frame, nullptr);
}

Frame readFrame(const FrameSource& src) {
  Frame out;
  const Image color = readImageAndAttributes(src.colorPath, src.frame, &out.attributes);
  out.transfer = color.transfer;
  if (src.depthPath.empty() || src.depthPath == src.colorPath)
    takeDepthFromColorFile(src, color, out);
  else
    takeDepthFromDepthFile(src, color, out);
  return out;
}

}  // namespace s3d

// Reading images and frames (color + depth) through OpenImageIO. Every file is read as
// float in one call; 8/16-bit values arrive normalized to [0,1] (OIIO's convention), and
// depth from integer files is scaled back to its integer codes, because integer depth
// (a disparity PNG, a 16-bit depth map) is a code whose meaning the depth kind defines.

#include "io/image_io.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "io/channel_names.h"
#include "io/data_window.h"
#include "io/io_error.h"

namespace s3d {
namespace {

using Attributes = std::vector<std::pair<std::string, std::string>>;

// The largest code of an integer pixel type; 1 for float types.
double codeMaxOf(OIIO::TypeDesc format) {
  switch (format.basetype) {
    case OIIO::TypeDesc::UINT8:
      return 255.0;
    case OIIO::TypeDesc::INT8:
      return 127.0;
    case OIIO::TypeDesc::UINT16:
      return 65535.0;
    case OIIO::TypeDesc::INT16:
      return 32767.0;
    case OIIO::TypeDesc::UINT32:
      return 4294967295.0;
    case OIIO::TypeDesc::INT32:
      return 2147483647.0;
    default:
      return 1.0;
  }
}

// Header attributes named "s3d:*", numbers stringified.
Attributes s3dAttributes(const OIIO::ImageSpec& spec) {
  Attributes out;
  for (const OIIO::ParamValue& p : spec.extra_attribs) {
    const std::string name = p.name().string();
    if (name.rfind("s3d:", 0) == 0) out.emplace_back(name, p.get_string(0));
  }
  return out;
}

cv::Mat readPixels(OIIO::ImageInput& in, const std::string& path, int frame) {
  const OIIO::ImageSpec& spec = in.spec();
  if (spec.depth > 1) throw ioError(path, frame, "volume images are not supported");
  if (spec.nchannels < 1 || spec.nchannels > CV_CN_MAX)
    throw ioError(path, frame,
                  std::to_string(spec.nchannels) + " channels (s3d reads 1 to " +
                      std::to_string(CV_CN_MAX) + ")");
  cv::Mat data(spec.height, spec.width, CV_32FC(spec.nchannels));
  if (!in.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, data.data))
    throw ioError(path, frame, "cannot read pixels: " + in.geterror());
  const bool hasDisplayWindow = spec.full_width > 0 && spec.full_height > 0;
  if (!hasDisplayWindow) return data;
  return placeInDisplayWindow(
      data, cv::Rect(spec.x, spec.y, spec.width, spec.height),
      cv::Rect(spec.full_x, spec.full_y, spec.full_width, spec.full_height));
}

Image readImageAndAttributes(const std::string& path, int frame, Attributes* attributes) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ioError(path, frame, "file not found");
  OIIO::ImageSpec config;  // values as stored: no premultiplying of PNG/TIFF color by alpha
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw ioError(path, frame, "cannot open: " + OIIO::geterror());
  Image image;
  image.pixels = readPixels(*in, path, frame);
  image.channels = in->spec().channelnames;
  image.codeMax = codeMaxOf(in->spec().format);
  image.transfer = image.codeMax == 1.0 ? Transfer::Linear : Transfer::SRGB;
  if (attributes) *attributes = s3dAttributes(in->spec());
  in->close();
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

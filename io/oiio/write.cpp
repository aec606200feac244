// Writing through OpenImageIO, for io/image_write.cpp: the values arrive in the file's
// convention and clamped; OIIO quantizes them to the pixel type (rounding).

#include <OpenImageIO/imageio.h>

#include "io/oiio/functions.h"

namespace s3d::oiio {
namespace {

OIIO::TypeDesc typeDescOf(PixelType t) {
  switch (t) {
    case PixelType::Half:
      return OIIO::TypeDesc::HALF;
    case PixelType::Float:
      return OIIO::TypeDesc::FLOAT;
    case PixelType::UInt8:
      return OIIO::TypeDesc::UINT8;
    case PixelType::UInt16:
      return OIIO::TypeDesc::UINT16;
  }
  return OIIO::TypeDesc::UNKNOWN;
}

// The last `image.floatChannels` channels are float whatever the type; the first of them is Z
// when zIndex >= 0.
OIIO::ImageSpec specOf(const StoredImage& image) {
  const std::vector<std::string>& names = image.channelNames;
  OIIO::ImageSpec spec(image.width, image.height, int(names.size()), typeDescOf(image.type));
  spec.channelnames = names;
  spec.alpha_channel = -1;
  for (size_t c = 0; c < names.size(); ++c)
    if (names[c] == "A") spec.alpha_channel = int(c);
  if (image.floatChannels > 0) {
    spec.channelformats.assign(names.size(), typeDescOf(image.type));
    for (size_t c = names.size() - size_t(image.floatChannels); c < names.size(); ++c)
      spec.channelformats[c] = OIIO::TypeDesc::FLOAT;
    spec.z_channel = image.zIndex;
  }
  spec.attribute("oiio:ColorSpace", isIntegerType(image.type) ? "sRGB" : "Linear");
  // Color is written as given, never divided by alpha (see the alpha note in io/image_io.h).
  if (isIntegerType(image.type)) spec.attribute("oiio:UnassociatedAlpha", 1);
  if (!image.compression.empty()) spec.attribute("compression", image.compression);
  for (const auto& [name, value] : image.attributes) spec.attribute(name, value);
  return spec;
}

}  // namespace

bool writeImage(const char* path, const StoredImage& image, const float* pixels, std::string* problem) {
  try {
    const OIIO::ImageSpec spec = specOf(image);
    auto out = OIIO::ImageOutput::create(path);
    if (!out) {
      *problem = "cannot write this format: " + OIIO::geterror();
      return false;
    }
    if (!out->open(path, spec)) {
      *problem = "cannot write: " + out->geterror();
      return false;
    }
    if (!out->write_image(OIIO::TypeDesc::FLOAT, pixels) || !out->close()) {
      *problem = "cannot write: " + out->geterror();
      return false;
    }
    return true;
  } catch (const std::exception& e) {
    *problem = std::string("cannot write: ") + e.what();
    return false;
  }
}

}  // namespace s3d::oiio

#pragma once
// The pixel format an encoder gets when none is asked for (io/'s video writer, internal).

extern "C" {
#include <libavcodec/avcodec.h>
}

#include <string>

#include "io/video.h"

namespace s3d {

// ffv1 keeps RGB (bgr0, gbrp10/12/16 at the source's depth); others their first format, or
// at more than 8 bits their 4:2:0 (else 4:2:2) format of 10 or 12 bits; prores_ks 4:2:2 10-bit.
AVPixelFormat defaultPixelFormat(const AVCodec& codec, int bits);

// The encoder and pixel format a writer of `path` with these settings uses. Throws IoError
// naming the file for an unknown encoder, one the container cannot hold (listing those it
// can), or a pixel format the encoder does not take.
struct ChosenEncoding {
  const AVCodec* codec = nullptr;
  AVPixelFormat pixelFormat = AV_PIX_FMT_NONE;
};
ChosenEncoding chooseEncoding(const std::string& path, const VideoWriteSettings& settings);
}  // namespace s3d

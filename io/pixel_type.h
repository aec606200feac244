#pragma once
// The pixel types s3d writes, shared by io/ and the OpenImageIO module (io/oiio/).

namespace s3d {

enum class PixelType { Half, Float, UInt8, UInt16 };

// 8/16-bit files hold sRGB codes; half and float files linear light.
constexpr bool isIntegerType(PixelType t) { return t == PixelType::UInt8 || t == PixelType::UInt16; }

}  // namespace s3d

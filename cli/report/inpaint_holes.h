#pragma once
// The slow, strong hole fill of the report: OpenCV's inpainting (Navier-Stokes, Bertalmio et
// al. 2001) of the pixels that fill none left empty.

#include "stereo/reproject.h"

namespace s3d::cli {

// Fills every PixelClass::Empty pixel of `eye` (reprojected with HoleFill::None and
// diagnostics, so that eye.pixelClass is set) channel by channel with cv::inpaint (INPAINT_NS,
// radius radiusPx) from the pixels around it. No empty pixel: nothing changes.
// Throws std::invalid_argument when eye.pixelClass is missing.
void inpaintHoles(EyeResult& eye, double radiusPx = 3);

}  // namespace s3d::cli

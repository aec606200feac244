#pragma once
// The stereo rig and the parallax model (docs/parallax.md).
//
// Convention used everywhere in s3d: pixel x covers [x, x+1) and its center is x + 0.5.
// Parallax d is in output pixels, positive behind the screen, and is the full left-to-right
// parallax of the rig; an eye at offset k (in units of the interaxial) sees a source pixel
// at x' = x + k * d.

#include <limits>

namespace s3d {

inline constexpr double kUnlimited = std::numeric_limits<double>::infinity();

struct StereoRig {
  double focalPx = 1000.0;     // f_px in output pixels: (W/2) / tan(fov/2)
  double interaxial = 0.065;   // b, scene units
  double convergence = 10.0;   // z_c, scene units: this plane has zero parallax; inf = parallel rig
  double zMin = 0.0;           // min-Z clamp, scene units; 0 = off
  double dBackPx = kUnlimited; // separation clamp behind the screen, pixels (> 0); inf = off
  double dFrontPx = kUnlimited;// separation clamp in front of the screen, pixels (> 0); inf = off
};

// Focal length in pixels from a horizontal field of view (degrees, in (0, 180)) and a width.
double focalFromFov(double fovDeg, int widthPx);

// Maximum parallax behind the screen so that the eyes never diverge: the on-screen parallax
// (d / W * screen width) must stay below the viewer's eye separation.
double dBackFromDisplay(double eyeSeparationMm, double screenWidthMm, int widthPx);

// Full parallax d(z) = f_px * b * (1/z_c - 1/z) for planar depth z (no clamps).
double parallaxPx(const StereoRig& rig, double z);

// A view to synthesize: its name ("left", "right") and its offset k in interaxials
// relative to the source camera (center source: -0.5 / +0.5; left source: right at +1).
struct EyeView {
  const char* name = "right";
  double k = 0.5;
};

}  // namespace s3d

#pragma once
// Overlays on finished eyes: a HUD, subtitles or a logo composited "over" each eye after the
// stereo conversion, shifted horizontally so that it appears at a chosen parallax, as games
// and films place them. Pure image math, no I/O: the caller brings the overlay as
// premultiplied RGBA in the space it composites in (docs/parallax.md, "Overlays").

#include <optional>

#include <opencv2/core.hpp>

#include "stereo/depth.h"
#include "stereo/rig.h"

namespace s3d {

// How an eye's stored values relate to the overlay's compositing.
struct OverlayTarget {
  int alphaChannel = -1;       // the eye's coverage channel (>= 3), -1: none (an opaque eye)
  bool straightAlpha = false;  // the eye's color is not multiplied by its alpha (PNG's way)
  // Per-value conversions from the eye's stored values into the compositing space and back
  // (for example sRGB codes to linear light); both null when the eye is stored in that space.
  // Applied only to the pixels the overlay touches.
  float (*toCompose)(float) = nullptr;
  float (*fromCompose)(float) = nullptr;
};

// The horizontal shift of the overlay in one eye for a parallax (right-eye x minus left-eye
// x, positive behind the screen): -parallaxPx/2 in the left eye, +parallaxPx/2 in the right.
inline double overlayShiftPx(double parallaxPx, bool rightEye) {
  return rightEye ? parallaxPx / 2 : -parallaxPx / 2;
}

// Composites `overlay` over `eye`, shifted right by shiftPx (negative: left).
// eye: CV_32FC(n), n >= 3, channels 0-2 R, G, B; alpha (target.alphaChannel) becomes
//   a_o + (1 - a_o) a_e; any other channel (AOVs) is left alone.
// overlay: CV_32FC4 premultiplied R, G, B, A, the eye's size.
// Eye pixel x shows the overlay at x - shiftPx: with n = floor(-shiftPx), t = -shiftPx - n,
// (1 - t) ov[x + n] + t ov[x + n + 1] (linear interpolation of premultiplied values, so no
// dark fringes), columns beyond the overlay's edges being transparent; an integer shift
// copies the overlay's values exactly. Then color = o + (1 - a_o) e per channel ("over").
// Pixels where the shifted overlay is all zero keep their bits. Overlay NaNs count as 0,
// infinities as +-FLT_MAX, alpha is clamped to [0, 1], and every value written is finite for
// finite eye values. Rows run in parallel; the result does not depend on the threads.
// Throws std::invalid_argument (sizes, types, channels, a non-finite shift).
void compositeOverlay(cv::Mat& eye, const cv::Mat& overlay, double shiftPx,
                      const OverlayTarget& target = {});

// The smallest full parallax d (output px, after the rig's clamps) of the source pixels that
// the overlay covers (alpha > 0), source column x + marginPx under overlay column x: where an
// overlay must sit in front of (below) to never be behind what it covers. Pixels whose depth
// is invalid do not count. nullopt when the overlay covers no valid pixel.
// overlay: CV_32FC4 (alpha in channel 3), depth.cols - 2 * marginPx wide, depth's height;
// depth: CV_32F stored values as `enc` describes. Throws std::invalid_argument on sizes.
std::optional<float> nearestParallaxUnder(const cv::Mat& overlay, const cv::Mat& depth,
                                          const DepthEncoding& enc, const StereoRig& rig,
                                          int marginPx);

}  // namespace s3d

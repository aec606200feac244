#pragma once
// Temporal filters over a sequence of frames (no I/O): an exponential moving average of the
// depth per pixel, for estimated depth that flickers, and automatic convergence (a
// percentile of the depth, smoothed over time, reset at a cut).
//
// Both carry state from frame to frame, so a frame's result depends on the frames before
// it: callers must feed frames in order, one at a time (the batch pipeline does this in its
// serial, in-order read stage, so results do not depend on the thread count).
//
// Smoothing happens in a space where averaging is meaningful for parallax, which is affine
// in 1/z: for planar depth / distance the EMA runs on 1/value; the zbuffer and inverse kinds
// are already affine in 1/z and the disparity kind is the parallax itself, so for them the
// EMA runs on the stored value (an affine map commutes with the average: same result).

#include <optional>

#include <opencv2/core.hpp>

#include "stereo/depth.h"
#include "stereo/rig.h"

namespace s3d {

// ---- Depth smoothing ----------------------------------------------------------------------

struct DepthSmoothing {
  float alpha = 1.f;    // weight of the new frame, in (0, 1]; 1 = no smoothing
  bool inverse = true;  // average 1/value (planar depth, distance) instead of the value
};

// The smoothing space for a depth kind (see the top of this file).
DepthSmoothing depthSmoothingFor(DepthKind kind, float alpha);

// The state between frames: the smoothed value per pixel, in the stored depth's units
// (CV_32F, NaN where a pixel has had no valid depth since the last reset). Empty = fresh.
struct DepthHistory {
  cv::Mat smoothed;
};

// Blends `depth` (CV_32F, stored depth values; changed in place) with the history:
//   s = alpha * v + (1 - alpha) * s_prev   (in 1/v when s.inverse)
// per valid pixel with history; a valid pixel without history passes through and starts
// one. A pixel is valid when finite, > 0 for s.inverse, and not marked in `invalid`
// (CV_8U of depth's size, nonzero = invalid, e.g. kFlagInvalid from decodeDepthRow; may be
// empty). Invalid pixels are left as they are and keep their history unchanged. reset (a cut,
// the first frame of a chunk) or a size change drops the history first: the frame passes
// through unchanged.
void smoothDepth(cv::Mat& depth, DepthHistory& history, const cv::Mat& invalid,
                 const DepthSmoothing& s, bool reset);

// ---- Automatic convergence ----------------------------------------------------------------

struct AutoConvergence {
  double percentile = 50;            // of the frame's valid depth, in [0, 100]
  double alpha = 0.2;                // weight of the new frame in the EMA, in (0, 1]
  double cutThreshold = kUnlimited;  // a jump of the frame's percentile from the smoothed
                                     // value by more than this is a cut: 1/scene units
                                     // (metric), pixels (disparity); inf = only given cuts
  bool disparity = false;            // the depth is parallax in pixels (disparity kind)
};

// The state between frames: the smoothed percentile, in 1/z (metric) or pixels.
struct ConvergenceState {
  bool primed = false;
  double smoothed = 0;
};

struct ConvergencePick {
  // Metric: the convergence z_c (scene units) for this frame; disparity: the offset in
  // pixels to subtract from the parallax (the smoothed percentile goes to the screen).
  // nullopt when no frame since the last reset had valid depth.
  std::optional<double> value;
  double framePercentile = 0;  // this frame's percentile (planar z or px); NaN when no valid
  bool cut = false;            // the smoothing restarted at this frame
};

// The `percentile` (in [0, 100]) of the valid values of `values` (CV_32F): finite, and > 0
// unless disparity. Linear interpolation between order statistics (rank p/100 * (n-1)).
// NaN when no value is valid.
double depthPercentile(const cv::Mat& values, double percentile, bool disparity);

// One frame of automatic convergence. `depth` (CV_32F) is planar depth in scene units (+inf
// or non-finite = no depth), or parallax in pixels for a.disparity (e.g. decodeDepthRow's
// depthOut). With `cut` (the caller knows a cut, or a chunk starts) or a jump past
// a.cutThreshold the EMA restarts at this frame's percentile; else
//   w = alpha * w_frame + (1 - alpha) * w_prev,  w = 1/z (metric) or px (disparity).
// A frame without valid depth keeps the state and returns the previous value.
ConvergencePick updateAutoConvergence(ConvergenceState& state, const cv::Mat& depth,
                                      const AutoConvergence& a, bool cut);

}  // namespace s3d

#pragma once
// Translucent surfaces in the stereo conversion. A frame whose color file holds the layer
// "translucent" (translucent.R, .G, .B, .A premultiplied and translucent.Z, as `s3d render`
// writes it for translucent materials; its RGBA is the blend of both) converts one of two ways:
//   flat     the talk's: the blended color moves with the opaque depth behind it, so a glass
//            pane or smoke seems painted on what it covers; the misplacement of the
//            translucent color (px, per source pixel) goes to the diagnostics and stats;
//   layered  the opaque surfaces (the blend with the layer taken out) and the layer are each
//            reprojected with their own depth and blended per eye; the layer keeps its name
//            in the eyes, with its own Z.
// Without the layer both are the plain conversion.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "stereo/reproject.h"

namespace s3d::cli {

enum class TranslucentHandling { Auto, Flat, Layered };  // auto: layered where the layer is

// Channel indices of the translucent layer in a color file's channels (none: absent).
struct TranslucentChannels {
  int r = -1, g = -1, b = -1, a = -1, z = -1;
  int baseR = -1, baseG = -1, baseB = -1;  // the blend's R, G, B
  bool present() const { return a >= 0; }
};

// Finds the layer among `channels`. Throws IoError naming the file and frame for a layer
// that is incomplete (e.g. translucent.A without translucent.Z: no depth to reproject it with),
// or a file with the layer but without R, G, B.
TranslucentChannels findTranslucentLayer(const std::vector<std::string>& channels, const std::string& file, int frame);

// What the translucent handling did to a frame, for the stats and diagnostics.
struct TranslucentReport {
  bool layered = false;
  long long pixels = 0;            // source pixels with translucent alpha > 0
  double meanMisplacementPx = 0;   // flat: |d(z_translucent) - d(z_opaque)| / 2, the shift each eye gets wrong
  double maxMisplacementPx = 0;
  cv::Mat misplacementPx;          // flat, with diagnostics: CV_32F per source pixel (0 where no layer)
};

// The layered conversion of `color` (channels as read, the layer at `layer`) with the opaque
// `depth` into `eyes` (as reproject() gives them: every channel, the layer's channels
// reprojected with translucent.Z, translucent.Z itself the layer's depth in each eye; R, G, B
// the blend of both per eye). `scratch` is reused from frame to frame.
struct LayeredScratch {
  cv::Mat opaque, layer, layerDepth;
  std::vector<EyeResult> layerEyes;
};
void reprojectLayered(std::vector<EyeResult>& eyes, LayeredScratch& scratch, const cv::Mat& color,
                      const TranslucentChannels& layer, const cv::Mat& depth, const DepthEncoding& enc,
                      const StereoRig& rig, std::span<const EyeView> views, int outWidth,
                      const ReprojectSettings& settings, ReprojectStats* stats);

// The flat conversion's misplacement of the layer (fills report.pixels and the misplacement
// figures; the plane too with `plane`). Metric depth kinds only (z in scene units).
void measureFlatMisplacement(TranslucentReport& report, const cv::Mat& color, const TranslucentChannels& layer,
                             const cv::Mat& depth, const StereoRig& rig, bool plane);

}  // namespace s3d::cli

#pragma once
// The deferred shadow mask at 1/16 resolution (docs/renderer.md section 5, as the Cars 2
// talk describes it): one shadow test per 4x4 block at the block's center pixel; a block
// whose value and whose eight neighbours' values are all exactly 0 or all exactly 1, all in
// one cascade, and whose own depths neither cross a cascade boundary nor spread widely is
// *accepted* and filled with its value (the 3x3 test is the one-block dilation of the edge
// set). Every other block is an *edge* block: its pixels are marked in a per-pixel mask (the
// early-stencil role) and re-evaluated at full resolution, and a two-pass (horizontal, then
// vertical) depth-aware blur runs on those pixels only, with weights
// w_q = G(|p - q|) / (eps + |z_p - z_q|) [JBU].
// Fails, as the talk's did, on shadow features thinner than a block that no block center
// sees; compareShadowMasks measures that against the full-resolution mask.
//
// Visibility here is the sun's visibility past the dynamic casters, 1 lit to 0 shadowed:
// sky pixels and pixels beyond the shadow distance are 1, pixels facing away from the sun 0.

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "render/raster/gbuffer.h"
#include "render/shadow/cascades.h"

namespace s3d {

struct ShadowMaskSettings {
  float depthSpread = 0.25f;  // a block whose (z_max - z_min) > depthSpread * z_min is an edge block
  bool blur = true;           // the bilateral blur on edge pixels
  int blurRadiusPx = 2;       // taps each side per pass
  float blurSigmaPx = 1.5f;   // G's standard deviation
  float blurEpsM = 0.05f;     // eps of the depth weight, metres
};

struct ShadowMaskStats {
  long long pixels = 0;
  long long blocks = 0, edgeBlocks = 0;
  long long reevaluatedPixels = 0;  // pixels of edge blocks, clipped to the image
  double reevaluatedShare() const { return pixels ? double(reevaluatedPixels) / double(pixels) : 0.0; }
};

// Working memory of deferredShadowMask, kept from frame to frame so that steady-state frames
// allocate nothing (fresh pages would cost more than the mask).
struct ShadowMaskScratch {
  std::vector<float> blockValue;
  std::vector<int> blockCascade;
  std::vector<std::uint8_t> blockSpread, blockEdge;
  std::vector<int> edgeBlocks;  // indices of the edge blocks, in order
  cv::Mat horizontal;           // CV_32F: the first blur pass, valid on edge pixels only
};

// The visibility of one G-buffer pixel (the per-pixel PCF test in its cascade; see above).
float pixelShadowVisibility(const GBuffer& g, const Cascades& c, int x, int y);

// The 1/16-resolution mask: `mask` (CV_32F, the G-buffer's size) gets the visibility of every
// pixel, `edgePixels` (CV_8U) 1 on re-evaluated pixels and 0 elsewhere. Both (re)allocated.
// Rows of blocks in parallel; every value depends only on the G-buffer and the cascades, so
// the result is identical for any thread count.
ShadowMaskStats deferredShadowMask(cv::Mat& mask, cv::Mat& edgePixels, const GBuffer& g, const Cascades& c,
                                   const ShadowMaskSettings& s = {});
ShadowMaskStats deferredShadowMask(cv::Mat& mask, cv::Mat& edgePixels, ShadowMaskScratch& scratch, const GBuffer& g,
                                   const Cascades& c, const ShadowMaskSettings& s = {});

// The reference: pixelShadowVisibility at every pixel (CV_32F, (re)allocated).
void fullResolutionShadowMask(cv::Mat& mask, const GBuffer& g, const Cascades& c);

struct ShadowMaskError {
  double meanAbs = 0, maxAbs = 0;
  double differingShare = 0;  // share of pixels with |a - b| > threshold
};
// a and b CV_32F of one size (asserted).
ShadowMaskError compareShadowMasks(const cv::Mat& a, const cv::Mat& b, float threshold = 0.1f);

}  // namespace s3d

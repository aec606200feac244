#pragma once
// Translucent surfaces (materials with opacity below 1), the way a game draws them: after the
// opaque pass, blended over the opaque radiance, writing no depth. The nearest translucent
// surface in front of the opaque one is kept per pixel (a second translucent surface behind it
// is not drawn: one layer). It is lit by the sun without shadows and by the sky model.
//
// Besides the blend, the layer itself is kept with its own depth, for a stereo conversion that
// reprojects it apart from the opaque surfaces (docs/renderer.md section 9).

#include <span>

#include <opencv2/core.hpp>

#include "render/camera/camera.h"
#include "render/raster/gbuffer.h"
#include "render/raster/rasterize.h"
#include "render/scene/mesh.h"
#include "render/scene/scene.h"

namespace s3d {

struct TranslucentLayer {
  bool any = false;   // the view has translucent draw items (the planes below are then valid)
  cv::Mat rgba;       // CV_32FC4 premultiplied: (opacity * radiance, opacity), scene units; 0 where none
  cv::Mat depth;      // CV_32F planar z of the translucent surface, +inf where none
  GBuffer gbuffer;    // the translucent surfaces' own G-buffer (working memory)
  RasterScratch scratch;
  cv::Mat radiance;   // their shaded radiance (working memory)
};

// True when any of `items` is translucent.
bool anyTranslucent(std::span<const DrawItem> items);

// The opaque ones of `items` (all of them when none is translucent: a copy).
std::vector<DrawItem> opaqueItems(std::span<const DrawItem> items);

// Rasterizes and shades the translucent ones of `items` seen by `cam` into out (out.any false
// and nothing else touched when there are none), keeps the pixels where a translucent surface
// is nearer than `opaqueDepth`, and blends them over `radiance` (CV_32FC3 scene units, the
// opaque shading, in place): radiance = opacity * translucent + (1 - opacity) * radiance.
// Bit-identical for any thread count.
void drawTranslucent(TranslucentLayer& out, cv::Mat& radiance, const cv::Mat& opaqueDepth, const Scene& scene,
                     std::span<const DrawItem> items, const Camera& cam, const RasterSettings& raster);

}  // namespace s3d

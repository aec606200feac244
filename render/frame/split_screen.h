#pragma once
// Split screen: 1 to 4 viewports of one frame (a clip's `viewports`), each its own camera in a
// cell of the output (1: full, 2: top and bottom halves, 3-4: quadrants, row-major). Work the
// viewports share is done once per frame: posing the scene, the static proxy shadow map (one
// map fitted around all the viewport cameras), the lightmap (once per scene). Each viewport
// has its own cascades (they follow its frustum) and its own mask. One exposure for the screen.

#include <vector>

#include "render/frame/render_frame.h"

namespace s3d {

struct SplitFrame {
  FrameScene pose;
  std::vector<Camera> cameras;       // per viewport
  std::vector<cv::Rect> cells;       // per viewport, in the output
  std::vector<RenderedView> views;   // per viewport
  std::vector<Cascades> cascades;    // per viewport
  ShadowMap proxyMap;                // shared
  std::vector<FrameShadowing> shadowing;
  cv::Mat buffer;                    // CV_32FC3 composite (s * radiance)
  FrameExposure exposure;
  double sharedMs = 0;               // posing + proxy map: the work done once
  double viewportsMs = 0;            // cascades + views, summed over viewports
};

// The cells of `count` viewports (1-4) in a width x height screen.
std::vector<cv::Rect> viewportCells(int count, int width, int height);

// Renders frame `frame` with the first `count` viewports of scene.viewports (count = 0: all;
// a clip without viewports has one, its camera). Output size from settings or the clip.
// Throws std::invalid_argument for a count above the clip's viewports.
void renderSplitFrame(SplitFrame& out, const Scene& scene, const SceneMeshes& meshes, int frame,
                      const FrameSettings& settings, AdaptationState& adaptation, const SceneLighting* lighting,
                      int count = 0);

}  // namespace s3d

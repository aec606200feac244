#pragma once
// Split screen: 1 to 4 viewports of one frame (a clip's `viewports`), each its own camera in a
// cell of the output (1: full, 2: top and bottom halves, 3-4: quadrants, row-major). Work the
// viewports share is done once per frame: posing the scene, the static proxy shadow map (one
// map fitted around all the viewport cameras), the lightmap (once per scene). Each viewport
// has its own cascades (they follow its frustum) and its own mask. One exposure for the screen,
// and one post chain on the composite, as the clip's effects say (motion blur with each
// viewport's velocity in its cell). The same frame seen by one eye of every viewport's rig
// (SplitEye) is the true eyes of a split screen: 8 views for 4 players.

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
  cv::Mat velocity;                  // CV_32FC2 composite motion (when motion blur runs)
  FrameExposure exposure;
  ViewPost post;                     // the composite's post chain: post.result.display is the display image
  PassPlan postTimes;                // its passes
  PostImage cut;                     // with settings.cut: the composite's chain image at the cut
  double sharedMs = 0;               // posing + proxy map: the work done once
  double viewportsMs = 0;            // cascades + views, summed over viewports
  double postMs = 0;                 // the composite's post chain
};

// Which view of each viewport's rig a split frame renders: the center (k = 0) or an eye
// (k = -0.5 left, +0.5 right). With `exposure` (the center's of the same frame) the frame is
// exposed with it, and `adaptation` is neither read nor advanced: the eyes of one camera share
// its exposure.
struct SplitEye {
  double k = 0;
  const FrameExposure* exposure = nullptr;
};

// The cells of `count` viewports (1-4) in a width x height screen.
std::vector<cv::Rect> viewportCells(int count, int width, int height);

// Renders frame `frame` with the first `count` viewports of scene.viewports (count = 0: all;
// a clip without viewports has one, its camera). Output size from settings or the clip.
// Throws std::invalid_argument for a count above the clip's viewports.
void renderSplitFrame(SplitFrame& out, const Scene& scene, const SceneMeshes& meshes, int frame,
                      const FrameSettings& settings, AdaptationState& adaptation, const SceneLighting* lighting,
                      int count = 0, SplitEye eye = {});

}  // namespace s3d

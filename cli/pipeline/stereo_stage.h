#pragma once
// The stereo stage of `s3d render --stereo`: where the renderer (render/) and the stereo core
// (stereo/) meet in the post chain. The frame hands its center's chain image over at the cut
// `--stereo-at` names (FrameSettings::cut); the stage reprojects it into both eyes with the
// center's depth and the clip's rig, and each eye goes through the rest of the chain with the
// frame's exposure (runPostFrom). At hdr the velocity is reprojected with the color, so that each
// eye's motion blur follows its own pixels. What each cut costs and gets wrong: docs/renderer.md
// section 8.

#include <array>
#include <vector>

#include "render/frame/render_frame.h"
#include "render/scene/scene.h"
#include "stereo/reproject.h"

namespace s3d::cli {

// Working memory and results of the stage, kept from frame to frame.
struct StereoStage {
  std::vector<EyeResult> reprojected;  // the cut image per eye (with the velocity at hdr)
  std::array<PostImage, 2> images;     // each eye at the cut, split from `reprojected`
  std::array<ViewPost, 2> post;        // each eye's chain: post[e].result.display is the finished eye
  std::array<PassPlan, 2> times;       // each eye's post passes
  cv::Mat source;                      // the cut's pixels with the velocity beside them (hdr)
  double reprojectMs = 0;              // the reprojection (with the hand-over of the cut)
  double postMs = 0;                   // both eyes' post passes
};

// Runs the stage on frame f, rendered with settings.cut set: f.cut at f.center's depth. The
// eyes' post passes read settings (the frame's) and write st.post. Throws std::invalid_argument
// for a frame rendered without a cut.
void runStereoStage(StereoStage& st, const RenderedFrame& f, const Scene& scene, const FrameSettings& settings);

// The stage's lines for --explain: the reprojection at its cut, then the eyes' post passes
// summed over both eyes.
std::string explainStereoStage(const StereoStage& st, PostCut cut);

}  // namespace s3d::cli

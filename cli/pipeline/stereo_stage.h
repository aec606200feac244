#pragma once
// The stereo stage of `s3d render --stereo`: where the renderer (render/) and the stereo core
// (stereo/) meet in the post chain. The frame hands its center's chain image over at the cut
// `--stereo-at` names (FrameSettings::cut); the stage reprojects it into both eyes with the
// center's depth and the clip's rig, and each eye goes through the rest of the chain with the
// frame's exposure (runPostFrom). At hdr the velocity is reprojected with the color, so that each
// eye's motion blur follows its own pixels. What each cut costs and gets wrong: docs/renderer.md
// section 8.

#include <array>
#include <span>
#include <vector>

#include "cli/pipeline/translucent_layers.h"
#include "render/frame/render_frame.h"
#include "render/frame/split_screen.h"
#include "render/scene/scene.h"
#include "stereo/reproject.h"

namespace s3d::cli {

// One camera's part of the image at the cut: the whole overscanned center, or a split
// screen's viewport (its cell, no overscan). Reprojected with its own depth and rig into
// `target` of each eye.
struct StereoCell {
  cv::Rect source;  // in the cut image
  cv::Rect target;  // in each eye (same height; the width the source has without its margins)
  cv::Mat depth;    // CV_32F planar z of source's size
  StereoRig rig;
};

// Working memory and results of the stage, kept from frame to frame.
struct StereoStage {
  std::vector<EyeResult> reprojected;  // a cell's cut image per eye (with the velocity at hdr)
  std::array<PostImage, 2> images;     // each eye at the cut, split from `reprojected`
  std::array<ViewPost, 2> post;        // each eye's chain: post[e].result.display is the finished eye
  std::array<PassPlan, 2> times;       // each eye's post passes
  cv::Mat source;                      // the cut's pixels with the velocity beside them (hdr)
  double reprojectMs = 0;              // the reprojection (with the hand-over of the cut)
  double postMs = 0;                   // both eyes' post passes
  bool layered = false;                // the last frame's translucent layer went its own way
  LayeredScratch layeredScratch;
  cv::Mat layeredSource;               // opaque + velocity + layer, for reprojectLayered
};

// How the stage treats a frame's translucent layer (RenderedFrame::center.translucent): flat,
// the talk's (the blend moves with the opaque depth), or layered (the opaque surfaces and the
// layer each reprojected with their own depth, blended per eye): at the hdr cut only, where
// the chain has not yet mixed the layer with anything else. Auto: layered at hdr, else flat.
enum class StageTranslucency { Auto, Flat, Layered };

// Runs the stage on frame f, rendered with settings.cut set: f.cut at f.center's depth. The
// eyes' post passes read settings (the frame's) and write st.post. Throws std::invalid_argument
// for a frame rendered without a cut.
// Throws OptionError for StageTranslucency::Layered at another cut than hdr.
void runStereoStage(StereoStage& st, const RenderedFrame& f, const Scene& scene, const FrameSettings& settings,
                    StageTranslucency translucency = StageTranslucency::Auto);

// The same for a split-screen frame (rendered with settings.cut): each viewport reprojected with
// its own camera, depth and rig, composited per eye, and each eye's composite through the rest of
// the chain.
void runStereoStage(StereoStage& st, const SplitFrame& f, const Scene& scene, const FrameSettings& settings);

// The stage on any cut image: cells tile the eyes (eyeSize), each reprojected from its source.
void runStereoStage(StereoStage& st, const PostImage& cut, std::span<const StereoCell> cells, cv::Size eyeSize,
                    const FrameExposure& exposure, const Scene& scene, const FrameSettings& settings);

// The stage's lines for --explain: the reprojection at its cut, then the eyes' post passes
// summed over both eyes.
std::string explainStereoStage(const StereoStage& st, PostCut cut);

}  // namespace s3d::cli

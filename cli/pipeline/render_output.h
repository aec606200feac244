#pragma once
// What `s3d render` writes per frame, and the stereo conversion it can run on its own
// center view: the point where the renderer (render/) meets io/ and the stereo core.

#include <filesystem>
#include <vector>

#include "cli/pipeline/stereo_stage.h"
#include "render/frame/render_frame.h"
#include "render/scene/scene.h"
#include "stereo/reproject.h"

namespace s3d::cli {

// The rig s3d converts a center view of `cam` with: focal length of the output width, the
// clip's interaxial, convergence and clamps (a clamp of 0 in the clip is off).
StereoRig stereoRigOf(const Camera& cam, const ClipStereo& stereo);

// A view's buffer back in scene units (buffer / pre-exposure) as CV_32FC4 RGBA, alpha 1.
cv::Mat sceneRadianceRgba(const RenderedView& view, double preExposure);

// Writes DIR/center.####.exr, DIR/display.####.png and, when rendered, the true eyes
// DIR/left.####.exr and DIR/right.####.exr with their finished DIR/left.####.png and
// DIR/right.####.png (each eye's own post chain; #### = the frame number). EXRs: half RGBA (scene-referred linear), float
// Z (planar depth, +inf for sky) and float "id" (object id, 0 for sky); where the clip has
// translucent surfaces, the layer "translucent" (float translucent.R, .G, .B, .A premultiplied,
// scene units, and translucent.Z, +inf where none) — RGBA is the blend of both; header attributes
// s3d:fovDeg, s3d:interaxial, s3d:convergence, s3d:zMin, s3d:dBackPx, s3d:dFrontPx (the clamps
// that are on), s3d:near, s3d:far, s3d:overscanPx, s3d:eyeK, s3d:exposure, s3d:preExposure and
// s3d:hdrFormat. Every file is written atomically; errors are IoError naming file and frame.
// Returns the center view's radiance as written (sceneRadianceRgba), for writeSynthesizedEyes.
cv::Mat writeRenderedFrame(const std::filesystem::path& dir, const RenderedFrame& f, const Scene& scene,
                           const FrameSettings& settings);

// Writes the stereo stage's finished eyes as DIR/left.####.png and DIR/right.####.png.
void writeFinishedEyes(const std::filesystem::path& dir, const StereoStage& st, int frame);

// Writes a display image (8-bit sRGB, a post chain's result) as DIR/NAME.####.png.
void writeDisplayFrame(const std::filesystem::path& dir, const char* name, const cv::Mat& srgb8, int frame);

// Synthesizes both eyes from f's center view as center.####.exr stores it (centerRadiance, from
// writeRenderedFrame, as half) and its depth, with stereoRigOf (into `eyes`, reused across
// frames), and writes DIR/left.####.exr and DIR/right.####.exr. Returns the conversion time
// (ms, without writing).
double writeSynthesizedEyes(const std::filesystem::path& dir, const RenderedFrame& f, const cv::Mat& centerRadiance,
                            const Scene& scene, std::vector<EyeResult>& eyes);

}  // namespace s3d::cli

#pragma once
// The measurements of `s3d report`: per setting of the sweep, the time per frame and the
// error of the synthesized eyes against the true two-eye renders, per pixel class.

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "cli/pipeline/error_classes.h"
#include "cli/report/sweep.h"
#include "render/frame/render_frame.h"
#include "render/scene/frame_scene.h"
#include "stereo/image_metrics.h"

namespace s3d::cli {

struct SettingResult {
  SweepSetting setting;
  // The times, medians over the frames. A conversion (measuredOf: Conversion) has the first
  // two, finished eyes (FinishedEyes) the other two; the rest stay 0.
  double renderMs = 0;     // the center view (raster, shade, store)
  double convertMs = 0;    // both eyes from it (and the inpainting)
  double reprojectMs = 0;  // the stereo stage's reprojection at its cut (with the cut's hand-over)
  double eyesPostMs = 0;   // the stage's rest of the post chain, both eyes
  // The time the block's Pareto front weighs: center view and conversion, or the stage.
  double totalMs() const { return renderMs + convertMs + reprojectMs + eyesPostMs; }
  // Pooled over the frames and both eyes (MSE, SSIM and MAE weighted by pixel count, the
  // largest max error); pixels == 0 where a class never occurred. Display-referred. A
  // conversion: both views Reinhard-tone-mapped at the reference render's exposure,
  // sRGB-encoded (what `s3d compare` measures on the files `s3d render --truth` and `convert`
  // write). Finished eyes: the 8-bit codes / 255 of both finished eyes (what `s3d compare`
  // measures on the synth/ and true left|right.####.png of `s3d render --stereo --truth`).
  std::array<ErrorMetrics, kErrorClassCount> errors{};
  bool onFront = false;  // set by the caller
};

// Renders each frame of `frames` with `base` and `lighting` (prepareRender; in order, each
// render configuration with its own exposure history) and measures every setting on it. The
// truth a setting's eyes are measured against is the two-eye render with the setting's
// lighting (probe lookup, shadow mask) at the default format, half-quantized as the EXR files
// hold them; the display exposure, rig and depth are the default setting's; the pixel classes
// come from a stretch-filled conversion of that lighting's center view. `progress(done, total)`
// is called after each frame. Renders run as the setting's threads say; the conversions' times
// are wall times of reproject() (plus inpainting), without diagnostics, the fastest of 3 runs.
//
// A finished-eye setting runs the center's post chain again on its configuration's render,
// with the exposure history that render started from and the setting's cut (the frame hands its
// image over there, as `s3d render --stereo --stereo-at` renders it), then the stereo stage
// (runStereoStage with its default translucency: a translucent layer layered at hdr, flat
// elsewhere; the fastest of 3 runs), and measures its finished eyes against the truth's
// finished eyes (RenderedFrame::leftPost, rightPost) per pixel class; the classes are those of
// the conversions (they depend on the depth and the rig, not on the cut). The existing
// settings' renders and numbers are the same with or without finished-eye settings.
std::vector<SettingResult> measureSweep(const Scene& scene, const SceneMeshes& meshes, const std::vector<int>& frames,
                                        const FrameSettings& base, const SceneLighting* lighting,
                                        const std::vector<SweepSetting>& settings,
                                        const std::function<void(int, int)>& progress = {});

// The same over frames that `s3d render --truth` wrote to `dir`: center.####.exr (color, Z,
// the rig in its s3d:* header) against left.####.exr and right.####.exr, at the true eyes'
// exposure. Nothing is rendered: renderMs is 0. Throws OptionError for a setting that changes
// the render (hdr_format, probe_lookup, shadow_mask) or measures finished eyes (stereo_at:
// the stored frames have no post chain to cut), naming the setting; IoError naming the file and frame for a missing or bad file or a
// true eye of another size than the conversion makes.
std::vector<SettingResult> measureSweepOnFiles(const std::string& dir, const std::vector<int>& frames,
                                               const std::vector<SweepSetting>& settings,
                                               const std::function<void(int, int)>& progress = {});

}  // namespace s3d::cli

#pragma once
// The overlay of `s3d convert` (--overlay, --overlay-parallax, --overlay-margin): an RGBA
// image (a HUD, subtitles, a logo) composited over each finished eye, before the eyes are
// packed into their layout, shifted so that it appears at a chosen parallax.
//
// File conventions: 8/16-bit files (PNG, TIFF) hold sRGB color with straight alpha, float
// files (EXR) linear color premultiplied by alpha. The overlay is composited in the space the
// output stores: linear light for half/float files (EXR, float TIFF), sRGB codes for 8/16-bit
// files and for video (as a game draws its HUD over the tone-mapped picture). The reading
// runs in the pipeline's read stage, the compositing in its parallel convert stage (after
// the reprojection, before packLayout), so every layout gets it.

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "cli/pipeline/frame_job.h"
#include "cli/pipeline/stereo_options.h"

namespace s3d::cli {

struct OverlayOptions {
  std::string path;                   // an image, or a pattern (# / %04d) read per frame; empty: none
  std::optional<double> parallaxPx = 0.0;  // right-eye x minus left-eye x, + behind the screen; nullopt: auto
  std::optional<double> marginPx;     // auto: this far in front of the nearest content (default 2)
  bool any() const { return !path.empty(); }
};

// "auto" -> nullopt, else the whole text as a finite number of pixels. Throws
// std::invalid_argument naming the text.
std::optional<double> parseOverlayParallax(const std::string& text);

// The transfer the output stores color in: sRGB for an integer pixel type and for video,
// linear for half and float (type nullopt: from the output's extension, half for stereo-exr).
// Throws IoError for an extension without a pixel type.
Transfer storedTransfer(std::optional<PixelType> type, Layout layout, const std::string& output,
                        bool video);

// What every frame of a run shares.
struct OverlayRun {
  OverlayOptions options;
  bool pattern = false;   // read per frame
  Transfer compose = Transfer::Linear;
  cv::Mat still;          // a single file, read once: premultiplied RGBA in `compose`
};

// Checks the options against the input (a pattern needs a sequence input, --overlay-margin
// needs auto; throws OptionError) and reads a single overlay file now (throws IoError or
// OptionError naming the file and `firstFrame`), so that a missing file stops the run before
// any frame.
OverlayRun startOverlay(const OverlayOptions& options, const FramePlan& plan, Transfer compose,
                        int firstFrame);

// Reads the file of `path` for `frame` as premultiplied CV_32FC4 RGBA in `compose`: R, G, B
// and A (or Y and A, grey) by name. Throws IoError (unreadable) or OptionError (no alpha,
// other channels) naming the file and frame.
cv::Mat readOverlay(const std::string& path, int frame, Transfer compose);

// The overlay file of `frame`: the pattern expanded, or the one file.
std::string overlayFile(const OverlayOptions& options, int frame);

// Sets f.overlay and f.overlayFile for f.frame (the read stage).
void takeOverlay(const OverlayRun& run, ConvertedFrame& f);

// Composites f.overlay over each eye in f.eyes at the run's parallax (auto: the nearest
// content under the overlay minus the margin; with --flat the content is on the screen) and
// records it in f.overlayParallaxPx; adds its time to f.times.convertMs. Throws OptionError
// naming the overlay file, the frame and both sizes when the overlay is not the eyes' size,
// or the color file when its color is not R, G, B.
void compositeOverlayOnEyes(ConvertedFrame& f, const OverlayRun& run, bool flat);

}  // namespace s3d::cli

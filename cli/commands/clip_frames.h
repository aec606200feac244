#pragma once
// The frames of a clip that a command (s3d render, s3d report) runs: --frames, checked
// against the clip, or the clip's own range.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "render/frame/render_frame.h"
#include "render/scene/scene.h"

namespace s3d::cli {

// parseFrames(framesText), or every frame of the clip for an empty text. Throws OptionError
// naming the frame and the clip file for a frame outside the clip.
std::vector<int> clipFrames(const std::string& framesText, const Scene& scene, const std::string& clipPath);

// Registers --frames (into framesText), --width, --height and --overscan (into f).
void addClipFrameOptions(CLI::App& app, std::string& framesText, FrameSettings& f);

}  // namespace s3d::cli

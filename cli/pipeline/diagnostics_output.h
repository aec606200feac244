#pragma once
// The diagnostics folder of a frame: per eye DIR/<view>.holes[.####].png (pixel classes),
// <view>.parallax (heat map), <view>.clamps (clamp mask), <view>.window (window
// violations), and DIR/stats[.####].json. The frame number appears only for sequences.

#include <string>
#include <vector>

#include "cli/pipeline/frame_job.h"

namespace s3d::cli {

// DIR/<name>[.####].<ext>: `name` is e.g. "left.holes" or "stats".
std::string diagnosticPath(const std::string& dir, const std::string& name, bool sequence,
                           int frame, const std::string& ext);

// Every file writeDiagnostics writes for a frame of these eyes: each eye's holes, parallax,
// clamps and window PNG and the stats JSON (in that order); with `translucent` (a frame
// whose translucent layer was converted flat) also translucent.png.
std::vector<std::string> diagnosticFiles(const std::string& dir, const std::vector<EyeView>& eyes,
                                         bool sequence, int frame, bool translucent = false);

// Writes the diagnostics of `f` (which must have been converted with settings.diagnostics
// and settings.stats) into `dir`, atomically. Throws IoError naming file and frame.
void writeDiagnostics(const ConvertedFrame& f, const std::string& dir);

}  // namespace s3d::cli

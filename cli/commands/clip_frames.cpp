#include "cli/commands/clip_frames.h"

#include "cli/commands/stereo_flags.h"
#include "io/sequence.h"

namespace s3d::cli {

std::vector<int> clipFrames(const std::string& framesText, const Scene& scene, const std::string& clipPath) {
  std::vector<int> frames;
  if (framesText.empty()) {
    for (int f = scene.frames.first; f <= scene.frames.last; ++f) frames.push_back(f);
    return frames;
  }
  frames = parseFrames(framesText);
  for (int f : frames)
    if (f < scene.frames.first || f > scene.frames.last)
      throw OptionError("--frames " + framesText + ": frame " + std::to_string(f) + " is outside the clip " +
                        clipPath + " (frames " + std::to_string(scene.frames.first) + "-" +
                        std::to_string(scene.frames.last) + ")");
  return frames;
}

void addClipFrameOptions(CLI::App& app, std::string& framesText, FrameSettings& f) {
  app.add_option("--frames", framesText, "Frames A-B, A-BxS, comma lists (default: the clip's)")
      ->check(parsedCheck(
          [](const std::string& t) {
            if (parseFrames(t).empty()) throw std::invalid_argument("'" + t + "' holds no frame");
          },
          "FRAMES"));
  app.add_option("--width", f.width, "Output width, px (default: the clip's)")->check(CLI::Range(1, 16384));
  app.add_option("--height", f.height, "Output height, px (default: the clip's)")->check(CLI::Range(1, 16384));
  app.add_option("--overscan", f.overscanPx, "Render the center view wider by PX on each side")
      ->check(CLI::Range(0, 4096));
}

}  // namespace s3d::cli

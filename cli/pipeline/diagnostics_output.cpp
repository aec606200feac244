#include "cli/pipeline/diagnostics_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli/pipeline/stats_json.h"
#include "io/image_io.h"
#include "stereo/diagnostics.h"

namespace s3d::cli {
namespace {

// Diagnostics images are display-ready 8-bit RGB (or grey for masks).
void writePng(const std::string& path, const cv::Mat& image, int frame) {
  ImageToWrite img;
  img.pixels = image;
  img.transfer = Transfer::SRGB;
  writeImage(path, img, frame, PixelType::UInt8);
}

}  // namespace

std::string diagnosticPath(const std::string& dir, const std::string& name, bool sequence,
                           int frame, const std::string& ext) {
  std::string file = name;
  if (sequence) {
    char number[16];
    std::snprintf(number, sizeof number, ".%04d", frame);
    file += number;
  }
  return (std::filesystem::path(dir) / (file + "." + ext)).string();
}

std::vector<std::string> diagnosticFiles(const std::string& dir, const std::vector<EyeView>& eyes,
                                         bool sequence, int frame, bool translucent) {
  std::vector<std::string> files;
  for (const EyeView& eye : eyes)
    for (const char* what : {"holes", "parallax", "clamps", "window"})
      files.push_back(diagnosticPath(dir, std::string(eye.name) + "." + what, sequence, frame, "png"));
  files.push_back(diagnosticPath(dir, "stats", sequence, frame, "json"));
  if (translucent) files.push_back(diagnosticPath(dir, "translucent", sequence, frame, "png"));
  return files;
}

void writeDiagnostics(const ConvertedFrame& f, const std::string& dir) {
  // One heat-map scale for both eyes, so that their colors compare.
  const float range = std::max(std::abs(f.stats.parallaxMin), std::abs(f.stats.parallaxMax));
  for (size_t i = 0; i < f.eyes.size(); ++i) {
    const EyeResult& eye = f.eyes[i];
    const std::string view = f.rig.eyes[i].name;
    auto path = [&](const char* what) {
      return diagnosticPath(dir, view + "." + what, f.sequence, f.frame, "png");
    };
    writePng(path("holes"), pixelClassImage(eye.pixelClass), f.frame);
    writePng(path("parallax"), parallaxHeatMap(eye.parallaxPx, range), f.frame);
    writePng(path("clamps"), clampMaskImage(eye.flags), f.frame);
    writePng(path("window"), f.windowMasks.at(i), f.frame);
  }
  if (f.translucent && !f.translucent->misplacementPx.empty())  // flat: where the blend sits at the wrong depth
    writePng(diagnosticPath(dir, "translucent", f.sequence, f.frame, "png"), parallaxHeatMap(f.translucent->misplacementPx),
             f.frame);
  writeJsonFile(diagnosticPath(dir, "stats", f.sequence, f.frame, "json"), frameStatsJson(f),
                f.frame);
}

}  // namespace s3d::cli

// s3d sample: renders the bundled analytic scene from the center camera into DIR/center.exr
// (half RGBA + float Z, with the rig as s3d:* header attributes, so that `s3d convert` needs
// no rig flags), and with --truth the true eyes DIR/left.exr and DIR/right.exr.
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/commands/commands.h"
#include "cli/commands/stereo_flags.h"
#include "cli/pipeline/header_attributes.h"
#include "io/image_io.h"
#include "render/sample_scene.h"

namespace s3d::cli {
namespace {

struct SampleOptions {
  std::string outputDir;
  SampleCamera camera;
  bool truth = false;
};

void writeView(const std::filesystem::path& path, const SampleCamera& cam) {
  const SampleFrame f = renderSampleScene(cam);
  ImageToWrite img;
  img.pixels = f.color;
  img.channels = {"R", "G", "B", "A"};
  img.transfer = Transfer::Linear;
  img.depth = f.depth;
  img.attributes = {
      {"s3d:fovDeg", headerNumber(cam.fovDeg)},
      {"s3d:interaxial", headerNumber(cam.interaxial)},
      {"s3d:convergence", headerNumber(cam.convergence)},
      {"s3d:overscanPx", std::to_string(cam.overscanPx)},
      {"s3d:eyeK", headerNumber(cam.eyeK)},
  };
  writeImage(path.string(), img, 0, PixelType::Half);
  std::printf("wrote %s (%dx%d)\n", path.string().c_str(), f.color.cols, f.color.rows);
}

int runSample(const SampleOptions& o) {
  const std::filesystem::path dir(o.outputDir);
  SampleCamera center = o.camera;
  center.eyeK = 0;
  writeView(dir / "center.exr", center);
  if (o.truth) {
    // The true eyes have the output width: no overscan.
    SampleCamera eye = o.camera;
    eye.overscanPx = 0;
    eye.eyeK = -0.5;
    writeView(dir / "left.exr", eye);
    eye.eyeK = 0.5;
    writeView(dir / "right.exr", eye);
  }
  return 0;
}

}  // namespace

Command addSampleCommand(CLI::App& root) {
  auto o = std::make_shared<SampleOptions>();
  SampleCamera& c = o->camera;
  CLI::App* app = root.add_subcommand(
      "sample", "Render the sample scene (center view, optionally the true eyes) as EXR");
  app->add_option("-o,--output", o->outputDir, "Output folder")->required();
  app->add_option("--width", c.width, "Output width, px")->check(CLI::Range(1, 1 << 15));
  app->add_option("--height", c.height, "Height, px")->check(CLI::Range(1, 1 << 15));
  app->add_option("--overscan", c.overscanPx, "Extra columns on each side of the center view")
      ->check(CLI::Range(0, 1 << 14));
  app->add_option("--fov", c.fovDeg, "Horizontal field of view of the output width, degrees")
      ->check(numberCheck([](double v) { return v > 0 && v < 180; }, "in (0, 180)"));
  app->add_option("--interaxial", c.interaxial, "Interaxial, metres")
      ->check(CLI::Range(0.0, 1e6));
  app->add_option("--convergence", c.convergence, "Convergence distance, metres")
      ->check(CLI::Range(1e-6, 1e9));
  app->add_option("--samples", c.samplesPerAxis, "Supersamples per axis (n x n per pixel)")
      ->check(CLI::Range(1, 64));
  app->add_flag("--truth", o->truth, "Also render the true left and right eyes");
  return {app, [o] { return runSample(*o); }};
}

}  // namespace s3d::cli

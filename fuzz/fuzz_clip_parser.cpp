// The clip parser on arbitrary text: every input either parses or throws ClipError (a message
// naming the file, the key path and the problem). Any other exception, a crash, a sanitizer
// finding or a hang is a bug. A parsed scene must also hold what scene.h promises downstream.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "render/scene/clip_parser.h"

namespace {
void check(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "parsed scene breaks scene.h's promise: %s\n", what);
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const s3d::Scene sc = s3d::parseClip(text, "fuzz.json");
    // What scene.h says the parser validated, so that downstream code may assert it.
    const s3d::ClipCamera& cam = sc.camera;
    check(sc.frames.first >= 0 && sc.frames.last >= sc.frames.first && sc.frames.fps > 0, "frames");
    check(sc.width > 0 && sc.height > 0, "render size");
    check(cam.fovDeg > 0 && cam.fovDeg < 180 && cam.nearZ > 0 && cam.farZ > cam.nearZ, "camera");
    check(std::isfinite(cam.nearZ), "camera near");
    check(sc.stereo.interaxial >= 0 && std::isfinite(sc.stereo.interaxial) && sc.stereo.convergence > 0, "stereo");
    for (const s3d::SceneInstance& i : sc.instances) {
      check(i.materialIndex < sc.materials.size(), "material index");
      for (int a = 0; a < 3; ++a) check(i.transform.scale[a] > 0 && std::isfinite(i.transform.scale[a]), "scale");
    }
  } catch (const s3d::ClipError& e) {
    const std::string_view what = e.what();
    if (what.substr(0, 10) != "fuzz.json:") {
      std::fprintf(stderr, "ClipError without the file name: %s\n", e.what());
      std::abort();
    }
  }
  return 0;
}

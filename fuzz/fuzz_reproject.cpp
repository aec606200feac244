// The reprojector on small random frames: size, overscan, channels, eyes, rig, depth kind and
// every fill / filter / clamp / band setting from the input; depths and colours too (colours
// finite, |c| <= 1e30), pixel by pixel. Checks: fuzz/reproject_checks.h.
#include "fuzz/reproject_checks.h"

using namespace s3d;

namespace {

float colorSample(fuzz::Input& in) {
  constexpr float kColors[] = {0.f, -0.f, 1e-40f, 1e-30f, 1.f, -1.f, 65504.f, 65536.f, 1e6f, 1e30f, -1e30f};
  const uint8_t s = in.byte();
  if (s < std::size(kColors)) return kColors[s];
  return float(s - 128) / 16.f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::Input in{data, size};
  const std::optional<DepthEncoding> enc = fuzz::encodingFrom(in);
  const std::optional<StereoRig> rig = fuzz::rigFrom(in);
  if (!enc || !rig) return -1;
  fuzz::FrameSetup f = fuzz::frameSetupFrom(in, 1 + in.byte() % 40, 4);
  const int ch = f.color.channels();
  for (int y = 0; y < f.color.rows; ++y) {
    float* c = f.color.ptr<float>(y);
    for (int i = 0; i < f.color.cols * ch; ++i) c[i] = colorSample(in);
    for (int x = 0; x < f.color.cols; ++x) f.depth.at<float>(y, x) = in.sample();
  }
  return fuzz::checkReprojection(f, *enc, *rig);
}

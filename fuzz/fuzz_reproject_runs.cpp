// The reprojector on wider frames made of runs of one depth (33-288 pixels, runs of up to 128):
// the long chains of one shift that the scatter leaves implied (stereo/item_buffer.h), with
// overlaps into them, gaps beside them and extreme depths between. Colours come from a small
// generator seeded per row (fuzz_reproject covers extreme colours). Checks:
// fuzz/reproject_checks.h.
#include "fuzz/reproject_checks.h"

using namespace s3d;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::Input in{data, size};
  const std::optional<DepthEncoding> enc = fuzz::encodingFrom(in);
  const std::optional<StereoRig> rig = fuzz::rigFrom(in);
  if (!enc || !rig) return -1;
  fuzz::FrameSetup f = fuzz::frameSetupFrom(in, 33 + in.byte(), 3);
  const int srcW = f.color.cols, ch = f.color.channels();
  for (int y = 0; y < f.color.rows; ++y) {
    uint32_t state = 0x9e3779b9u * (1u + in.byte());
    float* c = f.color.ptr<float>(y);
    for (int i = 0; i < srcW * ch; ++i) {
      state = state * 1664525u + 1013904223u;
      c[i] = float(state >> 8) * 0x1p-23f - 1.f;  // in [-1, 1)
    }
    float* d = f.depth.ptr<float>(y);
    for (int x = 0; x < srcW;) {
      const int run = 1 + in.byte() % 128;
      const float v = in.sample();
      for (int q = 0; q < run && x < srcW; ++q) d[x++] = v;
    }
  }
  return fuzz::checkReprojection(f, *enc, *rig);
}

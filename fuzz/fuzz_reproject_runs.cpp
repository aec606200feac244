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
  const int srcW = 33 + in.byte();
  const int margin = in.byte() % 4;
  const int outW = srcW - 2 * margin;
  const int h = 1 + in.byte() % 3;
  const int ch = 1 + in.byte() % 4;
  bool wantStats = false;
  const ReprojectSettings s = fuzz::settingsFrom(in, wantStats);
  const std::vector<EyeView> eyes = fuzz::eyesFrom(in);
  cv::Mat color(h, srcW, CV_32FC(ch)), depth(h, srcW, CV_32FC1);
  for (int y = 0; y < h; ++y) {
    uint32_t state = 0x9e3779b9u * (1u + in.byte());
    float* c = color.ptr<float>(y);
    for (int i = 0; i < srcW * ch; ++i) {
      state = state * 1664525u + 1013904223u;
      c[i] = float(state >> 8) * 0x1p-23f - 1.f;  // in [-1, 1)
    }
    float* d = depth.ptr<float>(y);
    for (int x = 0; x < srcW;) {
      const int run = 1 + in.byte() % 128;
      const float v = in.sample();
      for (int q = 0; q < run && x < srcW; ++q) d[x++] = v;
    }
  }
  return fuzz::checkReprojection(color, depth, *enc, *rig, eyes, outW, s, wantStats);
}

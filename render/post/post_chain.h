#pragma once
// The post chain of the center view, HDR buffer in, display image out:
//   motion blur (HDR, dynamic objects only) -> exposure -> bloom (HDR) -> tone map ->
//   sRGB encode -> colour grading (3D LUT, display-encoded) -> MLAA (display-encoded) -> 8 bits.
// Each step is optional (PostSettings); a frame runs them as passes of its pass table
// (render/frame/passes.cpp), which times each. The written center EXR stays the unprocessed
// render, so stereo conversion and comparisons see the renderer's radiance.

#include <opencv2/core.hpp>

#include "render/hdr/tonemap.h"
#include "render/post/bloom.h"
#include "render/post/color_lut.h"
#include "render/post/mlaa.h"
#include "render/post/motion_blur.h"

namespace s3d {

struct PostSettings {
  bool motionBlur = false;
  MotionBlurSettings motion;
  bool bloom = false;
  BloomSettings bloomSettings;
  ToneCurve curve = ToneCurve::Reinhard;
  bool grade = false;
  ColorLut lut = identityLut();
  bool mlaa = false;
  MlaaSettings mlaaSettings;
};

// Working memory of the chain, kept from frame to frame.
struct PostScratch {
  cv::Mat blurred, exposed, antialiased;
  BloomScratch bloom;
  MlaaScratch mlaa;
};

// The chain's tone map and sRGB encode, in place on an exposed CV_32FC3 image (NaN -> 0).
void toneMapToSrgb(cv::Mat& img, ToneCurve curve);

struct PostResult {
  cv::Mat display;  // CV_8UC3, RGB order, sRGB (reused from call to call)
  bool bloomHadSource = false;
  long long mlaaPixels = 0;
};

}  // namespace s3d

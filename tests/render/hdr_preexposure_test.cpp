// The talk's case for pre-exposure: a sunlit scene (50-500) saturates 7e3 (max 31.875) and a
// dark scene (~0.01) lands in its coarse denormals; scaling the radiance by s = key / L~ before
// storing fixes both. Each clip runs the renderer's frame loop of exposure.h for a static
// scene; the error is measured after tone mapping, in sRGB display code values (0..255, float,
// no 8-bit rounding), against the same scene tone-mapped in float32 with the true exposure.
#include "render/hdr/exposure.h"
#include "render/hdr/float7e3.h"
#include "render/hdr/hdr_format.h"
#include "render/hdr/srgb8.h"
#include "render/hdr/tonemap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace s3d {
namespace {

// A smooth scene whose luminance spans [lo, hi] log-uniformly along x, with a colour tint
// varying along y (sunlit ground, sky, shadow-ish blue).
cv::Mat scene(double lo, double hi) {
  cv::Mat img(48, 96, CV_32FC3);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const double l = lo * std::pow(hi / lo, x / double(img.cols - 1));
      const double t = y / double(img.rows - 1);
      img.at<cv::Vec3f>(y, x) = cv::Vec3f(static_cast<float>(l * (1.0 - 0.4 * t)), static_cast<float>(l),
                                          static_cast<float>(l * (0.6 + 0.6 * t)));
    }
  return img;
}

struct DisplayError {
  double rms = 0;  // sRGB code values
  double max = 0;
};

DisplayError displayError(const cv::Mat& displayLinear, const cv::Mat& referenceLinear) {
  DisplayError e;
  double sum = 0;
  for (int y = 0; y < displayLinear.rows; ++y)
    for (int x = 0; x < displayLinear.cols; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = 255 * (srgbFromLinear(displayLinear.at<cv::Vec3f>(y, x)[c]) -
                                srgbFromLinear(referenceLinear.at<cv::Vec3f>(y, x)[c]));
        sum += d * d;
        e.max = std::max(e.max, std::abs(d));
      }
  e.rms = std::sqrt(sum / (3.0 * displayLinear.total()));
  return e;
}

// Runs `frames` frames of a static scene through 7e3 and returns the last frame's display error.
// scaleDelta: measure the buffer with delta * s (bufferLogLuminanceSettings) or with the plain delta.
DisplayError runClip(const cv::Mat& radiance, bool preExpose, double preExposureKey, bool scaleDelta = true) {
  ExposureSettings settings;
  settings.preExposureKey = preExposureKey;
  settings.tauSeconds = 0.1;
  AdaptationState state;
  cv::Mat display;
  for (int frame = 0; frame < 30; ++frame) {
    const double s = preExpose ? preExposureScale(state, settings) : 1.0;
    cv::Mat buffer = radiance * s;
    storeThroughFormat(buffer, HdrFormat::Xbox7e3);
    const LogLuminance m = averageLogLuminance(
        buffer, bufferLogLuminanceSettings(scaleDelta ? s : 1.0, hdrFormatMaxLuminance(HdrFormat::Xbox7e3), settings));
    const FrameExposure fe = advanceExposure(state, m.average, s, 1.0 / 30, settings);
    display = toneMapImage(buffer, fe.bufferExposure);
  }
  const double trueExposure = exposureFromAverage(averageLogLuminance(radiance).average, settings.key);
  return displayError(display, toneMapImage(radiance, trueExposure));
}

void compare(const char* name, const cv::Mat& radiance, double factor) {
  const DisplayError without = runClip(radiance, false, 0.18);
  const DisplayError with = runClip(radiance, true, 0.18);
  const DisplayError withKey1 = runClip(radiance, true, 1.0);
  const DisplayError plainDelta = runClip(radiance, true, 1.0, false);
  std::printf("[ figures ] 7e3 %s scene, display error in sRGB codes after 30 frames (RMS / max): "
              "no pre-exposure %.2f / %.2f, pre-exposure s = 0.18/L~ %.3f / %.3f, s = 1.0/L~ %.3f / %.3f "
              "(s = 1.0/L~ measured with unscaled delta: %.3f / %.3f)\n",
              name, without.rms, without.max, with.rms, with.max, withKey1.rms, withKey1.max, plainDelta.rms,
              plainDelta.max);
  EXPECT_LT(with.rms * factor, without.rms) << name;
  EXPECT_LT(with.max, without.max) << name;
  EXPECT_LT(withKey1.rms * factor, without.rms) << name;
}

TEST(HdrPreExposure, BrightSceneIn7e3HasLowerErrorWithPreExposure) {
  compare("bright [50, 500]", scene(50, 500), 10);
}

TEST(HdrPreExposure, DarkSceneIn7e3HasLowerErrorWithPreExposure) {
  compare("dark [0.003, 0.03]", scene(0.003, 0.03), 3);
}

}  // namespace
}  // namespace s3d

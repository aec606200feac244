#include "cli/pipeline/compare_input.h"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <string>

#include "render/hdr/tonemap.h"
#include "stereo/diagnostics.h"

namespace s3d::cli {
namespace {

// io's message format: "frame 12: /x/a.png: problem".
IoError fileError(const std::string& path, int frame, const std::string& problem) {
  return IoError("frame " + std::to_string(frame) + ": " + path + ": " + problem);
}

std::string sizeText(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

int channelIndex(const std::vector<std::string>& names, const char* name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

bool hasDepthChannel(const std::vector<std::string>& names) {
  return channelIndex(names, "Z") >= 0 || channelIndex(names, "depth.Z") >= 0;
}

}  // namespace

ComparedFile readComparedFile(const std::string& path, int frame, bool wantExposure) {
  const Image img = readImage(path, frame);
  const int n = img.pixels.channels();
  std::array<int, 3> from{0, 0, 0};
  if (const int r = channelIndex(img.channels, "R"), g = channelIndex(img.channels, "G"),
      b = channelIndex(img.channels, "B");
      r >= 0 && g >= 0 && b >= 0) {
    from = {r, g, b};
  } else if (n >= 3) {
    from = {0, 1, 2};
  } else if (n != 1) {
    throw fileError(path, frame, std::to_string(n) + " channels: compare reads RGB(A) or grey images");
  }
  ComparedFile out;
  out.transfer = img.transfer;
  out.rgb.create(img.pixels.size(), CV_32FC3);
  for (int y = 0; y < img.pixels.rows; ++y) {
    const float* in = img.pixels.ptr<float>(y);
    float* o = out.rgb.ptr<float>(y);
    for (int x = 0; x < img.pixels.cols; ++x)
      for (int c = 0; c < 3; ++c) o[x * 3 + c] = in[x * n + from[c]];
  }
  if (wantExposure && img.transfer == Transfer::Linear && hasDepthChannel(img.channels)) {
    FrameSource src;
    src.colorPath = path;
    src.frame = frame;
    for (const auto& [name, value] : readFrame(src).attributes)
      if (name == "s3d:exposure") {
        char* end = nullptr;
        const double k = std::strtod(value.c_str(), &end);
        if (end == value.c_str() || *end != '\0' || !std::isfinite(k) || !(k > 0))
          throw fileError(path, frame, "s3d:exposure '" + value + "' is not a number > 0");
        out.exposure = k;
      }
  }
  return out;
}

cv::Mat toCompareScale(const ComparedFile& f, CompareScale scale, double exposure, double peakLinear,
                       const std::string& path, int frame) {
  cv::Mat out;
  if (scale == CompareScale::Display) {
    if (f.transfer == Transfer::SRGB) return f.rgb.clone();  // codes / code max: what is shown
    out = toneMapImage(f.rgb, exposure);                     // Reinhard, [0, 1]
    out.forEach<cv::Vec3f>([](cv::Vec3f& p, const int*) {
      for (int c = 0; c < 3; ++c) p[c] = linearToSrgb(p[c]);
    });
    return out;
  }
  out = f.rgb.clone();
  for (int y = 0; y < out.rows; ++y) {
    float* row = out.ptr<float>(y);
    for (int i = 0; i < out.cols * 3; ++i) {
      if (std::isnan(row[i]))
        throw fileError(path, frame, "NaN at pixel (" + std::to_string(i / 3) + ", " + std::to_string(y) + ")");
      const double lin = f.transfer == Transfer::SRGB ? srgbToLinear(row[i]) : row[i];
      row[i] = static_cast<float>(std::clamp(lin / peakLinear, 0.0, 1.0));
    }
  }
  return out;
}

cv::Mat readPixelClasses(const std::string& path, cv::Size eyeSize, int frame) {
  const Image img = readImage(path, frame);
  const cv::Size size = img.pixels.size();
  if (size.width < eyeSize.width || size.height < eyeSize.height)
    throw fileError(path, frame, "the pixel-class image is " + sizeText(size) + ", smaller than the eye (" +
                                     sizeText(eyeSize) + ")");
  const int n = img.pixels.channels();
  if (n < 3 || img.codeMax != 255)
    throw fileError(path, frame, "a pixel-class image is 8-bit RGB (as s3d convert --diagnostics writes it)");
  std::array<cv::Vec3b, kPixelClassCount> colors;
  for (int c = 0; c < kPixelClassCount; ++c) colors[c] = pixelClassColor(static_cast<PixelClass>(c));

  cv::Mat classes(eyeSize, CV_8U);
  for (int y = 0; y < eyeSize.height; ++y) {
    const float* in = img.pixels.ptr<float>(y);
    uint8_t* out = classes.ptr<uint8_t>(y);
    for (int x = 0; x < eyeSize.width; ++x) {
      cv::Vec3b code;
      for (int c = 0; c < 3; ++c) code[c] = static_cast<uint8_t>(std::lround(in[x * n + c] * 255.0f));
      const auto it = std::find(colors.begin(), colors.end(), code);
      if (it == colors.end()) {
        char what[128];
        std::snprintf(what, sizeof what, "color (%d,%d,%d) at pixel (%d, %d) is no pixel class", code[0],
                      code[1], code[2], x, y);
        throw fileError(path, frame, std::string(what) + " (a <view>.holes.png of s3d convert --diagnostics?)");
      }
      out[x] = static_cast<uint8_t>(it - colors.begin());
    }
  }
  return classes;
}

cv::Mat readVisibleMask(const std::string& path, cv::Size eyeSize, int frame) {
  const Image img = readImage(path, frame);
  if (img.pixels.size() != eyeSize)
    throw fileError(path, frame, "the mask is " + sizeText(img.pixels.size()) + ", the images are " +
                                     sizeText(eyeSize));
  const int n = img.pixels.channels();
  cv::Mat mask(eyeSize, CV_8U);
  for (int y = 0; y < eyeSize.height; ++y) {
    const float* in = img.pixels.ptr<float>(y);
    uint8_t* out = mask.ptr<uint8_t>(y);
    for (int x = 0; x < eyeSize.width; ++x) out[x] = in[x * n] > 0.5f ? 255 : 0;
  }
  return mask;
}

}  // namespace s3d::cli

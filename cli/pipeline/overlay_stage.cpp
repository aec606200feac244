// The overlay of `s3d convert`: its options, reading the file into the compositing space,
// and compositing it over each eye of a frame at the parallax asked for.
#include "cli/pipeline/overlay_stage.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "io/sequence.h"
#include "stereo/overlay.h"

namespace s3d::cli {
namespace {

constexpr double kDefaultMarginPx = 2;

std::string sizeText(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

std::string channelList(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

int channelIndex(const std::vector<std::string>& names, const char* name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

// Coverage as a weight: NaN and negatives 0, at most 1.
float unit(float a) { return a > 0 ? std::min(a, 1.0f) : 0.0f; }

// One overlay pixel (color as the file stores it, alpha) as premultiplied color in `compose`.
// 8/16-bit files are sRGB with straight alpha; float files linear, premultiplied.
void premultipliedIn(float rgb[3], float alpha, Transfer file, Transfer compose) {
  const float a = unit(alpha);
  for (int c = 0; c < 3; ++c) {
    float v = rgb[c];
    if (file == Transfer::SRGB) {
      if (compose == Transfer::Linear) v = srgbToLinear(v);
      v *= a;
    } else if (compose == Transfer::SRGB) {
      // Unpremultiply, encode, premultiply; alpha-0 light (additive) is encoded as it is.
      v = a > 0 ? linearToSrgb(v / a) * a : linearToSrgb(v);
    }
    rgb[c] = v;
  }
}

// The eye shift of a view name (left or right) for a parallax.
double eyeShift(const char* view, double parallaxPx) {
  return overlayShiftPx(parallaxPx, std::strcmp(view, "right") == 0);
}

OverlayTarget eyeTarget(const ConvertedFrame& f, Transfer compose) {
  const std::vector<std::string>& ch = f.input.colorChannels;
  if (ch.size() < 3 || ch[0] != "R" || ch[1] != "G" || ch[2] != "B")
    throw OptionError("frame " + std::to_string(f.frame) + ": " + f.colorFile +
                      ": --overlay needs R, G, B color (the file has " + channelList(ch) + ")");
  OverlayTarget t;
  t.alphaChannel = channelIndex(ch, "A");  // after R, G, B
  t.straightAlpha = t.alphaChannel >= 0 && f.input.transfer == Transfer::SRGB;
  if (f.input.transfer != compose) {
    const bool toLinear = compose == Transfer::Linear;
    t.toCompose = toLinear ? &srgbToLinear : &linearToSrgb;
    t.fromCompose = toLinear ? &linearToSrgb : &srgbToLinear;
  }
  return t;
}

// The parallax to composite f's overlay at.
double overlayParallax(const ConvertedFrame& f, const OverlayOptions& o, bool flat) {
  if (o.parallaxPx) return *o.parallaxPx;
  const double margin = o.marginPx.value_or(kDefaultMarginPx);
  if (flat) return -margin;  // both eyes are the source view: its content is on the screen
  const std::optional<float> nearest =
      nearestParallaxUnder(f.overlay, f.input.depth, f.rig.encoding, f.rig.rig, f.rig.overscanPx);
  return nearest ? *nearest - margin : 0.0;
}

}  // namespace

std::optional<double> parseOverlayParallax(const std::string& text) {
  if (text == "auto") return std::nullopt;
  const auto v = parseNumber(text);
  if (!v || !std::isfinite(*v))
    throw std::invalid_argument("'" + text + "' is not auto or a finite parallax in pixels");
  return *v;
}

Transfer storedTransfer(std::optional<PixelType> type, Layout layout, const std::string& output,
                        bool video) {
  if (video) return Transfer::SRGB;
  const PixelType t = type ? *type : layout == Layout::StereoExr ? PixelType::Half : defaultPixelType(output);
  return t == PixelType::UInt8 || t == PixelType::UInt16 ? Transfer::SRGB : Transfer::Linear;
}

OverlayRun startOverlay(const OverlayOptions& options, const FramePlan& plan, Transfer compose,
                        int firstFrame) {
  OverlayRun run;
  run.options = options;
  run.compose = compose;
  if (!options.any()) return run;
  run.pattern = hasFrameField(options.path);
  if (run.pattern && !plan.sequence)
    throw OptionError("the input is a single frame: the overlay '" + options.path +
                      "' must not hold a frame field (# or %04d)");
  if (options.marginPx && options.parallaxPx)
    throw OptionError("--overlay-margin is for --overlay-parallax auto");
  if (!run.pattern) run.still = readOverlay(options.path, firstFrame, compose);
  return run;
}

cv::Mat readOverlay(const std::string& path, int frame, Transfer compose) {
  const Image img = readImage(path, frame);
  const int r = channelIndex(img.channels, "R"), g = channelIndex(img.channels, "G"),
            b = channelIndex(img.channels, "B"), y = channelIndex(img.channels, "Y"),
            a = channelIndex(img.channels, "A");
  const bool rgb = r >= 0 && g >= 0 && b >= 0;
  if (a < 0 || (!rgb && y < 0))
    throw OptionError("frame " + std::to_string(frame) + ": " + path +
                      ": an overlay needs R, G, B and A channels, or Y and A (the file has " +
                      channelList(img.channels) + ")");
  const int from[3] = {rgb ? r : y, rgb ? g : y, rgb ? b : y};
  const int n = img.pixels.channels();
  cv::Mat out(img.pixels.size(), CV_32FC4);
  for (int row = 0; row < out.rows; ++row) {
    const float* in = img.pixels.ptr<float>(row);
    float* px = out.ptr<float>(row);
    for (int x = 0; x < out.cols; ++x, px += 4) {
      const float* p = in + x * n;
      float color[3] = {p[from[0]], p[from[1]], p[from[2]]};
      premultipliedIn(color, p[a], img.transfer, compose);
      px[0] = color[0], px[1] = color[1], px[2] = color[2], px[3] = p[a];
    }
  }
  return out;
}

std::string overlayFile(const OverlayOptions& options, int frame) {
  return hasFrameField(options.path) ? expandPattern(options.path, frame) : options.path;
}

void takeOverlay(const OverlayRun& run, ConvertedFrame& f) {
  if (!run.options.any()) {
    f.overlay.release();
    f.overlayFile.clear();
    return;
  }
  f.overlayFile = overlayFile(run.options, f.frame);
  f.overlay = run.pattern ? readOverlay(f.overlayFile, f.frame, run.compose) : run.still;
}

void compositeOverlayOnEyes(ConvertedFrame& f, const OverlayRun& run, bool flat) {
  f.overlayParallaxPx.reset();
  if (f.overlay.empty() || f.eyes.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  const cv::Mat& eye0 = f.eyes.front().color;
  if (f.overlay.size() != eye0.size())
    throw OptionError("frame " + std::to_string(f.frame) + ": " + f.overlayFile + ": the overlay is " +
                      sizeText(f.overlay) + ", the output eye is " + sizeText(eye0));
  const OverlayTarget target = eyeTarget(f, run.compose);
  const double parallax = overlayParallax(f, run.options, flat);
  for (size_t i = 0; i < f.eyes.size(); ++i)
    compositeOverlay(f.eyes[i].color, f.overlay, eyeShift(f.rig.eyes[i].name, parallax), target);
  f.overlayParallaxPx = parallax;
  f.times.convertMs +=
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace s3d::cli

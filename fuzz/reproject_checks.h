#pragma once
// What the reprojector fuzz targets share: the settings and eyes read from the input, and the
// checks of one reprojection (output sizes and types, finite colour, no NaN depth, classes in
// range, colour within the source row's range (a cubic overshoot allowed), empty pixels
// black, stats that add up, and the same bytes for another band height).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "fuzz/fuzz_input.h"
#include "stereo/reproject.h"

namespace s3d::fuzz {

// Fill, filter, band height, diagnostics and stats (wantStats), in that order of bytes.
inline ReprojectSettings settingsFrom(Input& in, bool& wantStats) {
  ReprojectSettings s;
  s.fill = HoleFill(in.byte() % 3);
  s.filter = Filter(in.byte() % 3);
  s.bandRows = 1 + in.byte() % 4;
  const uint8_t outputs = in.byte();
  s.diagnostics = outputs & 1;
  wantStats = outputs & 2;
  return s;
}

// A center pair, a left-source pair, or one or two eyes at any offset in [-4, 4).
inline std::vector<EyeView> eyesFrom(Input& in) {
  std::vector<EyeView> eyes;
  switch (in.byte() % 4) {
    case 0: eyes = {{"left", -0.5}, {"right", 0.5}}; break;  // from the center
    case 1: eyes = {{"left", 0.0}, {"right", 1.0}}; break;   // from the left eye
    case 2: eyes = {{"eye", double(int(in.byte()) - 128) / 32.0}}; break;
    default: eyes = {{"a", double(int(in.byte()) - 128) / 32.0}, {"b", double(int(in.byte()) - 128) / 32.0}};
  }
  return eyes;
}

// A frame's shape and settings, in the targets' byte order after the width: overscan, rows
// (1 .. maxRows), channels, settings, eyes; color and depth allocated, their values left to
// the target.
struct FrameSetup {
  int outW = 0;
  ReprojectSettings settings;
  bool wantStats = false;
  std::vector<EyeView> eyes;
  cv::Mat color, depth;
};

inline FrameSetup frameSetupFrom(Input& in, int srcW, int maxRows) {
  FrameSetup f;
  const int margin = std::min(in.byte() % 4, (srcW - 1) / 2);
  f.outW = srcW - 2 * margin;
  const int h = 1 + in.byte() % maxRows;
  const int ch = 1 + in.byte() % 4;
  f.settings = settingsFrom(in, f.wantStats);
  f.eyes = eyesFrom(in);
  f.color.create(h, srcW, CV_32FC(ch));
  f.depth.create(h, srcW, CV_32FC1);
  return f;
}

inline bool sameBytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  return true;
}

// Reprojects the frame and checks the result (the header's list); 0, or aborts on a failed check.
// (checkReprojection(FrameSetup, ...) below is the targets' form.)
inline int checkReprojection(const cv::Mat& color, const cv::Mat& depth, const DepthEncoding& enc,
                             const StereoRig& rig, const std::vector<EyeView>& eyes, int outW,
                             const ReprojectSettings& s, bool wantStats) {
  const int h = color.rows, srcW = color.cols, ch = color.channels();
  ReprojectStats stats;
  const std::vector<EyeResult> out =
      reproject(color, depth, enc, rig, eyes, outW, s, wantStats ? &stats : nullptr);
  S3D_FUZZ_CHECK(out.size() == eyes.size(), "%zu results for %zu eyes", out.size(), eyes.size());
  for (size_t e = 0; e < eyes.size(); ++e) {
    const EyeResult& r = out[e];
    S3D_FUZZ_CHECK(r.color.rows == h && r.color.cols == outW && r.color.type() == CV_32FC(ch),
                   "eye %zu colour %dx%d type %d", e, r.color.cols, r.color.rows, r.color.type());
    S3D_FUZZ_CHECK(r.depth.rows == h && r.depth.cols == outW && r.depth.type() == CV_32FC1, "eye %zu depth size", e);
    S3D_FUZZ_CHECK(cv::checkRange(r.color), "eye %zu (k=%g) colour not finite", e, eyes[e].k);
    S3D_FUZZ_CHECK(cv::countNonZero(r.depth != r.depth) == 0, "eye %zu depth NaN", e);
    if (s.diagnostics) {
      for (const cv::Mat* m : {&r.pixelClass, &r.parallaxPx, &r.flags})
        S3D_FUZZ_CHECK(m->rows == h && m->cols == outW, "eye %zu diagnostics size", e);
      S3D_FUZZ_CHECK(cv::countNonZero(r.pixelClass >= kPixelClassCount) == 0, "eye %zu class out of range", e);
      S3D_FUZZ_CHECK(cv::checkRange(r.parallaxPx), "eye %zu parallax diagnostic not finite", e);
    }
    for (int y = 0; y < h; ++y) {
      for (int c = 0; c < ch; ++c) {
        float lo = 0.f, hi = 0.f;  // empty pixels are 0
        for (int x = 0; x < srcW; ++x) {
          lo = std::min(lo, color.ptr<float>(y)[x * ch + c]);
          hi = std::max(hi, color.ptr<float>(y)[x * ch + c]);
        }
        // Catmull-Rom overshoots a step by at most 1/8 of it; nearest and linear never.
        const float over = (s.filter == Filter::Cubic ? 0.125f : 0.f) * (hi - lo) + 1e-5f * (hi - lo);
        for (int x = 0; x < outW; ++x) {
          const float v = r.color.ptr<float>(y)[x * ch + c];
          S3D_FUZZ_CHECK(v >= lo - over && v <= hi + over, "eye %zu (%d,%d) c%d: %g outside [%g, %g]", e, x, y, c,
                         v, lo, hi);
          if (s.diagnostics && r.pixelClass.at<uint8_t>(y, x) == uint8_t(PixelClass::Empty))
            S3D_FUZZ_CHECK(v == 0.f, "eye %zu (%d,%d) empty pixel %g", e, x, y, v);
        }
      }
    }
  }
  if (wantStats) {
    S3D_FUZZ_CHECK(stats.sourcePixels == int64_t(srcW) * h, "source pixels %lld", (long long)stats.sourcePixels);
    for (const EyeStats& es : stats.eyes) {
      int64_t sum = 0;
      for (int64_t c : es.classCounts) sum += c;
      S3D_FUZZ_CHECK(sum == int64_t(outW) * h, "eye %s classes add to %lld", es.name.c_str(), (long long)sum);
    }
    S3D_FUZZ_CHECK(std::isfinite(stats.parallaxMin) && std::isfinite(stats.parallaxMax) &&
                       stats.parallaxMin <= stats.parallaxMax,
                   "parallax range %g..%g", stats.parallaxMin, stats.parallaxMax);
  }
  // Deterministic for any band height (reproject.h).
  ReprojectSettings other = s;
  other.bandRows = s.bandRows == 1 ? 3 : 1;
  const std::vector<EyeResult> again = reproject(color, depth, enc, rig, eyes, outW, other);
  for (size_t e = 0; e < eyes.size(); ++e)
    S3D_FUZZ_CHECK(sameBytes(out[e].color, again[e].color) && sameBytes(out[e].depth, again[e].depth),
                   "eye %zu differs with %d-row bands", e, other.bandRows);
  return 0;
}

inline int checkReprojection(const FrameSetup& f, const DepthEncoding& enc, const StereoRig& rig) {
  return checkReprojection(f.color, f.depth, enc, rig, f.eyes, f.outW, f.settings, f.wantStats);
}

}  // namespace s3d::fuzz

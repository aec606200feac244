// The real Middlebury pairs (tests/data/middlebury): the right view
// synthesized from the left view and its disparity, for every hole fill and raster filter
// (and OpenCV inpainting), against a naive forward warp such as most tools do (each pixel to
// its nearest target pixel, nearer disparity wins, holes from the background neighbour).
// Prints the PSNR of all pixels and of the pixels visible in both views (occl.png carried to
// the right view) per method, and checks that s3d's default beats the naive warp.
#include <cmath>
#include <cstdio>
#include <map>

#include <opencv2/imgproc.hpp>

#include "cli/report/inpaint_holes.h"
#include "cli_test_support.h"
#include "stereo/image_metrics.h"
#include "stereo/reproject.h"

namespace s3d::test {
namespace {

struct Pair {
  cv::Mat left, right;  // CV_32FC3 sRGB codes / 255
  cv::Mat disparity;    // CV_32F raw codes: d = value / 4 px (x_right = x_left - d), 0 unknown
  cv::Mat occl;         // CV_32F left-view mask, 1 = visible in both
};

cv::Mat firstChannel(const cv::Mat& m) {
  cv::Mat c;
  cv::extractChannel(m, c, 0);
  return c;
}

Pair readPair(const fs::path& d) {
  Pair p;
  auto rgb = [](const Image& img) {
    cv::Mat out;
    if (img.pixels.channels() == 4) cv::cvtColor(img.pixels, out, cv::COLOR_RGBA2RGB);
    else out = img.pixels;
    return out;
  };
  p.left = rgb(readImage((d / "im2.png").string(), 0));
  p.right = rgb(readImage((d / "im6.png").string(), 0));
  const Image disp = readImage((d / "disp2.png").string(), 0);
  p.disparity = firstChannel(disp.pixels) * disp.codeMax;
  p.occl = firstChannel(readImage((d / "occl.png").string(), 0).pixels);
  return p;
}

// s3d: source left, the right eye at k = 1, d = -value / 4, value 0 invalid.
std::vector<EyeResult> s3dWarp(const cv::Mat& color, const Pair& p, HoleFill fill, Filter filter, bool diagnostics) {
  DepthEncoding enc;
  enc.kind = DepthKind::Disparity;
  enc.disparityScale = -0.25;
  enc.invalidValue = 0.0;
  ReprojectSettings s;
  s.fill = fill;
  s.filter = filter;
  s.diagnostics = diagnostics;
  const EyeView eye{"right", 1.0};
  return reproject(color, p.disparity, enc, StereoRig{}, std::span(&eye, 1), color.cols, s);
}

// What most tools do: every valid pixel to round(x - d); where two land, the larger disparity
// (nearer) wins; an empty pixel takes the nearest filled pixel on its left or right, whichever
// is farther (smaller disparity): the background.
cv::Mat naiveWarp(const Pair& p) {
  const int w = p.left.cols, h = p.left.rows;
  cv::Mat out(h, w, CV_32FC3, cv::Scalar::all(0));
  cv::Mat zbuf(h, w, CV_32F, cv::Scalar(-1));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float v = p.disparity.at<float>(y, x);
      if (v <= 0) continue;
      const int xr = int(std::lround(x - v / 4));
      if (xr < 0 || xr >= w || v <= zbuf.at<float>(y, xr)) continue;
      zbuf.at<float>(y, xr) = v;
      out.at<cv::Vec3f>(y, xr) = p.left.at<cv::Vec3f>(y, x);
    }
    const cv::Mat z = zbuf.row(y).clone();
    for (int x = 0; x < w; ++x) {
      if (z.at<float>(x) >= 0) continue;
      int l = x - 1, r = x + 1;
      while (l >= 0 && z.at<float>(l) < 0) --l;
      while (r < w && z.at<float>(r) < 0) ++r;
      if (l < 0 && r >= w) continue;
      const int src = l < 0 ? r : r >= w ? l : (z.at<float>(l) <= z.at<float>(r) ? l : r);
      out.at<cv::Vec3f>(y, x) = out.at<cv::Vec3f>(y, src);
    }
  }
  return out;
}

cv::Mat rgbOf(const cv::Mat& m) {
  if (m.channels() == 3) return m;
  cv::Mat out;
  cv::cvtColor(m, out, cv::COLOR_RGBA2RGB);
  return out;
}

TEST(MiddleburySweep, EveryFillAndFilterAgainstANaiveForwardWarp) {
  const fs::path root = fs::path(S3D_TEST_DATA) / "middlebury";
  for (const char* name : {"cones", "teddy"}) {
    const fs::path d = root / name;
    for (const char* file : {"im2.png", "im6.png", "disp2.png", "occl.png"})
      ASSERT_TRUE(fs::exists(d / file)) << "no " << (d / file);
    const Pair p = readPair(d);
    // Visible in both, in the right view: occl.png carried over by the same warp (nearest,
    // holes empty = not visible). One mask for every method.
    cv::Mat occl3;
    cv::merge(std::vector<cv::Mat>(3, p.occl), occl3);
    const EyeResult carried = s3dWarp(occl3, p, HoleFill::None, Filter::Nearest, true)[0];
    cv::Mat visible = (firstChannel(carried.color) > 0.5) & (carried.pixelClass == int(PixelClass::Source));

    std::map<std::string, std::pair<double, double>> psnr;  // method -> (all, visible)
    auto measure = [&](const std::string& method, const cv::Mat& synth) {
      const ErrorMaps maps = errorMaps(rgbOf(synth), p.right, 1);
      psnr[method] = {summarizeErrors(maps).psnrDb, summarizeErrors(maps, visible).psnrDb};
      std::printf("[ figures ] middlebury %s %-16s all %6.2f dB  visible-in-both %6.2f dB\n", name, method.c_str(),
                  psnr[method].first, psnr[method].second);
    };
    for (auto [fill, fillName] : {std::pair{HoleFill::Stretch, "stretch"}, std::pair{HoleFill::Mirror, "mirror"},
                                  std::pair{HoleFill::None, "none"}})
      for (auto [filter, filterName] : {std::pair{Filter::Nearest, "nearest"}, std::pair{Filter::Linear, "linear"},
                                        std::pair{Filter::Cubic, "cubic"}})
        measure(std::string(fillName) + "/" + filterName, s3dWarp(p.left, p, fill, filter, false)[0].color);
    EyeResult inpainted = s3dWarp(p.left, p, HoleFill::None, Filter::Linear, true)[0];
    cli::inpaintHoles(inpainted);
    measure("inpaint/linear", inpainted.color);
    measure("naive warp", naiveWarp(p));

    const auto& ours = psnr["stretch/linear"];  // the default
    const auto& naive = psnr["naive warp"];
    EXPECT_GT(ours.first, naive.first) << name;
    EXPECT_GT(ours.second, naive.second) << name;
    // Filling holes beats leaving them black.
    EXPECT_GT(ours.first, psnr["none/linear"].first + 1) << name;
  }
}

}  // namespace
}  // namespace s3d::test

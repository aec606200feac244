#include "cli/pipeline/stereo_stage.h"

#include <chrono>
#include <stdexcept>

#include "cli/pipeline/render_output.h"
#include "cli/pipeline/stereo_options.h"

namespace s3d::cli {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

constexpr EyeView kEyes[2] = {{"left", -0.5}, {"right", 0.5}};

// A reprojected eye's color (R, G, B, then vx, vy when `velocity` is allocated) into `pixels`
// and `velocity` (views of the eye images: the whole eye or one cell of it).
void unpackEye(const cv::Mat& eye, cv::Mat pixels, cv::Mat velocity) {
  cv::Mat outs[2] = {pixels, velocity};
  const int fromTo[] = {0, 0, 1, 1, 2, 2, 3, 3, 4, 4};
  cv::mixChannels(&eye, 1, outs, velocity.empty() ? 1 : 2, fromTo, velocity.empty() ? 3 : 5);
}

// Each eye of st.images from `cut` through the rest of the chain, timed into st.postMs.
void runEyesPost(StereoStage& st, PostCut cut, const FrameExposure& exposure, const Scene& scene,
                 const FrameSettings& settings) {
  const auto t = Clock::now();
  for (std::size_t e = 0; e < 2; ++e) runPostFrom(cut, st.images[e], st.post[e], exposure, scene, settings, st.times[e]);
  st.postMs = msSince(t);
}

}  // namespace

void runStereoStage(StereoStage& st, const PostImage& cut, std::span<const StereoCell> cells, cv::Size eyeSize,
                    const FrameExposure& exposure, const Scene& scene, const FrameSettings& settings) {
  if (!settings.cut || cut.pixels.empty()) throw std::invalid_argument("stereo stage: the frame was rendered without a cut");
  const auto t = Clock::now();
  const bool velocity = !cut.velocity.empty();
  const cv::Mat* source = &cut.pixels;
  if (velocity) {
    const cv::Mat planes[2] = {cut.pixels, cut.velocity};
    cv::merge(planes, 2, st.source);
    source = &st.source;
  }
  // One cell filling the eyes without velocity (a single camera at any cut but hdr): the
  // reprojection's output is the eye, no copy.
  const bool direct = cells.size() == 1 && cells[0].target == cv::Rect({0, 0}, eyeSize) && !velocity;
  for (int e = 0; e < 2; ++e) {
    PostImage& img = st.images[std::size_t(e)];
    if (direct) continue;
    if (st.reprojected.size() == 2 && img.pixels.data == st.reprojected[std::size_t(e)].color.data)
      img.pixels.release();  // it was the reprojection's output (a direct stage before): not a composite to write into
    // Where no cell is (a three-viewport screen's fourth quadrant: black, and what the chain
    // before the cut spread into it) the eyes show the cut image as it is, at the screen plane.
    const bool sameSize = cut.pixels.size() == eyeSize;
    img.pixels.create(eyeSize, CV_32FC3);
    if (sameSize) cut.pixels.copyTo(img.pixels);
    else img.pixels.setTo(cv::Scalar::all(0));
    if (velocity) {
      img.velocity.create(eyeSize, CV_32FC2);
      if (sameSize) cut.velocity.copyTo(img.velocity);
      else img.velocity.setTo(cv::Scalar::all(0));
    } else {
      img.velocity.release();
    }
  }
  for (const StereoCell& c : cells) {
    reproject(st.reprojected, (*source)(c.source), c.depth, DepthEncoding{}, c.rig, kEyes, c.target.width,
              ReprojectSettings{});
    for (int e = 0; e < 2; ++e) {
      PostImage& img = st.images[std::size_t(e)];
      const cv::Mat& eye = st.reprojected[std::size_t(e)].color;
      if (direct) {
        img.pixels = eye;
        img.velocity.release();
      } else if (velocity) {
        unpackEye(eye, img.pixels(c.target), img.velocity(c.target));
      } else {
        eye.copyTo(img.pixels(c.target));
      }
    }
  }
  st.reprojectMs = cut.handOverMs + msSince(t);
  runEyesPost(st, *settings.cut, exposure, scene, settings);
}

namespace {

// The layered stage at hdr: the buffer with the layer taken out and the layer (in buffer units)
// reprojected each with its own depth (reprojectLayered, the velocity going with the opaque
// surfaces), blended per eye, then each eye's whole chain.
void runLayeredHdrStage(StereoStage& st, const RenderedFrame& f, const Scene& scene, const FrameSettings& settings) {
  const Camera& cam = f.pose.camera;
  const auto t = Clock::now();
  const TranslucentLayer& layer = f.center.translucent;
  const bool velocity = !f.cut.velocity.empty();
  cv::Mat scaled;
  layer.rgba.convertTo(scaled, CV_32F);
  const float s = float(f.exposure.preExposure);
  scaled.forEach<cv::Vec4f>([s](cv::Vec4f& p, const int*) { p[0] *= s, p[1] *= s, p[2] *= s; });
  std::vector<cv::Mat> planes = {f.cut.pixels};
  if (velocity) planes.push_back(f.cut.velocity);
  planes.push_back(scaled);
  planes.push_back(layer.depth);
  cv::merge(planes, st.layeredSource);
  const int v = velocity ? 2 : 0;
  TranslucentChannels ch;
  ch.baseR = 0, ch.baseG = 1, ch.baseB = 2;
  ch.r = 3 + v, ch.g = 4 + v, ch.b = 5 + v, ch.a = 6 + v, ch.z = 7 + v;
  reprojectLayered(st.reprojected, st.layeredScratch, st.layeredSource, ch, f.center.gbuffer.depth, DepthEncoding{},
                   stereoRigOf(cam, scene.stereo), kEyes, cam.width, ReprojectSettings{}, nullptr);
  for (std::size_t e = 0; e < 2; ++e) {
    PostImage& img = st.images[e];
    const cv::Mat& eye = st.reprojected[e].color;
    if (img.pixels.data == eye.data) img.pixels.release();
    img.pixels.create(eye.size(), CV_32FC3);
    if (velocity) img.velocity.create(eye.size(), CV_32FC2);
    else img.velocity.release();
    unpackEye(eye, img.pixels, img.velocity);
  }
  st.reprojectMs = f.cut.handOverMs + msSince(t);
  runEyesPost(st, PostCut::Hdr, f.exposure, scene, settings);
}

}  // namespace

void runStereoStage(StereoStage& st, const RenderedFrame& f, const Scene& scene, const FrameSettings& settings,
                    StageTranslucency translucency) {
  if (translucency == StageTranslucency::Layered && settings.cut && *settings.cut != PostCut::Hdr)
    throw OptionError(std::string("--translucent layered needs --stereo-at hdr (the layer is reprojected before the "
                                  "post chain mixes it with the rest), not ") + postCutName(*settings.cut));
  st.layered = f.center.translucent.any && settings.cut == PostCut::Hdr && translucency != StageTranslucency::Flat;
  if (st.layered) return runLayeredHdrStage(st, f, scene, settings);
  const Camera& cam = f.pose.camera;
  const StereoCell cell{cv::Rect(0, 0, f.cut.pixels.cols, f.cut.pixels.rows), cv::Rect(0, 0, cam.width, cam.height),
                        f.center.gbuffer.depth, stereoRigOf(cam, scene.stereo)};
  runStereoStage(st, f.cut, {&cell, 1}, cv::Size(cam.width, cam.height), f.exposure, scene, settings);
}

void runStereoStage(StereoStage& st, const SplitFrame& f, const Scene& scene, const FrameSettings& settings) {
  std::vector<StereoCell> cells;
  for (std::size_t v = 0; v < f.views.size(); ++v)
    cells.push_back({f.cells[v], f.cells[v], f.views[v].gbuffer.depth, stereoRigOf(f.cameras[v], scene.stereo)});
  runStereoStage(st, f.cut, cells, f.buffer.size(), f.exposure, scene, settings);
}

std::string explainStereoStage(const StereoStage& st, PostCut cut) {
  std::string out = explainPass("stereo", {true, std::string("both eyes reprojected at ") + postCutName(cut), st.reprojectMs});
  const Pass first = firstPassAfter(cut);
  const std::string from = first <= Pass::Mlaa ? std::string("from ") + passName(first) + " on" : "to 8 bits";
  out += explainPass("eyes' post", {true, "both eyes, each its own chain " + from, st.postMs});
  for (Pass p = first; p <= Pass::Mlaa; p = Pass(int(p) + 1)) {
    PassDecision d = st.times[0][p];
    d.ms += st.times[1][p].ms;
    out += explainPass((std::string("  ") + passName(p)).c_str(), d);
  }
  return out;
}

}  // namespace s3d::cli

#include "cli/pipeline/stereo_stage.h"

#include <chrono>
#include <stdexcept>

#include "cli/pipeline/render_output.h"

namespace s3d::cli {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

constexpr EyeView kEyes[2] = {{"left", -0.5}, {"right", 0.5}};

}  // namespace

void runStereoStage(StereoStage& st, const RenderedFrame& f, const Scene& scene, const FrameSettings& settings) {
  if (!settings.cut || f.cut.pixels.empty()) throw std::invalid_argument("stereo stage: the frame was rendered without a cut");
  const PostCut cut = *settings.cut;
  const Camera& cam = f.pose.camera;
  auto t = Clock::now();
  const bool velocity = !f.cut.velocity.empty();
  const cv::Mat* source = &f.cut.pixels;
  if (velocity) {
    const cv::Mat planes[2] = {f.cut.pixels, f.cut.velocity};
    cv::merge(planes, 2, st.source);
    source = &st.source;
  }
  reproject(st.reprojected, *source, f.center.gbuffer.depth, DepthEncoding{}, stereoRigOf(cam, scene.stereo), kEyes,
            cam.width, ReprojectSettings{});
  for (int e = 0; e < 2; ++e) {
    PostImage& img = st.images[std::size_t(e)];
    const cv::Mat& eye = st.reprojected[std::size_t(e)].color;
    if (velocity) {
      img.pixels.create(eye.size(), CV_32FC3);
      img.velocity.create(eye.size(), CV_32FC2);
      cv::Mat outs[2] = {img.pixels, img.velocity};
      const int fromTo[] = {0, 0, 1, 1, 2, 2, 3, 3, 4, 4};
      cv::mixChannels(&eye, 1, outs, 2, fromTo, 5);
    } else {
      img.pixels = eye;
      img.velocity.release();
    }
  }
  st.reprojectMs = f.cut.handOverMs + msSince(t);

  t = Clock::now();
  for (std::size_t e = 0; e < 2; ++e)
    runPostFrom(cut, st.images[e], st.post[e], f.exposure, scene, settings, st.times[e]);
  st.postMs = msSince(t);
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

// End-to-end tests of what `s3d inspect` reads: a frame of a color + depth video and of a
// packed RGBD video gives the same eyes, diagnostics and contact sheet as that frame saved
// as a color and a depth image (inspect reads through convert's frame input).
#include "batch_test_support.h"
#include "io/video.h"

namespace s3d::test {
namespace {

constexpr int kFrame = 4;
const std::string kDepthFlags =
    " --depth-kind inverse --near 1 --far 100 --fov 60 --interaxial 0.1 --convergence 8";

class InspectInput : public CliTest {
 protected:
  // 8 frames of color, depth and packed video whose near box moves with the bar, so that
  // every frame differs.
  void writeVideos() { writeBarVideos(dir_, 8, 20, 1); }

  // Frame kFrame of the videos as io decodes them (so that any codec loss is in both inputs),
  // saved as 8-bit PNGs: frame.png (RGB) and depth.png (grey, the depth picture's red channel).
  void writeFrameImages() {
    VideoReader reader({(dir_ / "color.mkv").string(), (dir_ / "depth.mkv").string(),
                        PackedDepth::None});
    reader.seek(kFrame);
    Frame f;
    int index = -1;
    ASSERT_TRUE(reader.read(f, index));
    ASSERT_EQ(index, kFrame);
    ImageToWrite color, depth;
    f.color.convertTo(color.pixels, CV_8UC3, 255.0);  // RGB codes as decoded
    f.depth.convertTo(depth.pixels, CV_8U);           // the red channel's codes
    writeImage((dir_ / "frame.png").string(), color, kFrame, PixelType::UInt8);
    writeImage((dir_ / "depth.png").string(), depth, kFrame, PixelType::UInt8);
  }

  // Every PNG that inspect wrote to `folder` with its pixels; a sequence's diagnostics carry
  // the frame number (left.holes.0004.png), an image's do not, so names drop it.
  static std::map<std::string, cv::Mat> pictures(const fs::path& folder) {
    std::map<std::string, cv::Mat> out;
    for (const std::string& name : filesBelow(folder)) {
      if (!name.ends_with(".png")) continue;
      std::string key = name;
      if (const auto at = key.find(".0004.png"); at != std::string::npos) key.replace(at, 9, ".png");
      out[key] = readImage((folder / name).string(), 0).pixels;
    }
    return out;
  }

  static void expectSamePictures(const fs::path& a, const fs::path& b) {
    const auto pa = pictures(a), pb = pictures(b);
    ASSERT_EQ(pa.size(), pb.size()) << a << " vs " << b;
    for (const auto& [name, pixels] : pa) {
      ASSERT_TRUE(pb.count(name)) << name << " missing in " << b;
      ASSERT_EQ(pixels.size(), pb.at(name).size()) << name;
      EXPECT_EQ(cv::norm(pixels, pb.at(name), cv::NORM_INF), 0.0) << name;
    }
  }
};

TEST_F(InspectInput, VideoFrameMatchesTheSameFrameAsImages) {
  writeVideos();
  ASSERT_NO_FATAL_FAILURE(writeFrameImages());
  const RunResult image = runS3d("inspect --color " + q(dir_ / "frame.png") + " --depth " +
                                 q(dir_ / "depth.png") + kDepthFlags + " -o " + q(dir_ / "image"));
  ASSERT_EQ(image.exitCode, 0) << image.err;
  const RunResult video = runS3d("inspect --color " + q(dir_ / "color.mkv") + " --depth " +
                                 q(dir_ / "depth.mkv") + " --frames 4" + kDepthFlags + " -o " +
                                 q(dir_ / "video"));
  ASSERT_EQ(video.exitCode, 0) << video.err;
  EXPECT_NE(video.out.find("color.mkv (frame 4)"), std::string::npos) << video.out;
  const RunResult packed = runS3d("inspect --color " + q(dir_ / "packed.mkv") + " --packed sbs --frames 4" +
                                  kDepthFlags + " -o " + q(dir_ / "packed"));
  ASSERT_EQ(packed.exitCode, 0) << packed.err;

  EXPECT_EQ(pictures(dir_ / "image").size(), 11u) << "2 eyes, contact sheet, 4 diagnostics per eye";
  expectSamePictures(dir_ / "image", dir_ / "video");
  expectSamePictures(dir_ / "image", dir_ / "packed");
  // The per-frame figures agree too (not the file names, frame numbers or times).
  for (const char* folder : {"video", "packed"}) {
    nlohmann::json a = readJsonFile(dir_ / "image" / "stats.json");
    nlohmann::json b = readJsonFile(dir_ / folder / "stats.0004.json");
    for (nlohmann::json* j : {&a, &b})
      for (const char* key : {"frame", "file", "wall_ms", "stages_ms", "reproject_wall_ms"}) j->erase(key);
    EXPECT_EQ(a, b) << folder;
  }
}

// A video has no single frame to pick by default: inspect asks for one.
TEST_F(InspectInput, VideoNeedsTheFrame) {
  writeVideos();
  const RunResult r = runS3d("inspect --color " + q(dir_ / "packed.mkv") + " --packed sbs" + kDepthFlags +
                             " -o " + q(dir_ / "out"));
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find("--frames"), std::string::npos) << r.err;
  EXPECT_EQ(filesBelow(dir_ / "out"), std::vector<std::string>{});
}

}  // namespace
}  // namespace s3d::test

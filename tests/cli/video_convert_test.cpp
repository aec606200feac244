// End-to-end tests of `s3d convert` with videos: an image sequence into a side-by-side
// video, a color video + depth video (and a packed RGBD video) into image sequences, with
// --frames selecting from the video's frames (numbered from 0).
#include "batch_test_support.h"
#include "io/video.h"

namespace s3d::test {
namespace {

class VideoConvert : public CliTest {
 protected:
  // 10 frames of color, depth and packed video (the box stands still).
  void writeVideos() { writeBarVideos(dir_, 10, 24, 0); }
  static std::vector<std::string> pngs(const std::vector<int>& frames) {
    return eyeFileNames(frames, "png");
  }
  const std::string depthFlags =
      " --depth-kind inverse --near 1 --far 100 --fov 60 --interaxial 0.1 --convergence 8";
};

TEST_F(VideoConvert, SequenceBecomesASideBySideVideo) {
  writeSequence(dir_ / "in", 1, 6);
  const fs::path video = dir_ / "out" / "pair.mkv";
  const RunResult r = runS3d("convert --color " + q(seqPattern(dir_ / "in")) + kRigFlags +
                             " --frames 1-6 --layout sbs -o " + q(video));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(filesBelow(dir_ / "out"), std::vector<std::string>{"pair.mkv"}) << "no temporary left";
  VideoReader reader({video.string(), video.string(), PackedDepth::None});  // its own depth
  int frames = 0, index = -1;
  for (Frame f; reader.read(f, index); ++frames) EXPECT_EQ(f.color.size(), cv::Size(128, 32));
  EXPECT_EQ(frames, 6);
}

TEST_F(VideoConvert, ColorAndDepthVideosBecomeASequence) {
  writeVideos();
  const RunResult r = runS3d("convert --color " + q(dir_ / "color.mkv") + " --depth " +
                             q(dir_ / "depth.mkv") + depthFlags + " -o " +
                             q(dir_ / "out" / "%V.####.png"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(filesBelow(dir_ / "out"), pngs({0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  // The near box (depth code 200) moves apart in the two eyes; the far ramp nearly stays.
  const cv::Mat left = readImage((dir_ / "out" / "left.0004.png").string(), 0).pixels;
  const cv::Mat right = readImage((dir_ / "out" / "right.0004.png").string(), 0).pixels;
  EXPECT_EQ(left.size(), cv::Size(64, 32));
  EXPECT_GT(cv::norm(left, right, cv::NORM_INF), 0.0);
}

TEST_F(VideoConvert, FramesSelectFromTheVideoAndPackedDepthWorks) {
  writeVideos();
  const fs::path sep = dir_ / "sep", packed = dir_ / "packed";
  RunResult r = runS3d("convert --color " + q(dir_ / "color.mkv") + " --depth " +
                       q(dir_ / "depth.mkv") + depthFlags + " --frames 3-7x2 -o " +
                       q(sep / "%V.####.png"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(filesBelow(sep), pngs({3, 5, 7}));
  r = runS3d("convert --color " + q(dir_ / "packed.mkv") + " --packed sbs" + depthFlags +
             " --frames 3-7x2 -o " + q(packed / "%V.####.png"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // Lossless videos: the packed picture holds the same color and depth, so the same eyes.
  expectSameFolders(sep, packed);
}

TEST_F(VideoConvert, FramesPastTheEndOfAVideoAreAnError) {
  writeVideos();
  const RunResult r = runS3d("convert --color " + q(dir_ / "color.mkv") + " --depth " +
                             q(dir_ / "depth.mkv") + depthFlags + " --frames 8-12 -o " +
                             q(dir_ / "out" / "%V.####.png"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("frame 10"), std::string::npos) << r.err;
  EXPECT_EQ(filesBelow(dir_ / "out"), pngs({8, 9}));
}

TEST_F(VideoConvert, AVideoInputNeedsDepth) {
  writeVideos();
  const RunResult r = runS3d("convert --color " + q(dir_ / "color.mkv") + depthFlags + " -o " +
                             q(dir_ / "out" / "%V.####.png"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("--packed"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace s3d::test

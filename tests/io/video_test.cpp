// The video reader against fixtures that ffmpeg's command line makes: known pixels through
// lossless ffv1, frame-exact seeks in GOP-coded streams with B-frames, 10- to 16-bit samples,
// variable frame rates, colour tags, and broken files.
#include "io/video.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <stdexcept>

#include "ffmpeg_tool.h"
#include "test_files.h"

namespace s3d {
namespace {

namespace fs = std::filesystem;
using test::encodeRaw;
using test::ffmpegMake;
using test::shellQuoted;
using test::ioErrorMessage;
using test::TestDir;
using test::testSource;

// Frame-dependent 8-bit patterns (RGB), so a swapped, repeated or skipped frame shows.
cv::Vec3b colorAt(int x, int y, int k) {
  return {uchar((7 * x + 11 * k) % 256), uchar((13 * y + 5 * k + 40) % 256),
          uchar((x + y + 17 * k + 90) % 256)};
}
int depthAt(int x, int y, int k) { return (3 * x + 5 * y + 29 * k) % 256; }

cv::Mat colorPicture(cv::Size size, int k) {
  cv::Mat m(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) m.at<cv::Vec3b>(y, x) = colorAt(x, y, k);
  return m;
}

// A depth picture as an RGB video carries it: the code in red, other values in green and
// blue (which the reader must ignore).
cv::Mat depthPicture(cv::Size size, int k) {
  cv::Mat m(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      m.at<cv::Vec3b>(y, x) = {uchar(depthAt(x, y, k)), uchar(255 - x), uchar(y + 3)};
  return m;
}

// `frames` RGB pictures into a lossless ffv1 .mkv (bgr0 keeps the 8-bit RGB values exactly).
void writeLossless(const std::string& path, cv::Size size, int frames,
                   const std::function<cv::Mat(int)>& picture) {
  std::vector<cv::Mat> all;
  for (int k = 0; k < frames; ++k) all.push_back(picture(k));
  const std::string raw = path + ".raw";
  test::writeRawFrames(raw, all);
  encodeRaw(raw, "rgb24", size, "-c:v ffv1 -pix_fmt bgr0", path);
  fs::remove(raw);
}

// Every color and depth value of frame k of the patterns, as the reader's Frame has them.
void expectPatternFrame(const Frame& f, int k) {
  ASSERT_EQ(f.color.type(), CV_32FC3);
  ASSERT_EQ(f.depth.type(), CV_32F);
  ASSERT_EQ(f.color.size(), f.depth.size());
  EXPECT_EQ(f.colorChannels, std::vector<std::string>({"R", "G", "B"}));
  EXPECT_EQ(f.transfer, Transfer::SRGB);
  EXPECT_EQ(f.depthCodeMax, 255.0);
  int wrong = 0;
  for (int y = 0; y < f.color.rows; ++y)
    for (int x = 0; x < f.color.cols; ++x) {
      const cv::Vec3f c = f.color.at<cv::Vec3f>(y, x);
      for (int ch = 0; ch < 3; ++ch) wrong += std::abs(c[ch] * 255.0f - float(colorAt(x, y, k)[ch])) > 1e-4f;
      wrong += f.depth.at<float>(y, x) != float(depthAt(x, y, k));
    }
  EXPECT_EQ(wrong, 0) << "frame " << k;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Every frame, each in planes of its own (read() reuses the planes of the Frame it is given).
std::vector<Frame> readAll(VideoReader& reader) {
  std::vector<Frame> frames;
  for (int index = -1;;) {
    Frame f;
    if (!reader.read(f, index)) break;
    EXPECT_EQ(index, int(frames.size()));
    frames.push_back(f);
  }
  return frames;
}

const cv::Size kSize(24, 16);

TEST(VideoReader, ReadsColorAndSeparateDepthFrameByFrameInOrder) {
  TestDir dir;
  const std::string color = dir.file("color.mkv"), depth = dir.file("depth.mkv");
  writeLossless(color, kSize, 6, [](int k) { return colorPicture(kSize, k); });
  writeLossless(depth, kSize, 6, [](int k) { return depthPicture(kSize, k); });
  VideoReader reader({color, depth, PackedDepth::None});
  EXPECT_EQ(reader.colorSize(), kSize);
  EXPECT_EQ(reader.depthBits(), 8);
  Frame f;
  int index = -1;
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(reader.read(f, index));
    EXPECT_EQ(index, k);
    expectPatternFrame(f, k);
  }
  EXPECT_FALSE(reader.read(f, index));
}

// Color and depth of frame k packed into one picture.
cv::Mat packedPicture(PackedDepth layout, int k) {
  cv::Mat picture;
  if (layout == PackedDepth::SideBySide)
    cv::hconcat(colorPicture(kSize, k), depthPicture(kSize, k), picture);
  else
    cv::vconcat(colorPicture(kSize, k), depthPicture(kSize, k), picture);
  return picture;
}

void expectPackedSplit(PackedDepth layout, cv::Size whole) {
  TestDir dir;
  const std::string path = dir.file("packed.mkv");
  writeLossless(path, whole, 3, [&](int k) { return packedPicture(layout, k); });
  VideoReader reader({path, "", layout});
  EXPECT_EQ(reader.colorSize(), kSize);
  Frame f;
  int index = -1;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(reader.read(f, index));
    EXPECT_EQ(index, k);
    expectPatternFrame(f, k);
  }
  EXPECT_FALSE(reader.read(f, index));
}

TEST(VideoReader, SplitsSideBySidePackedRgbd) {
  expectPackedSplit(PackedDepth::SideBySide, cv::Size(2 * kSize.width, kSize.height));
}

TEST(VideoReader, SplitsTopBottomPackedRgbd) {
  expectPackedSplit(PackedDepth::TopBottom, cv::Size(kSize.width, 2 * kSize.height));
}

// ------------------------------------------------------------------------------- seeking

struct SeekCase {
  const char* name;
  const char* extension;
  const char* codecArgs;
};

void PrintTo(const SeekCase& c, std::ostream* os) { *os << c.name; }

class VideoSeek : public ::testing::TestWithParam<SeekCase> {
 protected:
  static constexpr int kFrames = 50;  // testsrc2, 2 s at 25 fps
  const cv::Size size{160, 96};

  std::string makeFixture(const TestDir& dir) const {
    const SeekCase c = GetParam();
    const std::string path = dir.file(std::string("src") + c.extension);
    ffmpegMake(testSource() + " " + c.codecArgs, path);
    return path;
  }
};

// The largest difference of two CV_32FC3 pictures, in 8-bit codes.
double codeDifference(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF) * 255.0; }

TEST_P(VideoSeek, LandsOnTheExactFrameInAnyOrder) {
  TestDir dir;
  const std::string path = makeFixture(dir);
  VideoReader reader({path, "", PackedDepth::TopBottom});
  ASSERT_EQ(reader.frameCount(), kFrames);
  const std::vector<Frame> sequential = readAll(reader);
  ASSERT_EQ(int(sequential.size()), kFrames);

  // The sequential frames are ffmpeg's own, in presentation order: each is ffmpeg's picture of
  // its number (converted to RGB as the reader does, so equal up to rounding) and farther
  // from its neighbours'.
  const std::vector<cv::Mat> theirs =
      test::ffmpegDecode(path, "rgb24", size, "-sws_flags bilinear+accurate_rnd");
  ASSERT_EQ(int(theirs.size()), kFrames);
  auto gap = [&](int ours, int their) {  // mean difference in 8-bit codes
    cv::Mat top;
    theirs[size_t(their)](cv::Rect(0, 0, size.width, size.height / 2)).convertTo(top, CV_32FC3, 1.0 / 255.0);
    return cv::norm(sequential[size_t(ours)].color, top, cv::NORM_L1) * 255.0 / double(top.total() * 3);
  };
  for (int k = 0; k < kFrames; ++k) {
    const double own = gap(k, k);
    EXPECT_LT(own, 0.25) << "frame " << k;
    if (k > 0) {
      EXPECT_LT(own, gap(k, k - 1)) << "frame " << k << " looks like frame " << k - 1;
    }
    if (k + 1 < kFrames) {
      EXPECT_LT(own, gap(k, k + 1)) << "frame " << k << " looks like frame " << k + 1;
    }
  }

  // Backward, forward within a GOP (12 frames), across GOPs, the last frame, frame 0, the
  // frame just read again, a B-frame's neighbours.
  Frame f;
  int index = -1;
  for (int target : {37, 5, 6, 8, 30, 13, 49, 0, 0, 24, 11, 12, 48, 1, 23, 22, 47}) {
    reader.seek(target);
    ASSERT_TRUE(reader.read(f, index)) << "seek " << target;
    EXPECT_EQ(index, target);
    EXPECT_EQ(codeDifference(f.color, sequential[size_t(target)].color), 0.0) << "seek " << target;
    EXPECT_EQ(cv::norm(f.depth, sequential[size_t(target)].depth, cv::NORM_INF), 0.0) << "seek " << target;
    if (target + 1 < kFrames) {  // and decoding goes on from there
      ASSERT_TRUE(reader.read(f, index));
      EXPECT_EQ(index, target + 1);
      EXPECT_EQ(codeDifference(f.color, sequential[size_t(target + 1)].color), 0.0)
          << "the frame after " << target;
    }
  }
}

TEST_P(VideoSeek, PastTheEndReadsNothingAndBackReadsAgain) {
  TestDir dir;
  const std::string path = makeFixture(dir);
  VideoReader reader({path, "", PackedDepth::TopBottom});
  Frame last, f;
  int index = -1;
  reader.seek(kFrames - 1);
  ASSERT_TRUE(reader.read(last, index));
  EXPECT_EQ(index, kFrames - 1);
  EXPECT_FALSE(reader.read(f, index));
  for (int past : {kFrames, kFrames + 1, 100000}) {
    reader.seek(past);
    EXPECT_FALSE(reader.read(f, index)) << "seek " << past;
  }
  reader.seek(kFrames - 1);
  ASSERT_TRUE(reader.read(f, index));
  EXPECT_EQ(index, kFrames - 1);
  EXPECT_EQ(codeDifference(f.color, last.color), 0.0);
  EXPECT_EQ(ioErrorMessage([&] { reader.seek(-1); }), path + ": cannot seek to frame -1");
}

// H.264 and H.265 with 3 B-frames and a 12-frame GOP (reordered: decode order is not
// presentation order); MPEG-4 part 2 in AVI (no presentation times stored: frames by
// decode time), with and without B-frames; ffv1 (lossless, a key frame every 12 frames).
INSTANTIATE_TEST_SUITE_P(
    Video, VideoSeek,
    ::testing::Values(
        SeekCase{"H264BFramesMp4", ".mp4", "-c:v libx264 -bf 3 -g 12 -pix_fmt yuv420p"},
        SeekCase{"H264BFramesMkv", ".mkv", "-c:v libx264 -bf 3 -g 12 -pix_fmt yuv420p"},
        SeekCase{"H265BFramesMkv", ".mkv",
                 "-c:v libx265 -bf 3 -g 12 -pix_fmt yuv420p -x265-params log-level=error"},
        SeekCase{"Mpeg4Avi", ".avi", "-c:v mpeg4 -g 12"},
        SeekCase{"Mpeg4BFramesAvi", ".avi", "-c:v mpeg4 -bf 2 -g 12"},
        SeekCase{"Ffv1Mkv", ".mkv", "-c:v ffv1"}),
    [](const auto& info) { return std::string(info.param.name); });

// ------------------------------------------------------------------ stream description

TEST(VideoReader, FrameCountIsExactAndFpsIsTheStreamsRate) {
  TestDir dir;
  const std::string mp4 = dir.file("a.mp4"), mkv = dir.file("b.mkv");
  ffmpegMake(testSource("64x32", 30) + " -r 30000/1001 -frames:v 37 -c:v libx264 -bf 3 -g 10", mp4);
  writeLossless(mkv, kSize, 9, [](int k) { return colorPicture(kSize, k); });
  VideoReader a({mp4, "", PackedDepth::SideBySide});
  EXPECT_EQ(a.frameCount(), 37);
  EXPECT_EQ(a.info().frameRate.num, 30000);
  EXPECT_EQ(a.info().frameRate.den, 1001);
  EXPECT_DOUBLE_EQ(a.fps(), 30000.0 / 1001.0);
  EXPECT_EQ(int(readAll(a).size()), 37);
  VideoReader b({mkv, "", PackedDepth::SideBySide});
  EXPECT_EQ(b.frameCount(), 9);
  EXPECT_DOUBLE_EQ(b.fps(), 25.0);
  const std::vector<std::string> counted =
      test::probeValues(mkv, "-count_frames -select_streams v -show_entries stream=nb_read_frames",
                        "nb_read_frames");
  EXPECT_EQ(counted, std::vector<std::string>{"9"});
}

TEST(VideoReader, InfoReportsCodecPixelFormatBitsAndColourTags) {
  TestDir dir;
  const std::string path = dir.file("tagged.mp4");
  ffmpegMake(testSource("64x32", 25, 0.4) +
                 " -c:v libx264 -pix_fmt yuv420p -color_primaries bt709 -color_trc bt709"
                 " -colorspace bt709 -color_range tv",
             path);
  VideoReader reader({path, "", PackedDepth::SideBySide});
  const VideoStreamInfo& info = reader.info();
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.pixelFormat, "yuv420p");
  EXPECT_EQ(info.bits, 8);
  EXPECT_EQ(reader.depthBits(), 8);  // packed: the color stream's
  EXPECT_EQ(info.color, (VideoColorTags{1, 1, 1, 1}));
  EXPECT_EQ(colorTagsText(info.color), "bt709/bt709/bt709/tv");
  EXPECT_EQ(reader.frameCount(), 10);
  EXPECT_EQ(reader.colorSize(), cv::Size(32, 32));
  EXPECT_GT(info.timeBase.den, 0);

  // An untagged stream says so.
  const std::string plain = dir.file("plain.mkv");
  ffmpegMake(testSource("64x32", 25, 0.2) + " -c:v libx264 -pix_fmt yuv420p", plain);
  VideoReader untagged({plain, "", PackedDepth::SideBySide});
  EXPECT_EQ(untagged.info().color, VideoColorTags{});
  EXPECT_EQ(colorTagsText(VideoColorTags{}), "unknown/unknown/unknown/unknown");
  EXPECT_EQ(colorTagsText({9, 16, 9, 2}), "bt2020/smpte2084/bt2020nc/pc");
}

// The share of values not on the 8-bit grid (k / 255).
double offGridShare(const cv::Mat& color) {
  const cv::Mat flat = color.reshape(1);
  int off = 0;
  for (int y = 0; y < flat.rows; ++y)
    for (int x = 0; x < flat.cols; ++x) {
      const float v = flat.at<float>(y, x) * 255.0f;
      off += std::abs(v - std::round(v)) > 0.01f;
    }
  return double(off) / double(flat.total());
}

class VideoTenBit : public ::testing::TestWithParam<const char*> {};

TEST_P(VideoTenBit, SourceKeepsMoreThanEightBits) {
  TestDir dir;
  const std::string deep = dir.file("deep.mkv"), shallow = dir.file("shallow.mkv");
  const std::string codec = GetParam();
  const std::string x265 = codec == "libx265" ? " -x265-params log-level=error" : "";
  ffmpegMake(testSource("64x32", 25, 0.2) + " -pix_fmt yuv420p10le -c:v " + codec + x265, deep);
  ffmpegMake(testSource("64x32", 25, 0.2) + " -pix_fmt yuv420p -c:v " + codec + x265, shallow);
  VideoReader reader({deep, "", PackedDepth::SideBySide});
  EXPECT_EQ(reader.info().bits, 10);
  EXPECT_EQ(reader.info().pixelFormat, "yuv420p10le");
  EXPECT_EQ(reader.depthBits(), 10);
  Frame f;
  int index = -1;
  ASSERT_TRUE(reader.read(f, index));
  EXPECT_GT(offGridShare(f.color), 0.5) << "10-bit samples decoded to 8 bits";
  EXPECT_EQ(f.depthCodeMax, 1023.0);
  // The same source in 8 bits lands on the grid: the measure tells the two apart.
  VideoReader eight({shallow, "", PackedDepth::SideBySide});
  EXPECT_EQ(eight.info().bits, 8);
  ASSERT_TRUE(eight.read(f, index));
  EXPECT_EQ(offGridShare(f.color), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Video, VideoTenBit, ::testing::Values("ffv1", "libx265"),
                         [](const auto& info) { return std::string(info.param); });

struct GreyDepthCase {
  const char* pixFmt;
  int bits;
};

class VideoGreyDepth : public ::testing::TestWithParam<GreyDepthCase> {};

// Grey depth codes of 10, 12 or 16 bits (the extremes, and values whose bytes differ) read
// exactly as coded.
TEST_P(VideoGreyDepth, CodesReadExactly) {
  const GreyDepthCase c = GetParam();
  const int top = (1 << c.bits) - 1;
  TestDir dir;
  const std::string color = dir.file("c.mkv"), depth = dir.file("d.mkv"), raw = dir.file("d.raw");
  auto codes = [&](int k) {
    cv::Mat m(kSize, CV_16U);
    for (int i = 0; i < int(m.total()); ++i) m.at<uint16_t>(i) = uint16_t((977 * i + 4099 * k) % (top + 1));
    m.at<uint16_t>(0) = 0;
    m.at<uint16_t>(1) = 1;
    m.at<uint16_t>(2) = uint16_t(std::min(257, top));
    m.at<uint16_t>(3) = uint16_t(top);
    m.at<uint16_t>(4) = uint16_t(top - 1);
    return m;
  };
  test::writeRawFrames(raw, {codes(0), codes(1), codes(2)});  // little-endian, as gray*le wants
  encodeRaw(raw, c.pixFmt, kSize, std::string("-c:v ffv1 -pix_fmt ") + c.pixFmt, depth);
  writeLossless(color, kSize, 3, [](int k) { return colorPicture(kSize, k); });
  VideoReader reader({color, depth, PackedDepth::None});
  EXPECT_EQ(reader.depthBits(), c.bits);
  Frame f;
  int index = -1;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(reader.read(f, index));
    EXPECT_EQ(f.depthCodeMax, double(top));
    cv::Mat want;
    codes(k).convertTo(want, CV_32F);
    EXPECT_EQ(cv::norm(f.depth, want, cv::NORM_INF), 0.0) << "frame " << k;
    EXPECT_EQ(f.depth.at<float>(0, 3), float(top));
  }
}

INSTANTIATE_TEST_SUITE_P(Video, VideoGreyDepth,
                         ::testing::Values(GreyDepthCase{"gray16le", 16}, GreyDepthCase{"gray12le", 12},
                                           GreyDepthCase{"gray10le", 10}),
                         [](const auto& info) { return std::string(info.param.pixFmt); });

TEST(VideoReader, VariableFrameRateTimesAreThePacketTimes) {
  TestDir dir;
  const std::string path = dir.file("vfr.mkv");
  // Every 4th frame from the second dropped: gaps of 2 frame durations.
  ffmpegMake(testSource("64x32") + " -vf \"select='not(eq(mod(n\\,4)\\,1))'\" -fps_mode vfr"
                                   " -c:v libx264 -bf 3 -g 12",
             path);
  std::vector<long long> pts = test::asIntegers(
      test::probeValues(path, "-select_streams v -show_entries packet=pts", "pts"));
  std::sort(pts.begin(), pts.end());  // presentation order
  const std::vector<long long> durations = test::asIntegers(
      test::probeValues(path, "-select_streams v -show_entries packet=duration", "duration"));
  ASSERT_EQ(pts.size(), 37u);
  VideoReader reader({path, "", PackedDepth::SideBySide});
  ASSERT_EQ(reader.frameCount(), 37);
  EXPECT_EQ(reader.info().timeBase.num, 1);
  EXPECT_EQ(reader.info().timeBase.den, 1000);
  std::set<int64_t> distinct;
  for (int k = 0; k < 37; ++k) {
    const VideoFrameTime t = reader.frameTime(k);
    EXPECT_EQ(t.pts, pts[size_t(k)]) << "frame " << k;
    const int64_t next = k + 1 < 37 ? pts[size_t(k + 1)] : pts.back() + durations.back();
    EXPECT_EQ(t.duration, next - pts[size_t(k)]) << "frame " << k;
    distinct.insert(t.duration);
  }
  EXPECT_EQ(distinct, (std::set<int64_t>{40, 80}));
  EXPECT_EQ(int(readAll(reader).size()), 37);
}

// -------------------------------------------------------------------------------- errors

TEST(VideoReader, MissingFileErrorNamesTheFile) {
  TestDir dir;
  const std::string path = dir.file("nothing.mp4");
  EXPECT_EQ(ioErrorMessage([&] { VideoReader({path, "", PackedDepth::SideBySide}); }),
            path + ": file not found");
}

TEST(VideoReader, NotAVideoErrorNamesTheFile) {
  TestDir dir;
  const std::string path = dir.file("text.mp4");
  test::writeBytes(path, "this is not a video, just some text\n");
  const std::string msg = ioErrorMessage([&] { VideoReader({path, "", PackedDepth::SideBySide}); });
  EXPECT_EQ(msg.rfind(path + ": cannot open as video", 0), 0u) << msg;
}

TEST(VideoReader, DepthOfAnotherSizeErrorNamesBothFiles) {
  TestDir dir;
  const std::string color = dir.file("c.mkv"), depth = dir.file("d.mkv");
  writeLossless(color, kSize, 1, [](int k) { return colorPicture(kSize, k); });
  writeLossless(depth, cv::Size(20, 16), 1, [](int k) { return depthPicture(cv::Size(20, 16), k); });
  EXPECT_EQ(ioErrorMessage([&] { VideoReader({color, depth, PackedDepth::None}); }),
            depth + ": depth video is 20x16, the color video " + color + " is 24x16");
}

TEST(VideoReader, OddPackedPicturesAreRefused) {
  TestDir dir;
  const std::string path = dir.file("odd.mkv");
  writeLossless(path, cv::Size(7, 5), 1, [](int k) { return colorPicture(cv::Size(7, 5), k); });
  EXPECT_EQ(ioErrorMessage([&] { VideoReader({path, "", PackedDepth::SideBySide}); }),
            path + ": side-by-side RGBD picture of odd width 7x5");
  EXPECT_EQ(ioErrorMessage([&] { VideoReader({path, "", PackedDepth::TopBottom}); }),
            path + ": top-bottom RGBD picture of odd height 7x5");
}

TEST(VideoReader, NoDepthSourceIsRefused) {
  TestDir dir;
  const std::string color = dir.file("c.mkv");
  writeLossless(color, kSize, 1, [](int k) { return colorPicture(kSize, k); });
  EXPECT_EQ(ioErrorMessage([&] { VideoReader({color, "", PackedDepth::None}); }),
            color + ": no depth: give a depth video or a packed RGBD layout");
}

// Known at open (the counts are exact): a shorter depth video is named with the frame where
// it ends, a longer one with its count.
TEST(VideoReader, DepthVideoOfAnotherLengthIsRefusedNamingIt) {
  TestDir dir;
  const std::string color = dir.file("c.mkv"), shorter = dir.file("d2.mkv"), longer = dir.file("d4.mkv");
  writeLossless(color, kSize, 3, [](int k) { return colorPicture(kSize, k); });
  writeLossless(shorter, kSize, 2, [](int k) { return depthPicture(kSize, k); });
  writeLossless(longer, kSize, 4, [](int k) { return depthPicture(kSize, k); });
  EXPECT_EQ(ioErrorMessage([&] { VideoReader({color, shorter, PackedDepth::None}); }),
            "frame 2: " + shorter + ": the depth video ends here, the color video " + color +
                " has 3 frames");
  EXPECT_EQ(ioErrorMessage([&] { VideoReader({color, longer, PackedDepth::None}); }),
            longer + ": the depth video has 4 frames, the color video " + color + " 3");
}

// A cut copy: the first half of a lossless video's bytes.
TEST(VideoReader, TruncatedFileErrorNamesTheFileAndFrame) {
  TestDir dir;
  const std::string path = dir.file("cut.mkv");
  ffmpegMake(testSource("64x32") + " -c:v ffv1", path);
  test::truncateFile(path, fs::file_size(path) / 2);
  const std::string msg = ioErrorMessage([&] { VideoReader({path, "", PackedDepth::SideBySide}); });
  EXPECT_EQ(msg.rfind("frame ", 0), 0u) << msg;
  EXPECT_TRUE(contains(msg, ": " + path + ": the file ends here")) << msg;
  EXPECT_TRUE(contains(msg, "truncated?")) << msg;
}

// The byte position and size of the video packet that holds the middle of the file.
std::pair<long long, long long> middlePacket(const std::string& path) {
  const std::string args = "-select_streams v -show_entries packet=pos,size";
  const std::vector<long long> pos = test::asIntegers(test::probeValues(path, args, "pos"));
  const std::vector<long long> size = test::asIntegers(test::probeValues(path, args, "size"));
  const long long middle = (long long)fs::file_size(path) / 2;
  for (size_t k = 0; k < pos.size(); ++k)
    if (pos[k] + size[k] > middle) return {pos[k], size[k]};
  throw std::runtime_error("no packet holds the middle of " + path);
}

void overwrite(const std::string& path, long long at, size_t count) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(std::streamoff(at));
  f << std::string(count, 'x');
}

// Bytes overwritten inside a frame's data decode without an error: Matroska's demuxer does
// not check its CRC-32 elements and ffv1 (version 1, ffmpeg's default) has no checksum, so
// FFmpeg cannot tell damage from pictures. The damaged frames differ from the intact ones.
// (Should FFmpeg or the reader learn to detect it, this test fails: expect the error then.)
TEST(VideoReader, BytesOverwrittenInAFramesDataDecodeWithoutAnError) {
  TestDir dir;
  const std::string intact = dir.file("intact.mkv"), damaged = dir.file("damaged.mkv");
  ffmpegMake(testSource("64x32") + " -c:v ffv1", intact);
  fs::copy_file(intact, damaged);
  const auto [pos, size] = middlePacket(damaged);
  overwrite(damaged, pos + size / 2, 16);
  VideoReader good({intact, "", PackedDepth::SideBySide}), bad({damaged, "", PackedDepth::SideBySide});
  EXPECT_EQ(bad.frameCount(), 50);
  const std::vector<Frame> a = readAll(good), b = readAll(bad);
  ASSERT_EQ(a.size(), 50u);
  ASSERT_EQ(b.size(), 50u);
  int differing = 0;
  for (size_t k = 0; k < a.size(); ++k) differing += codeDifference(a[k].color, b[k].color) > 0;
  EXPECT_GT(differing, 0) << "the overwritten bytes changed no picture";
}

// Bytes overwritten across packets: the Matroska demuxer logs the broken element and skips to
// the next cluster it can parse. The reader's packet scan hears that error and refuses the
// file, naming it and the frame where the damage starts, instead of numbering the later frames
// one cluster early.
TEST(VideoReader, BytesOverwrittenAcrossPacketsAreAnErrorNamingFileAndFrame) {
  TestDir dir;
  const std::string path = dir.file("damaged.mkv");
  ffmpegMake(testSource("64x32") + " -c:v ffv1", path);
  overwrite(path, (long long)fs::file_size(path) / 2, 2000);
  const std::string msg = ioErrorMessage([&] { VideoReader({path, "", PackedDepth::SideBySide}); });
  EXPECT_EQ(msg.rfind("frame ", 0), 0u) << msg;
  EXPECT_TRUE(contains(msg, ": " + path + ": the file is damaged here")) << msg;
}

}  // namespace
}  // namespace s3d

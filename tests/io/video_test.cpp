#include "io/video.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <opencv2/videoio.hpp>

#include "test_files.h"

namespace s3d {
namespace {

namespace fs = std::filesystem;
using test::TestDir;

// Frame-dependent 8-bit patterns, so a swapped, repeated or skipped frame shows.
int redAt(int x, int y, int k) { return (7 * x + 11 * k) % 256; }
int greenAt(int x, int y, int k) { return (13 * y + 5 * k + 40) % 256; }
int blueAt(int x, int y, int k) { return (x + y + 17 * k + 90) % 256; }
int depthAt(int x, int y, int k) { return (3 * x + 5 * y + 29 * k) % 256; }

// The color pattern of frame k as OpenCV wants it: BGR.
cv::Mat colorBgr(cv::Size size, int k) {
  cv::Mat m(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(blueAt(x, y, k), greenAt(x, y, k), redAt(x, y, k));
  return m;
}

cv::Mat depthGrey(cv::Size size, int k) {
  cv::Mat m(size, CV_8UC1);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) m.at<uchar>(y, x) = uchar(depthAt(x, y, k));
  return m;
}

// Writes a test video straight through OpenCV (not through the code under test).
void writeVideo(const std::string& path, const std::string& codec, double fps, cv::Size size,
                bool isColor, int frames, const std::function<cv::Mat(int)>& picture) {
  cv::VideoWriter w(path, cv::CAP_FFMPEG,
                    cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]), fps, size,
                    isColor);
  ASSERT_TRUE(w.isOpened()) << path << " " << codec;
  for (int k = 0; k < frames; ++k) w.write(picture(k));
}

// A raw Y4M grey video (FFmpeg reads it; OpenCV cannot write it): 8 or 16 bits, any size.
void writeGreyY4m(const std::string& path, cv::Size size, int bits, int frames) {
  std::ofstream out(path, std::ios::binary);
  out << "YUV4MPEG2 W" << size.width << " H" << size.height << " F10:1 Ip A1:1 C"
      << (bits == 16 ? "mono16" : "mono") << "\n";
  for (int k = 0; k < frames; ++k) {
    out << "FRAME\n";
    for (int i = 0; i < size.area(); ++i) {
      const int v = bits == 16 ? (300 * i + 1000 * k) % 65536 : (i + k) % 256;
      out.put(char(v & 255));
      if (bits == 16) out.put(char(v >> 8));
    }
  }
}

float colorAt(const Frame& f, int x, int y, int c) { return f.color.at<cv::Vec3f>(y, x)[c]; }

// Every color and depth value of frame k, in RGB order.
void expectFrame(const Frame& f, int k) {
  ASSERT_EQ(f.color.type(), CV_32FC3);
  ASSERT_EQ(f.depth.type(), CV_32F);
  ASSERT_EQ(f.color.size(), f.depth.size());
  EXPECT_EQ(f.colorChannels, std::vector<std::string>({"R", "G", "B"}));
  EXPECT_EQ(f.transfer, Transfer::SRGB);
  EXPECT_EQ(f.depthCodeMax, 255.0);
  int wrong = 0;
  for (int y = 0; y < f.color.rows; ++y)
    for (int x = 0; x < f.color.cols; ++x) {
      wrong += std::abs(colorAt(f, x, y, 0) * 255.0f - redAt(x, y, k)) > 1e-3f;
      wrong += std::abs(colorAt(f, x, y, 1) * 255.0f - greenAt(x, y, k)) > 1e-3f;
      wrong += std::abs(colorAt(f, x, y, 2) * 255.0f - blueAt(x, y, k)) > 1e-3f;
      wrong += f.depth.at<float>(y, x) != float(depthAt(x, y, k));
    }
  EXPECT_EQ(wrong, 0) << "frame " << k;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no IoError";
  return "";
}

const cv::Size kSize(24, 16);

TEST(VideoReader, ReadsColorAndSeparateDepthFrameByFrameInOrder) {
  TestDir dir;
  const std::string color = dir.file("color.mkv"), depth = dir.file("depth.mkv");
  writeVideo(color, "FFV1", 25, kSize, true, 6, [](int k) { return colorBgr(kSize, k); });
  writeVideo(depth, "FFV1", 25, kSize, false, 6, [](int k) { return depthGrey(kSize, k); });
  VideoReader reader({color, depth, PackedDepth::None});
  EXPECT_EQ(reader.colorSize(), kSize);
  Frame f;
  int index = -1;
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(reader.read(f, index));
    EXPECT_EQ(index, k);
    expectFrame(f, k);
  }
  EXPECT_FALSE(reader.read(f, index));
}

// Color and depth (grey in all three channels) of frame k packed into one picture.
cv::Mat packedPicture(PackedDepth layout, int k) {
  cv::Mat picture, depth3;
  cv::merge(std::vector<cv::Mat>(3, depthGrey(kSize, k)), depth3);
  if (layout == PackedDepth::SideBySide) cv::hconcat(colorBgr(kSize, k), depth3, picture);
  else cv::vconcat(colorBgr(kSize, k), depth3, picture);
  return picture;
}

void expectPackedSplit(PackedDepth layout, cv::Size whole) {
  TestDir dir;
  const std::string path = dir.file("packed.mkv");
  writeVideo(path, "FFV1", 25, whole, true, 3, [&](int k) { return packedPicture(layout, k); });
  VideoReader reader({path, "", layout});
  EXPECT_EQ(reader.colorSize(), kSize);
  Frame f;
  int index = -1;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(reader.read(f, index));
    expectFrame(f, k);
  }
}

TEST(VideoReader, SplitsSideBySidePackedRgbd) {
  expectPackedSplit(PackedDepth::SideBySide, cv::Size(2 * kSize.width, kSize.height));
}

TEST(VideoReader, SplitsTopBottomPackedRgbd) {
  expectPackedSplit(PackedDepth::TopBottom, cv::Size(kSize.width, 2 * kSize.height));
}

TEST(VideoReader, TakesDepthFromTheRedChannelOfAColorDepthVideo) {
  TestDir dir;
  const std::string color = dir.file("c.mkv"), depth = dir.file("d.mkv");
  writeVideo(color, "FFV1", 25, kSize, true, 1, [](int k) { return colorBgr(kSize, k); });
  writeVideo(depth, "FFV1", 25, kSize, true, 1, [](int) {
    return cv::Mat(kSize, CV_8UC3, cv::Scalar(10, 20, 200));  // B, G, R
  });
  VideoReader reader({color, depth, PackedDepth::None});
  Frame f;
  int index = -1;
  ASSERT_TRUE(reader.read(f, index));
  EXPECT_EQ(f.depth.at<float>(3, 5), 200.0f);
}

// Reads frame k of a "level" video: its top half is the flat grey 10 + 6k.
int levelFrameNumber(const Frame& f) {
  const cv::Mat top = f.color(cv::Rect(4, 4, f.color.cols - 8, f.color.rows / 2 - 8));
  return int(std::lround((cv::mean(top)[1] * 255.0 - 10.0) / 6.0));
}

struct SeekCase {
  const char* codec;
  const char* extension;
};

void PrintTo(const SeekCase& c, std::ostream* os) { *os << c.codec << " in " << c.extension; }

class VideoSeek : public ::testing::TestWithParam<SeekCase> {};

TEST_P(VideoSeek, SeekThenReadReturnsExactlyThatFrame) {
  const SeekCase c = GetParam();
  TestDir dir;
  const std::string path = dir.file(std::string("levels") + c.extension);
  const int frames = 40;
  const cv::Size size(64, 64);  // top half: frame level; bottom: a moving bar for motion
  // Debian 12's libavcodec59 encodes all four; a build without one fails, not skips.
  cv::VideoWriter probe;
  ASSERT_TRUE(probe.open(dir.file(std::string("probe") + c.extension), cv::CAP_FFMPEG,
                         cv::VideoWriter::fourcc(c.codec[0], c.codec[1], c.codec[2], c.codec[3]), 25,
                         size))
      << c.codec << " is not writable here: OpenCV's FFmpeg has no such encoder";
  probe.release();
  writeVideo(path, c.codec, 25, size, true, frames, [&](int k) {
    cv::Mat m(size, CV_8UC3, cv::Scalar::all(10 + 6 * k));
    m(cv::Rect(0, 32, 64, 32)).setTo(cv::Scalar::all(128));
    m(cv::Rect((3 * k) % 56, 36, 8, 24)).setTo(cv::Scalar::all(250));
    return m;
  });
  VideoReader reader({path, "", PackedDepth::TopBottom});
  Frame f;
  int index = -1;
  for (int target : {25, 3, 39, 12, 13, 0, 31, 30}) {
    reader.seek(target);
    ASSERT_TRUE(reader.read(f, index)) << "seek " << target;
    EXPECT_EQ(index, target);
    EXPECT_EQ(levelFrameNumber(f), target) << c.codec << " seek " << target;
    if (target + 1 < frames) {
      ASSERT_TRUE(reader.read(f, index));
      EXPECT_EQ(levelFrameNumber(f), target + 1) << "the frame after " << target;
    }
  }
  reader.seek(frames);
  EXPECT_FALSE(reader.read(f, index));
  reader.seek(frames - 1);  // back from the end
  ASSERT_TRUE(reader.read(f, index));
  EXPECT_EQ(levelFrameNumber(f), frames - 1);
}

// mp4v: GOP of 12 (P frames); avc1 (x264): B frames and reordering; FFV1: intra only.
INSTANTIATE_TEST_SUITE_P(Video, VideoSeek,
                         ::testing::Values(SeekCase{"mp4v", ".mp4"}, SeekCase{"avc1", ".mp4"},
                                           SeekCase{"FFV1", ".mkv"}, SeekCase{"MJPG", ".avi"}),
                         [](const auto& info) { return std::string(info.param.codec); });

TEST(VideoReader, ReportsFrameCountAndFps) {
  TestDir dir;
  const std::string mkv = dir.file("a.mkv"), mp4 = dir.file("a.mp4");
  writeVideo(mkv, "FFV1", 25, kSize, true, 9, [](int k) { return colorBgr(kSize, k); });
  writeVideo(mp4, "mp4v", 12, kSize, true, 7, [](int k) { return colorBgr(kSize, k); });
  VideoReader a({mkv, "", PackedDepth::SideBySide});
  EXPECT_EQ(a.frameCount(), 9);
  EXPECT_DOUBLE_EQ(a.fps(), 25.0);
  VideoReader b({mp4, "", PackedDepth::SideBySide});
  EXPECT_EQ(b.frameCount(), 7);
  EXPECT_DOUBLE_EQ(b.fps(), 12.0);
}

TEST(VideoReader, RefusesSixteenBitDepthNamingTheFile) {
  TestDir dir;
  const std::string color = dir.file("c.mkv"), depth = dir.file("depth16.y4m");
  writeVideo(color, "FFV1", 10, kSize, true, 2, [](int k) { return colorBgr(kSize, k); });
  writeGreyY4m(depth, kSize, 16, 2);
  const std::string msg = messageOf([&] { VideoReader({color, depth, PackedDepth::None}); });
  EXPECT_NE(msg.find(depth + ": depth is coded with 16 bits"), std::string::npos) << msg;
  EXPECT_NE(msg.find("OpenCV 4.7"), std::string::npos) << msg;
}

TEST(VideoReader, ReadsEightBitGreyY4mDepthExactly) {  // the 8-bit twin of the test above
  TestDir dir;
  const std::string color = dir.file("c.mkv"), depth = dir.file("depth8.y4m");
  writeVideo(color, "FFV1", 10, kSize, true, 2, [](int k) { return colorBgr(kSize, k); });
  writeGreyY4m(depth, kSize, 8, 2);
  VideoReader reader({color, depth, PackedDepth::None});
  Frame f;
  int index = -1;
  ASSERT_TRUE(reader.read(f, index));
  ASSERT_TRUE(reader.read(f, index));
  EXPECT_EQ(f.depth.at<float>(2, 3), float((2 * kSize.width + 3 + 1) % 256));
}

// Fails when Debian's OpenCV learns 16-bit grey writing (4.7+): then enable 16-bit depth.
TEST(VideoCodecs, ThisOpenCvCannotWriteSixteenBitGrey) {
  TestDir dir;
  cv::VideoWriter w;
  const bool opened =
      w.open(dir.file("d16.mkv"), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 10,
             kSize, {cv::VIDEOWRITER_PROP_IS_COLOR, 0, cv::VIDEOWRITER_PROP_DEPTH, CV_16U});
  EXPECT_FALSE(opened) << "OpenCV " CV_VERSION " writes CV_16UC1 video: 16-bit depth is possible";
}

TEST(VideoReader, MissingFileErrorNamesTheFile) {
  TestDir dir;
  const std::string path = dir.file("nothing.mp4");
  EXPECT_EQ(messageOf([&] { VideoReader({path, "", PackedDepth::SideBySide}); }),
            path + ": file not found");
}

TEST(VideoReader, NotAVideoErrorNamesTheFile) {
  TestDir dir;
  const std::string path = dir.file("text.mp4");
  test::writeBytes(path, "this is not a video, just some text\n");
  EXPECT_EQ(messageOf([&] { VideoReader({path, "", PackedDepth::SideBySide}); }),
            path + ": not a video the FFmpeg backend can decode");
}

TEST(VideoReader, DepthOfAnotherSizeErrorNamesBothFiles) {
  TestDir dir;
  const std::string color = dir.file("c.mkv"), depth = dir.file("d.mkv");
  writeVideo(color, "FFV1", 25, kSize, true, 1, [](int k) { return colorBgr(kSize, k); });
  writeVideo(depth, "FFV1", 25, cv::Size(20, 16), false, 1,
             [](int k) { return depthGrey(cv::Size(20, 16), k); });
  EXPECT_EQ(messageOf([&] { VideoReader({color, depth, PackedDepth::None}); }),
            depth + ": depth video is 20x16, the color video " + color + " is 24x16");
}

TEST(VideoReader, OddWidthSideBySidePictureIsRefused) {
  TestDir dir;
  const std::string path = dir.file("odd.y4m");
  writeGreyY4m(path, cv::Size(7, 4), 8, 1);
  const std::string msg = messageOf([&] { VideoReader({path, "", PackedDepth::SideBySide}); });
  EXPECT_EQ(msg, path + ": side-by-side RGBD picture of odd width 7x4");
}

TEST(VideoReader, NoDepthSourceIsRefused) {
  TestDir dir;
  const std::string color = dir.file("c.mkv");
  writeVideo(color, "FFV1", 25, kSize, true, 1, [](int k) { return colorBgr(kSize, k); });
  const std::string msg = messageOf([&] { VideoReader({color, "", PackedDepth::None}); });
  EXPECT_EQ(msg, color + ": no depth: give a depth video or a packed RGBD layout");
}

TEST(VideoReader, DepthVideoEndingFirstNamesFileAndFrame) {
  TestDir dir;
  const std::string color = dir.file("c.mkv"), depth = dir.file("d.mkv");
  writeVideo(color, "FFV1", 25, kSize, true, 3, [](int k) { return colorBgr(kSize, k); });
  writeVideo(depth, "FFV1", 25, kSize, false, 2, [](int k) { return depthGrey(kSize, k); });
  VideoReader reader({color, depth, PackedDepth::None});
  Frame f;
  int index = -1;
  ASSERT_TRUE(reader.read(f, index));
  ASSERT_TRUE(reader.read(f, index));
  EXPECT_EQ(messageOf([&] { reader.read(f, index); }),
            "frame 2: " + depth + ": depth video ended before the color video");
}

// Float RGB frame k of the color pattern, with an alpha channel that must be dropped.
cv::Mat floatRgba(cv::Size size, int k) {
  cv::Mat m(size, CV_32FC4);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      m.at<cv::Vec4f>(y, x) = cv::Vec4f(redAt(x, y, k) / 255.0f, greenAt(x, y, k) / 255.0f,
                                        blueAt(x, y, k) / 255.0f, 0.25f);
  return m;
}

TEST(VideoWriter, NoFileAtTheFinalPathBeforeCloseThenAllFramesInRgbOrder) {
  TestDir dir;
  const std::string path = dir.file("out/stereo.mkv");
  VideoWriter writer(path, kSize, 24, "FFV1");
  writer.write(floatRgba(kSize, 0), 0);
  writer.write(colorBgr(kSize, 1).clone().setTo(0), 1);  // CV_8UC3 path: black
  std::vector<cv::Mat> planes;
  cv::split(colorBgr(kSize, 2), planes);
  std::swap(planes[0], planes[2]);
  cv::Mat rgb8;
  cv::merge(planes, rgb8);
  writer.write(rgb8, 2);
  EXPECT_FALSE(fs::exists(path));
  std::vector<std::string> pending;
  for (const auto& e : fs::directory_iterator(dir.path / "out"))
    pending.push_back(e.path().filename().string());
  ASSERT_EQ(pending.size(), 1u);
  EXPECT_EQ(pending[0].front(), '.');                                // hidden
  EXPECT_EQ(fs::path(pending[0]).extension().string(), ".mkv");     // container by extension
  writer.close();
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path / "out"), fs::directory_iterator()), 1);
  cv::VideoCapture back(path, cv::CAP_FFMPEG);
  cv::Mat bgr;
  ASSERT_TRUE(back.read(bgr));
  EXPECT_EQ(cv::norm(bgr, colorBgr(kSize, 0), cv::NORM_INF), 0.0);
  ASSERT_TRUE(back.read(bgr));
  EXPECT_EQ(cv::countNonZero(bgr.reshape(1)), 0);
  ASSERT_TRUE(back.read(bgr));
  EXPECT_EQ(cv::norm(bgr, colorBgr(kSize, 2), cv::NORM_INF), 0.0);
  EXPECT_FALSE(back.read(bgr));
}

TEST(VideoWriter, ClampsFloatValuesAndMapsNanToZero) {
  TestDir dir;
  const std::string path = dir.file("clamp.mkv");
  cv::Mat image(kSize, CV_32FC3, cv::Scalar(-0.5, 0.5, 7.0));  // R, G, B
  image.at<cv::Vec3f>(0, 0) = cv::Vec3f(std::nanf(""), 1.0f, 0.0f);
  VideoWriter writer(path, kSize, 24, "FFV1");
  writer.write(image, 0);
  writer.close();
  cv::VideoCapture back(path, cv::CAP_FFMPEG);
  cv::Mat bgr;
  ASSERT_TRUE(back.read(bgr));
  EXPECT_EQ(bgr.at<cv::Vec3b>(1, 1), cv::Vec3b(255, 128, 0));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 255, 0));
}

TEST(VideoWriter, RemovesTheTemporaryFileWhenNotClosed) {
  TestDir dir;
  {
    VideoWriter writer(dir.file("abandoned.mp4"), kSize, 24, "mp4v");
    writer.write(floatRgba(kSize, 0), 0);
    EXPECT_EQ(dir.entries().size(), 1u);
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(VideoWriter, RefusesAnOddSize) {
  TestDir dir;
  const std::string path = dir.file("odd.mkv");
  const std::string msg = messageOf([&] { VideoWriter(path, cv::Size(25, 16), 24, "FFV1"); });
  EXPECT_EQ(msg.rfind(path + ": video size 25x16 must be positive and even", 0), 0u) << msg;
  EXPECT_TRUE(dir.entries().empty());
}

TEST(VideoWriter, UnwritableCodecErrorNamesTheFileAndListsWritableOnes) {
  TestDir dir;
  const std::string path = dir.file("x.mkv");
  const std::string msg = messageOf([&] { VideoWriter(path, kSize, 24, "ZZZZ"); });
  EXPECT_EQ(msg.rfind(path + ": FFmpeg cannot write codec \"ZZZZ\" into \".mkv\"", 0), 0u) << msg;
  EXPECT_NE(msg.find("FFV1"), std::string::npos) << msg;
  EXPECT_TRUE(dir.entries().empty());
}

TEST(VideoWriter, ImageOfAnotherSizeErrorNamesFileAndFrame) {
  TestDir dir;
  const std::string path = dir.file("x.mkv");
  VideoWriter writer(path, kSize, 24, "FFV1");
  EXPECT_EQ(messageOf([&] { writer.write(floatRgba(cv::Size(8, 8), 0), 17); }),
            "frame 17: " + path + ": image is 8x8, the video 24x16");
}

TEST(VideoWriter, CloseWithoutFramesFailsAndLeavesNothing) {
  TestDir dir;
  const std::string path = dir.file("empty.mkv");
  VideoWriter writer(path, kSize, 24, "FFV1");
  EXPECT_EQ(messageOf([&] { writer.close(); }), path + ": no frames were written");
  EXPECT_TRUE(dir.entries().empty());
}

TEST(VideoCodecs, ListsWritableCodecsPerContainer) {
  for (const char* container : {".mp4", ".avi", ".mkv", ".mov", ".webm"}) {
    const std::vector<std::string> codecs = writableVideoCodecs(container);
    std::string line;
    for (const std::string& c : codecs) line += " " + c;
    std::cout << "[ codecs   ] " << container << ":" << line << "  (default "
              << defaultVideoCodec(container) << ")" << std::endl;
    if (std::string(container) == ".avi" || std::string(container) == ".mkv") {
      EXPECT_FALSE(codecs.empty()) << container;
    }
  }
}

TEST(VideoCodecs, DefaultsAreLosslessForMkvAndMjpegForAvi) {
  EXPECT_EQ(defaultVideoCodec(".mkv"), "FFV1");
  EXPECT_EQ(defaultVideoCodec("AVI"), "MJPG");
  const std::vector<std::string> mp4 = writableVideoCodecs(".mp4");
  const bool h264 = std::find(mp4.begin(), mp4.end(), "avc1") != mp4.end();
  EXPECT_EQ(defaultVideoCodec(".mp4"), h264 ? "avc1" : "mp4v");
  EXPECT_THROW(defaultVideoCodec(".xyz"), IoError);
}

}  // namespace
}  // namespace s3d

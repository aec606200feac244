// The video writer, checked with ffmpeg's and ffprobe's view of what it wrote: pixels through
// lossless ffv1, the temporary file, errors, 10 and 16 bits, timestamps, colour and stereo
// tags, and the source's audio copied over the whole file or a span of it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "ffmpeg_tool.h"
#include "io/video.h"
#include "test_files.h"

namespace s3d {
namespace {

namespace fs = std::filesystem;
using test::ffmpegMake;
using test::probeValues;
using test::ioErrorMessage;
using test::TestDir;

const cv::Size kSize(24, 16);

VideoWriteSettings settingsFor(const std::string& codec) {
  VideoWriteSettings s;
  s.encode.codec = codec;
  s.frameRate = {25, 1};
  return s;
}

cv::Mat rgbPattern(int k) {
  cv::Mat m(kSize, CV_8UC3);
  for (int y = 0; y < kSize.height; ++y)
    for (int x = 0; x < kSize.width; ++x)
      m.at<cv::Vec3b>(y, x) = {uchar((7 * x + 11 * k) % 256), uchar((13 * y + 5 * k + 40) % 256),
                               uchar((x + y + 17 * k + 90) % 256)};
  return m;
}

// A one-frame video of the pattern.
void writeOneFrame(const std::string& path, const VideoWriteSettings& settings) {
  VideoWriter writer(path, kSize, settings);
  writer.write(rgbPattern(0), 0);
  writer.close();
}

TEST(VideoWriter, NoFileAtTheFinalPathBeforeCloseThenAllFramesInRgbOrder) {
  TestDir dir;
  const std::string path = dir.file("out/stereo.mkv");
  VideoWriter writer(path, kSize, settingsFor("ffv1"));
  EXPECT_EQ(writer.bits(), 8);
  cv::Mat rgb, rgba;  // float RGB with an alpha that must be dropped
  rgbPattern(0).convertTo(rgb, CV_32FC3, 1.0 / 255.0);
  cv::merge(std::vector<cv::Mat>{rgb, cv::Mat(kSize, CV_32F, cv::Scalar(0.25))}, rgba);
  writer.write(rgba, 0);
  writer.write(cv::Mat(kSize, CV_8UC3, cv::Scalar(0, 0, 0)), 1);
  writer.write(rgbPattern(2), 2);
  cv::Mat wide;  // 16-bit into an 8-bit file: rounded to 8 bits
  rgbPattern(3).convertTo(wide, CV_16UC3, 257.0);
  writer.write(wide, 3);
  EXPECT_FALSE(fs::exists(path));
  std::vector<std::string> pending;
  for (const auto& e : fs::directory_iterator(dir.path / "out"))
    pending.push_back(e.path().filename().string());
  ASSERT_EQ(pending.size(), 1u);
  EXPECT_EQ(pending[0].front(), '.');                             // hidden
  EXPECT_EQ(fs::path(pending[0]).extension().string(), ".mkv");  // container by extension
  writer.close();
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path / "out"), fs::directory_iterator()), 1);
  EXPECT_EQ(probeValues(path, "-show_entries stream=codec_name,pix_fmt", "pix_fmt"),
            std::vector<std::string>{"bgr0"});
  const std::vector<cv::Mat> back = test::ffmpegDecode(path, "rgb24", kSize);
  ASSERT_EQ(back.size(), 4u);
  EXPECT_EQ(cv::norm(back[0], rgbPattern(0), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::countNonZero(back[1].reshape(1)), 0);
  EXPECT_EQ(cv::norm(back[2], rgbPattern(2), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(back[3], rgbPattern(3), cv::NORM_INF), 0.0);
}

TEST(VideoWriter, ClampsFloatValuesAndMapsNanToZero) {
  TestDir dir;
  const std::string path = dir.file("clamp.mkv");
  cv::Mat image(kSize, CV_32FC3, cv::Scalar(-0.5, 0.5, 7.0));  // R, G, B
  image.at<cv::Vec3f>(0, 0) = cv::Vec3f(std::nanf(""), 1.0f, -INFINITY);
  image.at<cv::Vec3f>(0, 1) = cv::Vec3f(INFINITY, 0.0f, 1.0f);
  VideoWriter writer(path, kSize, settingsFor("ffv1"));
  writer.write(image, 0);
  writer.close();
  const std::vector<cv::Mat> back = test::ffmpegDecode(path, "rgb24", kSize);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].at<cv::Vec3b>(1, 1), cv::Vec3b(0, 128, 255));
  EXPECT_EQ(back[0].at<cv::Vec3b>(0, 0), cv::Vec3b(0, 255, 0));
  EXPECT_EQ(back[0].at<cv::Vec3b>(0, 1), cv::Vec3b(255, 0, 255));
}

// Float pictures go to a Y'CbCr encoder in one conversion: the codes in the file are the
// matrix's own (a picture under 720 lines is BT.601, limited range), clamped first.
TEST(VideoWriter, FloatPicturesBecomeTheMatrixsCodesInAYuvFile) {
  TestDir dir;
  const std::string path = dir.file("yuv.mkv");
  cv::Mat image(kSize, CV_32FC4, cv::Scalar(1, 0, 0, 0.25));  // red; alpha is dropped
  for (int y = 0; y < kSize.height; ++y)
    for (int x = kSize.width / 2; x < kSize.width; ++x) image.at<cv::Vec4f>(y, x) = {2.f, NAN, 0.5f, 1.f};
  VideoWriteSettings s = settingsFor("ffv1");  // lossless: the file holds the codes written
  s.encode.pixelFormat = "yuv444p";
  VideoWriter writer(path, kSize, s);
  writer.write(image, 0);
  writer.close();
  // Planar Y, Cb, Cr of w x h bytes each, read into a w x h three-byte Mat's memory.
  const std::vector<cv::Mat> back = test::ffmpegDecode(path, "yuv444p", kSize);
  ASSERT_EQ(back.size(), 1u);
  const uint8_t* planes = back[0].data;
  const size_t n = size_t(kSize.area());
  auto codes = [&](int x, int y) {
    const size_t i = size_t(y * kSize.width + x);
    return cv::Vec3i(planes[i], planes[n + i], planes[2 * n + i]);
  };
  EXPECT_EQ(codes(3, 5), cv::Vec3i(81, 90, 240));  // BT.601 red
  // (1, 0, 0.5) after the clamp: Y = 0.299 + 0.114 / 2.
  const double yy = 0.299 + 0.114 * 0.5;
  EXPECT_EQ(codes(20, 5), cv::Vec3i(int(std::lround(16 + 219 * yy)), int(std::lround(128 + 224 * (0.5 - yy) / 1.772)),
                                    int(std::lround(128 + 224 * (1 - yy) / 1.402))));
}

TEST(VideoWriter, RemovesTheTemporaryFileWhenNotClosed) {
  TestDir dir;
  {
    VideoWriter writer(dir.file("abandoned.mp4"), kSize, settingsFor("libx264"));
    writer.write(rgbPattern(0), 0);
    EXPECT_EQ(dir.entries().size(), 1u);
  }
  EXPECT_TRUE(dir.entries().empty());
}

// An error of the constructor names the file, says what is wrong, and leaves nothing.
void expectRefused(const TestDir& dir, const std::string& path, cv::Size size,
                   const VideoWriteSettings& settings, const std::string& problem) {
  const std::string msg = ioErrorMessage([&] { VideoWriter(path, size, settings); });
  EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
  EXPECT_NE(msg.find(problem), std::string::npos) << msg;
  EXPECT_TRUE(dir.entries().empty());
}

TEST(VideoWriter, UnknownCodecErrorNamesTheFile) {
  TestDir dir;
  expectRefused(dir, dir.file("x.mkv"), kSize, settingsFor("zzz"),
                "--codec zzz: no such video encoder");
}

TEST(VideoWriter, CodecTheContainerCannotHoldErrorNamesTheFileAndWhatItCan) {
  TestDir dir;
  expectRefused(dir, dir.file("x.mp4"), kSize, settingsFor("ffv1"),
                "a .mp4 file cannot hold ffv1 (it can: libx264");
}

TEST(VideoWriter, PixelFormatTheEncoderDoesNotTakeErrorNamesTheFile) {
  TestDir dir;
  VideoWriteSettings s = settingsFor("libx264");
  s.encode.pixelFormat = "rgb48le";
  expectRefused(dir, dir.file("x.mp4"), kSize, s, "--pix-fmt rgb48le: libx264 does not take it");
  s.encode.pixelFormat = "no-such-format";
  expectRefused(dir, dir.file("x.mp4"), kSize, s, "--pix-fmt no-such-format");
}

TEST(VideoWriter, CrfForFfv1ErrorNamesTheFile) {
  TestDir dir;
  VideoWriteSettings s = settingsFor("ffv1");
  s.encode.crf = 18;
  expectRefused(dir, dir.file("x.mkv"), kSize, s, "--crf: ffv1 has no constant rate factor");
}

TEST(VideoWriter, OddSizeForYuv420pErrorNamesTheFile) {
  TestDir dir;
  VideoWriteSettings s = settingsFor("libx264");
  s.encode.pixelFormat = "yuv420p";
  expectRefused(dir, dir.file("odd.mp4"), cv::Size(25, 16), s,
                "video size 25x16 does not fit yuv420p's chroma subsampling");
  expectRefused(dir, dir.file("odd.mp4"), cv::Size(24, 15), s,
                "video size 24x15 does not fit yuv420p's chroma subsampling");
  // ffv1's RGB takes any size.
  VideoWriter any(dir.file("odd.mkv"), cv::Size(25, 15), settingsFor("ffv1"));
}

TEST(VideoWriter, ImageOfAnotherSizeErrorNamesFileAndFrame) {
  TestDir dir;
  const std::string path = dir.file("x.mkv");
  VideoWriter writer(path, kSize, settingsFor("ffv1"));
  EXPECT_EQ(ioErrorMessage([&] { writer.write(cv::Mat(8, 8, CV_32FC3, cv::Scalar::all(0)), 17); }),
            "frame 17: " + path + ": image is 8x8, the video 24x16");
}

TEST(VideoWriter, CloseWithoutFramesFailsAndLeavesNothing) {
  TestDir dir;
  const std::string path = dir.file("empty.mkv");
  VideoWriter writer(path, kSize, settingsFor("ffv1"));
  EXPECT_EQ(ioErrorMessage([&] { writer.close(); }), path + ": no frames were written");
  EXPECT_TRUE(dir.entries().empty());
}

// 16-bit RGB values no 8-bit picture has (odd, between multiples of 257), the extremes.
cv::Mat sixteenBitPattern(int k) {
  cv::Mat m(kSize, CV_16UC3);
  for (int i = 0; i < int(m.total()); ++i)
    m.at<cv::Vec3w>(i) = {uint16_t((2731 * i + 97 * k) % 65536), uint16_t((40503 * i + 1) % 65536),
                          uint16_t((65535 - 613 * i) % 65536)};
  m.at<cv::Vec3w>(0) = {0, 1, 257};
  m.at<cv::Vec3w>(1) = {65535, 65534, 256};
  return m;
}

TEST(VideoWriter, SixteenBitPicturesRoundTripExactlyThroughGbrp16) {
  TestDir dir;
  const std::string path = dir.file("deep.mkv");
  VideoWriteSettings s = settingsFor("ffv1");
  s.bits = 16;  // the default pixel format keeps them
  EXPECT_EQ(videoOutputBits(path, s), 16);
  VideoWriter writer(path, kSize, s);
  EXPECT_EQ(writer.bits(), 16);
  writer.write(sixteenBitPattern(0), 0);
  writer.write(sixteenBitPattern(1), 1);
  cv::Mat floats(kSize, CV_32FC3, cv::Scalar(0.1234567, 0.5, 1.0 / 65535.0));
  writer.write(floats, 2);
  writer.close();
  EXPECT_EQ(probeValues(path, "-show_entries stream=pix_fmt", "pix_fmt"),
            std::vector<std::string>{"gbrp16le"});
  const std::vector<cv::Mat> back = test::ffmpegDecode(path, "rgb48le", kSize);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(cv::norm(back[0], sixteenBitPattern(0), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(back[1], sixteenBitPattern(1), cv::NORM_INF), 0.0);
  EXPECT_EQ(back[2].at<cv::Vec3w>(3, 5), cv::Vec3w(uint16_t(std::lround(0.1234567 * 65535)), 32768, 1));
}

// Distinct values of the first channel, as 16-bit codes.
size_t distinctLevels(const cv::Mat& rgb16) {
  std::set<uint16_t> levels;
  for (int i = 0; i < int(rgb16.total()); ++i) levels.insert(rgb16.at<cv::Vec3w>(i)[0]);
  return levels.size();
}

TEST(VideoWriter, TenBitPixelFormatKeepsMoreThanEightBits) {
  TestDir dir;
  const cv::Size size(64, 32);  // a ramp of 2048 levels
  cv::Mat ramp(size, CV_16UC3);
  for (int i = 0; i < int(ramp.total()); ++i) ramp.at<cv::Vec3w>(i) = cv::Vec3w::all(uint16_t(i * 32));
  for (const char* codec : {"ffv1", "libx265"}) {
    const std::string path = dir.file(std::string(codec) + ".mkv");
    VideoWriteSettings s = settingsFor(codec);
    s.encode.pixelFormat = std::string(codec) == "ffv1" ? "gbrp10le" : "yuv444p10le";
    if (std::string(codec) == "libx265") s.encode.crf = 0;
    VideoWriter writer(path, size, s);
    EXPECT_EQ(writer.bits(), 10) << codec;
    writer.write(ramp, 0);
    writer.close();
    const std::vector<cv::Mat> back = test::ffmpegDecode(path, "rgb48le", size);
    ASSERT_EQ(back.size(), 1u) << codec;
    EXPECT_GT(distinctLevels(back[0]), 512u) << codec;  // 8 bits would give at most 256
    cv::Mat diff;
    cv::absdiff(back[0], ramp, diff);
    double worst = 0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
    // Lossless ffv1 within one 10-bit step; x265 (not lossless at crf 0) within a few.
    EXPECT_LE(worst, (std::string(codec) == "ffv1" ? 1 : 4) * 65535.0 / 1023.0) << codec;
  }
}

struct TimedCase {
  const char* codec;
  const char* extension;
};

class VideoWriterTimes : public ::testing::TestWithParam<TimedCase> {};

// Irregular timestamps given to write() are the file's packet times (in presentation order,
// B-frames or not).
TEST_P(VideoWriterTimes, GivenTimestampsAreThePacketTimes) {
  TestDir dir;
  const std::string path = dir.file(std::string("vfr") + GetParam().extension);
  VideoWriteSettings s = settingsFor(GetParam().codec);
  s.timeBase = {1, 1000};
  VideoWriter writer(path, kSize, s);
  std::vector<long long> given;
  int64_t t = 0;
  for (int k = 0; k < 20; ++k) {
    const int64_t duration = k % 3 == 1 ? 80 : k % 5 == 2 ? 20 : 40;
    writer.write(rgbPattern(k), k, VideoFrameTime{t, duration});
    given.push_back(t);
    t += duration;
  }
  writer.close();
  std::vector<long long> pts =
      test::asIntegers(probeValues(path, "-select_streams v -show_entries packet=pts", "pts"));
  std::sort(pts.begin(), pts.end());
  EXPECT_EQ(probeValues(path, "-select_streams v -show_entries stream=time_base", "time_base"),
            std::vector<std::string>{"1/1000"});
  EXPECT_EQ(pts, given);
  VideoReader reader({path, "", PackedDepth::SideBySide});
  ASSERT_EQ(reader.frameCount(), 20);
  for (int k = 0; k < 20; ++k) EXPECT_EQ(reader.frameTime(k).pts, given[size_t(k)]) << k;
}

INSTANTIATE_TEST_SUITE_P(Video, VideoWriterTimes,
                         ::testing::Values(TimedCase{"ffv1", ".mkv"}, TimedCase{"libx264", ".mkv"}),
                         [](const auto& info) { return std::string(info.param.codec); });

TEST(VideoWriter, ColourTagsGivenAreInTheFile) {
  TestDir dir;
  const std::string path = dir.file("hdr.mkv");
  VideoWriteSettings s = settingsFor("libx265");
  s.encode.pixelFormat = "yuv420p10le";
  s.color = {9, 16, 9, 1};  // BT.2020 primaries, PQ, BT.2020 non-constant, limited
  writeOneFrame(path, s);
  const std::string entries = "-show_entries stream=color_primaries,color_transfer,color_space,color_range";
  EXPECT_EQ(probeValues(path, entries, "color_primaries"), std::vector<std::string>{"bt2020"});
  EXPECT_EQ(probeValues(path, entries, "color_transfer"), std::vector<std::string>{"smpte2084"});
  EXPECT_EQ(probeValues(path, entries, "color_space"), std::vector<std::string>{"bt2020nc"});
  EXPECT_EQ(probeValues(path, entries, "color_range"), std::vector<std::string>{"tv"});
  VideoReader reader({path, "", PackedDepth::SideBySide});
  EXPECT_EQ(reader.info().color, s.color);
}

TEST(VideoWriter, StereoModeIsTheMatroskaStreamTag) {
  TestDir dir;
  for (const auto& [mode, tag] : {std::pair{VideoStereoMode::SideBySide, "left_right"},
                                  std::pair{VideoStereoMode::TopBottom, "top_bottom"},
                                  std::pair{VideoStereoMode::Mono, ""}}) {
    const std::string path = dir.file(std::string("s") + tag + ".mkv");
    VideoWriteSettings s = settingsFor("ffv1");
    s.stereo = mode;
    writeOneFrame(path, s);
    const std::vector<std::string> tags =
        probeValues(path, "-show_entries stream_tags=stereo_mode", "TAG:stereo_mode");
    EXPECT_EQ(tags, *tag ? std::vector<std::string>{tag} : std::vector<std::string>{}) << tag;
  }
}

TEST(VideoWriter, SideBySideH264CarriesFramePacking) {
  TestDir dir;
  for (const auto mode : {VideoStereoMode::SideBySide, VideoStereoMode::Mono}) {
    const std::string path = dir.file(mode == VideoStereoMode::Mono ? "mono.mp4" : "sbs.mp4");
    VideoWriteSettings s = settingsFor("libx264");
    s.stereo = mode;
    writeOneFrame(path, s);
    const std::vector<std::string> side =
        probeValues(path, "-select_streams v -show_frames", "side_data_type");
    const bool packing = std::find(side.begin(), side.end(), "Stereo 3D") != side.end();
    EXPECT_EQ(packing, mode == VideoStereoMode::SideBySide) << path;
  }
}

// ----------------------------------------------------------------------------- audio copy

// A 2 s source: testsrc2 at 25 fps and a 440 Hz AAC tone, in Matroska.
std::string writeSourceWithAudio(const TestDir& dir) {
  const std::string path = dir.file("source.mkv");
  ffmpegMake(test::testSource("64x32") + " -f lavfi -i sine=frequency=440:duration=2 -c:v ffv1 -c:a aac",
             path);
  return path;
}

struct AudioPacket {
  long long pts;
  std::string hash;
};

std::vector<AudioPacket> audioPackets(const std::string& path) {
  const std::string args = "-select_streams a -show_packets -show_data_hash md5 -show_entries packet=pts,data_hash";
  const std::vector<long long> pts = test::asIntegers(probeValues(path, args, "pts"));
  const std::vector<std::string> hashes = probeValues(path, args, "data_hash");
  EXPECT_EQ(pts.size(), hashes.size()) << path;
  std::vector<AudioPacket> out;
  for (size_t k = 0; k < std::min(pts.size(), hashes.size()); ++k) out.push_back({pts[k], hashes[k]});
  return out;
}

// Writes frames first..last of `source` (flat grey pictures at the source's times).
void writeSpan(const std::string& source, const std::string& out, int first, int last, bool wholeFile) {
  VideoReader reader({source, source, PackedDepth::None});
  VideoWriteSettings s = settingsFor("ffv1");
  s.timeBase = reader.info().timeBase;
  const VideoFrameTime end = reader.frameTime(last);
  s.copy = {source, reader.info().timeBase, reader.frameTime(first).pts, end.pts + end.duration, wholeFile};
  if (!wholeFile) s.originPts = reader.frameTime(first).pts;  // the span starts at 0
  VideoWriter writer(out, cv::Size(32, 16), s);
  for (int k = first; k <= last; ++k)
    writer.write(cv::Mat(16, 32, CV_8UC3, cv::Scalar::all(4 * k)), k, reader.frameTime(k));
  writer.close();
}

TEST(VideoWriter, CopiesTheWholeAudioTrackPacketForPacket) {
  TestDir dir;
  const std::string source = writeSourceWithAudio(dir), out = dir.file("out.mkv");
  writeSpan(source, out, 0, 49, true);
  const std::vector<AudioPacket> in = audioPackets(source), copied = audioPackets(out);
  ASSERT_GT(in.size(), 80u);  // 2 s of 1024-sample AAC frames at 44.1 kHz
  ASSERT_EQ(copied.size(), in.size());
  for (size_t k = 0; k < in.size(); ++k) {
    EXPECT_EQ(copied[k].hash, in[k].hash) << "packet " << k;
    EXPECT_EQ(copied[k].pts, in[k].pts) << "packet " << k;
  }
  EXPECT_EQ(probeValues(out, "-select_streams a -show_entries stream=codec_name", "codec_name"),
            std::vector<std::string>{"aac"});
}

TEST(VideoWriter, CopiesTheAudioOfASpanShiftedToItsStart) {
  TestDir dir;
  const std::string source = writeSourceWithAudio(dir), out = dir.file("span.mkv");
  writeSpan(source, out, 10, 29, false);
  VideoReader reader({source, source, PackedDepth::None});
  ASSERT_EQ(reader.info().timeBase.den, 1000);  // Matroska: audio and video both in ms
  const int64_t start = reader.frameTime(10).pts;
  const int64_t end = reader.frameTime(29).pts + reader.frameTime(29).duration;
  std::vector<AudioPacket> want;
  for (const AudioPacket& p : audioPackets(source))
    if (p.pts >= start && p.pts < end) want.push_back({p.pts - start, p.hash});
  ASSERT_GT(want.size(), 30u);
  const std::vector<AudioPacket> copied = audioPackets(out);
  ASSERT_EQ(copied.size(), want.size());
  for (size_t k = 0; k < want.size(); ++k) {
    EXPECT_EQ(copied[k].hash, want[k].hash) << "packet " << k;
    EXPECT_EQ(copied[k].pts, want[k].pts) << "packet " << k;
  }
  std::vector<long long> video =
      test::asIntegers(probeValues(out, "-select_streams v -show_entries packet=pts", "pts"));
  ASSERT_EQ(video.size(), 20u);
  EXPECT_EQ(video.front(), 0);
}

// ------------------------------------------------------------------------------- codecs

TEST(VideoCodecs, DefaultsAreLosslessForMkvH264ForMp4AndMjpegForAvi) {
  EXPECT_EQ(defaultVideoCodec(".mkv"), "ffv1");
  EXPECT_EQ(defaultVideoCodec("AVI"), "mjpeg");
  EXPECT_EQ(defaultVideoCodec(".mp4"), "libx264");
  EXPECT_EQ(defaultVideoCodec("mov"), "libx264");
  EXPECT_THROW(defaultVideoCodec(".xyz"), IoError);
}

TEST(VideoCodecs, AliasesNameTheirEncoders) {
  EXPECT_EQ(videoEncoderName("h264"), "libx264");
  EXPECT_EQ(videoEncoderName("avc1"), "libx264");
  EXPECT_EQ(videoEncoderName("HEVC"), "libx265");
  EXPECT_EQ(videoEncoderName("FFV1"), "ffv1");
  EXPECT_EQ(videoEncoderName("MJPG"), "mjpeg");
  EXPECT_EQ(videoEncoderName("mpeg4"), "mpeg4");
  const std::string msg = ioErrorMessage([] { videoEncoderName("zzz"); });
  EXPECT_EQ(msg.rfind("--codec zzz: no such video encoder", 0), 0u) << msg;
  EXPECT_NE(msg.find("libx264"), std::string::npos) << msg;  // lists the known ones
}

TEST(VideoCodecs, ContainersHoldTheirCodecs) {
  const std::vector<std::string> mkv = writableVideoCodecs("mkv"), mp4 = writableVideoCodecs(".mp4");
  for (const char* c : {"ffv1", "libx264", "libx265"})
    EXPECT_NE(std::find(mkv.begin(), mkv.end(), c), mkv.end()) << c;
  EXPECT_NE(std::find(mp4.begin(), mp4.end(), "libx264"), mp4.end());
  EXPECT_EQ(std::find(mp4.begin(), mp4.end(), "ffv1"), mp4.end());  // MP4 has no ffv1 mapping
}

TEST(VideoCodecs, OutputBitsFollowTheSourceAndThePixelFormat) {
  VideoWriteSettings s = settingsFor("ffv1");
  EXPECT_EQ(videoOutputBits("a.mkv", s), 8);
  s.bits = 12;
  EXPECT_EQ(videoOutputBits("a.mkv", s), 12);
  s = settingsFor("libx264");
  s.bits = 16;
  EXPECT_EQ(videoOutputBits("a.mp4", s), 10);  // x264's deepest 4:2:0
  s.encode.pixelFormat = "yuv420p";
  EXPECT_EQ(videoOutputBits("a.mp4", s), 8);
}

}  // namespace
}  // namespace s3d

// End-to-end tests of `s3d convert` on videos made by the ffmpeg command line: what a player
// and a muxer see in the output (ffprobe): size, frame count, rate, colour tags, the stereo
// layout, the audio and subtitle streams copied unchanged (over the span of a frame range),
// variable frame rate kept, 10 bits kept, chunks that join into the whole run, and clear
// errors for a cut-short video.
#include <cstdio>
#include <fstream>
#include <sstream>

#include "cli_test_support.h"

namespace s3d::test {
namespace {

// Runs a shell command; its stdout, or a failed assertion with the command on a non-zero exit.
std::string shell(const std::string& command) {
  std::string out;
  FILE* p = ::popen((command + " 2>/dev/null").c_str(), "r");
  if (!p) ADD_FAILURE() << "cannot run " << command;
  if (!p) return out;
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, p)) > 0;) out.append(buffer, n);
  const int rc = ::pclose(p);
  EXPECT_EQ(rc, 0) << command;
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

// One value of the first video stream, as ffprobe names it (width, pix_fmt, color_space, ...;
// or a whole section=entry such as stream_tags=stereo_mode).
std::string videoEntry(const fs::path& file, const std::string& entry) {
  const std::string spec = entry.find('=') == std::string::npos ? "stream=" + entry : entry;
  const auto v = lines(shell("ffprobe -v error -select_streams v:0 -show_entries " + spec +
                             " -of default=nw=1:nk=1 " + q(file)));
  return v.empty() ? "" : v.front();
}

int decodedFrames(const fs::path& file) {
  return std::stoi(videoEntry(file, "nb_read_frames -count_frames"));
}

// Each packet of the streams `select` (a, s, v) as "pts,MD5:..." or just the hash (lines
// of packet side data, such as AAC's skip samples, left out).
std::vector<std::string> packets(const fs::path& file, const std::string& select, bool withPts) {
  // ffprobe prints a packet with side data as two lines: "pts,<side data...>" and ",MD5:...".
  std::vector<std::string> out;
  std::string sidePts;
  for (const std::string& l : lines(shell("ffprobe -v error -select_streams " + select +
                                          " -show_packets -show_data_hash md5 -show_entries packet=" +
                                          (withPts ? "pts_time," : "") + "data_hash -of csv=p=0 " + q(file)))) {
    const size_t hash = l.find("MD5:");
    if (hash == std::string::npos) {
      sidePts = l.substr(0, l.find(','));
      continue;
    }
    out.push_back((withPts && l[0] == ',' ? sidePts : "") + l.substr(0, hash + 36));
  }
  return out;
}

// Each decoded video frame as "pts,md5" (framemd5 on the stream's time base).
std::vector<std::string> frameHashes(const fs::path& file) {
  std::vector<std::string> out;
  for (const std::string& l : lines(shell("ffmpeg -v error -i " + q(file) + " -map 0:v -f framemd5 -"))) {
    if (l[0] == '#') continue;
    std::vector<std::string> f;
    std::istringstream in(l);
    for (std::string field; std::getline(in, field, ',');) f.push_back(field);
    out.push_back(f.at(2) + "," + f.at(5));
  }
  return out;
}

class VideoStreams : public CliTest {
 protected:
  // 2 s at 25 fps of 160x96: H.264 with B-frames, BT.709 tags and an AAC track, and an 8-bit
  // grey depth video (FFV1).
  void SetUp() override {
    CliTest::SetUp();
    color_ = dir_ / "color.mp4";
    depth_ = dir_ / "depth.mkv";
    shell("ffmpeg -v error -y -f lavfi -i testsrc2=size=160x96:rate=25:duration=2 -f lavfi -i "
          "sine=frequency=440:duration=2 -c:v libx264 -g 12 -bf 3 -pix_fmt yuv420p "
          "-color_primaries bt709 -color_trc bt709 -colorspace bt709 -color_range tv -c:a aac " +
          q(color_));
    shell("ffmpeg -v error -y -f lavfi -i testsrc2=size=160x96:rate=25:duration=2 -vf format=gray "
          "-c:v ffv1 " + q(depth_));
  }
  RunResult convert(const fs::path& color, const fs::path& out, const std::string& flags) {
    return runS3d("convert -q --color " + q(color) + " --depth " + q(depth_) + kDepthFlags + " " +
                  flags + " -o " + q(out));
  }
  static constexpr const char* kDepthFlags =
      " --depth-kind inverse --near 1 --far 100 --fov 60 --interaxial 0.1 --convergence 8";
  fs::path color_, depth_;
};

TEST_F(VideoStreams, HalfSideBySideKeepsSizeRateColourTagsAndTheAudio) {
  const fs::path out = dir_ / "out" / "pair.mp4";
  const RunResult r = convert(color_, out, "--layout sbs-half --codec h264 --crf 20");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(filesBelow(dir_ / "out"), std::vector<std::string>{"pair.mp4"}) << "no temporary left";
  EXPECT_EQ(videoEntry(out, "codec_name"), "h264");
  EXPECT_EQ(videoEntry(out, "width"), "160");
  EXPECT_EQ(videoEntry(out, "height"), "96");
  EXPECT_EQ(videoEntry(out, "r_frame_rate"), "25/1");
  EXPECT_EQ(videoEntry(out, "color_space"), "bt709");
  EXPECT_EQ(videoEntry(out, "color_primaries"), "bt709");
  EXPECT_EQ(videoEntry(out, "color_transfer"), "bt709");
  EXPECT_EQ(videoEntry(out, "color_range"), "tv");
  EXPECT_EQ(decodedFrames(out), 50);
  const auto audioIn = packets(color_, "a", true), audioOut = packets(out, "a", true);
  EXPECT_GT(audioIn.size(), 80u);
  EXPECT_EQ(audioOut, audioIn) << "the audio packets are copied unchanged, with their times";
  // H.264's frame-packing SEI tells a player the layout even in MP4.
  EXPECT_NE(shell("ffprobe -v error -select_streams v -read_intervals %+#1 -show_frames "
                  "-show_entries frame_side_data=side_data_type -of csv " + q(out)).find("Stereo 3D"),
            std::string::npos);
}

TEST_F(VideoStreams, MatroskaCarriesTheStereoMode) {
  ASSERT_EQ(convert(color_, dir_ / "sbs.mkv", "--layout sbs").exitCode, 0);
  ASSERT_EQ(convert(color_, dir_ / "tb.mkv", "--layout tb-half").exitCode, 0);
  ASSERT_EQ(convert(color_, dir_ / "left.mkv", "--eyes left").exitCode, 0);
  EXPECT_EQ(videoEntry(dir_ / "sbs.mkv", "stream_tags=stereo_mode"), "left_right");
  EXPECT_EQ(videoEntry(dir_ / "tb.mkv", "stream_tags=stereo_mode"), "top_bottom");
  EXPECT_EQ(videoEntry(dir_ / "left.mkv", "stream_tags=stereo_mode"), "") << "one eye is mono";
}

TEST_F(VideoStreams, AFrameRangeTakesTheAudioOfItsSpan) {
  const fs::path out = dir_ / "range.mkv";
  ASSERT_EQ(convert(color_, out, "--frames 10-29 --layout sbs").exitCode, 0);
  EXPECT_EQ(decodedFrames(out), 20);
  EXPECT_EQ(lines(shell("ffprobe -v error -select_streams v -show_entries packet=pts_time -of "
                        "csv=p=0 " + q(out))).front(), "0.000000") << "the range starts at 0";
  // The copied packets are the input's whose time lies in [0.4 s, 1.2 s), in order.
  std::vector<std::string> expected;
  for (const std::string& p : packets(color_, "a", true)) {
    const double t = std::stod(p.substr(0, p.find(',')));
    if (t >= 0.4 - 1e-9 && t < 1.2 - 1e-9) expected.push_back(p.substr(p.find(',') + 1));
  }
  EXPECT_GT(expected.size(), 30u);
  EXPECT_EQ(packets(out, "a", false), expected);
}

TEST_F(VideoStreams, NoAudioLeavesTheStreamsOut) {
  const fs::path out = dir_ / "silent.mkv";
  ASSERT_EQ(convert(color_, out, "--no-audio").exitCode, 0);
  EXPECT_EQ(lines(shell("ffprobe -v error -show_entries stream=codec_type -of default=nw=1:nk=1 " +
                        q(out))),
            std::vector<std::string>{"video"});
}

TEST_F(VideoStreams, SubtitlesAreCopied) {
  const fs::path srt = dir_ / "subs.srt", withSubs = dir_ / "subs.mkv", out = dir_ / "out.mkv";
  std::ofstream(srt) << "1\n00:00:00,200 --> 00:00:00,900\nfirst\n\n2\n00:00:01,000 --> "
                        "00:00:01,800\nsecond\n";
  shell("ffmpeg -v error -y -i " + q(color_) + " -i " + q(srt) + " -map 0 -map 1 -c:v copy -c:a copy "
        "-c:s srt " + q(withSubs));
  ASSERT_EQ(convert(withSubs, out, "--layout sbs").exitCode, 0);
  EXPECT_EQ(packets(out, "s", true), packets(withSubs, "s", true));
  EXPECT_EQ(packets(out, "s", true).size(), 2u);
}

TEST_F(VideoStreams, TenBitSourceStaysTenBit) {
  const fs::path c10 = dir_ / "c10.mkv", out = dir_ / "out10.mkv";
  shell("ffmpeg -v error -y -f lavfi -i testsrc2=size=160x96:rate=25:duration=2 -c:v libx265 "
        "-x265-params log-level=none -pix_fmt yuv420p10le " + q(c10));
  ASSERT_EQ(convert(c10, out, "--layout sbs-half --codec h265").exitCode, 0);
  EXPECT_EQ(videoEntry(out, "pix_fmt"), "yuv420p10le");
  EXPECT_EQ(videoEntry(out, "codec_name"), "hevc");
}

TEST_F(VideoStreams, VariableFrameRateStaysVariable) {
  const fs::path vfr = dir_ / "vfr.mkv", out = dir_ / "out.mkv";
  shell("ffmpeg -v error -y -f lavfi -i testsrc2=size=160x96:rate=25:duration=2 -vf "
        "\"select='not(eq(mod(n\\,4)\\,1))'\" -vsync vfr -c:v ffv1 " + q(vfr));
  const auto times = [](const fs::path& f) {
    return lines(shell("ffprobe -v error -select_streams v -show_entries packet=pts_time -of "
                       "csv=p=0 " + q(f)));
  };
  const auto in = times(vfr);
  ASSERT_EQ(in.size(), 37u) << "13 of 50 frames dropped";
  ASSERT_EQ(runS3d("convert -q --color " + q(vfr) + " --depth " + q(vfr) + kDepthFlags +
                   " --layout sbs -o " + q(out)).exitCode, 0);
  EXPECT_EQ(times(out), in);
}

TEST_F(VideoStreams, ChunksJoinIntoTheWholeRun) {
  // As docs/farm.md says: chunks without audio, joined by the concat demuxer, the audio
  // taken from the source.
  const fs::path whole = dir_ / "whole.mkv", joined = dir_ / "joined.mkv", list = dir_ / "list.txt";
  ASSERT_EQ(convert(color_, whole, "--layout sbs --codec ffv1").exitCode, 0);
  std::ofstream lst(list);
  for (int k = 1; k <= 3; ++k) {
    const fs::path chunk = dir_ / ("chunk" + std::to_string(k) + ".mkv");
    const RunResult r = convert(color_, chunk, "--layout sbs --codec ffv1 --no-audio --chunk " +
                                                   std::to_string(k) + "/3");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    lst << "file '" << chunk.string() << "'\n";
  }
  lst.close();
  shell("ffmpeg -v error -y -f concat -safe 0 -i " + q(list) + " -i " + q(color_) +
        " -map 0:v -map 1:a? -map 1:s? -c copy " + q(joined));
  const auto wholeFrames = frameHashes(whole);
  EXPECT_EQ(wholeFrames.size(), 50u);
  EXPECT_EQ(frameHashes(joined), wholeFrames) << "frame for frame, at the same times";
  EXPECT_EQ(packets(joined, "a", true), packets(whole, "a", true));
}

TEST_F(VideoStreams, ATruncatedVideoNamesTheFileAndTheFrame) {
  const fs::path cut = dir_ / "cut.mkv", out = dir_ / "out.mkv";
  shell("ffmpeg -v error -y -f lavfi -i testsrc2=size=160x96:rate=25:duration=2 -c:v ffv1 " +
        q(dir_ / "full.mkv"));
  const auto bytes = fs::file_size(dir_ / "full.mkv");
  fs::copy_file(dir_ / "full.mkv", cut);
  fs::resize_file(cut, bytes / 2);
  const RunResult r = convert(cut, out, "--layout sbs");
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find(cut.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("frame"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(filesBelow(dir_).size(), 4u) << "nothing but the inputs";
}

TEST_F(VideoStreams, EncoderOptionsReachTheFile) {
  ASSERT_EQ(convert(color_, dir_ / "p.mov", "--codec prores --no-audio").exitCode, 0);
  EXPECT_EQ(videoEntry(dir_ / "p.mov", "codec_name"), "prores");
  EXPECT_EQ(videoEntry(dir_ / "p.mov", "pix_fmt"), "yuv422p10le");
  ASSERT_EQ(convert(color_, dir_ / "x.mp4", "--codec libx264 --pix-fmt yuv444p --bitrate 400k").exitCode, 0);
  EXPECT_EQ(videoEntry(dir_ / "x.mp4", "pix_fmt"), "yuv444p");
  const RunResult bad = convert(color_, dir_ / "bad.mp4", "--codec libx264 --pix-fmt rgb48le");
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.err.find("--pix-fmt rgb48le"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("yuv420p10le"), std::string::npos) << "lists what it takes: " << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad.mp4"));
}

}  // namespace
}  // namespace s3d::test

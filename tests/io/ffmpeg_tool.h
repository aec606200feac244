#pragma once
// The io video tests' fixtures and checks through FFmpeg's command-line tools (ffmpeg,
// ffprobe): files made and inspected by a program other than the code under test, so that a
// reader and a writer that agree on the same mistake still fail.

#include <cstdio>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace s3d::test {

// A path or argument in single quotes for /bin/sh.
inline std::string shellQuoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs `command` through the shell; returns what it printed on stdout. Throws (failing the
// test with the command and its output) when it exits with another status than 0.
inline std::string runTool(const std::string& command) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run: " + command);
  std::string out;
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  const int status = ::pclose(pipe);
  if (status != 0) throw std::runtime_error("failed (" + std::to_string(status) + "): " + command + "\n" + out);
  return out;
}

// ffmpeg with `args` (inputs, filters, codec options) writing `out`, quietly.
inline void ffmpegMake(const std::string& args, const std::string& out) {
  runTool("ffmpeg -hide_banner -nostdin -loglevel error -y " + args + " " + shellQuoted(out));
}

// testsrc2 (a moving pattern with a frame counter drawn, so every frame differs) of the
// given size, rate and length as ffmpeg's input arguments.
inline std::string testSource(const std::string& size = "160x96", int rate = 25, double seconds = 2) {
  std::ostringstream os;
  os << "-f lavfi -i testsrc2=size=" << size << ":rate=" << rate << ":duration=" << seconds;
  return os.str();
}

// Packed pictures (CV_8UC3 RGB, CV_16UC1 ...) as raw bytes, frame after frame.
inline void writeRawFrames(const std::string& path, const std::vector<cv::Mat>& frames) {
  std::ofstream out(path, std::ios::binary);
  for (const cv::Mat& f : frames) {
    const cv::Mat c = f.isContinuous() ? f : f.clone();
    out.write(reinterpret_cast<const char*>(c.data), std::streamsize(c.total() * c.elemSize()));
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

// Encodes raw frames (`pixFmt`: rgb24, gray16le, ...) of `size` at 25 fps with `codecArgs`.
inline void encodeRaw(const std::string& raw, const std::string& pixFmt, cv::Size size,
                      const std::string& codecArgs, const std::string& out) {
  ffmpegMake("-f rawvideo -pix_fmt " + pixFmt + " -s " + std::to_string(size.width) + "x" +
                 std::to_string(size.height) + " -r 25 -i " + shellQuoted(raw) + " " + codecArgs,
             out);
}

// Every frame of a video as ffmpeg decodes it into `pixFmt` (rgb24 -> CV_8UC3, rgb48le ->
// CV_16UC3), through a raw file next to it. `extra`: options before the output (-sws_flags).
inline std::vector<cv::Mat> ffmpegDecode(const std::string& video, const std::string& pixFmt,
                                         cv::Size size, const std::string& extra = "") {
  const std::string raw = video + ".decoded.raw";
  ffmpegMake("-i " + shellQuoted(video) + " " + extra + " -f rawvideo -pix_fmt " + pixFmt, raw);
  const int type = pixFmt == "rgb48le" ? CV_16UC3 : CV_8UC3;
  std::ifstream in(raw, std::ios::binary);
  std::vector<cv::Mat> frames;
  for (;;) {
    cv::Mat f(size, type);
    if (!in.read(reinterpret_cast<char*>(f.data), std::streamsize(f.total() * f.elemSize()))) break;
    frames.push_back(f);
  }
  std::remove(raw.c_str());
  return frames;
}

// The values of `key` in ffprobe's key=value output for `args` (e.g. "-select_streams a
// -show_entries packet=pts", key "pts"; stream tags are "TAG:name"), in the order printed.
inline std::vector<std::string> probeValues(const std::string& file, const std::string& args,
                                            const std::string& key) {
  const std::string out =
      runTool("ffprobe -v error " + args + " -of default=noprint_wrappers=1 " + shellQuoted(file));
  std::vector<std::string> values;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind(key + "=", 0) == 0) values.push_back(line.substr(key.size() + 1));
  return values;
}

inline std::vector<long long> asIntegers(const std::vector<std::string>& values) {
  std::vector<long long> out;
  for (const std::string& v : values) out.push_back(std::stoll(v));
  return out;
}

}  // namespace s3d::test

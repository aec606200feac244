#pragma once
// Video files through FFmpeg's libraries (libavformat, libavcodec, libswscale): a color
// video with a separate depth video, or one "packed RGBD" video with color and depth side
// by side or top-bottom (as 2D-to-3D tools export); any container and codec this FFmpeg
// decodes, 8 to 16 bits per sample. And writing a video of stereo pictures with a chosen
// encoder, the source's timestamps and colour tags, the source's audio and subtitle streams
// copied, and the stereo layout tagged where the container has a field for it.
//
// Frame numbers are presentation order: frame N is the N-th picture a player shows, whatever
// the GOP, B-frames or seeks. The reader finds them by scanning the packets once at open
// (demuxing only, no decoding), so the frame count is exact and a seek lands on the frame.
// No FFmpeg header leaks out of this file: tags are FFmpeg's enum values as plain ints.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "io/image_io.h"

namespace s3d {

// Where depth is in a packed RGBD picture: color left | depth right, or color over depth.
enum class PackedDepth { None, SideBySide, TopBottom };

struct VideoSource {
  std::string colorPath;  // a video file
  std::string depthPath;  // a separate depth video (same frame count and size); empty when packed
  PackedDepth packed = PackedDepth::None;
};

// A rational number as FFmpeg keeps time bases and rates.
struct Rational {
  int num = 0;
  int den = 1;
  double value() const { return den != 0 ? double(num) / den : 0.0; }
};

// The colour description a stream carries (FFmpeg's AVColorPrimaries,
// AVColorTransferCharacteristic, AVColorSpace and AVColorRange values; 2 = unspecified for
// the first three, 0 for the range).
struct VideoColorTags {
  int primaries = 2;
  int transfer = 2;
  int matrix = 2;
  int range = 0;  // 1 limited (MPEG, 16-235), 2 full (JPEG)
  bool operator==(const VideoColorTags&) const = default;
};

// "bt709/bt709/bt709/tv" style: primaries/transfer/matrix/range by FFmpeg's names.
std::string colorTagsText(const VideoColorTags& tags);

// What the reader knows of the color video's stream.
struct VideoStreamInfo {
  std::string codec;        // decoder name, e.g. "h264"
  std::string pixelFormat;  // e.g. "yuv420p10le"
  int bits = 8;             // bits per sample of the coded pictures
  Rational timeBase;        // of the timestamps below
  Rational frameRate;       // average (a variable-rate stream has no single one)
  VideoColorTags color;
};

// A frame's place on the stream's timeline, in VideoStreamInfo::timeBase units.
struct VideoFrameTime {
  int64_t pts = 0;
  int64_t duration = 0;  // to the next frame's pts (the last frame: its packet's duration)
};

// Reads a color (+ depth) video. Each frame comes as an io Frame: color CV_32FC3 R, G, B
// normalized to [0,1], Transfer::SRGB (the display values as coded, converted from YUV with
// the stream's matrix and range; an untagged stream is BT.709 from 720 lines up, else BT.601);
// depth CV_32F integer codes 0..2^bits-1 (depthCodeMax 2^bits-1): a grey depth video's samples
// as coded, a planar YUV depth video's luma in full range (limited range expanded: the grey
// value of a grey picture), another (RGB, packed) depth video's red channel after conversion,
// at the depth stream's bit depth; a packed RGBD picture's depth half likewise (red channel). read() writes into the Frame's color and depth
// planes when they have the size and type (a pipeline that recycles frames allocates once),
// else allocates them.
class VideoReader {
 public:
  // Opens the file(s) and scans their packets. Throws IoError naming the file: missing, not
  // a video this FFmpeg can decode, no depth (no depth video and not packed), color and depth
  // videos of different sizes or frame counts, a packed picture of odd width (side by side)
  // or height (top-bottom), a file that cannot be read to its end (truncated, corrupt).
  explicit VideoReader(const VideoSource& src);
  ~VideoReader();
  VideoReader(const VideoReader&) = delete;
  VideoReader& operator=(const VideoReader&) = delete;

  int frameCount() const;  // exact: the color video's presented frames
  double fps() const;      // the average frame rate
  cv::Size colorSize() const;  // of the color part (half the picture when packed)
  const VideoStreamInfo& info() const;
  int depthBits() const;       // of the depth samples (the color stream's when packed)
  VideoFrameTime frameTime(int index) const;  // index in [0, frameCount())

  // Positions the reader so that the next read() returns frame `index`, exactly: seeks to
  // the key frame at or before it and decodes forward, dropping the frames before. Past the
  // end, the next read() returns false. Throws IoError if index < 0.
  void seek(int index);

  // Decodes the next frame into `out` (index = its number). Returns false after the last
  // frame. Throws IoError naming the file and frame when a frame does not decode (a corrupt
  // packet), or when the depth video's frame does not.
  bool read(Frame& out, int& index);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The stereo layout a player needs to know to show a picture as 3D (Matroska StereoMode,
// H.264 frame-packing SEI). Left first unless said.
enum class VideoStereoMode { Mono, SideBySide, TopBottom, AnaglyphRedCyan };

// How to encode. Empty or unset fields take the encoder's defaults.
struct VideoEncodeSettings {
  std::string codec;    // an FFmpeg encoder ("libx264", "libx265", "prores_ks", "ffv1", ...) or
                        // an alias (h264, h265/hevc, prores, and the FOURCCs avc1, hev1, FFV1,
                        // MJPG, mp4v); empty = the container's default (defaultVideoCodec)
  std::optional<int> crf;          // x264/x265 constant rate factor (0-51)
  std::optional<int64_t> bitrate;  // bits per second
  std::string pixelFormat;         // e.g. "yuv420p10le"; empty = the encoder's first (x264:
                                   // yuv420p), or the source's when it has more bits
  std::string preset;              // x264/x265 preset ("medium" when empty)
  int threads = 0;                 // the encoder's own threads; 0 = as many as it likes
};

// The source streams copied into the output unchanged (audio and subtitles), and for a run
// over part of the video the span of them that goes with its frames.
struct StreamCopy {
  std::string path;        // the color video; empty = copy nothing
  Rational timeBase;       // of the times below (the source video stream's)
  int64_t startPts = 0;    // the run's first frame
  int64_t endPts = 0;      // its last frame's end (pts + duration)
  bool wholeFile = true;   // the run starts at frame 0 and ends at the last: copy everything
};

struct VideoWriteSettings {
  VideoEncodeSettings encode;
  Rational frameRate{24, 1};
  Rational timeBase;         // of the pts given to write(); {0,1} = 1/frameRate
  VideoColorTags color;      // tags the output carries (and the RGB -> YUV conversion uses)
  VideoStereoMode stereo = VideoStereoMode::Mono;
  StreamCopy copy;
  int64_t originPts = 0;  // subtracted from the times given to write() and from the copied
                          // streams' (a run over part of a video starts at 0)
  int bits = 8;  // the pictures' precision: the default pixel format keeps up to it
};

// Writes frames to a video file, atomically: frames go to a temporary file in the same
// folder (keeping the extension, which picks the container) that is renamed over `path` by
// close() (a destructor without close() removes it). Parent folders are created. Memory
// stays flat: copied packets are written as the video reaches their time.
class VideoWriter {
 public:
  // Throws IoError naming the file: a container FFmpeg cannot write, an unknown encoder or
  // one this FFmpeg lacks, a pixel format the encoder does not take, odd sizes for a
  // chroma-subsampled format, options the encoder refuses, a stream copy the container
  // cannot hold.
  VideoWriter(const std::string& path, cv::Size size, const VideoWriteSettings& settings);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // image: CV_32FC3/CV_32FC4 display values in [0,1] (R, G, B[, A]; sRGB-encoded already;
  // clamped, NaN -> 0, alpha dropped), CV_16UC3 or CV_8UC3 RGB, of the writer's size.
  // time: on the settings' time base (nullopt = frames in order at the frame rate).
  // Throws IoError naming the file and frame.
  void write(const cv::Mat& image, int frame, std::optional<VideoFrameTime> time = std::nullopt);
  // Flushes the encoder, copies the rest of the streams' span, writes the trailer and renames
  // the file into place. Throws IoError (and removes the temporary file) when no frame was
  // written or the file cannot be finished (a full disk).
  void close();

  int bits() const;  // bits per sample of the output's pixel format

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Bits per sample of the pixel format a writer with these settings encodes in (so that a
// caller can hand it 16-bit pictures when it keeps more than 8). Throws as the writer would
// for an unknown codec or a pixel format the encoder does not take.
int videoOutputBits(const std::string& path, const VideoWriteSettings& settings);

// The FFmpeg encoder a codec name or alias means ("h264" -> "libx264"); throws IoError
// naming the codec and listing the ones known when there is no such encoder here.
std::string videoEncoderName(const std::string& codec);

// The encoders of the preference lists that this FFmpeg has and that `container` (".mp4",
// ".mkv", ".mov", ".avi", ".webm"; the dot optional) can hold.
std::vector<std::string> writableVideoCodecs(const std::string& container);

// The default encoder for a container: .mp4/.m4v/.mov libx264, .mkv ffv1 (lossless), .avi
// mjpeg, .webm libvpx-vp9. Throws IoError for another container.
std::string defaultVideoCodec(const std::string& container);

}  // namespace s3d

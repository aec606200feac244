// Video reading and writing through OpenCV videoio, always with the FFmpeg backend (so the
// result does not depend on which other backends a build has). OpenCV hands pictures over as
// 8-bit BGR; s3d works in RGB, so every picture is reordered on the way in and out.
// Exact seeking decodes forward instead of trusting CAP_PROP_POS_FRAMES, whose keyframe
// seek plus timestamp arithmetic can land on a neighbouring frame (B-frames, odd
// timestamps, variable frame rate).

#include "io/video.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <opencv2/videoio.hpp>

#include "io/io_error.h"

namespace s3d {
namespace {

namespace fs = std::filesystem;

IoError fileError(const std::string& path, const std::string& problem) {
  return IoError(path + ": " + problem);
}

std::string sizeText(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

// Bits per sample of a decoder's pixel format, from its FFmpeg raw tag
// (CAP_PROP_CODEC_PIXEL_FORMAT): high-bit-depth tags carry the bit count as a control byte
// ('Y','1',0,16 = gray16le; 'Y','3',11,10 = yuv420p10le); 8-bit ones are printable.
int codedBits(double tagProperty) {
  const auto tag = static_cast<unsigned>(static_cast<int>(tagProperty));
  for (int i = 0; i < 4; ++i) {
    const unsigned b = (tag >> (8 * i)) & 0xffu;
    if (b == 9 || b == 10 || b == 12 || b == 14 || b == 16) return int(b);
  }
  return 8;
}

// One opened video file and the number of the frame its next read returns.
struct Stream {
  std::string path;
  cv::VideoCapture cap;
  cv::Size size;  // of the whole picture
  int next = 0;

  void open() {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw fileError(path, "file not found");
    cap.release();
    bool opened = false;
    try {
      opened = cap.open(path, cv::CAP_FFMPEG);
    } catch (const cv::Exception& e) {
      throw fileError(path, std::string("cannot open as video: ") + e.what());
    }
    size = cv::Size(int(cap.get(cv::CAP_PROP_FRAME_WIDTH)), int(cap.get(cv::CAP_PROP_FRAME_HEIGHT)));
    if (!opened || size.width <= 0 || size.height <= 0)
      throw fileError(path, "not a video the FFmpeg backend can decode");
    next = 0;
  }

  // Decodes (without converting) up to `count` frames; false when the stream ended first.
  bool skip(int count) {
    for (; count > 0; --count, ++next)
      if (!cap.grab()) return false;
    return true;
  }

  bool read(cv::Mat& bgr) {
    if (!cap.read(bgr)) return false;
    ++next;
    if (bgr.type() != CV_8UC3)  // OpenCV 4.6 always converts; a later one might not
      throw ioError(path, next - 1, "decoded picture is not 8-bit BGR");
    if (bgr.size() != size)
      throw ioError(path, next - 1,
                    "picture is " + sizeText(bgr.size()) + ", the video " + sizeText(size));
    return true;
  }
};

// 8-bit BGR -> float RGB in [0,1].
cv::Mat rgbFromBgr(const cv::Mat& bgr) {
  cv::Mat rgb8(bgr.size(), CV_8UC3), out;
  const int fromTo[] = {0, 2, 1, 1, 2, 0};
  cv::mixChannels(&bgr, 1, &rgb8, 1, fromTo, 3);
  rgb8.convertTo(out, CV_32F, 1.0 / 255.0);
  return out;
}

// The R channel of a BGR picture as float codes 0..255.
cv::Mat depthFromBgr(const cv::Mat& bgr) {
  cv::Mat r8, out;
  cv::extractChannel(bgr, r8, 2);
  r8.convertTo(out, CV_32F);
  return out;
}

float clamp01(float v) { return std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f); }

// Float RGB(A) display values -> 8-bit BGR, rounded; alpha dropped.
cv::Mat bgrFromFloat(const cv::Mat& image) {
  const int n = image.channels();
  cv::Mat bgr(image.size(), CV_8UC3);
  for (int y = 0; y < image.rows; ++y) {
    const float* in = image.ptr<float>(y);
    uchar* out = bgr.ptr<uchar>(y);
    for (int x = 0; x < image.cols; ++x, in += n, out += 3)
      for (int c = 0; c < 3; ++c) out[2 - c] = uchar(clamp01(in[c]) * 255.0f + 0.5f);
  }
  return bgr;
}

std::atomic<unsigned long> tempCounter{0};

// A hidden sibling that keeps the extension, as io/atomic_file.cpp names its temporaries.
fs::path tempSibling(const fs::path& target) {
  std::string name = ".";
  name.append(target.stem().string()).append(".tmp-").append(std::to_string(::getpid()));
  name.append("-").append(std::to_string(tempCounter.fetch_add(1))).append(target.extension().string());
  return target.parent_path() / name;
}

int fourccOf(const std::string& codec) {
  return cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]);
}

std::string containerExtension(std::string container) {
  std::transform(container.begin(), container.end(), container.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (container.empty() || container[0] == '.') return container;
  std::string dotted(1, '.');  // built piecewise: GCC 12 warns falsely on insert(0, ".")
  return dotted.append(container);
}

// True when the file opens and its first picture decodes.
bool firstFrameDecodes(const fs::path& file, cv::Size size) {
  cv::VideoCapture r(file.string(), cv::CAP_FFMPEG);
  cv::Mat back;
  return r.read(back) && back.size() == size;
}

// Writes a few frames with this codec into this container and reads them back. Four, not
// one: OpenCV 4.6's flush loses a 1- or 2-frame x265 (hev1) video now and then.
bool canWrite(const std::string& extension, const std::string& codec) {
  const fs::path probe = fs::temp_directory_path() / ("s3d-codec-probe" + extension);
  const fs::path file = tempSibling(probe);
  const cv::Size size(32, 32);
  const int frames = 4;
  bool ok = false;
  try {
    cv::VideoWriter w;
    if (w.open(file.string(), cv::CAP_FFMPEG, fourccOf(codec), 10.0, size, true)) {
      for (int k = 0; k < frames; ++k) w.write(cv::Mat(size, CV_8UC3, cv::Scalar(40, 80, 20 * k)));
      w.release();
      cv::VideoCapture r(file.string(), cv::CAP_FFMPEG);
      cv::Mat back;
      int decoded = 0;
      while (r.read(back) && back.size() == size) ++decoded;
      ok = decoded == frames;
    }
  } catch (const cv::Exception&) {
    ok = false;
  }
  std::error_code ignored;
  fs::remove(file, ignored);
  return ok;
}

const std::vector<std::string>& candidateCodecs() {
  static const std::vector<std::string> all = {"avc1", "hev1", "mp4v", "XVID", "MJPG",
                                               "FFV1", "HFYU", "VP80", "VP90", "AV01"};
  return all;
}

std::vector<std::string> preferredCodecs(const std::string& extension) {
  if (extension == ".mp4" || extension == ".mov" || extension == ".m4v") return {"avc1", "mp4v"};
  if (extension == ".mkv") return {"FFV1", "avc1", "mp4v"};
  if (extension == ".avi") return {"MJPG", "mp4v"};
  if (extension == ".webm") return {"VP90", "VP80"};
  return {};
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "none" : out;
}

}  // namespace

// ---------------------------------------------------------------------------------- reader

struct VideoReader::Impl {
  Stream color;
  Stream depth;  // unused (empty path) when packed
  PackedDepth packed = PackedDepth::None;
  cv::Size colorSize;

  bool separateDepth() const { return packed == PackedDepth::None; }

  void open() {
    color.open();
    if (separateDepth()) depth.open();
  }

  // Rejects depth of more than 8 bits, which OpenCV would truncate to its top byte.
  void checkDepthBits() {
    const Stream& s = separateDepth() ? depth : color;
    const int bits = codedBits(s.cap.get(cv::CAP_PROP_CODEC_PIXEL_FORMAT));
    if (bits > 8)
      throw fileError(s.path, "depth is coded with " + std::to_string(bits) +
                                  " bits per sample, but OpenCV " CV_VERSION
                                  " decodes video only to 8-bit BGR and would keep just the top "
                                  "8 bits (16-bit reading needs OpenCV 4.7); use an 8-bit depth "
                                  "video or a 16-bit PNG/TIFF/EXR image sequence");
  }
};

VideoReader::VideoReader(const VideoSource& src) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.color.path = src.colorPath;
  m.depth.path = src.depthPath;
  m.packed = src.packed;
  if (m.separateDepth() && src.depthPath.empty())
    throw fileError(src.colorPath, "no depth: give a depth video or a packed RGBD layout");
  m.open();
  const cv::Size whole = m.color.size;
  switch (m.packed) {
    case PackedDepth::None:
      if (m.depth.size != whole)
        throw fileError(m.depth.path, "depth video is " + sizeText(m.depth.size) +
                                          ", the color video " + src.colorPath + " is " +
                                          sizeText(whole));
      m.colorSize = whole;
      break;
    case PackedDepth::SideBySide:
      if (whole.width % 2 != 0)
        throw fileError(m.color.path, "side-by-side RGBD picture of odd width " + sizeText(whole));
      m.colorSize = cv::Size(whole.width / 2, whole.height);
      break;
    case PackedDepth::TopBottom:
      if (whole.height % 2 != 0)
        throw fileError(m.color.path, "top-bottom RGBD picture of odd height " + sizeText(whole));
      m.colorSize = cv::Size(whole.width, whole.height / 2);
      break;
  }
  m.checkDepthBits();
}

VideoReader::~VideoReader() = default;

int VideoReader::frameCount() const {
  return int(std::lround(impl_->color.cap.get(cv::CAP_PROP_FRAME_COUNT)));
}

double VideoReader::fps() const { return impl_->color.cap.get(cv::CAP_PROP_FPS); }

cv::Size VideoReader::colorSize() const { return impl_->colorSize; }

void VideoReader::seek(int index) {
  Impl& m = *impl_;
  if (index < 0) throw fileError(m.color.path, "cannot seek to frame " + std::to_string(index));
  if (index < m.color.next) m.open();  // backward: decode again from frame 0
  const int ahead = index - m.color.next;
  m.color.skip(ahead);  // an ended stream makes the next read() return false
  if (m.separateDepth()) m.depth.skip(index - m.depth.next);
}

bool VideoReader::read(Frame& out, int& index) {
  Impl& m = *impl_;
  cv::Mat picture;
  index = m.color.next;
  if (!m.color.read(picture)) return false;
  cv::Mat colorPart = picture, depthPart;
  switch (m.packed) {
    case PackedDepth::None:
      if (!m.depth.read(depthPart))
        throw ioError(m.depth.path, index, "depth video ended before the color video");
      break;
    case PackedDepth::SideBySide:
      colorPart = picture(cv::Rect(0, 0, m.colorSize.width, m.colorSize.height));
      depthPart = picture(cv::Rect(m.colorSize.width, 0, m.colorSize.width, m.colorSize.height));
      break;
    case PackedDepth::TopBottom:
      colorPart = picture(cv::Rect(0, 0, m.colorSize.width, m.colorSize.height));
      depthPart = picture(cv::Rect(0, m.colorSize.height, m.colorSize.width, m.colorSize.height));
      break;
  }
  out = Frame{};
  out.color = rgbFromBgr(colorPart);
  out.colorChannels = {"R", "G", "B"};
  out.transfer = Transfer::SRGB;
  out.depth = depthFromBgr(depthPart);
  out.depthCodeMax = 255.0;
  return true;
}

// ---------------------------------------------------------------------------------- writer

struct VideoWriter::Impl {
  std::string path;
  fs::path tmp;
  cv::Size size;
  cv::VideoWriter writer;
  int frames = 0;
  bool closed = false;

  void discard() {
    writer.release();
    std::error_code ignored;
    fs::remove(tmp, ignored);
  }
};

VideoWriter::VideoWriter(const std::string& path, cv::Size size, double fps,
                         const std::string& codec)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.size = size;
  if (size.width <= 0 || size.height <= 0 || size.width % 2 != 0 || size.height % 2 != 0)
    throw fileError(path, "video size " + sizeText(size) +
                              " must be positive and even (FFmpeg's writer would drop the "
                              "last column/row)");
  if (!(fps > 0)) throw fileError(path, "frame rate must be positive");
  if (codec.size() != 4) throw fileError(path, "codec \"" + codec + "\" is not a FOURCC");
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw fileError(path, "cannot create the folder: " + ec.message());
  m.tmp = tempSibling(target);
  bool opened = false;
  try {
    opened = m.writer.open(m.tmp.string(), cv::CAP_FFMPEG, fourccOf(codec), fps, size, true);
  } catch (const cv::Exception& e) {
    m.discard();
    throw fileError(path, std::string("cannot open a video writer: ") + e.what());
  }
  if (!opened) {
    m.discard();
    const std::string ext = target.extension().string();
    throw fileError(path, "FFmpeg cannot write codec \"" + codec + "\" into \"" + ext +
                              "\" here (writable: " + joined(writableVideoCodecs(ext)) + ")");
  }
}

VideoWriter::~VideoWriter() {
  if (impl_ && !impl_->closed) impl_->discard();
}

void VideoWriter::write(const cv::Mat& image, int frame) {
  Impl& m = *impl_;
  if (m.closed) throw ioError(m.path, frame, "write after close");
  if (image.size() != m.size)
    throw ioError(m.path, frame, "image is " + sizeText(image.size()) + ", the video " +
                                     sizeText(m.size));
  cv::Mat bgr;
  if (image.type() == CV_32FC3 || image.type() == CV_32FC4) {
    bgr = bgrFromFloat(image);
  } else if (image.type() == CV_8UC3) {
    bgr.create(image.size(), CV_8UC3);
    const int fromTo[] = {0, 2, 1, 1, 2, 0};
    cv::mixChannels(&image, 1, &bgr, 1, fromTo, 3);
  } else {
    throw ioError(m.path, frame, "image must be CV_32FC3, CV_32FC4 or CV_8UC3");
  }
  try {
    m.writer.write(bgr);
  } catch (const cv::Exception& e) {
    throw ioError(m.path, frame, std::string("cannot encode: ") + e.what());
  }
  ++m.frames;
}

void VideoWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.closed = true;
  if (m.frames == 0) {
    m.discard();
    throw fileError(m.path, "no frames were written");
  }
  m.writer.release();  // flushes delayed frames and writes the trailer (mp4: the index)
  if (!firstFrameDecodes(m.tmp, m.size)) {  // a full disk, or an encoder that lost its frames
    m.discard();
    throw fileError(m.path, "the finished video does not decode (disk full?)");
  }
  std::error_code ec;
  fs::rename(m.tmp, m.path, ec);
  if (ec) {
    m.discard();
    throw fileError(m.path, "cannot move the finished video into place: " + ec.message());
  }
}

// ---------------------------------------------------------------------------------- codecs

std::vector<std::string> writableVideoCodecs(const std::string& container) {
  const std::string ext = containerExtension(container);
  std::vector<std::string> out;
  for (const std::string& codec : candidateCodecs())
    if (canWrite(ext, codec)) out.push_back(codec);
  return out;
}

std::string defaultVideoCodec(const std::string& container) {
  const std::string ext = containerExtension(container);
  for (const std::string& codec : preferredCodecs(ext))
    if (canWrite(ext, codec)) return codec;
  throw IoError(container + ": no default video codec for this container (known: .mp4, .mov, "
                            ".m4v, .mkv, .avi, .webm)");
}

}  // namespace s3d

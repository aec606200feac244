// Frame ranges ("1-10,20,30-40x5") and sequence patterns ("beauty.####.exr",
// "shot_%V.%04d.exr") as Nuke writes them.

#include "io/sequence.h"

#include <charconv>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string_view>

namespace s3d {
namespace {

// ---- frame ranges ----

[[noreturn]] void badRange(const std::string& text, std::string_view item, const char* why) {
  throw std::invalid_argument("invalid frame range \"" + text + "\": \"" + std::string(item) +
                              "\" " + why + " (expected e.g. 7, 1-48, 1-48x2, 1-10,20)");
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

// Parses a signed integer at the front of s and advances past it; false if there is none.
bool takeInt(std::string_view& s, int& value) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc()) return false;
  s.remove_prefix(size_t(end - s.data()));
  return true;
}

bool takeChar(std::string_view& s, char c) {
  if (s.empty() || s.front() != c) return false;
  s.remove_prefix(1);
  return true;
}

// One comma-separated item: "A", "A-B" or "A-BxS", appended to frames.
void appendItem(const std::string& text, std::string_view item, std::vector<int>& frames) {
  std::string_view s = item;
  int first = 0, last = 0, step = 1;
  if (!takeInt(s, first)) badRange(text, item, "is not a frame number");
  last = first;
  if (takeChar(s, '-')) {
    if (!takeInt(s, last)) badRange(text, item, "has no end frame");
    if (takeChar(s, 'x') && !takeInt(s, step)) badRange(text, item, "has no step");
  }
  if (!s.empty()) badRange(text, item, "has trailing characters");
  if (last < first) badRange(text, item, "ends before it starts");
  if (step <= 0) badRange(text, item, "has a step that is not positive");
  for (long long f = first; f <= last; f += step) frames.push_back(int(f));
}

// ---- patterns ----

enum class FieldKind { None, Frame, ViewName, ViewLetter, Percent };

struct Field {
  FieldKind kind = FieldKind::None;
  size_t length = 0;  // characters of the pattern it spans
  int width = 0;      // frame digits (zero-padded); 0 = as many as needed
};

// The field starting at pattern[pos], or kind None when pattern[pos] is a plain character.
Field fieldAt(const std::string& p, size_t pos) {
  if (p[pos] == '#') {
    size_t n = 0;
    while (pos + n < p.size() && p[pos + n] == '#') ++n;
    return {FieldKind::Frame, n, int(n)};
  }
  if (p[pos] != '%' || pos + 1 >= p.size()) return {};
  const char c = p[pos + 1];
  if (c == 'd') return {FieldKind::Frame, 2, 0};
  if (c == 'V') return {FieldKind::ViewName, 2, 0};
  if (c == 'v') return {FieldKind::ViewLetter, 2, 0};
  if (c == '%') return {FieldKind::Percent, 2, 0};
  if (c == '0') {  // %0Nd, N of one or two digits
    size_t end = pos + 2;
    while (end < p.size() && end < pos + 4 && p[end] >= '0' && p[end] <= '9') ++end;
    if (end > pos + 2 && end < p.size() && p[end] == 'd')
      return {FieldKind::Frame, end + 1 - pos, std::atoi(p.c_str() + pos + 2)};
  }
  return {};  // any other '%' is a literal character
}

bool hasField(const std::string& pattern, FieldKind a, FieldKind b) {
  for (size_t pos = 0; pos < pattern.size();) {
    const Field f = fieldAt(pattern, pos);
    if (f.kind == a || f.kind == b) return true;
    pos += f.kind == FieldKind::None ? 1 : f.length;
  }
  return false;
}

// "-" then the magnitude padded to `width` digits, so "####" and "%04d" agree for -5: "-0005".
std::string formatFrame(int frame, int width) {
  const long long magnitude = std::llabs(static_cast<long long>(frame));
  std::string digits = std::to_string(magnitude);
  if (int(digits.size()) < width) digits.insert(0, size_t(width) - digits.size(), '0');
  return frame < 0 ? "-" + digits : digits;
}

std::string viewText(const std::string& pattern, const std::string& view, FieldKind kind) {
  if (view.empty())
    throw std::invalid_argument("pattern \"" + pattern +
                                "\" has a view field but no view was given");
  return kind == FieldKind::ViewName ? view : view.substr(0, 1);
}

}  // namespace

std::vector<int> parseFrames(const std::string& text) {
  std::vector<int> frames;
  std::string_view rest = text;
  if (trim(rest).empty()) badRange(text, rest, "is empty");
  while (true) {
    const size_t comma = rest.find(',');
    const std::string_view item = trim(rest.substr(0, comma));
    if (item.empty()) badRange(text, item, "(an empty item) is not a frame number");
    appendItem(text, item, frames);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return frames;
}

std::string formatFrames(const std::vector<int>& frames) {
  std::string text;
  for (size_t i = 0; i < frames.size();) {
    // The longest steady run from i (the step must fit an int to be read back).
    long long step = 0;
    size_t end = i + 1;
    if (i + 1 < frames.size()) {
      step = static_cast<long long>(frames[i + 1]) - frames[i];
      if (step > 0 && step <= std::numeric_limits<int>::max())
        while (++end < frames.size() && static_cast<long long>(frames[end]) - frames[end - 1] == step) {
        }
    }
    if (!text.empty()) text += ',';
    const size_t length = end - i;
    if ((step == 1 && length >= 2) || (step > 1 && length >= 3)) {
      // Appended piecewise: GCC 12 warns falsely on "x" + std::string.
      text.append(std::to_string(frames[i])).append("-").append(std::to_string(frames[end - 1]));
      if (step > 1) text.append("x").append(std::to_string(step));
      i = end;
    } else {
      text += std::to_string(frames[i]);
      ++i;
    }
  }
  return text;
}

bool hasFrameField(const std::string& pattern) {
  return hasField(pattern, FieldKind::Frame, FieldKind::Frame);
}

bool hasViewField(const std::string& pattern) {
  return hasField(pattern, FieldKind::ViewName, FieldKind::ViewLetter);
}

std::string expandPattern(const std::string& pattern, int frame, const std::string& view) {
  std::string out;
  for (size_t pos = 0; pos < pattern.size();) {
    const Field f = fieldAt(pattern, pos);
    switch (f.kind) {
      case FieldKind::None:
        out += pattern[pos];
        break;
      case FieldKind::Frame:
        out += formatFrame(frame, f.width);
        break;
      case FieldKind::ViewName:
      case FieldKind::ViewLetter:
        out += viewText(pattern, view, f.kind);
        break;
      case FieldKind::Percent:
        out += '%';
        break;
    }
    pos += f.kind == FieldKind::None ? 1 : f.length;
  }
  return out;
}

}  // namespace s3d

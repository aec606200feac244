#include "render/scene/clip_json.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace s3d::clipjson {
namespace {

std::string joinPath(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

std::string prefix(const std::string& file, const std::string& path) {
  return path.empty() ? file + ": " : file + ": " + path + ": ";
}

std::string lineColumn(std::string_view text, std::size_t byte1) {
  // nlohmann's byte is the 1-based offset of the character it stopped at.
  const std::size_t at = std::min(byte1 > 0 ? byte1 - 1 : 0, text.size());
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') ++line, col = 1;
    else ++col;
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

// nlohmann's what() is "[json.exception.parse_error.101] parse error at line 3, column 7: syntax
// error ..."; keep what follows its own position.
std::string reasonOf(const std::string& what) {
  const std::size_t col = what.find("column ");
  const std::size_t colon = what.find(": ", col == std::string::npos ? 0 : col);
  if (colon != std::string::npos) return what.substr(colon + 2);
  const std::size_t bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

double expectNumber(const JsonNode& n) {
  if (!n.value->is_number()) clipFail(n, "expected a number, got " + describeJson(*n.value));
  const double v = n.value->get<double>();
  if (!std::isfinite(v)) clipFail(n, "expected a finite number, got " + n.value->dump());
  return v;
}

}  // namespace

std::string formatNumber(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

nlohmann::json parseJsonText(std::string_view text, const std::string& file) {
  // Track the key path while parsing, only to name a repeated key.
  struct Level {
    bool array = false;
    std::size_t count = 0;
    std::string label, lastKey;
    std::set<std::string> keys;
  };
  std::vector<Level> stack;
  std::string duplicate;
  const auto pathNow = [&] {
    std::string p;
    for (const Level& l : stack) p += l.label;
    return p.size() > 0 && p[0] == '.' ? p.substr(1) : p;
  };
  const auto elementLabel = [&]() -> std::string {
    if (stack.empty()) return "";
    Level& top = stack.back();
    if (top.array) return "[" + std::to_string(top.count++) + "]";
    return "." + top.lastKey;
  };
  using Event = nlohmann::json::parse_event_t;
  const nlohmann::json::parser_callback_t callback = [&](int, Event event, nlohmann::json& parsed) {
    switch (event) {
      case Event::object_start:
      case Event::array_start: {
        Level l;
        l.array = event == Event::array_start;
        l.label = elementLabel();
        stack.push_back(std::move(l));
        break;
      }
      case Event::object_end:
      case Event::array_end: stack.pop_back(); break;
      case Event::key: {
        Level& top = stack.back();
        top.lastKey = parsed.get<std::string>();
        if (!top.keys.insert(top.lastKey).second && duplicate.empty())
          duplicate = prefix(file, joinPath(pathNow(), top.lastKey)) + "duplicate key";
        break;
      }
      case Event::value:
        if (!stack.empty() && stack.back().array) ++stack.back().count;
        break;
    }
    return true;
  };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.begin(), text.end(), callback);
  } catch (const nlohmann::json::parse_error& e) {
    throw ClipError(file + ": " + lineColumn(text, e.byte) + ": invalid JSON: " + reasonOf(e.what()));
  } catch (const nlohmann::json::exception& e) {
    throw ClipError(file + ": invalid JSON: " + reasonOf(e.what()));
  }
  if (!duplicate.empty()) throw ClipError(duplicate);
  return j;
}

void clipFail(const JsonNode& n, const std::string& problem) { throw ClipError(prefix(*n.file, n.path) + problem); }

std::string describeJson(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::object: return "an object";
    case nlohmann::json::value_t::array: return "an array";
    case nlohmann::json::value_t::string: return "a string (" + v.dump() + ")";
    case nlohmann::json::value_t::boolean: return "a boolean (" + v.dump() + ")";
    default: return "the number " + v.dump();
  }
}

std::string closestWord(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t bestD = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = editDistance(word, c);
    if (d < bestD) bestD = d, best = c;
  }
  return best;
}

void expectObject(const JsonNode& n, const std::vector<std::string>& allowed) {
  if (!n.value->is_object()) clipFail(n, "expected an object, got " + describeJson(*n.value));
  for (const auto& [key, value] : n.value->items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string near = closestWord(key, allowed);
    throw ClipError(prefix(*n.file, joinPath(n.path, key)) + "unknown key" +
                    (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
  }
}

std::size_t expectArray(const JsonNode& n, std::size_t minSize) {
  if (!n.value->is_array()) clipFail(n, "expected an array, got " + describeJson(*n.value));
  if (n.value->size() < minSize)
    clipFail(n, "expected at least " + std::to_string(minSize) + " element" + (minSize == 1 ? "" : "s") + ", got " +
                    std::to_string(n.value->size()));
  return n.value->size();
}

JsonNode child(const JsonNode& n, const std::string& key) {
  const auto it = n.value->find(key);
  if (it == n.value->end()) clipFail(n, "missing required key \"" + key + "\"");
  return {&*it, joinPath(n.path, key), n.file};
}

std::optional<JsonNode> optionalChild(const JsonNode& n, const std::string& key) {
  const auto it = n.value->find(key);
  if (it == n.value->end()) return std::nullopt;
  return JsonNode{&*it, joinPath(n.path, key), n.file};
}

JsonNode element(const JsonNode& n, std::size_t i) {
  return {&(*n.value)[i], n.path + "[" + std::to_string(i) + "]", n.file};
}

double number(const JsonNode& n) { return expectNumber(n); }

double positive(const JsonNode& n) {
  const double v = expectNumber(n);
  if (!(v > 0)) clipFail(n, "must be > 0, got " + n.value->dump());
  return v;
}

double nonNegative(const JsonNode& n) {
  const double v = expectNumber(n);
  if (!(v >= 0)) clipFail(n, "must be >= 0, got " + n.value->dump());
  return v;
}

double numberIn(const JsonNode& n, double lo, double hi) {
  const double v = expectNumber(n);
  if (!(v >= lo && v <= hi))
    clipFail(n, "must be in [" + formatNumber(lo) + ", " + formatNumber(hi) + "], got " +
                    n.value->dump());
  return v;
}

int integer(const JsonNode& n, int lo, int hi) {
  const double v = expectNumber(n);
  if (v != std::floor(v)) clipFail(n, "expected a whole number, got " + n.value->dump());
  if (v < lo || v > hi)
    clipFail(n, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + n.value->dump());
  return int(v);
}

bool boolean(const JsonNode& n) {
  if (!n.value->is_boolean()) clipFail(n, "expected true or false, got " + describeJson(*n.value));
  return n.value->get<bool>();
}

std::string nonEmptyString(const JsonNode& n) {
  if (!n.value->is_string()) clipFail(n, "expected a string, got " + describeJson(*n.value));
  std::string s = n.value->get<std::string>();
  if (s.empty()) clipFail(n, "must not be empty");
  return s;
}

static std::vector<double> numbers(const JsonNode& n, std::size_t count, const char* what) {
  if (!n.value->is_array() || n.value->size() != count ||
      !std::all_of(n.value->begin(), n.value->end(), [](const nlohmann::json& e) { return e.is_number(); }))
    clipFail(n, std::string("expected ") + what + ", got " +
                    (n.value->is_array() ? "an array of " + std::to_string(n.value->size()) + " element" +
                                               (n.value->size() == 1 ? "" : "s") +
                                               (n.value->size() == count ? " that are not all numbers" : "")
                                         : describeJson(*n.value)));
  std::vector<double> v(count);
  for (std::size_t i = 0; i < count; ++i) v[i] = expectNumber(element(n, i));
  return v;
}

cv::Vec3d vec3(const JsonNode& n) {
  const std::vector<double> v = numbers(n, 3, "an array of 3 numbers");
  return {v[0], v[1], v[2]};
}

cv::Vec3d nonZeroVec3(const JsonNode& n) {
  const cv::Vec3d v = vec3(n);
  if (cv::norm(v) < 1e-12) clipFail(n, "must not be the zero vector");
  return v;
}

cv::Vec2d positiveVec2(const JsonNode& n) {
  const std::vector<double> v = numbers(n, 2, "an array of 2 numbers");
  for (std::size_t i = 0; i < 2; ++i)
    if (!(v[i] > 0)) clipFail(element(n, i), "must be > 0, got " + (*n.value)[i].dump());
  return {v[0], v[1]};
}

cv::Vec3d positiveVec3(const JsonNode& n) {
  const std::vector<double> v = numbers(n, 3, "an array of 3 numbers");
  for (std::size_t i = 0; i < 3; ++i)
    if (!(v[i] > 0)) clipFail(element(n, i), "must be > 0, got " + (*n.value)[i].dump());
  return {v[0], v[1], v[2]};
}

cv::Vec3f color(const JsonNode& n, double maxValue) {
  const std::vector<double> v = numbers(n, 3, "an array of 3 numbers");
  for (std::size_t i = 0; i < 3; ++i)
    if (!(v[i] >= 0 && v[i] <= maxValue))
      clipFail(element(n, i), "must be in [0, " + formatNumber(maxValue) + "], got " + (*n.value)[i].dump());
  return {float(v[0]), float(v[1]), float(v[2])};
}

double optionalNumber(const JsonNode& parent, const std::string& key, double fallback) {
  const auto c = optionalChild(parent, key);
  return c ? number(*c) : fallback;
}

double optionalPositive(const JsonNode& parent, const std::string& key, double fallback) {
  const auto c = optionalChild(parent, key);
  return c ? positive(*c) : fallback;
}

double optionalNonNegative(const JsonNode& parent, const std::string& key, double fallback) {
  const auto c = optionalChild(parent, key);
  return c ? nonNegative(*c) : fallback;
}

}  // namespace s3d::clipjson

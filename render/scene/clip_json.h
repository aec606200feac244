#pragma once
// Reading a clip's JSON with errors that name the file, the key path and the problem:
// `clips/x.json: instances[2].primitive.radius: must be > 0, got -1`. The schema itself is in
// clip_parser.cpp; this file is the vocabulary it is written in (a node is a JSON value plus its
// path, and every accessor validates the type and the range it promises).

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace s3d {

// Every problem found in a clip file. what() = "<file>: <key path>: <problem>" (the key path is
// left out for problems of the whole file, and is "line L, column C" for bad JSON).
struct ClipError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

namespace clipjson {

struct JsonNode {
  const nlohmann::json* value = nullptr;
  std::string path;         // "instances[2].primitive.radius"; empty for the root
  const std::string* file = nullptr;
};

// Parses JSON text; a syntax error becomes a ClipError at "line L, column C" (from the byte
// offset), and so does a key repeated within one object (nlohmann would keep the last silently).
nlohmann::json parseJsonText(std::string_view text, const std::string& file);

[[noreturn]] void clipFail(const JsonNode& n, const std::string& problem);

// A number for a message: whole numbers without a decimal point, others to 10 digits.
std::string formatNumber(double v);

// "a string", "an array", "the number -1", ...: how a problem message names what it got.
std::string describeJson(const nlohmann::json& v);

// The closest of `candidates` to `word` if it is a plausible typo (edit distance <= 1/3 of the
// length, at least 2), else empty.
std::string closestWord(const std::string& word, const std::vector<std::string>& candidates);

// Requires an object whose keys are all in `allowed` (else "unknown key" naming the closest).
void expectObject(const JsonNode& n, const std::vector<std::string>& allowed);
// Requires an array of at least minSize elements.
std::size_t expectArray(const JsonNode& n, std::size_t minSize = 0);

JsonNode child(const JsonNode& n, const std::string& key);                  // required key
std::optional<JsonNode> optionalChild(const JsonNode& n, const std::string& key);
JsonNode element(const JsonNode& n, std::size_t i);                         // of an array

double number(const JsonNode& n);                      // any finite number
double positive(const JsonNode& n);                    // > 0
double nonNegative(const JsonNode& n);                 // >= 0
double numberIn(const JsonNode& n, double lo, double hi);  // lo <= x <= hi
int integer(const JsonNode& n, int lo, int hi);        // a whole number in [lo, hi]
bool boolean(const JsonNode& n);
std::string nonEmptyString(const JsonNode& n);                 // non-empty
cv::Vec3d vec3(const JsonNode& n);                     // [x, y, z]
cv::Vec3d nonZeroVec3(const JsonNode& n);
cv::Vec2d positiveVec2(const JsonNode& n);
cv::Vec3d positiveVec3(const JsonNode& n);
cv::Vec3f color(const JsonNode& n, double maxValue);   // [r, g, b], 0 <= c <= maxValue

// Optional scalars with a documented default.
double optionalNumber(const JsonNode& parent, const std::string& key, double fallback);
double optionalPositive(const JsonNode& parent, const std::string& key, double fallback);
double optionalNonNegative(const JsonNode& parent, const std::string& key, double fallback);

}  // namespace clipjson
}  // namespace s3d

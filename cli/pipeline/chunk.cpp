#include "cli/pipeline/chunk.h"

#include <cstdlib>
#include <stdexcept>

namespace s3d::cli {
namespace {

// The whole of `text` as a positive int; 0 otherwise.
int positiveInt(const std::string& text) {
  if (text.empty() || text.size() > 9) return 0;
  for (char c : text)
    if (c < '0' || c > '9') return 0;
  return std::atoi(text.c_str());
}

}  // namespace

Chunk parseChunk(const std::string& text) {
  const auto slash = text.find('/');
  const Chunk c{slash == std::string::npos ? 0 : positiveInt(text.substr(0, slash)),
                slash == std::string::npos ? 0 : positiveInt(text.substr(slash + 1))};
  if (c.index < 1 || c.count < 1 || c.index > c.count)
    throw std::invalid_argument("'" + text + "' is not a chunk I/N with 1 <= I <= N (e.g. 3/10)");
  return c;
}

std::vector<int> chunkFrames(const std::vector<int>& frames, const Chunk& c) {
  const long long n = static_cast<long long>(frames.size());
  const auto begin = static_cast<size_t>(n * (c.index - 1) / c.count);
  const auto end = static_cast<size_t>(n * c.index / c.count);
  return {frames.begin() + static_cast<std::ptrdiff_t>(begin),
          frames.begin() + static_cast<std::ptrdiff_t>(end)};
}

}  // namespace s3d::cli

#pragma once
// Farm chunks: `--chunk I/N` gives task I (1-based) of N a contiguous share of the selected
// frame list. The shares are disjoint, deterministic (they depend only on the list, I and N)
// and their union, in order, is the list: a job array of N tasks converts every frame once.

#include <string>
#include <vector>

namespace s3d::cli {

struct Chunk {
  int index = 1;  // 1-based
  int count = 1;  // N >= 1
};

// Parses "I/N" (1 <= I <= N). Throws std::invalid_argument naming the text otherwise.
Chunk parseChunk(const std::string& text);

// The share of chunk `c` of `frames`: positions [floor((I-1)·n/N), floor(I·n/N)) of the list
// (n = frames.size()), so share sizes differ by at most one. A chunk may be empty when N > n.
std::vector<int> chunkFrames(const std::vector<int>& frames, const Chunk& c);

}  // namespace s3d::cli

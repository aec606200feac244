// Unit tests of farm chunks (cli/pipeline/chunk): shares are contiguous, disjoint, cover the list.
#include <gtest/gtest.h>

#include <numeric>

#include "cli/pipeline/chunk.h"

namespace s3d::cli {
namespace {

TEST(Chunk, SharesAreContiguousDisjointAndCoverTheListInOrder) {
  for (int n : {0, 1, 2, 5, 7, 48, 1000})
    for (int count : {1, 2, 3, 7, 10, 64}) {
      std::vector<int> frames(n);
      std::iota(frames.begin(), frames.end(), 1001);
      std::vector<int> joined;
      size_t smallest = frames.size(), largest = 0;
      for (int i = 1; i <= count; ++i) {
        const std::vector<int> share = chunkFrames(frames, {i, count});
        joined.insert(joined.end(), share.begin(), share.end());
        smallest = std::min(smallest, share.size());
        largest = std::max(largest, share.size());
      }
      EXPECT_EQ(joined, frames) << n << " frames in " << count << " chunks";
      EXPECT_LE(largest - std::min(smallest, largest), 1u) << "balanced: " << n << "/" << count;
    }
}

TEST(Chunk, ShareOfAStepListIsAContiguousPartOfIt) {
  const std::vector<int> frames = {1, 3, 5, 7, 9, 11};
  EXPECT_EQ(chunkFrames(frames, {1, 3}), (std::vector<int>{1, 3}));
  EXPECT_EQ(chunkFrames(frames, {2, 3}), (std::vector<int>{5, 7}));
  EXPECT_EQ(chunkFrames(frames, {3, 3}), (std::vector<int>{9, 11}));
}

TEST(Chunk, ParsesIOfNAndRejectsTheRest) {
  const Chunk c = parseChunk("3/10");
  EXPECT_EQ(c.index, 3);
  EXPECT_EQ(c.count, 10);
  for (const char* bad : {"", "3", "0/3", "4/3", "-1/3", "1/0", "a/b", "1/3/5", " 1/3", "1/ 3"})
    EXPECT_THROW(parseChunk(bad), std::invalid_argument) << bad;
}

}  // namespace
}  // namespace s3d::cli

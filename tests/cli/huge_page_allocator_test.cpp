#include "cli/pipeline/huge_page_allocator.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

namespace s3d::cli {
namespace {

// A Mat from the frame allocator (the tests' default allocator is OpenCV's).
cv::Mat frameMat(int rows, int cols, int type) {
  cv::Mat m;
  m.allocator = hugePageAllocator();
  m.create(rows, cols, type);
  return m;
}

TEST(HugePageAllocator, FreedFrameBufferIsHandedOutAgainForTheSameSize) {
  releaseKeptBuffers();
  const LargeBufferCounts before = largeBufferCounts();
  const uchar* first = nullptr;
  {
    cv::Mat a = frameMat(1080, 1920, CV_32FC3);
    first = a.data;
    a.setTo(cv::Scalar::all(0.25));
  }
  EXPECT_GE(largeBufferCounts().keptBytes, size_t(1080) * 1920 * 12);
  cv::Mat b = frameMat(1080, 1920, CV_32FC3);
  EXPECT_EQ(b.data, first);
  const LargeBufferCounts after = largeBufferCounts();
  EXPECT_EQ(after.fresh - before.fresh, 1u);
  EXPECT_EQ(after.reused - before.reused, 1u);
  EXPECT_EQ(after.keptBytes, 0u);
}

TEST(HugePageAllocator, OtherSizesTakeFreshBuffers) {
  releaseKeptBuffers();
  { cv::Mat a = frameMat(1080, 1920, CV_32FC3); }
  const LargeBufferCounts before = largeBufferCounts();
  cv::Mat b = frameMat(1080, 1920, CV_32FC4);  // a third larger: not the kept one
  EXPECT_EQ(largeBufferCounts().fresh - before.fresh, 1u);
  EXPECT_EQ(largeBufferCounts().reused, before.reused);
}

TEST(HugePageAllocator, KeptBytesStayWithinTheBound) {
  releaseKeptBuffers();
  {
    std::vector<cv::Mat> many;  // distinct sizes, freed together: more than the bound
    for (int i = 0; i < 40; ++i) many.push_back(frameMat(1024 + 16 * i, 4096, CV_32FC1));
  }
  const LargeBufferCounts c = largeBufferCounts();
  EXPECT_LE(c.keptBytes, kKeptBytesBound);
  EXPECT_GT(c.keptBytes, kKeptBytesBound / 2);
  releaseKeptBuffers();
  EXPECT_EQ(largeBufferCounts().keptBytes, 0u);
}

TEST(HugePageAllocator, SmallBuffersAreNotKept) {
  releaseKeptBuffers();
  { cv::Mat a = frameMat(64, 64, CV_32FC3); }
  EXPECT_EQ(largeBufferCounts().keptBytes, 0u);
}

}  // namespace
}  // namespace s3d::cli

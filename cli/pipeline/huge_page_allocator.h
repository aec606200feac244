#pragma once
// Frame-sized cv::Mat buffers in transparent huge pages, recycled: the first touch of every
// fresh page is a page fault (dear on virtual machines: the kernel zeroes the page), and a
// 2 MiB page takes one where 4 KiB pages take 512. A frame's buffers have the sizes the
// frame before had, so a freed large buffer is kept (up to a bound) and handed out again to
// the next request of its size instead of going back to the kernel and faulting in anew.
// Small buffers keep OpenCV's own allocator.

#include <cstddef>

#include <opencv2/core.hpp>

namespace s3d::cli {

// The process-wide allocator (a function-local static); install it with
// cv::Mat::setDefaultAllocator(hugePageAllocator()) before any Mat is created.
cv::MatAllocator* hugePageAllocator();

// What the allocator keeps: the bound on the bytes of freed buffers it holds for reuse, and
// counts for tests and benchmarks.
struct LargeBufferCounts {
  size_t fresh = 0;     // large buffers taken from the system
  size_t reused = 0;    // large buffers handed out again from the kept ones
  size_t keptBytes = 0; // freed large buffers held now
};
LargeBufferCounts largeBufferCounts();
// Frees every kept buffer (the allocator keeps at most kKeptBytesBound of them).
void releaseKeptBuffers();
inline constexpr size_t kKeptBytesBound = size_t(512) << 20;

}  // namespace s3d::cli

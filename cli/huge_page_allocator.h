#pragma once
// Frame-sized cv::Mat buffers in transparent huge pages. On the machines s3d runs on, the
// first touch of a fresh 4 KiB page costs tens of microseconds (a virtual machine's page
// fault), so a 1080p RGBA float frame pays ~0.1 s before any work is done; with 2 MiB pages
// the same touch costs a few milliseconds. Small buffers keep OpenCV's own allocator.

#include <opencv2/core.hpp>

namespace s3d::cli {

// The process-wide allocator (a function-local static); install it with
// cv::Mat::setDefaultAllocator(hugePageAllocator()) before any Mat is created.
cv::MatAllocator* hugePageAllocator();

}  // namespace s3d::cli

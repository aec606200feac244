#pragma once
// Frame-sized cv::Mat buffers in transparent huge pages: the first touch of every fresh page
// is a page fault (dear on virtual machines), and a 2 MiB page takes one where 4 KiB pages
// take 512. Small buffers keep OpenCV's own allocator.

#include <opencv2/core.hpp>

namespace s3d::cli {

// The process-wide allocator (a function-local static); install it with
// cv::Mat::setDefaultAllocator(hugePageAllocator()) before any Mat is created.
cv::MatAllocator* hugePageAllocator();

}  // namespace s3d::cli

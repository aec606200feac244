#include "cli/pipeline/huge_page_allocator.h"

#include <cstdlib>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace s3d::cli {
namespace {

constexpr size_t kHugePage = size_t(2) << 20;
constexpr size_t kLargeBytes = size_t(4) << 20;  // from here on, buffers are frame-sized

// As OpenCV's StdMatAllocator (modules/core/src/matrix.cpp), with large buffers aligned to
// a huge page and advised to use huge pages. The size decides which free() applies.
class HugePageAllocator : public cv::MatAllocator {
 public:
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data0, size_t* step,
                         cv::AccessFlag, cv::UMatUsageFlags) const override {
    size_t total = CV_ELEM_SIZE(type);
    for (int i = dims - 1; i >= 0; --i) {
      if (step) {
        if (data0 && step[i] != cv::Mat::AUTO_STEP) {
          CV_Assert(total <= step[i]);
          total = step[i];
        } else {
          step[i] = total;
        }
      }
      total *= size_t(sizes[i]);
    }
    uchar* data = static_cast<uchar*>(data0);
    if (!data) data = total >= kLargeBytes ? allocateLarge(total) : static_cast<uchar*>(cv::fastMalloc(total));
    auto* u = new cv::UMatData(this);
    u->data = u->origdata = data;
    u->size = total;
    if (data0) u->flags |= cv::UMatData::USER_ALLOCATED;
    return u;
  }

  bool allocate(cv::UMatData* u, cv::AccessFlag, cv::UMatUsageFlags) const override {
    return u != nullptr;
  }

  void deallocate(cv::UMatData* u) const override {
    if (!u) return;
    CV_Assert(u->urefcount == 0 && u->refcount == 0);
    if (!(u->flags & cv::UMatData::USER_ALLOCATED)) {
      if (u->size >= kLargeBytes)
        std::free(u->origdata);
      else
        cv::fastFree(u->origdata);
      u->origdata = nullptr;
    }
    delete u;
  }

 private:
  static uchar* allocateLarge(size_t bytes) {
    const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (!p) CV_Error(cv::Error::StsNoMem, "out of memory for a frame buffer");
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without huge pages all still works
#endif
    return static_cast<uchar*>(p);
  }
};

}  // namespace

cv::MatAllocator* hugePageAllocator() {
  static HugePageAllocator allocator;
  return &allocator;
}

}  // namespace s3d::cli

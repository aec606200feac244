#pragma once
// Runs a test body with the AVX2 loops (where the CPU has them) and with the SSE2 ones
// (stereo/simd.h), then restores the process's choice.
#include <gtest/gtest.h>

#include "stereo/simd.h"

namespace s3d::test {

template <class Body>
void atBothVectorWidths(Body body) {
  const bool wide = wideVectors();
  for (const bool useWide : {true, false}) {
    SCOPED_TRACE(useWide ? "wide vectors" : "SSE2");
    useWideVectors(useWide);
    body();
  }
  useWideVectors(wide);
}

}  // namespace s3d::test

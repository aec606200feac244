#pragma once
// Runs a test body at every vector width (instruction set, stereo/simd/isa.h) the CPU has, then
// restores the process's choice. A width the CPU lacks is not tested: each says so in a line
// of the test's output and in a test property (skipped_AVX2, skipped_AVX-512 in the XML
// report); the dedicated VectorWidths.* tests (wide_vectors_test.cpp) skip visibly instead.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "stereo/simd/isa.h"

namespace s3d::test {

// Restores the instruction set active at construction (also when an assertion ends the test).
struct ActiveIsaRestore {
  Isa was = activeIsa();
  ~ActiveIsaRestore() { useIsa(was); }
};

template <class Body>
void atEveryVectorWidth(Body body) {
  const ActiveIsaRestore restore;
  for (const Isa isa : kAllIsas) {
    if (!cpuHas(isa)) {
      ::testing::Test::RecordProperty(std::string("skipped_") + nameOf(isa), "this CPU lacks it");
      std::printf("[  NOTE    ] %s not tested: this CPU lacks it\n", nameOf(isa));
      continue;
    }
    SCOPED_TRACE(nameOf(isa));
    useIsa(isa);
    body();
  }
}

}  // namespace s3d::test

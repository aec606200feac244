#pragma once
// The instruction set the stereo kernels run on, chosen once at run time from what the CPU
// has (the build itself stays portable across x86-64 machines). Every kernel is written once
// over a lane width (lanes.inl) and compiled for each instruction set (for_each_isa.h); every
// width gives the same bits: the same IEEE operations per lane, in the same order, no FMA
// (stereo/ builds with -ffp-contract=off). docs/architecture.md, "Vector widths".

#include <cstdint>

namespace s3d {

enum class Isa : uint8_t {
  Sse2,    // 4 float lanes: baseline x86-64
  Avx2,    // 8 lanes
  Avx512,  // 16 lanes (AVX-512 F, VL, DQ, BW)
};

inline constexpr Isa kAllIsas[] = {Isa::Sse2, Isa::Avx2, Isa::Avx512};

// Float lanes of one vector of isa.
constexpr int lanesOf(Isa isa) { return isa == Isa::Sse2 ? 4 : isa == Isa::Avx2 ? 8 : 16; }

// "SSE2", "AVX2", "AVX-512".
const char* nameOf(Isa isa);

// Whether this CPU runs isa.
bool cpuHas(Isa isa);

// The widest instruction set this CPU has.
Isa widestIsa();

// The instruction set the kernels use now: widestIsa() unless useIsa said otherwise.
Isa activeIsa();

// Use isa, or the widest the CPU has below it. Process-wide, like tbb::global_control;
// returns the instruction set now active. Tests and benchmarks compare the widths with it.
Isa useIsa(Isa isa);

}  // namespace s3d

// One vector of S3D_LANES lanes and its operations, for the instruction set that S3D_TARGET
// names (for_each_isa.h includes this inside that set's namespace). GCC/Clang vector
// extensions carry the arithmetic, comparisons and selects (a < b gives an I of -1 / 0 per
// lane; m ? a : b selects); the few operations they lack are the intrinsics below. Lane 0
// is the lowest address. No include guard: included once per namespace.

inline constexpr int kLanes = S3D_LANES;
using F = float __attribute__((vector_size(4 * S3D_LANES)));  // memory goes through load/store
using I = int32_t __attribute__((vector_size(4 * S3D_LANES)));
// Bit i for lane i (movemask); all lanes: kAllLanes.
inline constexpr unsigned kAllLanes = (1u << S3D_LANES) - 1u;

S3D_TARGET inline F load(const float* p) {
  F v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
S3D_TARGET inline I load(const int32_t* p) {
  I v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
S3D_TARGET inline void store(float* p, F v) { std::memcpy(p, &v, sizeof v); }
S3D_TARGET inline void store(int32_t* p, I v) { std::memcpy(p, &v, sizeof v); }

// Every lane v: one broadcast (v - (+0) is v, -0.f included; compilers drop the subtraction).
// Not a lane loop: GCC 12 builds that lane by lane, a dozen instructions for four lanes.
S3D_TARGET inline F splat(float v) { return v - F{}; }
S3D_TARGET inline I splat(int32_t v) { return I{} + v; }
// 0, 1, 2, ... (exact as floats).
S3D_TARGET inline I iotaI() {
  I v{};
  for (int q = 0; q < kLanes; ++q) v[q] = q;
  return v;
}
S3D_TARGET inline F iotaF() { return __builtin_convertvector(iotaI(), F); }

S3D_TARGET inline I asI(F v) { return (I)v; }  // the bits, unchanged
S3D_TARGET inline F asF(I v) { return (F)v; }

// m ? a : b per lane (m: -1 / 0).
S3D_TARGET inline F select(I m, F a, F b) { return m ? a : b; }
S3D_TARGET inline I select(I m, I a, I b) { return m ? a : b; }
// minps / maxps: the second operand where the first is not strictly smaller (larger), so
// NaNs and signed zeros come out as from std::min(b, a) / std::max(b, a).
// The instructions themselves: GCC lowers the selects to a compare and masks (SSE2 has no
// blend), two or three instructions for one.
S3D_TARGET inline F min(F a, F b) {
#if S3D_LANES == 4
  return F(_mm_min_ps(__m128(a), __m128(b)));
#elif S3D_LANES == 8
  return F(_mm256_min_ps(__m256(a), __m256(b)));
#else  // the masked form: GCC 12 warns on the undefined source of _mm512_min_ps
  return F(_mm512_mask_min_ps(__m512(a), __mmask16(0xffff), __m512(a), __m512(b)));
#endif
}
S3D_TARGET inline F max(F a, F b) {
#if S3D_LANES == 4
  return F(_mm_max_ps(__m128(a), __m128(b)));
#elif S3D_LANES == 8
  return F(_mm256_max_ps(__m256(a), __m256(b)));
#else
  return F(_mm512_mask_max_ps(__m512(a), __mmask16(0xffff), __m512(a), __m512(b)));
#endif
}
S3D_TARGET inline F abs(F v) { return asF(asI(v) & 0x7fffffff); }

// Truncation toward zero (cvttps2dq) and conversion back.
S3D_TARGET inline I truncate(F v) { return __builtin_convertvector(v, I); }
S3D_TARGET inline F toFloat(I v) { return __builtin_convertvector(v, F); }

// The sign bits of the lanes: bit i = lane i.
S3D_TARGET inline unsigned bits(I m) {
#if S3D_LANES == 4
  return unsigned(_mm_movemask_ps(__m128(m)));
#elif S3D_LANES == 8
  return unsigned(_mm256_movemask_ps(__m256(m)));
#else
  return unsigned(_mm512_movepi32_mask(__m512i(m)));
#endif
}
S3D_TARGET inline bool all(I m) { return bits(m) == kAllLanes; }
S3D_TARGET inline bool any(I m) { return bits(m) != 0u; }

// Lane q of the result is lane q - 1 of v, lane 0 is the last lane of before (a shift by
// one lane across two vectors: pixel x's left neighbour when v holds pixels x ..).
S3D_TARGET inline F shiftInLast(F before, F v) {
#if S3D_LANES == 4  // byte shifts: GCC turns the shuffle into six shuffles and copies
  return asF(I(_mm_or_si128(_mm_slli_si128(__m128i(asI(v)), 4), _mm_srli_si128(__m128i(asI(before)), 12))));
#elif S3D_LANES == 8
  return __builtin_shufflevector(before, v, 7, 8, 9, 10, 11, 12, 13, 14);
#else
  return __builtin_shufflevector(before, v, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28,
                                 29, 30);
#endif
}

// Sum of the lanes (integer).
S3D_TARGET inline int32_t sum(I v) {
  int32_t s = 0;
  for (int q = 0; q < kLanes; ++q) s += v[q];
  return s;
}

// A store that bypasses the cache (p aligned to the vector's size); end a run of them with
// streamFence().
S3D_TARGET inline void stream(float* p, F v) {
#if S3D_LANES == 4
  _mm_stream_ps(p, __m128(v));
#elif S3D_LANES == 8
  _mm256_stream_ps(p, __m256(v));
#else
  _mm512_stream_ps(p, __m512(v));
#endif
}

// The vector loops of sample.cpp, kLanes floats at a time, compiled once per instruction set
// (stereo/simd/for_each_isa.h): the taps of tapsRange and the RGBA linear chain span. Lane for
// lane the operations of the scalar code they stand for, so every width gives the same bits.

// Taps of pixels [x, x1) in whole vectors, as tapsRange's scalar loop computes them (the
// clamp as maxps and minps compute it: NaN becomes 0); returns where it stopped. Offsets are
// float products: the caller keeps them below 2^24.
S3D_TARGET size_t taps(RasterRow& row, int last, int channels, size_t x, size_t x1) {
  const float* __restrict srcX = row.srcX.data();
  int32_t* __restrict tap0 = row.tap0.data();
  int32_t* __restrict tap1 = row.tap1.data();
  int32_t* __restrict nearest = row.nearest.data();
  float* __restrict weight = row.weight.data();
  const F half = splat(0.5f), zero = splat(0.f), lastF = splat(float(last));
  const F channelsF = splat(float(channels));
  const I lastI = splat(int32_t(last)), channelsI = splat(int32_t(channels));
  for (; x + kLanes <= x1; x += kLanes) {
    const F p = min(max(load(srcX + x) - half, zero), lastF);
    const I i = truncate(p);  // p >= 0: the floor
    const F fi = toFloat(i);
    const F t = p - fi;
    const I step = lastI > i;  // -1 below the last pixel
    const I off0 = truncate(fi * channelsF);
    store(weight + x, t);
    store(tap0 + x, off0);
    store(tap1 + x, off0 + (step & channelsI));
    store(nearest + x, i - ((t >= half) & step));  // i + 1 where the position is past the middle
  }
  return x;
}

// One RGBA pixel of a span, (a1 - a0) * t + a0 with a0 the pixel at a and a1 the next one,
// in four lanes whatever the width (the pixels before an aligned vector and after the last).
using Pixel = float __attribute__((vector_size(16)));
template <bool Stream>
S3D_TARGET inline void spanPixel(float* d, const float* a, float t) {
  Pixel a0, a1;
  std::memcpy(&a0, a, sizeof a0);
  std::memcpy(&a1, a + 4, sizeof a1);
  const Pixel v = (a1 - a0) * t + a0;
  if constexpr (Stream)
    _mm_stream_ps(d, __m128(v));
  else
    std::memcpy(d, &v, sizeof v);
}

// The RGBA linear chain span (sampleSpan): pixel q of d is (a[q + 1] - a[q]) * t + a[q] per
// channel, kLanes / 4 pixels per vector. Stream: streaming stores, which want d aligned to
// the vector (it is 16-byte aligned: single pixels align it).
template <bool Stream>
S3D_TARGET void spanLinear4(float* d, const float* a, size_t n, float t) {
  constexpr size_t kPixels = size_t(kLanes) / 4;
  size_t q = 0;
  if constexpr (Stream)
    for (; q < n && reinterpret_cast<uintptr_t>(d + 4 * q) % sizeof(F) != 0; ++q)
      spanPixel<true>(d + 4 * q, a + 4 * q, t);
  const F tv = splat(t);
#pragma GCC unroll 4  // a handful of instructions per vector: the loop's own overhead shows
  for (; q + kPixels <= n; q += kPixels) {
    const F a0 = load(a + 4 * q), a1 = load(a + 4 * q + 4);
    const F v = (a1 - a0) * tv + a0;
    if constexpr (Stream)
      stream(d + 4 * q, v);
    else
      store(d + 4 * q, v);
  }
  for (; q < n; ++q) spanPixel<Stream>(d + 4 * q, a + 4 * q, t);
}

// The instantiations for the dispatch.
inline constexpr auto spanLinear4Cached = &spanLinear4<false>;
inline constexpr auto spanLinear4Streaming = &spanLinear4<true>;

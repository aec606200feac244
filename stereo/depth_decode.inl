// The z kind's vector loop of decodeMetric (depth.cpp), kLanes values at a time, compiled once
// per instruction set (stereo/simd/for_each_isa.h). Lane for lane the operations of the scalar
// loop there: each min/max takes its operands in the order that makes it the std:: call, so
// that equal values (and signed zeros) come out the same.

// Values [0, n - n % kLanes): parallax, key and (unless Lazy) planar depth; returns where it
// stopped and whether any value was invalid (Lazy leaves depthOut unwritten).
template <bool Lazy>
S3D_TARGET int decodeZ(float* __restrict dPx, float* __restrict key, float* __restrict depthOut,
                       const float* depth, int n, const DecodeZ& p, bool& anyInvalidOut) {
  const F zero = splat(0.f), inf = splat(std::numeric_limits<float>::infinity());
  const F fltMax = splat(FLT_MAX), one = splat(1.f);
  const F sentinel = splat(p.sentinel), wMax = splat(p.wMax), fb = splat(p.fb);
  const F invZc = splat(p.invZc), dBack = splat(p.dBack), minusFront = splat(-p.dFront);
  I anyInvalid = splat(int32_t(0));
  int x = 0;
  for (; x + kLanes <= n; x += kLanes) {
    const F v = load(depth + x);
    const F wRaw = one / v;  // v > 0: in (0, inf], so wRaw >= 0 holds
    const I invalid = (v == sentinel) | ~(v > zero);  // NaN is invalid
    const F w = select(invalid, zero, min(fltMax, wRaw));
    const F wc = min(wMax, w);
    const F dRaw = fb * (invZc - wc);
    store(dPx + x, max(minusFront, min(dBack, dRaw)));
    store(key + x, asF(asI(w) ^ int32_t(0x80000000)));
    if constexpr (Lazy)
      anyInvalid |= invalid;
    else
      store(depthOut + x, select(invalid, inf, v));
  }
  anyInvalidOut = any(anyInvalid);
  return x;
}

// The instantiations for the dispatch (function pointers of one type per Lazy).
inline constexpr auto decodeZLazy = &decodeZ<true>;
inline constexpr auto decodeZStored = &decodeZ<false>;

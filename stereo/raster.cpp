// Raster of one output row (docs/item_buffer.md, raster): the source position of every
// output pixel from the item buffer, and the fused driver of a moving eye, which samples
// chains of consecutive source pixels with one shift as spans and the rest through positions
// and taps (the samplers are in sample.cpp).
#include "stereo/raster.h"

#include <algorithm>
#include <cmath>

#include "stereo/implied_chains.h"
#include "stereo/sample.h"
#include "stereo/simd/dispatch.h"

namespace s3d {
// The item buffer's arrays that the position kernel reads (raster_positions.inl), offset so
// that index x is pixel x's bin.
struct PositionInputs {
  const float *newX, *oldX, *key, *link;
};
}  // namespace s3d

#define S3D_KERNEL_FILE "stereo/raster_positions.inl"
#include "stereo/simd/for_each_isa.h"

namespace s3d {

namespace {

// The item shift (diagnostics) at every output pixel center: interpolated across a link,
// else held from the item the raster takes (the bin's own, or the next bin's item when its
// footprint reaches the center and it is nearer, see rasterPositions).
void rasterShift(float* dst, const ItemBuffer& it) {
  const int w = it.width;
  const float* n = it.newX.data() + 1;
  const float* v = it.shift.data() + 1;
  const float* key = it.key.data() + 1;
  const float* link = it.link.data() + 1;
  for (int x = 0; x < w; ++x) {
    const float c = float(x) + 0.5f;
    const float nM = n[x - 1], n0 = n[x], nP = n[x + 1];
    const float vM = v[x - 1], v0 = v[x], vP = v[x + 1];
    const float kM = key[x - 1], k0 = key[x], kP = key[x + 1];
    const float lM = link[x - 1], l0 = link[x];
    const bool left = n0 > c;  // bracket (x-1, x) rather than (x, x+1)
    const float nA = left ? nM : n0, nB = left ? n0 : nP;
    const float vA = left ? vM : v0, vB = left ? v0 : vP;
    const bool linked = (left ? lM : l0) != 0.f;
    // The clamp keeps unlinked, stale brackets finite and lets GCC if-convert the division.
    const float t = std::min(1.f, std::max(0.f, (c - nA) / (nB - nA)));
    const float vLinked = vA + t * (vB - vA);
    const float nO = left ? nM : nP, vO = left ? vM : vP, kO = left ? kM : kP;
    const bool otherWins = (kO < kEmptyKey) & (std::fabs(c - nO) <= 0.5f) & (kO < k0);
    dst[x] = !(k0 < kEmptyKey) ? 0.f : linked ? vLinked : otherWins ? vO : v0;
  }
}

}  // namespace

// Pixel x is bin j = x + 1 and its center c = x + 0.5; the bin's item sits at n0 in
// [x, x + 1) (fill items at c exactly). Its bracket is (j-1, j) when n0 > c, else (j, j+1).
// Both brackets pass through the own item, so across a link the position is
// o0 + (c - n0) * slope of the bracket's link; an unlinked bracket has slope 1, which is the
// own item extrapolated. The only other case: an unlinked right bracket whose next item
// sits at exactly c + 1/2 (its footprint reaches c; the left neighbour's never can, it lies
// below c - 1/2) and is nearer. Unconditional loads and selects only: it vectorizes.
namespace {

// srcX of pixels [x0, x1) (see above); returns how many of them are Empty. The vector loop
// (raster_positions.inl) makes the same selects; GCC's own vectorization of the scalar loop
// below costs half as much again (it evaluates both slopes and reloads neighbours).
int positionsRange(float* srcX, const ItemBuffer& it, int x0, int x1) {
  const float* n = it.newX.data() + 1;
  const float* o = it.oldX.data() + 1;
  const float* key = it.key.data() + 1;
  const float* link = it.link.data() + 1;
  const PositionInputs in{n, o, key, link};
  int occupied = 0;
  const auto wide = pickKernel(sse2::positions, avx2::positions, avx512::positions);
  int x = wide(srcX, in, x0, x1, occupied);
  x = sse2::positions(srcX, in, x, x1, occupied);  // the last whole groups of four
  int empties = (x - x0) - occupied;
  for (; x < x1; ++x) {
    const float c = float(x) + 0.5f;
    // Unconditional loads: GCC does not if-convert a loop with conditional loads.
    const float nM = n[x - 1], n0 = n[x], nP = n[x + 1], oM = o[x - 1], o0 = o[x], oP = o[x + 1];
    const float k0 = key[x], kP = key[x + 1], lM = link[x - 1], l0 = link[x];
    const bool left = n0 > c;
    const float dO = left ? o0 - oM : oP - o0, dN = left ? n0 - nM : nP - n0;
    const float g = (left ? lM : l0) != 0.f ? dO / dN : 1.f;
    const float vOwn = o0 + (c - n0) * g;
    // nP >= x + 1 for an item: its footprint covers c only at nP == x + 1 exactly.
    const bool otherWins = !left & (l0 == 0.f) & (nP <= float(x + 1)) & (kP < k0);
    const float v = otherWins ? oP - 0.5f : vOwn;
    srcX[x] = k0 < kEmptyKey ? v : 0.5f;
    empties += !(k0 < kEmptyKey);
  }
  return empties;
}

// cls (and with diagnostics shift) of the whole row. Pixels that read an implied bin are
// Source with the chain's shift (what its bins would give: linked items of one shift).
void classesAndShift(RasterRow& out, const ItemBuffer& it, bool diagnostics) {
  const int w = it.width;
  if (diagnostics || out.hasEmpty) {
    out.cls.resize(size_t(w));
    for (int x = 0; x < w; ++x) out.cls[size_t(x)] = uint8_t(binClass(it, x + 1));
    patchImpliedClasses(it, out.cls);
  }
  if (diagnostics) {
    out.shift.resize(size_t(w));
    rasterShift(out.shift.data(), it);
    patchImpliedShifts(it, out.shift);
  }
}

}  // namespace

void rasterPositions(RasterRow& out, const ItemBuffer& it, bool diagnostics) {
  const int w = it.width;
  out.srcX.resize(size_t(w));
  out.hasEmpty = positionsRange(out.srcX.data(), it, 0, w) != 0;
  classesAndShift(out, it, diagnostics);
}

void rasterIdentity(RasterRow& out, int outWidth, int marginPx, bool diagnostics) {
  const size_t w = size_t(outWidth);
  out.srcX.resize(w);
  for (size_t x = 0; x < w; ++x) out.srcX[x] = float(x) + float(marginPx) + 0.5f;
  out.hasEmpty = false;
  if (diagnostics) {
    out.cls.assign(w, uint8_t(PixelClass::Source));
    out.shift.assign(w, 0.f);
  }
}

namespace {

// Spans shorter than this go the general way: the switch costs more than it saves.
constexpr int kMinSpan = 8;

}  // namespace

void rasterSampleRow(float* dst, float* depthDst, RasterRow& row, const ItemBuffer& it,
                     const float* src, const float* depthSrc, int channels, int srcWidth,
                     int marginPx, Filter filter, std::span<const int> nearest, bool diagnostics,
                     bool streamRows) {
  const int w = it.width;
  // Positions and taps go in whole groups of four (no scalar tails): up to three pixels
  // past a range, into these padded arrays, from the item buffer's padding at the end.
  const size_t padded = size_t(w) + 3;
  row.srcX.resize(padded);
  row.tap0.resize(padded);
  row.tap1.resize(padded);
  row.weight.resize(padded);
  row.nearest.resize(padded);
  const bool stream =
      streamRows && channels == 4 && nearest.empty() && reinterpret_cast<uintptr_t>(dst) % 16 == 0;
  int empties = 0;
  const float* key = it.key.data() + 1;
  auto general = [&](int x0, int x1) {
    if (x0 >= x1) return;
    const int xe = x0 + ((x1 - x0 + 3) & ~3);
    // The extra pixels' positions are overwritten (chain diagnostics) or unused.
    empties += positionsRange(row.srcX.data(), it, x0, xe);
    for (int x = x1; x < xe; ++x) empties -= !(key[x] < kEmptyKey);
    tapsRange(row, srcWidth, channels, size_t(x0), size_t(xe));
    sampleRange(dst, depthDst, src, depthSrc, channels, srcWidth, row, filter, nearest, size_t(x0),
                size_t(x1), stream);
  };
  // Pixel x (bin x + 1) lies on a chain when both of its bin pairs do: same[x] and
  // same[x + 1]. Its position is then c + marginPx - shift (the items' own mapping, slope 1).
  const float* shift = it.shift.data() + 1;
  const int lo = filter == Filter::Cubic ? -1 : 0, hi = filter == Filter::Cubic ? 2 : 1;
  int pending = 0;  // pixels [pending, x) still need the general way
  SameScan scan(it);  // implied pairs count as `same`, unread
  for (int x = 0; x < w;) {
    const int a = scan.nextSame(x, w);
    if (a >= w) break;
    const int b = scan.nextBreak(a + 1);  // same[a .. b-1] = 1: pixels [a, b - 1) chained
    int x0 = a, x1 = std::min(b - 1, w);
    x = b;
    if (x1 - x0 < kMinSpan) continue;
    const float offset = float(marginPx) - shift[x0];  // source position - output position
    const int base = floorToInt(offset);
    const float t = offset - float(base);  // exact: removing the integer part
    x0 = std::max(x0, -base - lo);
    x1 = std::min(x1, srcWidth - hi - base);
    if (x1 - x0 < kMinSpan) continue;
    general(pending, x0);
    sampleSpan(dst, depthDst, src, depthSrc, channels, x0, x1, base, t, filter, nearest, stream);
    if (diagnostics)
      for (int q = x0; q < x1; ++q) row.srcX[size_t(q)] = float(q + base) + t + 0.5f;
    pending = x1;
  }
  general(pending, w);
  if (stream) endStreaming();
  row.hasEmpty = empties != 0;
  classesAndShift(row, it, diagnostics);
  zeroEmpty(dst, channels, row);
}

}  // namespace s3d

// The scatter's vector loop (item_buffer.cpp), kLanes pixels per group, compiled once per
// instruction set (stereo/simd/for_each_isa.h). Its shape: a tight loop over the groups that
// continue the run on top (each lands on the kLanes bins right above it, the previous pixel
// on top: one compare per group), and, for the group that stops it, its leading lanes as a
// block, the depth test of all lanes at once, or the lanes before the first one above top
// through the walk. Lane for lane the operations of the walk's scatterPixel.

// A group of kLanes pixels from i: landing positions, shifts, keys, bins (floor of the
// clamped position, plus one).
struct Group {
  F x, s, key;
  I bin;
};

S3D_TARGET inline Group land(const float* dPx, const float* key, int i, float k, float origin, float hi) {
  Group g;
  g.s = splat(k) * load(dPx + i);
  // i + origin + lane, exact (multiples of 1/2 far below 2^23): the walk's float(i) + origin.
  g.x = (iotaF() + splat(float(i) + origin)) + g.s;
  const F xc = min(max(g.x, splat(-2.f)), splat(hi));  // std::min(std::max(x, -2), hi)
  const I tr = truncate(xc);
  g.bin = tr + 1 + (toFloat(tr) > xc);  // floor + 1: one down where truncation rounded up
  g.key = load(key + i);
  return g;
}

// Lanes whose bin is `expect` and (unless AllScattered) whose key is not kEmptyKey, as bits.
template <bool AllScattered>
S3D_TARGET inline unsigned fitting(const Group& g, I expect) {
  I ok = g.bin == expect;
  if constexpr (!AllScattered) ok &= g.key < splat(kEmptyKey);
  return bits(ok);
}

// Group g of pixels i .. into bins q .., with the links of pairs (q - 1, q) .. from the shift
// steps; returns the pairs that are `same`, (q - 1, q) as bit 0.
S3D_TARGET inline unsigned place(const Bins& b, const Group& g, const float* dPx, int i, float k, size_t q) {
  const F one = splat(1.f), zero = splat(0.f);
  store(b.newX + q, g.x);
  store(b.oldX + q, (iotaF() + splat(0.5f)) + splat(float(i)));
  store(b.key + q, g.key);
  store(b.shift + q, g.s);
  const F dS = g.s - splat(k) * load(dPx + i - 1);  // the previous pixels' shifts: the same products
  store(b.link + q - 1, select(abs(dS) < splat(kContinuousShiftPx), one, zero));
  const I same = dS == zero;
  store(b.same + q - 1, select(same, one, zero));
  std::memset(b.cls + q, uint8_t(PixelClass::Source), kLanes);
  return bits(same);
}

// A group that falls back onto the written bins b0 .. b0 + kLanes - 1 (consecutive, all <= top,
// b0 >= 1, keys finite): the depth test of all lanes at once when they all lose (nothing
// changes) or all win (a block, its outer pairs tested at the end); false when the outcome is
// mixed: the walk takes the group then.
S3D_TARGET inline bool depthTest(ItemBuffer& it, Walk& w, const Bins& b, const Group& g,
                                 const float* dPx, int i, float k, int b0) {
  writeImpliedNear(it, w, b0, b0 + kLanes - 1);
  const unsigned wins = bits(g.key < load(b.key + b0));
  if (wins == kAllLanes) {
    place(b, g, dPx, i, k, size_t(b0));
    it.touched.push_back(b0 - 1);
    it.touched.push_back(b0 + kLanes - 1);
  } else if (wins != 0) {
    return false;
  }
  w.prevOnTop = false;
  return true;
}

// Implied chains go in whole groups (the loop stays on its group grid). After one, the loop
// writes its right margin, kMarginGroups groups; it implies at least kMinImpliedGroups.
inline constexpr int kMarginGroups = (kChainMargin + kLanes - 1) / kLanes;
static_assert(kMarginGroups * kLanes >= kChainMargin);
inline constexpr int kMinImpliedGroups = (kMinImpliedPx + kLanes - 1) / kLanes;

// Lanes of the group from j with parallax d exactly and (unless AllScattered) a finite key.
template <bool AllScattered>
S3D_TARGET inline I chainLanes(const float* dPx, const float* key, int j, F d) {
  I ok = load(dPx + j) == d;
  if constexpr (!AllScattered) ok &= load(key + j) < splat(kEmptyKey);
  return ok;
}

// How many whole groups from pixel i (at most maxGroups) have parallax d and finite keys.
template <bool AllScattered>
S3D_TARGET int chainGroups(const float* dPx, const float* key, int i, int maxGroups, float d) {
  const F dv = splat(d);
  auto fits = [&](int j) S3D_TARGET { return chainLanes<AllScattered>(dPx, key, j, dv); };
  int m = 0;
  for (; m + 4 <= maxGroups; m += 4, i += 4 * kLanes)  // chains are long: four groups per test
    if (!all(fits(i) & fits(i + kLanes) & fits(i + 2 * kLanes) & fits(i + 3 * kLanes))) break;
  for (; m < maxGroups; ++m, i += kLanes)
    if (!all(fits(i))) break;
  return m;
}

// With pixel i - 1 on `top`, the kChainMargin bins up to top written as one chain by the
// caller (the chain's left margin): the whole groups that follow with pixel i - 1's parallax,
// all but the last kMarginGroups of them (the right margin, which the caller writes next, as
// the groups landing right above the new top), as one implied chain. Returns the pixels it
// took (0: none).
template <bool AllScattered>
S3D_TARGET int implyChain(ItemBuffer& it, const Walk& w, int top, const float* dPx, const float* key,
                          int i, int srcWidth, float k, int bins) {
  constexpr int kMinGroups = kMinImpliedGroups + kMarginGroups;
  // The right margin's last bin stays below the last bin (its right pair exists).
  const int maxGroups = std::min((srcWidth - i) / kLanes, (bins - 2 - top) / kLanes);
  if (maxGroups < kMinGroups) return 0;
  const float d = dPx[i - 1];
  int m = chainGroups<AllScattered>(dPx, key, i, maxGroups, d);
  if (m < kMinGroups) return 0;
  const float s = k * d;
  // Pixel p lands at p + origin + s rounded once, and the exact sums of the chain share their
  // fraction: as p grows by one its bin grows by one, or by two where the rounding (coarser as
  // x grows, x > 0 here) starts to carry into the next integer, after which it stays one
  // ahead. So the groups whose last pixel lands where a chain would put it are a prefix: the
  // chain ends before the first that does not (almost always none; else found by bisection).
  auto onChain = [&](int groups) S3D_TARGET {
    return floorToInt(float(i + kLanes * groups - 1) + w.origin + s) + 1 == top + kLanes * groups;
  };
  if (!onChain(m)) {
    int good = 0;  // onChain(good) holds (trivially for 0), onChain(m) does not
    while (m - good > 1) {
      const int mid = (good + m) / 2;
      (onChain(mid) ? good : m) = mid;
    }
    m = good;
    if (m < kMinGroups) return 0;
  }
  const int n = kLanes * (m - kMarginGroups);
  it.implied.push_back({top + 1, top + n, i, s});
  return n;
}

// The vector loop of scatterRow from pixel i >= 1; returns where it stopped.
template <bool AllScattered>
S3D_TARGET int scatterGroups(ItemBuffer& it, Walk& w, const float* dPx, const float* key, int i,
                             int srcWidth, float k, float origin, float hi, int bins) {
  const Bins b = binsOf(it);
  const bool imply = w.imply;  // a local: the loop's byte stores (classes) could alias w
  while (i + kLanes <= srcWidth) {
    if (w.prevOnTop) {  // groups continuing the run on top
      const int toBin = w.top + 1 - i;  // pixel p goes to bin p + toBin
      const int end = i + kLanes * std::min((srcWidth - i) / kLanes, (bins - 1 - w.top) / kLanes);
      I expect = iotaI() + (w.top + 1);
      // The bins up to top that this loop placed with their left pairs `same`: a chain's left
      // margin once kChainMargin. A chain sets it to kAfterChain, so that its right margin (the
      // next kMarginGroups groups) is written before the next scan, which comes one group later
      // (a chain ends where its parallax does: a scan right at its margin's end finds nothing).
      constexpr int kAfterChain = -kLanes;
      static_assert(kAfterChain + (kMarginGroups - 1) * kLanes < kChainMargin, "a scan in a margin");
      int sameRun = 0;
      for (; i < end; i += kLanes, expect += kLanes) {
        const Group g = land(dPx, key, i, k, origin, hi);
        if (fitting<AllScattered>(g, expect) != kAllLanes) break;
        sameRun = place(b, g, dPx, i, k, size_t(i + toBin)) == kAllLanes ? sameRun + kLanes : 0;
        if (imply && sameRun >= kChainMargin) {
          const int taken =
              implyChain<AllScattered>(it, w, i + toBin + kLanes - 1, dPx, key, i + kLanes, srcWidth, k, bins);
          if (taken > 0) {
            i += taken, expect += taken;
            sameRun = kAfterChain;
          }
        }
      }
      w.top = i + toBin - 1;
      if (i + kLanes > srcWidth) break;
    }
    // The group that stopped it: its leading lanes as a block (after a gap, or up to a
    // rounding hole or an overlap; the next group starts after them), all lanes depth-tested
    // at once, else the lanes before the first one landing above `top` through the walk (at
    // least one; the next group starts at that lane).
    const Group g = land(dPx, key, i, k, origin, hi);
    const int b0 = g.bin[0];
    const unsigned consecutive = fitting<AllScattered>(g, iotaI() + b0);
    const int n = blockLanes(w, b0, consecutive, kLanes, bins);
    if (n > 0) {
      if (!(b0 == w.top + 1 && w.prevOnTop)) openGap(it, w, b0);
      place(b, g, dPx, i, k, size_t(b0));
      w.top = b0 + n - 1;
      w.prevOnTop = true;
      i += n;
    } else if (consecutive == kAllLanes && b0 >= 1 && b0 + kLanes - 1 <= w.top &&
               depthTest(it, w, b, g, dPx, i, k, b0)) {
      i += kLanes;
    } else {
      float xs[kLanes], ss[kLanes];
      int32_t bs[kLanes];
      store(xs, g.x);
      store(ss, g.s);
      store(bs, g.bin);
      const unsigned above = bits(g.bin > splat(int32_t(w.top)));
      const int m = std::max(1, above != 0 ? std::countr_zero(above) : kLanes);
      placeLanes(it, w, dPx, key, i, k, xs, ss, bs, bins, m);
      i += m;
    }
  }
  return i;
}

// The instantiations for the dispatch (one function pointer type per AllScattered).
inline constexpr auto scatterGroupsAllScattered = &scatterGroups<true>;
inline constexpr auto scatterGroupsChecked = &scatterGroups<false>;

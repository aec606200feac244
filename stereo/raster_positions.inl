// The vector loop of positionsRange (raster.cpp), kLanes pixels at a time, compiled once per
// instruction set (stereo/simd/for_each_isa.h). Lane for lane the selects of the scalar loop
// there, so every width gives the same bits.

// The slope across pixel j's right pair (j, j + 1): 1 without a link (the division of an
// unlinked, possibly stale pair is masked).
S3D_TARGET inline float rightSlope(const PositionInputs& in, int j) {
  return in.link[j] != 0.f ? (in.oldX[j + 1] - in.oldX[j]) / (in.newX[j + 1] - in.newX[j]) : 1.f;
}

// srcX of pixels [x, x1) in whole vectors; returns where it stopped and adds the occupied
// pixels among them to `occupied`.
S3D_TARGET int positions(float* srcX, const PositionInputs& in, int x, int x1, int& occupied) {
  if (x + kLanes > x1) return x;
  const float* n = in.newX;
  const float* o = in.oldX;
  const float* key = in.key;
  const float* link = in.link;
  const F inf = splat(kEmptyKey), half = splat(0.5f), zero = splat(0.f), one = splat(1.f);
  const F step = splat(float(kLanes));
  F c = splat(float(x)) + (iotaF() + half);  // pixel centers, exact up to 2^23
  // A pixel's left pair is the previous pixel's right one: the right slopes shifted by one
  // lane, the last lane carried from vector to vector (it starts as pixel x - 1's).
  F gBefore = splat(rightSlope(in, x - 1));
  I count = splat(int32_t(0));
  for (; x + kLanes <= x1; x += kLanes, c += step) {
    const F n0 = load(n + x), nP = load(n + x + 1);
    const F o0 = load(o + x), oP = load(o + x + 1);
    const F k0 = load(key + x), kP = load(key + x + 1);
    const F l0 = load(link + x);
    const I left = n0 > c;  // bracket (x - 1, x) rather than (x, x + 1)
    const F gR = select(l0 != zero, (oP - o0) / (nP - n0), one);
    const F gL = shiftInLast(gBefore, gR);
    gBefore = gR;
    const F vOwn = o0 + (c - n0) * select(left, gL, gR);
    // nP >= x + 1 for an item: its footprint covers c only at nP == x + 1 exactly.
    const I otherWins = ~left & (l0 == zero) & (nP <= c + half) & (kP < k0);
    const F v = select(otherWins, oP - half, vOwn);
    const I occ = k0 < inf;
    store(srcX + x, select(occ, v, half));
    count -= occ;  // -1 per occupied lane
  }
  occupied += sum(count);
  return x;
}

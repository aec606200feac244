#include "render/raster/clip.h"

#include <cassert>
#include <utility>

namespace s3d::raster {

namespace {

// Signed distance to plane k (>= 0 inside), linear in the vertex.
double planeDistance(const ClipVertex& v, const ClipPlanes& p, int k) {
  switch (k) {
    case 0: return v.w - p.nearW;
    case 1: return p.guardX * v.w - v.x;
    case 2: return p.guardX * v.w + v.x;
    case 3: return p.guardY * v.w - v.y;
    default: return p.guardY * v.w + v.y;
  }
}
constexpr int kPlaneCount = 5;

ClipVertex intersect(const ClipVertex& in, double dIn, const ClipVertex& out, double dOut, bool nearPlane,
                     double nearW) {
  const double t = dIn / (dIn - dOut);  // in [0, 1): dIn >= 0 > dOut
  const float tf = float(t);
  ClipVertex r;
  r.x = in.x + t * (out.x - in.x);
  r.y = in.y + t * (out.y - in.y);
  // On the near plane w is exactly nearW (rounding could leave it a hair in front or behind).
  r.w = nearPlane ? nearW : in.w + t * (out.w - in.w);
  r.position = in.position + tf * (out.position - in.position);
  r.normal = in.normal + tf * (out.normal - in.normal);
  r.uv = in.uv + tf * (out.uv - in.uv);
  return r;
}

}  // namespace

bool insideClipPlanes(const ClipVertex v[3], const ClipPlanes& planes) {
  bool inside = true;
  for (int i = 0; i < 3; ++i) {
    const double gx = planes.guardX * v[i].w, gy = planes.guardY * v[i].w;
    inside &= v[i].w >= planes.nearW && v[i].x <= gx && -v[i].x <= gx && v[i].y <= gy && -v[i].y <= gy;
  }
  return inside;
}

int clipTriangle(ClipVertex out[kMaxClipVertices], const ClipVertex v[3], const ClipPlanes& planes) {
  ClipVertex bufA[kMaxClipVertices], bufB[kMaxClipVertices];
  ClipVertex* src = bufA;
  ClipVertex* dst = bufB;
  int n = 3;
  for (int i = 0; i < 3; ++i) src[i] = v[i];
  for (int k = 0; k < kPlaneCount && n > 0; ++k) {
    double d[kMaxClipVertices];
    bool anyOut = false;
    for (int i = 0; i < n; ++i) {
      d[i] = planeDistance(src[i], planes, k);
      anyOut |= d[i] < 0;
    }
    if (!anyOut) continue;
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;  // edge src[i] -> src[j]
      const bool inI = d[i] >= 0, inJ = d[j] >= 0;
      if (inI) dst[m++] = src[i];
      if (inI != inJ) {
        dst[m++] = inI ? intersect(src[i], d[i], src[j], d[j], k == 0, planes.nearW)
                       : intersect(src[j], d[j], src[i], d[i], k == 0, planes.nearW);
      }
      assert(m <= kMaxClipVertices);
    }
    n = m < 3 ? 0 : m;
    std::swap(src, dst);
  }
  for (int i = 0; i < n; ++i) out[i] = src[i];
  return n;
}

}  // namespace s3d::raster

#include "stereo/squeeze.h"

namespace s3d {
namespace {

// The pairs of a row of `ch` channels; Ch > 0 names the count at compile time, so that the
// pairs' loads vectorize (Ch = 0: ch at run time).
template <int Ch>
void squeezePairs(const float* __restrict in, float* __restrict out, int pairs, int ch) {
  const int n = Ch > 0 ? Ch : ch;
  for (int j = 0; j < pairs; ++j)
    for (int c = 0; c < n; ++c) out[j * n + c] = (in[2 * j * n + c] + in[(2 * j + 1) * n + c]) * 0.5f;
}

}  // namespace

void squeezeColumnPairs(const float* in, float* out, int cols, int ch) {
  const int pairs = cols / 2;
  switch (ch) {
    case 1: squeezePairs<1>(in, out, pairs, ch); break;
    case 3: squeezePairs<3>(in, out, pairs, ch); break;
    case 4: squeezePairs<4>(in, out, pairs, ch); break;
    default: squeezePairs<0>(in, out, pairs, ch);
  }
  if (cols % 2)
    for (int c = 0; c < ch; ++c) out[pairs * ch + c] = in[(cols - 1) * ch + c];
}

void averageRows(const float* a, const float* b, float* out, int n) {
  for (int i = 0; i < n; ++i) out[i] = (a[i] + b[i]) * 0.5f;
}

}  // namespace s3d

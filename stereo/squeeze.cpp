#include "stereo/squeeze.h"

namespace s3d {
namespace {

// One channel count known at compile time, so that the pairs' loads vectorize.
template <int Ch>
void squeezePairs(const float* __restrict in, float* __restrict out, int pairs) {
  for (int j = 0; j < pairs; ++j)
    for (int c = 0; c < Ch; ++c) out[j * Ch + c] = (in[2 * j * Ch + c] + in[(2 * j + 1) * Ch + c]) * 0.5f;
}

}  // namespace

void squeezeColumnPairs(const float* in, float* out, int cols, int ch) {
  const int pairs = cols / 2;
  switch (ch) {
    case 1: squeezePairs<1>(in, out, pairs); break;
    case 3: squeezePairs<3>(in, out, pairs); break;
    case 4: squeezePairs<4>(in, out, pairs); break;
    default:
      for (int j = 0; j < pairs; ++j)
        for (int c = 0; c < ch; ++c) out[j * ch + c] = (in[2 * j * ch + c] + in[(2 * j + 1) * ch + c]) * 0.5f;
  }
  if (cols % 2)
    for (int c = 0; c < ch; ++c) out[pairs * ch + c] = in[(cols - 1) * ch + c];
}

void averageRows(const float* a, const float* b, float* out, int n) {
  for (int i = 0; i < n; ++i) out[i] = (a[i] + b[i]) * 0.5f;
}

}  // namespace s3d

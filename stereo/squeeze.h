#pragma once
// The half-resolution squeeze of frame packing, one row or one pair of rows at a time: the
// pixels of each pair averaged, an odd last one copied. sideBySide and topBottom squeeze
// whole eyes with it; the reprojector squeezes each eye row as it is made (so that a half
// side-by-side frame never stores its full-width eyes) with the same arithmetic, bit for bit.

namespace s3d {

// Pixels of a squeezed row of `cols` pixels: ceil(cols / 2).
inline int squeezedWidth(int cols) { return (cols + 1) / 2; }

// out[j] = (in[2j] + in[2j+1]) * 0.5 per channel (`ch` interleaved floats a pixel), for the
// squeezedWidth(cols) output pixels; an odd last input pixel is copied.
void squeezeColumnPairs(const float* in, float* out, int cols, int ch);

// out[i] = (a[i] + b[i]) * 0.5 for i < n: two rows into one.
void averageRows(const float* a, const float* b, float* out, int n);

}  // namespace s3d

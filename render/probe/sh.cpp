// Order-3 SH basis, projection of a directional light and the irradiance convolution
// (Ramamoorthi & Hanrahan 2001, "An Efficient Representation for Irradiance Environment Maps";
// constants and signs as DirectXMath's sh_eval_basis_2, docs/renderer.md section 1).
#include "render/probe/sh.h"

#include <cmath>

namespace s3d {
namespace {

constexpr float kY0 = 0.282094791773878f;
constexpr float kY1 = 0.488602511902920f;
constexpr float kY2 = 1.092548430592079f;
constexpr float kY6 = 0.315391565252520f;
constexpr float kY8 = 0.546274215296040f;

}  // namespace

void shBasis(float y[kShCount], const cv::Vec3f& d) {
  const float x = d[0], yy = d[1], z = d[2];
  y[0] = kY0;
  y[1] = -kY1 * yy;
  y[2] = kY1 * z;
  y[3] = -kY1 * x;
  y[4] = kY2 * x * yy;
  y[5] = -kY2 * yy * z;
  y[6] = kY6 * (3 * z * z - 1);
  y[7] = -kY2 * x * z;
  y[8] = kY8 * (x * x - yy * yy);
}

Sh9 shConstant(const cv::Vec3f& radiance) {
  Sh9 s;
  s.c[0] = radiance * float(2 * std::sqrt(CV_PI));
  return s;
}

void shAddDirectional(Sh9& radiance, const cv::Vec3f& toLight, const cv::Vec3f& irradiance) {
  float y[kShCount];
  shBasis(y, toLight);
  for (int i = 0; i < kShCount; ++i) radiance.c[i] += irradiance * y[i];
}

Sh9 shIrradianceFromRadiance(const Sh9& radiance) {
  const float a[3] = {float(CV_PI), float(2 * CV_PI / 3), float(CV_PI / 4)};
  Sh9 e;
  for (int i = 0; i < kShCount; ++i) e.c[i] = radiance.c[i] * a[shBand(i)];
  return e;
}

// The hot loops (per pixel) use the 27 floats directly: cv::Vec's generic arithmetic is slow.
cv::Vec3f shEvaluate(const Sh9& sh, const cv::Vec3f& n) {
  float y[kShCount];
  shBasis(y, n);
  const float* c = sh.c[0].val;
  float r = 0, g = 0, b = 0;
  for (int i = 0; i < kShCount; ++i) {
    r += c[3 * i] * y[i];
    g += c[3 * i + 1] * y[i];
    b += c[3 * i + 2] * y[i];
  }
  return {r, g, b};
}

void shAccumulate(Sh9& acc, const Sh9& s, float w) {
  float* a = acc.c[0].val;
  const float* b = s.c[0].val;
  for (int i = 0; i < 3 * kShCount; ++i) a[i] += b[i] * w;
}

Sh9 shScaled(const Sh9& s, float w) {
  Sh9 r;
  shAccumulate(r, s, w);
  return r;
}

}  // namespace s3d

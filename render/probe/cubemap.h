#pragma once
// Cubemaps: what a probe capture renders (six 90-degree views at one point) and what a volume's
// environment map holds for reflections. Face k is the image of a Camera looking along
// cubeFace(k).forward with up cubeFace(k).up (right = forward x up), so texel (i, j) of a face of
// N x N looks along forward + s right - t up with s = 2(i + 0.5)/N - 1, t = 2(j + 0.5)/N - 1
// (the renderer's own pixel-center convention); faces in D3D's order +X, -X, +Y, -Y, +Z, -Z.

#include <opencv2/core.hpp>

#include <array>

#include "render/probe/sh.h"

namespace s3d {

struct CubeFace {
  cv::Vec3d forward, up;
};
const CubeFace& cubeFace(int face);  // face in [0, 6)

struct Cubemap {
  int size = 0;                   // N: each face is N x N
  std::array<cv::Mat, 6> faces;   // CV_32FC3 linear radiance
};

// Allocates six N x N faces (contents undefined).
void allocateCubemap(Cubemap& c, int size);

// The unit direction through the center of texel (i, j) of `face`.
cv::Vec3f cubeTexelDirection(int face, int size, int i, int j);

// The exact solid angle of texel (i, j) of an N x N face (Filament CubemapUtils::solidAngle):
// with A(x, y) = atan2(xy, sqrt(x^2 + y^2 + 1)), the four corner terms. Sums to 4 pi over the cube.
double cubeTexelSolidAngle(int size, int i, int j);

// The face and texel a direction falls in (d need not be unit; must be non-zero and finite).
struct CubeTexel {
  int face, i, j;
};
CubeTexel cubeTexelOf(int size, const cv::Vec3f& d);

// Nearest-texel radiance along d.
cv::Vec3f sampleCubemap(const Cubemap& c, const cv::Vec3f& d);

// The radiance SH of a cubemap: L_i = sum over texels L Y_i(texel direction) dOmega(texel).
// Faces in parallel, each summed in double in row order, then added in face order: the same
// bits for any thread count.
Sh9 projectCubemap(const Cubemap& c);

// The slow reference: the integral over the sphere in spherical coordinates (midpoint rule,
// `steps` x 2 `steps` cells of d(cos theta) x d(phi)), each direction looked up with
// sampleCubemap. Independent of the texel geometry and solid angles of projectCubemap.
Sh9 projectCubemapReference(const Cubemap& c, int steps);

}  // namespace s3d

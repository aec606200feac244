#pragma once
// Procedural albedo textures, band-limited by the pixel footprint so that they do not alias:
// the synthesized eyes are compared with true eye renders at >= 45 dB on a diffuse textured
// scene, and an aliased texture would differ between the two views by more than that.
//
// Filter: a tent of half-width `footprint` (a box of the footprint's width applied twice: area
// sampling over the pixel, then the linear reconstruction of its neighbours), evaluated in
// closed form for checker and stripes: the second antiderivative of the square wave is a
// periodic piecewise quadratic, so the tent-filtered wave is its second difference over
// the footprint. Its response at Nyquist is 0.41 (a box's is 0.64) and it falls as 1/f^2.
// Noise is a sum of gradient-noise octaves (Perlin, "Improving noise", SIGGRAPH 2002); octaves
// whose cell is under four footprints fade out (to their mean, 0), so a footprint far larger
// than the texture returns the average of the two colours, as every filtered texture must.
// Deterministic: integer hashes of lattice coordinates and the seed, no global state.

#include "render/scene/scene.h"

#include <opencv2/core.hpp>

namespace s3d {

// The albedo (linear RGB) at uv (metres) seen through a pixel whose footprint on the surface
// is `footprintM` metres wide (>= 0; 0 = point sample). For a pixel at planar depth z seeing
// the surface at angle theta from its normal, the footprint's long axis is about
// z / (focalPx * cos(theta)) (clamp cos away from 0); the filter is isotropic, so pass that
// longer axis and grazing surfaces blur rather than alias. uv and footprint in the same units. Equals (1 - mix) * colorA + mix * colorB
// with mix = textureMix(...).
cv::Vec3f albedoAt(const ProceduralTexture& tex, cv::Vec2f uv, float footprintM);

// The filtered share of colorB at uv, in [0, 1] (0 for Solid).
float textureMix(const ProceduralTexture& tex, cv::Vec2f uv, float footprintM);

// The square wave that is +1 on [0, period) and -1 on [period, 2*period), filtered by a tent of
// half-width halfWidth (>= 0; below period * 1e-4 it is point sampled). In [-1, 1]; accurate
// to a few float ulps of 1 for any halfWidth (no cancellation for narrow footprints).
float filteredSquareWave(float x, float period, float halfWidth);

}  // namespace s3d

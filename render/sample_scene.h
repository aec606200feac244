#pragma once
// The bundled sample frame: an analytic scene (textured ground plane, a back wall, spheres at
// known depths) ray-cast exactly, from the center camera or from either true eye, so that
// reprojection can be checked against a real second view before the full renderer exists.
// Camera model = the parallax model of docs/parallax.md: an eye at offset k*b along x keeps a
// parallel axis and shifts its sensor so that the plane z = convergence has zero parallax.
//
// Scene space: metres, x right, y up, the camera looks down +z (image y goes down). Shading is
// Lambert (one sun + constant sky ambient, analytic sphere shadows) and nothing depends on
// the view direction, so a true eye and a reprojection agree wherever both see a surface.

#include <opencv2/core.hpp>

#include <span>

namespace s3d {

struct SampleCamera {
  int width = 960;            // output width, pixels (without overscan)
  int height = 540;
  int overscanPx = 0;         // extra columns rendered on each side (same focal length)
  double fovDeg = 60;         // horizontal field of view of `width`
  double interaxial = 0.065;  // b, scene units (metres)
  double convergence = 6.0;   // z_c, metres (> 0; inf = parallel rig)
  double eyeK = 0;            // eye offset in interaxials: 0 center, -0.5 left, +0.5 right
  int samplesPerAxis = 4;     // supersampling (n x n stratified samples per pixel, box filter)
};

struct SampleFrame {
  cv::Mat color;  // CV_32FC4 linear RGBA (alpha 1), (width + 2*overscan) x height
  cv::Mat depth;  // CV_32F planar depth z of the first hit at the pixel center; +inf for sky
};

// Renders the sample scene from `cam`. Rows in parallel; each pixel depends only on its
// coordinates, so the result is bit-identical for any thread count, and the central `width`
// columns of an overscanned render equal the render without overscan.
// Throws std::invalid_argument for a camera outside its documented ranges.
SampleFrame renderSampleScene(const SampleCamera& cam);

// A camera ray. dir.z == 1, so the ray parameter at a hit is its planar depth z.
struct SampleRay {
  cv::Vec3d origin;  // the eye: (eyeK * interaxial, 0, 0)
  cv::Vec3d dir;
};

// The ray of eye `cam.eyeK` through image point (xPx, yPx) of the full (overscanned) image;
// pixel (px, py) covers [px, px+1) x [py, py+1), so its center is (px + 0.5, py + 0.5).
// f = (width/2)/tan(fov/2), cx = (width + 2*overscan)/2, cy = height/2, and
// dir = ((xPx - cx - f*k*b/z_c)/f, -(yPx - cy)/f, 1).
SampleRay sampleCameraRay(const SampleCamera& cam, double xPx, double yPx);

// The scene's analytic geometry, for tests and documentation (metres, camera space).
inline constexpr double kSampleGroundY = -1.6;     // ground plane y; infinite
inline constexpr double kSampleWallZ = 25.0;       // back wall plane z, facing the camera
inline constexpr double kSampleWallHalfWidth = 9;  // the wall spans |x| <= this
inline constexpr double kSampleWallTopY = 3.8;     // and kSampleGroundY <= y <= this

struct SampleSphere {
  cv::Vec3d center;  // metres
  double radius;     // metres
  cv::Vec3d albedo;  // linear RGB base color of its procedural texture
};
std::span<const SampleSphere> sampleSpheres();

}  // namespace s3d

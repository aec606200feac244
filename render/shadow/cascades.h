#pragma once
// Cascaded shadow maps for the dynamic casters (docs/renderer.md section 5): the view
// frustum up to a reduced shadow distance cut into slices by the practical split scheme
// [PSSM], z_i = lambda n (f/n)^(i/N) + (1 - lambda)(n + (f - n) i/N), each slice fitted with a
// bounding sphere and a texel-snapped orthographic map [MSS]. Beyond the shadow distance a
// receiver gets no dynamic shadow.

#include <span>
#include <vector>

#include "render/camera/camera.h"
#include "render/shadow/shadow_map.h"

namespace s3d {

struct CascadeSettings {
  int count = 2;                 // cascades (>= 1)
  double shadowDistanceM = 60;   // f of the split scheme: far end of the last cascade, planar depth
  double lambda = 0.7;           // log/uniform blend of the split scheme, [0, 1]
  int resolution = 1024;         // texels per side of each cascade's map
  ShadowBias bias;
};

struct Cascades {
  std::vector<double> splits;    // count + 1 planar depths, splits[0] = near, splits[count] = shadow distance
  std::vector<ShadowMap> maps;   // one per cascade
  ShadowBias bias;
};

// The split depths for a camera from nearZ to farZ (0 < nearZ < farZ): count + 1 values,
// strictly increasing, first nearZ and last farZ.
std::vector<double> cascadeSplits(double nearZ, double farZ, int count, double lambda);

// Fits the cascades to `cam`'s frustum (its full width, overscan included; padded by the
// interaxial so the true eyes are covered by the center's cascades) and renders `casters`
// into them. `out`'s maps are reused when their resolution matches.
// Throws std::invalid_argument for a count < 1, resolution < 1, shadow distance <= near or a
// lambda outside [0, 1].
void buildCascades(Cascades& out, const Camera& cam, const cv::Vec3d& toSun, std::span<const DrawItem> casters,
                   const CascadeSettings& settings);

// The cascade a receiver at planar depth z falls in, or -1 beyond the last (or for +inf / NaN).
int cascadeIndex(const Cascades& c, float viewDepth);

// Sun visibility from the dynamic casters at world point p (normal n, planar depth z): the
// PCF test in its cascade, 1 outside all cascades.
float cascadeVisibility(const Cascades& c, const cv::Vec3f& p, const cv::Vec3f& n, float viewDepth);

}  // namespace s3d

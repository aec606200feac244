// Probe captures shade what they see with the sun's shadows of the static casters, so a probe
// under a roof sees the shadowed ground below it, not sunlit ground.
#include <gtest/gtest.h>

#include "render/probe/probe_bake.h"
#include "render/scene/clip_parser.h"

namespace s3d {
namespace {

// A 200 m ground, optionally a 40 m square roof 3 m up, and one probe (a single-point volume)
// 1.5 m above the ground under the roof's middle.
Scene roofClip(bool roof) {
  const std::string roofInstance =
      R"(, {"name": "roof", "primitive": {"type": "box", "size": [40, 40, 0.2]}, "material": "grey",
            "transform": {"translate": [0, 0, 3]}})";
  return parseClip(R"({
    "frames": {"first": 0, "last": 0, "fps": 24},
    "render": {"width": 64, "height": 36},
    "camera": {"fov": 60, "near": 0.1, "far": 500, "path": {"type": "fixed", "position": [0, -30, 5], "lookAt": [0, 0, 1]}},
    "sun": {"direction": [0.3, -0.5, 0.8], "color": [1, 0.9, 0.8], "intensity": 3},
    "sky": {"zenith": [0.2, 0.4, 0.8], "horizon": [0.7, 0.8, 0.9], "intensity": 1},
    "materials": [{"name": "grey", "albedo": [0.5, 0.5, 0.5]}],
    "instances": [{"name": "ground", "primitive": {"type": "plane", "size": [200, 200]}, "material": "grey"})" +
                       (roof ? roofInstance : std::string()) + R"(],
    "probes": {"faceSize": 16, "dering": false,
               "volumes": [{"name": "p", "center": [0, 0, 1.5], "size": [1, 1, 1], "probes": [1, 1, 1]}]}
  })",
                   roof ? "roof.json" : "open.json");
}

// The probe's irradiance on a normal facing straight down: what it sees of the ground.
cv::Vec3f downwardIrradiance(bool roof) {
  const Scene scene = roofClip(roof);
  const ProbeField field = bakeProbeField(scene, buildMeshes(scene));
  return shEvaluate(field.baked[0].sh[size_t(ProbeSet::Indirect)][0], {0, 0, -1});
}

// Facing down, the probe sees ground of radiance rho E / pi over its whole lower hemisphere,
// so E_down = rho E_ground. Open: E_ground = E_sky + E_sun cos = pi * 0.4 + 3 * 0.9 * 0.808
// (green; the shading's sky on an up-facing surface is pi * zenith), E_down = 1.72. Under the
// roof the ground the probe sees is in the roof's shadow out to 18 m (85 degrees from the nadir:
// 1 - sin^2 85 = 0.7% of the cosine lobe sees sunlit ground beyond), so E_ground = E_sky: a
// share of 1.257 / (1.257 + 2.179) = 0.366. The order-3 SH adds at most about 0.06: its cosine
// lobe weighs directions at the horizon by 3/32 (the true lobe by 0), and there, within 5
// degrees, the probe sees bright sky (radiance 0.8) above and sunlit ground below:
// 2 pi sin 5 * 3/32 * 0.8 / 1.72 = 0.024 for the sky band alone (0.400 measured). A capture
// without shadows saw sunlit ground under the roof as well: a share of 1.02.
TEST(ProbeCapture, ProbeUnderARoofSeesTheRoofsShadowOnTheGround) {
  const cv::Vec3f open = downwardIrradiance(false), roofed = downwardIrradiance(true);
  EXPECT_NEAR(open[1], 1.72, 0.02);
  const double share = roofed[1] / open[1];
  EXPECT_GT(share, 0.366 - 0.02);
  EXPECT_LT(share, 0.366 + 0.06);
}

}  // namespace
}  // namespace s3d

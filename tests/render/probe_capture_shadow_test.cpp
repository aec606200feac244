// Probe captures shade what they see with the sun's shadows of the static casters, so a probe
// under a roof sees the shadowed ground below it, not sunlit ground.
#include <gtest/gtest.h>

#include "render/probe/probe_bake.h"
#include "small_clip.h"

namespace s3d {
namespace {

// A 200 m ground, optionally a 40 m square roof 3 m up, and one probe (a single-point volume)
// 1.5 m above the ground under the roof's middle.
Scene roofClip(bool roof) {
  const std::string ground = R"({"name": "ground", "primitive": {"type": "plane", "size": [200, 200]}, "material": "m"})";
  const std::string roofBox = R"(, {"name": "roof", "primitive": {"type": "box", "size": [40, 40, 0.2]}, "material": "m",
                                    "transform": {"translate": [0, 0, 3]}})";
  return testing::smallClip(ground + (roof ? roofBox : ""),
                            R"("probes": {"faceSize": 16, "dering": false, "volumes": [{"name": "p", "center": [0, 0, 1.5],
                                          "size": [1, 1, 1], "probes": [1, 1, 1]}]})");
}

// The probe's irradiance on a normal facing straight down: what it sees of the ground.
cv::Vec3f downwardIrradiance(bool roof) {
  const Scene scene = roofClip(roof);
  const ProbeField field = bakeProbeField(scene, buildMeshes(scene));
  return shEvaluate(field.baked[0].sh[size_t(ProbeSet::Indirect)][0], {0, 0, -1});
}

// Facing down, the probe sees ground of radiance rho E / pi over its whole lower hemisphere,
// so E_down = rho E_ground. Open: E_ground = E_sky + E_sun cos = pi * 0.4 + 3 * 0.941 (green;
// the shading's sky on an up-facing surface is pi * zenith), E_down = 0.5 * 4.08 = 2.04. Under
// the roof the ground the probe sees is in the roof's shadow out to 19 m (85 degrees from the
// nadir: 1 - sin^2 85 = 0.7% of the cosine lobe sees sunlit ground beyond), so E_ground = E_sky:
// a share of 1.257 / (1.257 + 2.822) = 0.308. The order-3 SH adds at most about 0.06: its cosine
// lobe weighs directions at the horizon by 3/32 (the true lobe by 0), and there, within 5
// degrees, the probe sees bright sky (radiance 0.8) above and sunlit ground below:
// 2 pi sin 5 * 3/32 * 0.8 / 2.04 = 0.020 for the sky band alone (0.342 measured in all). A
// capture without shadows saw sunlit ground under the roof as well: a share of 1.01.
TEST(ProbeCapture, ProbeUnderARoofSeesTheRoofsShadowOnTheGround) {
  const cv::Vec3f open = downwardIrradiance(false), roofed = downwardIrradiance(true);
  EXPECT_NEAR(open[1], 2.04, 0.02);
  const double share = roofed[1] / open[1];
  EXPECT_GT(share, 0.308 - 0.02);
  EXPECT_LT(share, 0.308 + 0.06);
}

}  // namespace
}  // namespace s3d

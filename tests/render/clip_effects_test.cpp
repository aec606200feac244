// The clip keys `effects` and `viewports`, parsed with errors that name the file,
// the key and the problem.
#include <gtest/gtest.h>

#include "render/frame/render_frame.h"
#include "small_clip.h"

namespace s3d {
namespace {

const char* kInstances = R"({"name": "ground", "primitive": {"type": "plane", "size": [40, 40]}, "material": "m"},
  {"name": "car", "primitive": {"type": "car"}, "material": "m", "animation": {"follow": "loop", "speed": 10}})";

std::string errorOf(const std::string& key) {
  try {
    testing::smallClip(kInstances, key);
  } catch (const ClipError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ClipEffects, ParseAndTurnOnThePostEffects) {
  const Scene s = testing::smallClip(kInstances, R"("effects": {"shadowDistance": 80, "bloom": true, "bloomThreshold": 2,
                                                            "grade": "cool", "mlaa": true, "motionBlur": true})");
  EXPECT_EQ(s.effects.shadowDistanceM, 80);
  FrameSettings f;
  applyClipEffects(f, s.effects);
  EXPECT_TRUE(f.post.bloom && f.post.grade && f.post.mlaa && f.post.motionBlur);
  EXPECT_EQ(f.post.bloomSettings.threshold, 2.0f);
  EXPECT_EQ(f.cascades.shadowDistanceM, 80);
}

TEST(ClipEffects, BadValuesNameTheKey) {
  EXPECT_NE(errorOf(R"("effects": {"grade": "sepia"})").find("small.json: effects.grade: unknown grade \"sepia\""),
            std::string::npos)
      << errorOf(R"("effects": {"grade": "sepia"})");
  EXPECT_NE(errorOf(R"("effects": {"shadowDistance": -1})").find("effects.shadowDistance: must be > 0"), std::string::npos);
  EXPECT_NE(errorOf(R"("effects": {"blom": true})").find("did you mean \"bloom\""), std::string::npos)
      << errorOf(R"("effects": {"blom": true})");
}

TEST(ClipViewports, ParseCameraPathsAndRejectBadOnes) {
  const Scene s = testing::smallClip(kInstances, R"("viewports": [{"type": "chase", "target": "car", "distance": 6, "height": 2, "lookAhead": 10},
                                                              {"type": "fixed", "position": [0, -9, 3], "lookAt": [0, 0, 0]}])");
  ASSERT_EQ(s.viewports.size(), 2u);
  EXPECT_TRUE(std::holds_alternative<ChaseCamera>(s.viewports[0]));
  EXPECT_NE(errorOf(R"("viewports": [])").find("viewports"), std::string::npos);
  EXPECT_NE(errorOf(R"("viewports": [{"type": "chase", "target": "ground", "distance": 6, "height": 2, "lookAhead": 10}])")
                .find("viewports[0].target: instance \"ground\" has no animation to chase"),
            std::string::npos)
      << errorOf(R"("viewports": [{"type": "chase", "target": "ground", "distance": 6, "height": 2, "lookAhead": 10}])");
}

}  // namespace
}  // namespace s3d

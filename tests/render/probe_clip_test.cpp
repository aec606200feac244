// The clip's `probes` key: a valid one parses into the ProbeScene it describes; a bad one is an
// error naming the file, the key path and the problem.
#include "render/scene/clip_parser.h"

#include <gtest/gtest.h>

#include <cmath>

namespace s3d {
namespace {

using nlohmann::json;

json clipWithProbes(const json& probes) {
  json c = json::parse(R"({
    "frames": {"first": 0, "last": 1, "fps": 24},
    "render": {"width": 64, "height": 36},
    "camera": {"fov": 60, "near": 0.1, "far": 100, "path": {"type": "fixed", "position": [0, -10, 2], "lookAt": [0, 0, 0]}},
    "sun": {"direction": [0, 0, 1], "color": [1, 1, 1], "intensity": 1},
    "sky": {"zenith": [0.2, 0.4, 0.8], "horizon": [0.7, 0.8, 0.9], "intensity": 1},
    "materials": [{"name": "grey", "albedo": [0.5, 0.5, 0.5]}],
    "instances": [{"name": "ground", "primitive": {"type": "plane", "size": [20, 20]}, "material": "grey"}]
  })");
  c["probes"] = probes;
  return c;
}

json validProbes() {
  return json::parse(R"({
    "faceSize": 12, "dering": false, "invalidBackFaces": 0.3, "timeAveraging": 0.6,
    "global": {"position": [0, 0, 20]},
    "volumes": [
      {"name": "hall", "center": [1, 2, 3], "size": [10, 4, 3], "rotate": {"yaw": 90}, "probes": [5, 2, 1],
       "fade": [1, 0.5, 0], "ambient": [0.1, 0.2, 0.3],
       "lights": [{"direction": [0, 0, -2], "color": [1, 0.5, 0.25], "intensity": 4}]},
      {"name": "point", "center": [0, 0, 1], "size": [2, 2, 2], "probes": [1, 1, 1], "environment": "hall"},
      {"name": "dark", "center": [0, 0, 1], "size": [2, 2, 2], "probes": [2, 2, 2], "environment": false}
    ]
  })");
}

std::string errorOf(const json& probes) {
  try {
    parseClip(clipWithProbes(probes).dump(), "clips/p.json");
  } catch (const ClipError& e) {
    return e.what();
  }
  return "";
}

TEST(ProbeClip, ParsesEveryKey) {
  const Scene s = parseClip(clipWithProbes(validProbes()).dump(), "clips/p.json");
  const ProbeScene& p = s.probes;
  EXPECT_TRUE(p.enabled);
  EXPECT_EQ(p.faceSize, 12);
  EXPECT_FALSE(p.dering);
  EXPECT_EQ(p.invalidBackFaceShare, 0.3);
  EXPECT_EQ(p.timeAveraging, 0.6);
  EXPECT_TRUE(p.globalCaptured);
  EXPECT_EQ(p.globalPosition, cv::Vec3d(0, 0, 20));
  ASSERT_EQ(p.volumes.size(), 3u);
  const ProbeVolumeDesc& h = p.volumes[0];
  EXPECT_EQ(h.probes, cv::Vec3i(5, 2, 1));
  EXPECT_EQ(h.fade, cv::Vec3d(1, 0.5, 0));
  EXPECT_NEAR(cv::norm(h.rotation * cv::Vec3d(1, 0, 0) - cv::Vec3d(0, 1, 0)), 0, 1e-12);  // yaw 90: x -> y
  ASSERT_EQ(h.directional.size(), 1u);
  EXPECT_EQ(h.directional[0].direction, cv::Vec3d(0, 0, -1));
  EXPECT_EQ(h.ambient, cv::Vec3f(0.1f, 0.2f, 0.3f));
  EXPECT_TRUE(h.environment);
  EXPECT_EQ(h.environmentOf, 0u);
  EXPECT_EQ(p.volumes[1].environmentOf, 0u);  // shares the hall's cubemap
  EXPECT_FALSE(p.volumes[2].environment);
}

TEST(ProbeClip, ClipWithoutProbesHasThemOff) {
  json c = clipWithProbes(nullptr);
  c.erase("probes");
  EXPECT_FALSE(parseClip(c.dump(), "x.json").probes.enabled);
}

TEST(ProbeClip, BadValuesNameTheKeyPath) {
  json p = validProbes();
  p["volumes"][0]["probes"][1] = 0;
  EXPECT_EQ(errorOf(p), "clips/p.json: probes.volumes[0].probes[1]: must be in [1, 256], got 0");
  p = validProbes();
  p["volumes"][1]["size"] = {2, -1, 2};
  EXPECT_EQ(errorOf(p).rfind("clips/p.json: probes.volumes[1].size", 0), 0u) << errorOf(p);
  p = validProbes();
  p["volumes"][0]["fade"] = {6, 0, 0};
  EXPECT_EQ(errorOf(p), "clips/p.json: probes.volumes[0].fade: fade 6 m on axis x exceeds half the volume's size (5 m)");
  p = validProbes();
  p["timeAveraging"] = 1;
  EXPECT_EQ(errorOf(p), "clips/p.json: probes.timeAveraging: must be in [0, 1) (the share of last frame's lighting kept), got 1");
  p = validProbes();
  p["volumes"][0]["probes"] = {2, 2};
  EXPECT_EQ(errorOf(p).rfind("clips/p.json: probes.volumes[0].probes: ", 0), 0u) << errorOf(p);
}

TEST(ProbeClip, UnknownKeysAndNamesSuggestTheClosest) {
  json p = validProbes();
  p["volumes"][0]["fades"] = 1;
  EXPECT_NE(errorOf(p).find("probes.volumes[0].fades: unknown key (did you mean \"fade\"?)"), std::string::npos) << errorOf(p);
  p = validProbes();
  p["volumes"][1]["environment"] = "hal";
  EXPECT_EQ(errorOf(p), "clips/p.json: probes.volumes[1].environment: no volume named \"hal\" (did you mean \"hall\"?)");
  p = validProbes();
  p["volumes"][1]["environment"] = "dark";
  EXPECT_EQ(errorOf(p), "clips/p.json: probes.volumes[1].environment: volume \"dark\" has no cubemap of its own to share");
  p = validProbes();
  p["volumes"][2]["name"] = "hall";
  EXPECT_EQ(errorOf(p).rfind("clips/p.json: probes.volumes[2].name: duplicate name \"hall\"", 0), 0u) << errorOf(p);
}

}  // namespace
}  // namespace s3d

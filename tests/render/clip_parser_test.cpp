// A malformed clip is a clear error naming the file, the key path and the problem; a valid one
// parses into exactly the scene it describes.
#include "render/scene/clip_parser.h"

#include "render/scene/spline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/temp_path.h"

namespace s3d {
namespace {

using nlohmann::json;

const char* kFile = "clips/x.json";

json validClip() {
  return json::parse(R"({
    "frames": {"first": 0, "last": 9, "fps": 24},
    "render": {"width": 640, "height": 360},
    "camera": {"fov": 50, "near": 0.1, "far": 900,
               "path": {"type": "chase", "target": "car", "distance": 6, "height": 2, "lookAhead": 10}},
    "sun": {"direction": [0, -3, 4], "color": [1, 0.9, 0.8], "intensity": 3},
    "sky": {"zenith": [0.2, 0.4, 0.8], "horizon": [0.7, 0.8, 0.9], "intensity": 1},
    "stereo": {"interaxial": 0.1, "convergence": 12, "dFrontPx": 40},
    "materials": [
      {"name": "grass", "albedo": {"kind": "noise", "colors": [[0.1, 0.3, 0.1], [0.2, 0.4, 0.1]], "period": 4}},
      {"name": "paint", "albedo": {"kind": "stripes", "colors": [[0.8, 0, 0], [1, 1, 1]], "period": 0.5, "axis": "v"},
       "specular": 0.5, "reflective": 0.2},
      {"name": "grey", "albedo": [0.5, 0.5, 0.5], "emissive": [2, 2, 2]}
    ],
    "splines": [{"name": "loop", "closed": true, "points": [[0, 0, 0], [50, 0, 0], [50, 50, 0], [0, 50, 0]]}],
    "instances": [
      {"name": "ground", "primitive": {"type": "plane", "size": [200, 200]}, "material": "grass"},
      {"name": "ball", "primitive": {"type": "sphere", "radius": 1.5}, "material": "grey",
       "transform": {"translate": [3, 4, 1.5], "rotate": {"axis": [0, 0, 2], "angle": 90}, "scale": 2}},
      {"name": "car", "primitive": {"type": "car"}, "material": "paint",
       "animation": {"follow": "loop", "speed": 20, "start": 5, "lateral": -2}}
    ]
  })");
}

// The message of the ClipError that parsing `clip` throws ("" if none).
std::string errorOf(const json& clip) {
  try {
    parseClip(clip.dump(), kFile);
  } catch (const ClipError& e) {
    return e.what();
  }
  return "";
}

std::string errorOfText(const std::string& text) {
  try {
    parseClip(text, kFile);
  } catch (const ClipError& e) {
    return e.what();
  }
  return "";
}

TEST(ClipParser, ParsesAValidClip) {
  const Scene s = parseClip(validClip().dump(), kFile);
  EXPECT_EQ(s.fileName, kFile);
  EXPECT_EQ(s.frames.last, 9);
  EXPECT_EQ(s.width, 640);
  EXPECT_NEAR(cv::norm(s.sun.direction - cv::Vec3d(0, -0.6, 0.8)), 0, 1e-12);  // normalized
  EXPECT_EQ(s.stereo.interaxial, 0.1);
  EXPECT_EQ(s.stereo.dFrontPx, 40);
  EXPECT_EQ(s.stereo.dBackPx, 0);  // absent = off
  ASSERT_EQ(s.materials.size(), 3u);
  EXPECT_EQ(s.materials[1].albedo.kind, TextureKind::Stripes);
  EXPECT_EQ(s.materials[1].albedo.stripeAxis, 1);
  EXPECT_EQ(s.materials[2].albedo.kind, TextureKind::Solid);
  EXPECT_EQ(s.materials[2].emissive, cv::Vec3f(2, 2, 2));
  ASSERT_EQ(s.instances.size(), 3u);
  const SceneInstance& ball = s.instances[1];
  EXPECT_EQ(ball.materialIndex, 2u);
  EXPECT_TRUE(ball.transform.axisAngle);
  EXPECT_EQ(ball.transform.axis, cv::Vec3d(0, 0, 1));
  EXPECT_EQ(ball.transform.scale, cv::Vec3d(2, 2, 2));
  EXPECT_FALSE(ball.dynamic);
  const SceneInstance& car = s.instances[2];
  EXPECT_TRUE(car.animated);
  EXPECT_TRUE(car.dynamic);
  EXPECT_EQ(car.follow.splineIndex, 0u);
  EXPECT_EQ(car.follow.lateralM, -2);
  ASSERT_TRUE(std::holds_alternative<ChaseCamera>(s.camera.path));
  EXPECT_EQ(std::get<ChaseCamera>(s.camera.path).targetIndex, 2u);
}

TEST(ClipParser, BadJsonNamesLineAndColumn) {
  const std::string text = "{\n  \"frames\": {\"first\": 0,\n    \"last\": ]\n}";
  const std::string msg = errorOfText(text);
  EXPECT_EQ(msg.rfind("clips/x.json: line 3, column 13: invalid JSON: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("unexpected ']'"), std::string::npos) << msg;
}

TEST(ClipParser, EmptyFileIsBadJson) {
  EXPECT_EQ(errorOfText("").rfind("clips/x.json: line 1, column 1: invalid JSON: ", 0), 0u);
}

TEST(ClipParser, DuplicateKeyIsAnError) {
  const std::string text = validClip().dump();
  // Repeat "fps" inside frames.
  std::string dup = text;
  dup.replace(dup.find("\"fps\":24"), 8, "\"fps\":24,\"fps\":25");
  EXPECT_EQ(errorOfText(dup), "clips/x.json: frames.fps: duplicate key");
}

TEST(ClipParser, UnknownKeyNamesPathAndSuggestion) {
  json c = validClip();
  c["instances"][0]["matrial"] = "grass";
  EXPECT_EQ(errorOf(c), "clips/x.json: instances[0].matrial: unknown key (did you mean \"material\"?)");
  json d = validClip();
  d["postfx"] = json::object();
  EXPECT_EQ(errorOf(d), "clips/x.json: postfx: unknown key");
}

TEST(ClipParser, UnknownKeyDependsOnThePrimitiveType) {
  json c = validClip();
  c["instances"][1]["primitive"]["height"] = 2;  // a sphere has no height
  EXPECT_EQ(errorOf(c), "clips/x.json: instances[1].primitive.height: unknown key");
}

TEST(ClipParser, WrongTypeNamesWhatItGot) {
  json c = validClip();
  c["sun"]["color"] = "yellow";
  EXPECT_EQ(errorOf(c), "clips/x.json: sun.color: expected an array of 3 numbers, got a string (\"yellow\")");
  json d = validClip();
  d["frames"]["last"] = 9.5;
  EXPECT_EQ(errorOf(d), "clips/x.json: frames.last: expected a whole number, got 9.5");
  json e = validClip();
  e["splines"][0]["closed"] = 1;
  EXPECT_EQ(errorOf(e), "clips/x.json: splines[0].closed: expected true or false, got the number 1");
}

TEST(ClipParser, MissingFieldNamesTheObject) {
  json c = validClip();
  c["camera"].erase("fov");
  EXPECT_EQ(errorOf(c), "clips/x.json: camera: missing required key \"fov\"");
  json d = validClip();
  d.erase("frames");
  EXPECT_EQ(errorOf(d), "clips/x.json: missing required key \"frames\"");
}

TEST(ClipParser, NegativeSizeIsAnError) {
  json c = validClip();
  c["instances"][1]["primitive"]["radius"] = -1;
  EXPECT_EQ(errorOf(c), "clips/x.json: instances[1].primitive.radius: must be > 0, got -1");
  json d = validClip();
  d["instances"][0]["primitive"]["size"] = {200, 0};
  EXPECT_EQ(errorOf(d), "clips/x.json: instances[0].primitive.size[1]: must be > 0, got 0");
}

TEST(ClipParser, OutOfRangeValuesAreErrors) {
  json c = validClip();
  c["camera"]["fov"] = 180;
  EXPECT_EQ(errorOf(c), "clips/x.json: camera.fov: must be in (0, 180) degrees, got 180");
  json d = validClip();
  d["materials"][1]["albedo"]["colors"][0][2] = 1.5;
  EXPECT_EQ(errorOf(d), "clips/x.json: materials[1].albedo.colors[0][2]: must be in [0, 1], got 1.5");
  json e = validClip();
  e["frames"]["last"] = -1;
  EXPECT_EQ(errorOf(e), "clips/x.json: frames.last: must be in [0, 100000000], got -1");
}

TEST(ClipParser, DanglingReferencesAreErrors) {
  json c = validClip();
  c["instances"][0]["material"] = "gras";
  EXPECT_EQ(errorOf(c), "clips/x.json: instances[0].material: no material named \"gras\" (did you mean \"grass\"?)");
  json d = validClip();
  d["instances"][2]["animation"]["follow"] = "track";
  EXPECT_EQ(errorOf(d), "clips/x.json: instances[2].animation.follow: no spline named \"track\"");
  json e = validClip();
  e["camera"]["path"]["target"] = "ball";
  EXPECT_EQ(errorOf(e), "clips/x.json: camera.path.target: instance \"ball\" has no animation to chase");
}

TEST(ClipParser, UnknownEnumValueListsTheChoices) {
  json c = validClip();
  c["instances"][1]["primitive"]["type"] = "sphre";
  EXPECT_EQ(errorOf(c),
            "clips/x.json: instances[1].primitive.type: unknown primitive type \"sphre\" (expected one of plane, box, "
            "sphere, cylinder, ribbon, wall, car); did you mean \"sphere\"?");
}

TEST(ClipParser, DuplicateNamesAreErrors) {
  json c = validClip();
  c["instances"][1]["name"] = "ground";
  EXPECT_EQ(errorOf(c), "clips/x.json: instances[1].name: duplicate name \"ground\" (also instances[0])");
}

TEST(ClipParser, AnimationMustStayOnAnOpenSpline) {
  json c = validClip();
  c["splines"][0]["closed"] = false;
  Spline open;
  open.name = "loop";
  for (const auto& p : c["splines"][0]["points"]) open.points.push_back({p[0], p[1], p[2]});
  const double length = buildSplineCurve(open).length;
  // The car drives 20 m/s * 9/24 s = 7.5 m during the clip.
  c["instances"][2]["animation"]["start"] = length - 8;
  EXPECT_EQ(errorOf(c), "");
  c["instances"][2]["animation"]["start"] = length - 7;
  EXPECT_EQ(errorOf(c).rfind("clips/x.json: instances[2].animation: drives off the open spline \"loop\"", 0), 0u)
      << errorOf(c);
  c["instances"][2]["animation"]["start"] = -0.1;
  EXPECT_NE(errorOf(c), "");
}

TEST(ClipParser, SweepWiderThanTheTightestBendIsAnError) {
  json c = validClip();
  c["instances"].push_back(json::parse(R"({"name": "road", "primitive": {"type": "ribbon", "spline": "loop", "width": 8},
                                            "material": "grey"})"));
  EXPECT_EQ(errorOf(c), "");
  c["instances"][3]["primitive"]["width"] = 60;  // the loop's corners bend far tighter than 30 m
  const std::string msg = errorOf(c);
  EXPECT_EQ(msg.rfind("clips/x.json: instances[3].primitive: reaches 30 m from spline \"loop\", beyond its tightest bend", 0), 0u)
      << msg;
}

TEST(ClipParser, ChaseCameraMustFitOnAClosedSpline) {
  json c = validClip();
  c["camera"]["path"]["distance"] = 60;
  c["camera"]["path"]["lookAhead"] = 60;  // together more than half of the ~190 m loop
  EXPECT_EQ(errorOf(c).rfind("clips/x.json: camera.path: distance + lookAhead must be under half the length", 0), 0u)
      << errorOf(c);
}

TEST(ClipParser, AnimatedInstanceCannotBeStatic) {
  json c = validClip();
  c["instances"][2]["dynamic"] = false;
  EXPECT_EQ(errorOf(c), "clips/x.json: instances[2].dynamic: must be true for an animated instance");
}

TEST(ClipParser, RotationIsEitherEulerOrAxisAngle) {
  json c = validClip();
  c["instances"][1]["transform"]["rotate"]["yaw"] = 10;
  EXPECT_EQ(errorOf(c), "clips/x.json: instances[1].transform.rotate: give either yaw/pitch/roll or axis/angle, not both");
}

TEST(ClipParser, CoincidentSplinePointsAreErrors) {
  json c = validClip();
  c["splines"][0]["points"][2] = {50, 0, 0};
  EXPECT_EQ(errorOf(c), "clips/x.json: splines[0].points[2]: coincides with the previous point");
}

TEST(ClipParser, LoadClipNamesAMissingFile) {
  try {
    loadClip("/nonexistent/dir/clip.json");
    FAIL() << "no error";
  } catch (const ClipError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/dir/clip.json: cannot open the clip file");
  }
}

TEST(ClipParser, LoadClipNamesTheFileInParseErrors) {
  const std::filesystem::path p = test::tempPath("s3d_clip_parser_test_bad", ".json");
  {
    std::ofstream(p) << "{\"frames\": 3}";
  }
  try {
    loadClip(p);
    FAIL() << "no error";
  } catch (const ClipError& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ": frames: expected an object, got the number 3");
  }
  std::filesystem::remove(p);
}

}  // namespace
}  // namespace s3d

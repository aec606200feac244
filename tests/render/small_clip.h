#pragma once
// A small clip for the shadow and pass tests: a fixed camera over the origin, a sun at about
// 70 degrees, one grey material "m", a 40 m square loop "loop" for animations, and the given
// instances (JSON text of the array's elements) and extra top-level keys (JSON text, may be empty).
#include <string>

#include "render/frame/render_frame.h"
#include "render/scene/clip_parser.h"

namespace s3d::testing {

inline Scene smallClip(const std::string& instances, const std::string& extraKeys = "") {
  return parseClip(R"({
    "frames": {"first": 0, "last": 3, "fps": 24},
    "render": {"width": 96, "height": 54},
    "camera": {"fov": 60, "near": 0.1, "far": 500, "path": {"type": "fixed", "position": [0, -12, 6], "lookAt": [0, 0, 0]}},
    "sun": {"direction": [0.3, -0.2, 1], "color": [1, 1, 1], "intensity": 3},
    "sky": {"zenith": [0.2, 0.4, 0.8], "horizon": [0.7, 0.8, 0.9], "intensity": 1},
    "materials": [{"name": "m", "albedo": [0.5, 0.5, 0.5]}],
    "splines": [{"name": "loop", "closed": true, "points": [[-20, -20, 0], [20, -20, 0], [20, 20, 0], [-20, 20, 0]]}],
    "instances": [)" + instances + "]" + (extraKeys.empty() ? "" : ", " + extraKeys) + "}",
                   "small.json");
}

// Frame settings with every shadow and post feature on, at a small size.
inline FrameSettings everyFeature(int width = 96, int height = 54) {
  FrameSettings s;
  s.width = width;
  s.height = height;
  s.shadows = s.staticShadows = s.lightmaps = true;
  s.post.bloom = s.post.mlaa = s.post.grade = s.post.motionBlur = true;
  return s;
}

}  // namespace s3d::testing

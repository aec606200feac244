#pragma once
// A small diffuse, textured clip for the renderer's end-to-end tests: no view-dependent
// effects, so a reprojected eye and a true eye must agree wherever both see a surface.

#include <string>

namespace s3d::test {

// Ground, a far wall, boxes and spheres at 4-20 m, checker / stripes / noise textures.
inline constexpr const char* kDiffuseClip = R"({
  "frames": {"first": 0, "last": 0, "fps": 24},
  "render": {"width": 640, "height": 360},
  "camera": {"fov": 60, "near": 0.1, "far": 500,
             "path": {"type": "fixed", "position": [0, -8, 1.7], "lookAt": [0, 10, 1.2]}},
  "sun": {"direction": [0.4, -0.5, 0.77], "color": [1, 0.95, 0.9], "intensity": 3},
  "sky": {"zenith": [0.2, 0.4, 0.8], "horizon": [0.7, 0.8, 0.9], "intensity": 1},
  "stereo": {"interaxial": 0.1, "convergence": 8},
  "materials": [
    {"name": "ground", "albedo": {"kind": "checker", "colors": [[0.2, 0.3, 0.1], [0.5, 0.45, 0.3]], "period": 1}},
    {"name": "wall", "albedo": {"kind": "stripes", "colors": [[0.6, 0.2, 0.1], [0.8, 0.8, 0.7]], "period": 0.8, "axis": "u"}},
    {"name": "stone", "albedo": {"kind": "noise", "colors": [[0.2, 0.2, 0.25], [0.7, 0.65, 0.6]], "period": 1.5, "octaves": 4, "seed": 7}}
  ],
  "instances": [
    {"name": "ground", "primitive": {"type": "plane", "size": [80, 80]}, "material": "ground"},
    {"name": "wall", "primitive": {"type": "box", "size": [40, 1, 8]}, "material": "wall",
     "transform": {"translate": [0, 20, 4]}},
    {"name": "box1", "primitive": {"type": "box", "size": [1.5, 1.5, 1.5]}, "material": "stone",
     "transform": {"translate": [-2, 0, 0.75], "rotate": {"yaw": 30}}},
    {"name": "box2", "primitive": {"type": "box", "size": [2, 2, 3]}, "material": "wall",
     "transform": {"translate": [3.5, 6, 1.5], "rotate": {"yaw": -20}}},
    {"name": "ball", "primitive": {"type": "sphere", "radius": 1}, "material": "stone",
     "transform": {"translate": [0.8, -3, 1]}}
  ]
})";

// The diffuse clip with a glass pane (opacity 0.3) 2.5 m in front of the camera, over the
// middle of the view: a translucent layer for the stereo conversion.
inline std::string withGlassPane(std::string clip) {
  clip.replace(clip.find("\"materials\": ["), 14,
               R"("materials": [{"name": "glass", "albedo": [0.3, 0.6, 0.8], "opacity": 0.3},)");
  clip.replace(clip.find("\"instances\": ["), 14,
               R"("instances": [{"name": "pane", "primitive": {"type": "box", "size": [2.2, 0.05, 1.6]}, "material": "glass",
                   "transform": {"translate": [0.3, -5.5, 1.6]}},)");
  return clip;
}

}  // namespace s3d::test

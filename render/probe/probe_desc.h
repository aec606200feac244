#pragma once
// What a clip says about light probes (the `probes` key, parsed by render/probe/probe_clip.h):
// the global probe, the irradiance volumes and the capture settings. Plain data, validated
// by the parser (sizes > 0, probe counts >= 1, fades within the box, names unique,
// environment references resolved).

#include <opencv2/core.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace s3d {

// A light that only probes see (an artist's override inside one volume).
struct ProbeDirectionalLight {
  cv::Vec3d direction{0, 0, 1};  // unit, toward the light
  cv::Vec3f color{1, 1, 1};      // linear RGB
  float intensity = 1;           // irradiance facing the light = color * intensity
};

struct ProbeVolumeDesc {
  std::string name;
  cv::Vec3d center{0, 0, 0};     // world, metres
  cv::Matx33d rotation = cv::Matx33d::eye();  // local box axes -> world (as an instance's rotate)
  cv::Vec3d size{1, 1, 1};       // the outer box (fade reaches 0 on it), metres, > 0
  cv::Vec3i probes{2, 2, 2};     // per local axis, >= 1; probes sit at the cell centers of the box
                                 // (1 = one slice at the box's middle on that axis)
  cv::Vec3d fade{0, 0, 0};       // metres per axis from the outer box in to the inner box (weight 1), <= size/2
  cv::Vec3f ambient{0, 0, 0};    // override: constant radiance added inside this volume
  std::vector<ProbeDirectionalLight> directional;  // overrides: lights added inside this volume
  bool environment = true;       // has an environment cubemap for reflections
  std::size_t environmentOf = 0; // the volume whose cubemap it uses (itself unless shared)
};

struct ProbeScene {
  bool enabled = false;          // the clip has a `probes` key
  int faceSize = 16;             // capture cubemap face, texels
  bool dering = true;            // window SH whose irradiance would go negative (sh_window.h)
  double invalidBackFaceShare = 0.25;  // a probe seeing more back faces than this is invalid
  double timeAveraging = 0;      // [0, 1): share of last frame's SH a dynamic object keeps
  bool globalCaptured = false;   // false: the global probe is the sky and sun; true: captured at
  cv::Vec3d globalPosition{0, 0, 0};  // this point
  std::vector<ProbeVolumeDesc> volumes;
};

}  // namespace s3d

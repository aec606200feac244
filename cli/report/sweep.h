#pragma once
// The settings `s3d report` sweeps: the default, and each other value of one axis at a time
// with everything else at its default (a sweep along each axis, not their product).

#include <string>
#include <vector>

#include "render/hdr/hdr_format.h"
#include "render/probe/probe_lighting.h"
#include "stereo/reproject.h"

namespace s3d::cli {

struct SweepSetting {
  std::string axis;   // "default", or the one axis this setting changes
  std::string value;  // its value on that axis ("cubic", "mirror", "off", "7e3", "1", ...)
  ReprojectSettings reproject;  // fill and filter
  bool inpaint = false;         // holes left by fill none filled by OpenCV's inpainting
  bool clamps = true;           // the clip's min-Z and separation clamps
  HdrFormat format = HdrFormat::Half16;  // the center view's render target
  int threads = 0;              // worker threads; 0 = all cores
  ProbeLookup probeLookup = ProbeLookup::Object;  // clips with probes
  bool fullResolutionMask = false;                // clips with dynamic shadow casters
};

// The axes in sweep order and, per axis, the values swept besides the default:
//   filter      nearest, cubic                       (default linear)
//   fill        mirror, none, inpaint                (default stretch)
//   clamps      off                                  (default on: the clip's clamps)
//   hdr_format  float, srgb8, 7e3, r11g11b10, rgbm, logluv, ps3luv   (default 16f)
//   threads     1 .. cores-1                         (default all cores)
//   probe_lookup  vertex, pixel                      (default object; clips with probes)
//   shadow_mask   full                               (default 1/16 with edges per pixel)
const std::vector<std::string>& sweepAxes();

// The default setting, then each axis of `axes` (names of sweepAxes(), in that order) value by
// value. Throws OptionError for an unknown axis, listing the valid ones.
std::vector<SweepSetting> sweepSettings(const std::vector<std::string>& axes, int cores);

// "default", or "axis=value".
std::string settingLabel(const SweepSetting& s);

// The settings that share one center-view render: same format, threads, probe lookup and mask.
bool sameRender(const SweepSetting& a, const SweepSetting& b);

// The settings whose eyes are measured against the same true eyes: same probe lookup and
// mask (the truth is the two-eye render with the setting's lighting, stored as 16f).
bool sameLighting(const SweepSetting& a, const SweepSetting& b);

}  // namespace s3d::cli

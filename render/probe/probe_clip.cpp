// The `probes` key of a clip (units and conventions as in render/scene/clip_parser.cpp):
//
//   probes?: { faceSize? (16): int 1..256       capture cubemap face, texels
//              dering? (true)                   window SH that would ring into negative irradiance
//              invalidBackFaces? (0.25): [0,1]  a probe seeing more back faces than this is invalid
//              timeAveraging? (0): [0, 1)       share of last frame's SH a dynamic object keeps
//              global? { position }             (default: the sky and sun) capture the global probe here
//              volumes?: [ volume, ... ] }
//     volume: { name, center, size: [x, y, z] > 0, rotate? ({ yaw?, pitch?, roll? } | { axis, angle }),
//               probes: [nx, ny, nz] ints >= 1  (1 on an axis: a 2D, 1D or single-point volume)
//               fade? (0): metres | [x, y, z]   from the box in to where the volume has full weight, <= size/2
//               ambient? ([0,0,0]): colour       override: constant radiance added inside the volume
//               lights? ([]): [ { direction, color, intensity: >= 0 } ]  override: directional lights inside it
//               environment? (true): true | false | "volume"  its own cubemap for reflections, none,
//                                                or share that of another volume }
#include "render/probe/probe_clip.h"

#include "render/scene/clip_parser.h"
#include "render/scene/transform.h"

#include <cmath>

namespace s3d {
namespace {

using namespace clipjson;

ProbeDirectionalLight parseLight(const JsonNode& n) {
  expectObject(n, {"direction", "color", "intensity"});
  ProbeDirectionalLight l;
  l.direction = cv::normalize(nonZeroVec3(child(n, "direction")));
  l.color = color(child(n, "color"), 1e6);
  l.intensity = float(nonNegative(child(n, "intensity")));
  return l;
}

ProbeVolumeDesc parseVolume(const JsonNode& n) {
  expectObject(n, {"name", "center", "size", "rotate", "probes", "fade", "ambient", "lights", "environment"});
  ProbeVolumeDesc v;
  v.name = nonEmptyString(child(n, "name"));
  v.center = vec3(child(n, "center"));
  v.size = positiveVec3(child(n, "size"));
  if (const auto r = optionalChild(n, "rotate")) {
    Transform t;
    parseRotate(*r, t);
    v.rotation = rotationOf(t);
  }
  const JsonNode probes = child(n, "probes");
  if (expectArray(probes, 3) != 3) clipFail(probes, "expected 3 probe counts [nx, ny, nz], got " + std::to_string(probes.value->size()));
  for (int a = 0; a < 3; ++a) v.probes[a] = integer(element(probes, size_t(a)), 1, 256);
  if (double(v.probes[0]) * v.probes[1] * v.probes[2] > 1e6) clipFail(probes, "more than a million probes");
  if (const auto f = optionalChild(n, "fade")) {
    if (f->value->is_number()) {
      const double k = nonNegative(*f);
      v.fade = {k, k, k};
    } else {
      if (expectArray(*f, 3) != 3) clipFail(*f, "expected a number or [x, y, z]");
      for (int a = 0; a < 3; ++a) v.fade[a] = nonNegative(element(*f, size_t(a)));
    }
    for (int a = 0; a < 3; ++a)
      if (v.fade[a] > 0.5 * v.size[a] + 1e-12)
        clipFail(*f, "fade " + formatNumber(v.fade[a]) + " m on axis " + "xyz"[a] + " exceeds half the volume's size (" +
                         formatNumber(0.5 * v.size[a]) + " m)");
  }
  if (const auto a = optionalChild(n, "ambient")) v.ambient = color(*a, 1e6);
  if (const auto l = optionalChild(n, "lights"))
    for (std::size_t i = 0, count = expectArray(*l); i < count; ++i) v.directional.push_back(parseLight(element(*l, i)));
  return v;
}

// The environment of volume i: true / false, or another volume's name.
void resolveEnvironment(const JsonNode& volumes, std::vector<ProbeVolumeDesc>& all, std::size_t i) {
  ProbeVolumeDesc& v = all[i];
  v.environmentOf = i;
  const auto e = optionalChild(element(volumes, i), "environment");
  if (!e) return;
  if (e->value->is_boolean()) {
    v.environment = e->value->get<bool>();
    return;
  }
  const std::string name = nonEmptyString(*e);
  std::vector<std::string> names;
  for (std::size_t j = 0; j < all.size(); ++j) {
    if (all[j].name == name) {
      const auto other = optionalChild(element(volumes, j), "environment");
      if (j == i || (other && !(other->value->is_boolean() && other->value->get<bool>())))
        clipFail(*e, "volume \"" + name + "\" has no cubemap of its own to share");
      v.environmentOf = j;
      return;
    }
    names.push_back(all[j].name);
  }
  const std::string near = closestWord(name, names);
  clipFail(*e, "no volume named \"" + name + "\"" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
}

}  // namespace

ProbeScene parseProbeScene(const JsonNode& n) {
  expectObject(n, {"faceSize", "dering", "invalidBackFaces", "timeAveraging", "global", "volumes"});
  ProbeScene p;
  p.enabled = true;
  if (const auto f = optionalChild(n, "faceSize")) p.faceSize = integer(*f, 1, 256);
  if (const auto d = optionalChild(n, "dering")) p.dering = boolean(*d);
  if (const auto b = optionalChild(n, "invalidBackFaces")) p.invalidBackFaceShare = numberIn(*b, 0, 1);
  if (const auto t = optionalChild(n, "timeAveraging")) {
    p.timeAveraging = number(*t);
    if (!(p.timeAveraging >= 0 && p.timeAveraging < 1))
      clipFail(*t, "must be in [0, 1) (the share of last frame's lighting kept), got " + t->value->dump());
  }
  if (const auto g = optionalChild(n, "global")) {
    expectObject(*g, {"position"});
    p.globalCaptured = true;
    p.globalPosition = vec3(child(*g, "position"));
  }
  if (const auto vols = optionalChild(n, "volumes")) {
    const std::size_t count = expectArray(*vols);
    for (std::size_t i = 0; i < count; ++i) p.volumes.push_back(parseVolume(element(*vols, i)));
    for (std::size_t i = 0; i < count; ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (p.volumes[i].name == p.volumes[j].name)
          clipFail(child(element(*vols, i), "name"),
                   "duplicate name \"" + p.volumes[i].name + "\" (also " + element(*vols, j).path + ")");
    for (std::size_t i = 0; i < count; ++i) resolveEnvironment(*vols, p.volumes, i);
  }
  return p;
}

}  // namespace s3d

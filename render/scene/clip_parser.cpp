// The clip format. Units: metres, seconds, degrees; colours linear RGB; z up. [x, y, z] arrays.
// Keys marked ? are optional (default in parentheses); every other key is required, and any key
// not listed here is an error.
//
//   description?: string
//   frames:   { first: int >= 0, last: int >= first, fps: > 0 }
//   render:   { width: int, height: int }                       default output size, pixels
//   camera:   { fov: (0,180), near: > 0, far: > near, path }
//     path:   { type: "chase", target: instance, distance: > 0, height, lookAhead: > 0, lookHeight? (1) }
//           | { type: "fixed", position, lookAt }
//           | { type: "keyframes", keys: [ { time: s, position, lookAt }, ... ] }  (times increasing)
//   sun:      { direction (toward the sun), color, intensity: >= 0 }
//   sky:      { zenith, horizon, intensity: >= 0 }
//   stereo?:  { interaxial: >= 0, convergence: > 0, zMin? (0), dBackPx? (0), dFrontPx? (0) }  (0 = off)
//   materials: [ { name, albedo, emissive? ([0,0,0]), specular? (0), shininess? (32), reflective? (0),
//                  opacity? (1; below 1 translucent) } ]
//     albedo: [r, g, b]                                                         (solid)
//           | { kind: "solid", color }
//           | { kind: "checker", colors: [a, b], period }
//           | { kind: "stripes", colors: [a, b], period, axis? ("u" | "v"; "u") }
//           | { kind: "noise", colors: [a, b], period, octaves? (4), seed? (0) }
//   splines?: [ { name, points: [[x,y,z], ...], closed? (false) } ]
//   instances: [ { name, primitive, material, transform?, dynamic? (= animated), animation? } ]
//     primitive: { type: "plane", size: [x, y], cellSize? (4) }
//              | { type: "box", size: [x, y, z], cellSize? (4) }
//              | { type: "sphere", radius, segments? (auto) }
//              | { type: "cylinder", radius, height, segments? (auto) }
//              | { type: "ribbon", spline, width, segmentLength? (2) }
//              | { type: "wall", spline, width, height, offset? (0), segmentLength? (2) }
//              | { type: "car", length? (4.4), width? (1.8), height? (1.4), wheelRadius? (0.34) }
//     transform: { translate? ([0,0,0]), rotate?, scale? (1 or [x, y, z]) }
//       rotate:  { yaw?, pitch?, roll? } | { axis, angle }
//     animation: { follow: spline, speed: >= 0, start? (0), lateral? (0) }
//   probes?:  light probes and irradiance volumes: see render/probe/probe_clip.cpp
//   viewports?: [ path, ... ]     1-4 camera paths (as camera.path) for split screen, in screen
//                                 order (1: full, 2: top/bottom, 3-4: quadrants); camera.fov etc. apply
//   effects?:  { shadowDistance? (60), bloom? (false), bloomThreshold? (1), bloomIntensity? (0.25),
//                grade? ("warm" | "cool"), mlaa? (false), motionBlur? (false) }
#include "render/scene/clip_parser.h"

#include "render/probe/probe_clip.h"
#include "render/scene/spline.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace s3d {

void parseRotate(const clipjson::JsonNode& r, Transform& t) {
  using namespace clipjson;
  expectObject(r, {"yaw", "pitch", "roll", "axis", "angle"});
  const bool euler = r.value->contains("yaw") || r.value->contains("pitch") || r.value->contains("roll");
  const bool axis = r.value->contains("axis") || r.value->contains("angle");
  if (euler && axis) clipFail(r, "give either yaw/pitch/roll or axis/angle, not both");
  if (axis) {
    t.axisAngle = true;
    t.axis = cv::normalize(nonZeroVec3(child(r, "axis")));
    t.angleDeg = number(child(r, "angle"));
  } else {
    t.yawDeg = optionalNumber(r, "yaw", 0);
    t.pitchDeg = optionalNumber(r, "pitch", 0);
    t.rollDeg = optionalNumber(r, "roll", 0);
  }
}

namespace {

using namespace clipjson;

std::vector<std::string> keysOf(std::initializer_list<const char*> keys) { return {keys.begin(), keys.end()}; }

// A string naming one of `names` (the index), with a suggestion when it names none.
template <class T>
std::size_t resolve(const JsonNode& n, const std::vector<T>& items, const char* what) {
  const std::string name = nonEmptyString(n);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].name == name) return i;
    names.push_back(items[i].name);
  }
  const std::string near = closestWord(name, names);
  clipFail(n, std::string("no ") + what + " named \"" + name + "\"" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
}

// One of `choices`, by name.
std::size_t choice(const JsonNode& n, const std::vector<std::string>& choices, const char* what) {
  const std::string s = nonEmptyString(n);
  for (std::size_t i = 0; i < choices.size(); ++i)
    if (choices[i] == s) return i;
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
  const std::string near = closestWord(s, choices);
  clipFail(n, std::string("unknown ") + what + " \"" + s + "\" (expected one of " + list + ")" +
                  (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
}

template <class T>
void checkUniqueNames(const JsonNode& list, const std::vector<T>& items) {
  for (std::size_t i = 0; i < items.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (items[i].name == items[j].name)
        clipFail(child(element(list, i), "name"),
                 "duplicate name \"" + items[i].name + "\" (also " + element(list, j).path + ")");
}

ClipFrames parseFrames(const JsonNode& n) {
  expectObject(n, keysOf({"first", "last", "fps"}));
  ClipFrames f;
  f.first = integer(child(n, "first"), 0, 100000000);
  const JsonNode last = child(n, "last");
  f.last = integer(last, 0, 100000000);
  if (f.last < f.first)
    clipFail(last, "must be >= first (" + std::to_string(f.first) + "), got " + std::to_string(f.last));
  f.fps = positive(child(n, "fps"));
  return f;
}

ProceduralTexture parseTexture(const JsonNode& n) {
  ProceduralTexture t;
  if (n.value->is_array()) {  // shorthand for a solid colour
    t.colorA = t.colorB = color(n, 1);
    return t;
  }
  if (!n.value->is_object())
    clipFail(n, "expected a colour [r, g, b] or a texture object, got " + describeJson(*n.value));
  const std::size_t kind = choice(child(n, "kind"), {"solid", "checker", "stripes", "noise"}, "texture kind");
  t.kind = TextureKind(kind);
  if (t.kind == TextureKind::Solid) {
    expectObject(n, keysOf({"kind", "color"}));
    t.colorA = t.colorB = color(child(n, "color"), 1);
    return t;
  }
  if (t.kind == TextureKind::Checker) expectObject(n, keysOf({"kind", "colors", "period"}));
  if (t.kind == TextureKind::Stripes) expectObject(n, keysOf({"kind", "colors", "period", "axis"}));
  if (t.kind == TextureKind::Noise) expectObject(n, keysOf({"kind", "colors", "period", "octaves", "seed"}));
  const JsonNode colors = child(n, "colors");
  if (expectArray(colors, 2) != 2) clipFail(colors, "expected 2 colours, got " + std::to_string(colors.value->size()));
  t.colorA = color(element(colors, 0), 1);
  t.colorB = color(element(colors, 1), 1);
  t.periodM = float(positive(child(n, "period")));
  if (const auto axis = optionalChild(n, "axis")) t.stripeAxis = int(choice(*axis, {"u", "v"}, "stripe axis"));
  if (const auto oct = optionalChild(n, "octaves")) t.octaves = integer(*oct, 1, 12);
  if (const auto seed = optionalChild(n, "seed")) t.seed = std::uint32_t(integer(*seed, 0, 1 << 30));
  return t;
}

Material parseMaterial(const JsonNode& n) {
  expectObject(n, keysOf({"name", "albedo", "emissive", "specular", "shininess", "reflective", "opacity"}));
  Material m;
  m.name = nonEmptyString(child(n, "name"));
  m.albedo = parseTexture(child(n, "albedo"));
  if (const auto e = optionalChild(n, "emissive")) m.emissive = color(*e, 1e6);
  if (const auto s = optionalChild(n, "specular")) m.specular = float(numberIn(*s, 0, 1));
  m.shininess = float(optionalPositive(n, "shininess", m.shininess));
  if (const auto r = optionalChild(n, "reflective")) m.reflective = float(numberIn(*r, 0, 1));
  if (const auto o = optionalChild(n, "opacity")) m.opacity = float(numberIn(*o, 0, 1));
  return m;
}

Spline parseSpline(const JsonNode& n) {
  expectObject(n, keysOf({"name", "points", "closed"}));
  Spline s;
  s.name = nonEmptyString(child(n, "name"));
  if (const auto c = optionalChild(n, "closed")) s.closed = boolean(*c);
  const JsonNode pts = child(n, "points");
  const std::size_t count = expectArray(pts, s.closed ? 3 : 2);
  for (std::size_t i = 0; i < count; ++i) {
    s.points.push_back(vec3(element(pts, i)));
    if (i > 0 && cv::norm(s.points[i] - s.points[i - 1]) < 1e-6)
      clipFail(element(pts, i), "coincides with the previous point");
  }
  if (s.closed && cv::norm(s.points.back() - s.points.front()) < 1e-6)
    clipFail(element(pts, count - 1), "repeats the first point; a closed spline joins them by itself");
  return s;
}

int optionalSegments(const JsonNode& n) {
  const auto c = optionalChild(n, "segments");
  return c ? integer(*c, 3, 1024) : 0;
}

// A sweep reaching `reach` metres from its spline must stay outside the tightest bend.
void checkSweepReach(const JsonNode& n, const Spline& spline, const SplineCurve& curve, double reach) {
  const double r = minHorizontalRadius(curve);
  if (reach >= r)
    clipFail(n, "reaches " + formatNumber(reach) + " m from spline \"" + spline.name +
                    "\", beyond its tightest bend (radius " + formatNumber(std::round(r * 100) / 100) +
                    " m): the sweep would fold over itself");
}

Primitive parsePrimitive(const JsonNode& n, const std::vector<Spline>& splines, const std::vector<SplineCurve>& curves) {
  if (!n.value->is_object()) clipFail(n, "expected an object, got " + describeJson(*n.value));
  const std::size_t type =
      choice(child(n, "type"), {"plane", "box", "sphere", "cylinder", "ribbon", "wall", "car"}, "primitive type");
  switch (type) {
    case 0: {
      expectObject(n, keysOf({"type", "size", "cellSize"}));
      return PlanePrim{positiveVec2(child(n, "size")), optionalPositive(n, "cellSize", 4)};
    }
    case 1: {
      expectObject(n, keysOf({"type", "size", "cellSize"}));
      return BoxPrim{positiveVec3(child(n, "size")), optionalPositive(n, "cellSize", 4)};
    }
    case 2: {
      expectObject(n, keysOf({"type", "radius", "segments"}));
      return SpherePrim{positive(child(n, "radius")), optionalSegments(n)};
    }
    case 3: {
      expectObject(n, keysOf({"type", "radius", "height", "segments"}));
      return CylinderPrim{positive(child(n, "radius")), positive(child(n, "height")), optionalSegments(n)};
    }
    case 4: {
      expectObject(n, keysOf({"type", "spline", "width", "segmentLength"}));
      RibbonPrim r;
      const JsonNode s = child(n, "spline");
      r.splineIndex = resolve(s, splines, "spline");
      r.spline = splines[r.splineIndex].name;
      r.width = positive(child(n, "width"));
      r.segmentM = optionalPositive(n, "segmentLength", 2);
      checkSweepReach(n, splines[r.splineIndex], curves[r.splineIndex], 0.5 * r.width);
      return r;
    }
    case 5: {
      expectObject(n, keysOf({"type", "spline", "width", "height", "offset", "segmentLength"}));
      WallPrim w;
      const JsonNode s = child(n, "spline");
      w.splineIndex = resolve(s, splines, "spline");
      w.spline = splines[w.splineIndex].name;
      w.width = positive(child(n, "width"));
      w.height = positive(child(n, "height"));
      w.offset = optionalNumber(n, "offset", 0);
      w.segmentM = optionalPositive(n, "segmentLength", 2);
      checkSweepReach(n, splines[w.splineIndex], curves[w.splineIndex], std::abs(w.offset) + 0.5 * w.width);
      return w;
    }
    default: {
      expectObject(n, keysOf({"type", "length", "width", "height", "wheelRadius"}));
      CarPrim c;
      c.length = optionalPositive(n, "length", c.length);
      c.width = optionalPositive(n, "width", c.width);
      c.height = optionalPositive(n, "height", c.height);
      c.wheelRadius = optionalPositive(n, "wheelRadius", c.wheelRadius);
      if (c.length <= 4 * c.wheelRadius) clipFail(n, "length must exceed 4 wheel radii");
      if (c.height <= 2 * c.wheelRadius) clipFail(n, "height must exceed 2 wheel radii");
      return c;
    }
  }
}

Transform parseTransform(const JsonNode& n) {
  expectObject(n, keysOf({"translate", "rotate", "scale"}));
  Transform t;
  if (const auto tr = optionalChild(n, "translate")) t.translate = vec3(*tr);
  if (const auto r = optionalChild(n, "rotate")) parseRotate(*r, t);
  if (const auto s = optionalChild(n, "scale")) {
    if (s->value->is_number()) {
      const double k = positive(*s);
      t.scale = {k, k, k};
    } else {
      t.scale = positiveVec3(*s);
    }
  }
  return t;
}

SceneInstance parseInstance(const JsonNode& n, const Scene& scene, const std::vector<SplineCurve>& curves) {
  expectObject(n, keysOf({"name", "primitive", "material", "transform", "dynamic", "animation"}));
  SceneInstance inst;
  inst.name = nonEmptyString(child(n, "name"));
  inst.primitive = parsePrimitive(child(n, "primitive"), scene.splines, curves);
  const JsonNode mat = child(n, "material");
  inst.materialIndex = resolve(mat, scene.materials, "material");
  inst.material = scene.materials[inst.materialIndex].name;
  if (const auto t = optionalChild(n, "transform")) inst.transform = parseTransform(*t);
  if (const auto a = optionalChild(n, "animation")) {
    expectObject(*a, keysOf({"follow", "speed", "start", "lateral"}));
    inst.animated = true;
    FollowSpline& f = inst.follow;
    const JsonNode spline = child(*a, "follow");
    f.splineIndex = resolve(spline, scene.splines, "spline");
    f.spline = scene.splines[f.splineIndex].name;
    f.speed = nonNegative(child(*a, "speed"));
    f.startM = optionalNumber(*a, "start", 0);
    f.lateralM = optionalNumber(*a, "lateral", 0);
    const Spline& s = scene.splines[f.splineIndex];
    if (!s.closed) {  // an open spline ends: the instance must stay on it for the whole clip
      const double length = curves[f.splineIndex].length;
      const double s0 = f.startM + f.speed * scene.frames.first / scene.frames.fps;
      const double s1 = f.startM + f.speed * scene.frames.last / scene.frames.fps;
      if (s0 < 0 || s1 > length)
        clipFail(*a, "drives off the open spline \"" + s.name + "\" (length " + formatNumber(length) +
                         " m) between frames " + std::to_string(scene.frames.first) + " and " +
                         std::to_string(scene.frames.last));
    }
  }
  inst.dynamic = inst.animated;
  if (const auto d = optionalChild(n, "dynamic")) {
    inst.dynamic = boolean(*d);
    if (inst.animated && !inst.dynamic) clipFail(*d, "must be true for an animated instance");
  }
  return inst;
}

void checkLookAt(const JsonNode& n, const cv::Vec3d& position, const cv::Vec3d& lookAt) {
  const cv::Vec3d d = lookAt - position;
  if (cv::norm(d) < 1e-9) clipFail(n, "lookAt equals position");
  if (cv::norm(d.cross(cv::Vec3d(0, 0, 1))) < 1e-9 * cv::norm(d))
    clipFail(n, "looks straight up or down: the camera's up (+z) is undefined");
}

CameraPath parseCameraPath(const JsonNode& n, const Scene& scene, const std::vector<SplineCurve>& curves) {
  if (!n.value->is_object()) clipFail(n, "expected an object, got " + describeJson(*n.value));
  const std::size_t type = choice(child(n, "type"), {"chase", "fixed", "keyframes"}, "camera path type");
  if (type == 0) {
    expectObject(n, keysOf({"type", "target", "distance", "height", "lookAhead", "lookHeight"}));
    ChaseCamera c;
    const JsonNode target = child(n, "target");
    c.targetIndex = resolve(target, scene.instances, "instance");
    c.target = scene.instances[c.targetIndex].name;
    if (!scene.instances[c.targetIndex].animated)
      clipFail(target, "instance \"" + c.target + "\" has no animation to chase");
    c.distanceM = positive(child(n, "distance"));
    c.heightM = number(child(n, "height"));
    c.lookAheadM = positive(child(n, "lookAhead"));
    c.lookHeightM = optionalNumber(n, "lookHeight", 1);
    // On a loop shorter than the camera's reach the eye and its look-at point could meet.
    const FollowSpline& f = scene.instances[c.targetIndex].follow;
    if (scene.splines[f.splineIndex].closed && c.distanceM + c.lookAheadM >= 0.5 * curves[f.splineIndex].length)
      clipFail(n, "distance + lookAhead must be under half the length of the closed spline \"" + f.spline + "\" (" +
                      formatNumber(std::round(curves[f.splineIndex].length)) + " m)");
    return c;
  }
  if (type == 1) {
    expectObject(n, keysOf({"type", "position", "lookAt"}));
    FixedCamera c{vec3(child(n, "position")), vec3(child(n, "lookAt"))};
    checkLookAt(n, c.position, c.lookAt);
    return c;
  }
  expectObject(n, keysOf({"type", "keys"}));
  KeyframeCamera k;
  const JsonNode keys = child(n, "keys");
  const std::size_t count = expectArray(keys, 1);
  for (std::size_t i = 0; i < count; ++i) {
    const JsonNode e = element(keys, i);
    expectObject(e, keysOf({"time", "position", "lookAt"}));
    CameraKey key{number(child(e, "time")), vec3(child(e, "position")), vec3(child(e, "lookAt"))};
    if (i > 0 && !(key.timeS > k.keys.back().timeS)) clipFail(child(e, "time"), "must be greater than the previous key's time");
    checkLookAt(e, key.position, key.lookAt);
    k.keys.push_back(key);
  }
  return k;
}

ClipCamera parseCamera(const JsonNode& n, const Scene& scene, const std::vector<SplineCurve>& curves) {
  expectObject(n, keysOf({"fov", "near", "far", "path"}));
  ClipCamera c;
  const JsonNode fov = child(n, "fov");
  c.fovDeg = number(fov);
  if (!(c.fovDeg > 0 && c.fovDeg < 180)) clipFail(fov, "must be in (0, 180) degrees, got " + fov.value->dump());
  c.nearZ = positive(child(n, "near"));
  const JsonNode far = child(n, "far");
  c.farZ = number(far);
  if (!(c.farZ > c.nearZ)) clipFail(far, "must be > near (" + formatNumber(c.nearZ) + "), got " + far.value->dump());
  c.path = parseCameraPath(child(n, "path"), scene, curves);
  return c;
}

std::vector<CameraPath> parseViewports(const JsonNode& n, const Scene& scene, const std::vector<SplineCurve>& curves) {
  const std::size_t count = expectArray(n, 1);
  if (count > 4) clipFail(n, "at most 4 viewports, got " + std::to_string(count));
  std::vector<CameraPath> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(parseCameraPath(element(n, i), scene, curves));
  return out;
}

ClipEffects parseEffects(const JsonNode& n) {
  expectObject(n, keysOf({"shadowDistance", "bloom", "bloomThreshold", "bloomIntensity", "grade", "mlaa", "motionBlur"}));
  ClipEffects e;
  e.shadowDistanceM = optionalPositive(n, "shadowDistance", e.shadowDistanceM);
  if (const auto b = optionalChild(n, "bloom")) e.bloom = boolean(*b);
  e.bloomThreshold = float(optionalPositive(n, "bloomThreshold", e.bloomThreshold));
  e.bloomIntensity = float(optionalNonNegative(n, "bloomIntensity", e.bloomIntensity));
  if (const auto g = optionalChild(n, "grade")) e.grade = choice(*g, {"warm", "cool"}, "grade") == 0 ? "warm" : "cool";
  if (const auto m = optionalChild(n, "mlaa")) e.mlaa = boolean(*m);
  if (const auto m = optionalChild(n, "motionBlur")) e.motionBlur = boolean(*m);
  return e;
}

}  // namespace

Scene parseClip(std::string_view json, const std::string& fileName) {
  const nlohmann::json doc = parseJsonText(json, fileName);
  const JsonNode root{&doc, "", &fileName};
  expectObject(root, keysOf({"description", "frames", "render", "camera", "sun", "sky", "stereo", "materials",
                             "splines", "instances", "probes", "viewports", "effects"}));
  Scene scene;
  scene.fileName = fileName;
  if (const auto d = optionalChild(root, "description")) scene.description = nonEmptyString(*d);
  scene.frames = parseFrames(child(root, "frames"));

  const JsonNode render = child(root, "render");
  expectObject(render, keysOf({"width", "height"}));
  scene.width = integer(child(render, "width"), 1, 16384);
  scene.height = integer(child(render, "height"), 1, 16384);

  const JsonNode sun = child(root, "sun");
  expectObject(sun, keysOf({"direction", "color", "intensity"}));
  scene.sun.direction = cv::normalize(nonZeroVec3(child(sun, "direction")));
  scene.sun.color = color(child(sun, "color"), 1e6);
  scene.sun.intensity = float(nonNegative(child(sun, "intensity")));

  const JsonNode sky = child(root, "sky");
  expectObject(sky, keysOf({"zenith", "horizon", "intensity"}));
  scene.sky.zenith = color(child(sky, "zenith"), 1e6);
  scene.sky.horizon = color(child(sky, "horizon"), 1e6);
  scene.sky.intensity = float(nonNegative(child(sky, "intensity")));

  if (const auto st = optionalChild(root, "stereo")) {
    expectObject(*st, keysOf({"interaxial", "convergence", "zMin", "dBackPx", "dFrontPx"}));
    scene.stereo.interaxial = nonNegative(child(*st, "interaxial"));
    scene.stereo.convergence = positive(child(*st, "convergence"));
    scene.stereo.zMin = optionalNonNegative(*st, "zMin", 0);
    scene.stereo.dBackPx = optionalNonNegative(*st, "dBackPx", 0);
    scene.stereo.dFrontPx = optionalNonNegative(*st, "dFrontPx", 0);
  }

  const JsonNode materials = child(root, "materials");
  for (std::size_t i = 0, n = expectArray(materials, 1); i < n; ++i)
    scene.materials.push_back(parseMaterial(element(materials, i)));
  checkUniqueNames(materials, scene.materials);

  if (const auto splines = optionalChild(root, "splines")) {
    for (std::size_t i = 0, n = expectArray(*splines); i < n; ++i) scene.splines.push_back(parseSpline(element(*splines, i)));
    checkUniqueNames(*splines, scene.splines);
  }
  std::vector<SplineCurve> curves;  // for lengths and bends; the parser has checked the points
  for (const Spline& s : scene.splines) curves.push_back(buildSplineCurve(s));

  const JsonNode instances = child(root, "instances");
  for (std::size_t i = 0, n = expectArray(instances, 1); i < n; ++i)
    scene.instances.push_back(parseInstance(element(instances, i), scene, curves));
  checkUniqueNames(instances, scene.instances);

  scene.camera = parseCamera(child(root, "camera"), scene, curves);
  if (const auto p = optionalChild(root, "probes")) scene.probes = parseProbeScene(*p);
  if (const auto v = optionalChild(root, "viewports")) scene.viewports = parseViewports(*v, scene, curves);
  if (const auto e = optionalChild(root, "effects")) scene.effects = parseEffects(*e);
  return scene;
}

Scene loadClip(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ClipError(path.string() + ": cannot open the clip file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ClipError(path.string() + ": cannot read the clip file");
  return parseClip(text.str(), path.string());
}

}  // namespace s3d

#pragma once
// The scene model: what a clip file (clips/*.json, read by render/scene/clip_parser.h) describes.
// Plain data, validated once by the parser: names are unique, references are resolved to
// indices, sizes are positive. Everything downstream (tessellation, posing, shading) may rely
// on that and asserts instead of re-checking.
//
// World space: metres, right-handed, z up (render/scene/mesh.h). Colours are linear RGB.
// Angles in the clip are degrees. Time of frame n is n / fps seconds.

#include <opencv2/core.hpp>

#include "render/probe/probe_desc.h"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <variant>
#include <vector>

namespace s3d {

// ---- Procedural textures (evaluated by render/scene/texture.h) ----

enum class TextureKind {
  Solid,    // colorA everywhere
  Checker,  // squares of side `periodM` in uv, alternating colorA / colorB (colorA at [0,p)^2)
  Stripes,  // bands of width `periodM` across `stripeAxis`, alternating colorA / colorB
  Noise,    // fractal gradient noise blending colorA (noise low) to colorB (noise high)
};

struct ProceduralTexture {
  TextureKind kind = TextureKind::Solid;
  cv::Vec3f colorA{0.5f, 0.5f, 0.5f};  // linear RGB albedo in [0, 1]
  cv::Vec3f colorB{0.5f, 0.5f, 0.5f};  // unused by Solid
  float periodM = 1;     // checker square side, stripe width, or the coarsest noise feature size; uv metres
  int stripeAxis = 0;    // Stripes: 0 = bands vary along u, 1 = along v
  int octaves = 4;       // Noise: number of octaves (each half the size of the previous one)
  std::uint32_t seed = 0;  // Noise: selects the lattice gradients
  bool operator==(const ProceduralTexture&) const = default;
};

struct Material {
  std::string name;
  ProceduralTexture albedo;
  cv::Vec3f emissive{0, 0, 0};  // linear RGB radiance added to the shaded colour, >= 0
  float specular = 0;           // [0, 1]: weight of a Blinn-Phong highlight (view dependent)
  float shininess = 32;         // > 0: Blinn-Phong exponent of that highlight
  float reflective = 0;         // [0, 1]: weight of a mirror reflection of the environment
  float opacity = 1;            // [0, 1]: below 1 translucent, blended over the opaque surfaces behind
                                // after the opaque pass, writing no depth (nor casting shadows)
};

// ---- Splines (evaluated by render/scene/spline.h) ----

struct Spline {
  std::string name;
  std::vector<cv::Vec3d> points;  // control points, world metres; consecutive points distinct
  bool closed = false;            // a loop: the last point joins the first (not repeated)
};

// ---- Primitives (tessellated by render/scene/tessellate.h) ----
// Object space: z up. Sizes in metres. Every primitive is centred on the origin except the
// spline-based ones (already in world space: give their instance an identity transform) and
// the car (origin on the ground under its centre, facing +y, right +x).

struct PlanePrim {      // the rectangle |x| <= size/2, |y| <= size/2 at z = 0, facing +z
  cv::Vec2d size{10, 10};
  double cellM = 4;     // largest grid cell side: long planes get a vertex every cellM metres
  bool operator==(const PlanePrim&) const = default;
};
struct BoxPrim {        // |x|,|y|,|z| <= size/2; faces gridded like the plane
  cv::Vec3d size{1, 1, 1};
  double cellM = 4;
  bool operator==(const BoxPrim&) const = default;
};
struct SpherePrim {     // UV sphere; segments = 0 picks about one metre per segment (>= 12)
  double radius = 1;
  int segments = 0;     // around the z axis; rings = segments / 2
  bool operator==(const SpherePrim&) const = default;
};
struct CylinderPrim {   // axis z, |z| <= height/2, capped at both ends
  double radius = 0.5;
  double height = 1;
  int segments = 0;     // 0 = about one metre per segment (>= 12)
  bool operator==(const CylinderPrim&) const = default;
};
struct RibbonPrim {     // a road surface along a spline, facing up; uv = (across, along) metres
  std::string spline;
  std::size_t splineIndex = 0;  // resolved by the parser
  double width = 10;
  double segmentM = 2;  // length of one segment along the spline
  bool operator==(const RibbonPrim&) const = default;
};
struct WallPrim {       // a closed rectangular profile extruded along a spline (barriers)
  std::string spline;
  std::size_t splineIndex = 0;
  double offset = 0;    // lateral offset of the profile centre, metres, + = right of travel
  double width = 0.3;   // profile width across the spline
  double height = 1;    // profile height above the spline point
  double segmentM = 2;
  bool operator==(const WallPrim&) const = default;
};
struct CarPrim {        // body box, cabin box and four wheel cylinders in one mesh
  double length = 4.4;  // along y
  double width = 1.8;   // along x
  double height = 1.4;  // ground to cabin roof
  double wheelRadius = 0.34;
  bool operator==(const CarPrim&) const = default;
};

using Primitive = std::variant<PlanePrim, BoxPrim, SpherePrim, CylinderPrim, RibbonPrim, WallPrim, CarPrim>;

// Planes and ribbons lie on the ground, facing up: they cast no sun shadow onto anything the
// renderer shows, so the shadow maps of static casters leave them out.
inline bool isGroundPrimitive(const Primitive& p) {
  return std::holds_alternative<PlanePrim>(p) || std::holds_alternative<RibbonPrim>(p);
}

// ---- Instances ----

// Object-to-parent transform: translate * rotate * scale (scale applied first). Rotation is
// either yaw (about z), pitch (about x) and roll (about y), composed R = Rz(yaw) Rx(pitch) Ry(roll),
// or an axis and an angle. Scale stretches the uv too (textures are in object-space metres).
struct Transform {
  cv::Vec3d translate{0, 0, 0};  // metres
  bool axisAngle = false;        // false: yaw/pitch/roll; true: axis/angleDeg
  double yawDeg = 0, pitchDeg = 0, rollDeg = 0;
  cv::Vec3d axis{0, 0, 1};       // unit
  double angleDeg = 0;
  cv::Vec3d scale{1, 1, 1};      // > 0
};

// Drive along spline `spline`: at time t the object frame sits at arc length
// s = startM + speed * t (wrapped on closed splines), `lateralM` to the right of the spline,
// facing the tangent (+y = forward, +x = right, +z = up, the tangent's horizontal right).
struct FollowSpline {
  std::string spline;
  std::size_t splineIndex = 0;
  double speed = 10;    // m/s along the spline, >= 0
  double startM = 0;    // s0, metres
  double lateralM = 0;  // + = right of travel
};

struct SceneInstance {
  std::string name;
  Primitive primitive;
  std::string material;
  std::size_t materialIndex = 0;  // resolved by the parser
  Transform transform;            // object -> world, or object -> spline frame when animated
  bool dynamic = false;           // moves during the clip; true whenever `animated`
  bool animated = false;
  FollowSpline follow;            // valid when animated
};

struct Scene;
// A translucent instance (its material's opacity below 1): not drawn with the opaque surfaces,
// no shadow caster, not seen by light probes or the lightmap bake.
bool isTranslucent(const Scene& scene, const SceneInstance& inst);

// ---- Camera ----

// Behind instance `target` (which follows a spline): on the same spline `distanceM` behind it,
// at its lateral offset, `heightM` above the spline, looking at the point `lookAheadM` ahead of
// it and `lookHeightM` above the spline. Following the spline (not a rigid offset) keeps the
// camera on the road through bends; on an open spline it stops at the ends.
struct ChaseCamera {
  std::string target;
  std::size_t targetIndex = 0;
  double distanceM = 8;
  double heightM = 2.5;
  double lookAheadM = 10;
  double lookHeightM = 1;
};
struct FixedCamera {
  cv::Vec3d position{0, -10, 2};
  cv::Vec3d lookAt{0, 0, 0};
};
struct CameraKey {
  double timeS = 0;  // seconds; strictly increasing across keys
  cv::Vec3d position{0, -10, 2};
  cv::Vec3d lookAt{0, 0, 0};
};
struct KeyframeCamera {  // linear in position and look-at point, held before the first / after the last key
  std::vector<CameraKey> keys;
};
using CameraPath = std::variant<ChaseCamera, FixedCamera, KeyframeCamera>;

struct ClipCamera {
  double fovDeg = 60;   // horizontal, (0, 180)
  double nearZ = 0.1;   // metres, > 0
  double farZ = 5000;   // metres, > nearZ
  CameraPath path = FixedCamera{};  // up is always world +z
};

// ---- Lights ----

struct SunLight {
  cv::Vec3d direction{0, 0, 1};    // unit, toward the sun
  cv::Vec3f color{1, 1, 1};        // linear RGB, >= 0
  float intensity = 1;             // irradiance on a surface facing the sun = color * intensity
};
struct SkyLight {
  cv::Vec3f zenith{0.3f, 0.5f, 0.9f};   // linear RGB radiance straight up, >= 0
  cv::Vec3f horizon{0.7f, 0.8f, 0.9f};  // at the horizon (and below)
  float intensity = 1;
};

// ---- Stereo, frames, output ----

// The clip's stereo rig (docs/parallax.md). A clamp of 0 is off.
struct ClipStereo {
  double interaxial = 0;    // b, metres; 0 = no stereo (both eyes see the center view)
  double convergence = std::numeric_limits<double>::infinity();  // z_c, metres, > 0
  double zMin = 0;          // min-Z clamp, metres
  double dBackPx = 0;       // separation clamp behind the screen, pixels
  double dFrontPx = 0;      // separation clamp in front of the screen, pixels
};

struct ClipFrames {
  int first = 0;  // >= 0
  int last = 0;   // >= first; inclusive
  double fps = 24;
};

// The clip's post effects and shadow range; `s3d render` flags can add to them.
struct ClipEffects {
  double shadowDistanceM = 60;  // far end of the dynamic shadow cascades, metres
  bool bloom = false;
  float bloomThreshold = 1.0f;  // exposed units (display white before tone mapping)
  float bloomIntensity = 0.25f;
  std::string grade;            // "" (none), "warm" or "cool": a look baked into a 16^3 LUT
  bool mlaa = false;
  bool motionBlur = false;
};

struct Scene {
  std::string fileName;     // as given to the parser; for messages
  std::string description;  // free text
  ClipFrames frames;
  int width = 1280, height = 720;  // default render size, pixels
  ClipCamera camera;
  SunLight sun;
  SkyLight sky;
  ClipStereo stereo;
  std::vector<Material> materials;
  std::vector<Spline> splines;
  std::vector<SceneInstance> instances;
  ProbeScene probes;  // light probes and irradiance volumes (render/probe/); off unless the clip has them
  std::vector<CameraPath> viewports;  // split screen: 1-4 camera paths; empty = the camera alone
  ClipEffects effects;
};

}  // namespace s3d

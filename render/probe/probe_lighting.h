#pragma once
// Probe lighting of one frame: the lookup (per object at the mesh center as shipped, per vertex,
// or per pixel, the talk's future idea), time averaging of dynamic objects, and the per-pixel
// planes the shading pass reads (render/shade/shade.h).

#include <opencv2/core.hpp>

#include <cstdint>
#include <span>
#include <vector>

#include "render/camera/camera.h"
#include "render/probe/probe_field.h"
#include "render/probe/time_average.h"
#include "render/raster/gbuffer.h"
#include "render/scene/mesh.h"
#include "render/scene/scene.h"

namespace s3d {

enum class ProbeLookup {
  Object,  // one SH per draw item, at its mesh's bounding-box center (time-averaged if dynamic)
  Vertex,  // one SH per mesh vertex, interpolated across each triangle
  Pixel,   // looked up at every pixel's world position
};

// Per frame and independent of the view: what the lookup mode needs per draw item. Every
// surface, static or dynamic, uses ProbeSet::Indirect and gets the sun as direct light, which
// its shadows then scale (the lightmap on static receivers; the proxy map and the cascades on
// dynamic ones): a dynamic object in a static or dynamic shadow is darker in diffuse as well as
// in its highlight.
struct ProbeFrame {
  ProbeLookup lookup = ProbeLookup::Object;
  std::vector<int> itemOfObject;               // objectId -> draw item index, -1 for none
  std::vector<std::uint8_t> dynamic;           // per item
  std::vector<const Mesh*> meshes;             // per item (not owned)
  std::vector<Sh9> objectSh;                   // per item (Object)
  std::vector<std::vector<Sh9>> vertexSh;      // per item, per mesh vertex (Vertex)
  std::vector<std::vector<cv::Vec3f>> vertexWorld;  // per item, per mesh vertex (Vertex), metres
};

// World position of the center of a draw item's mesh bounding box.
cv::Vec3d meshCenterWorld(const DrawItem& item);

// Fills `out` for `items` (parallel over items; deterministic). Dynamic objects' per-object SH
// is time-averaged with `history` by `timeAveraging` (render/probe/time_average.h).
void prepareProbeFrame(ProbeFrame& out, const ProbeField& field, std::span<const DrawItem> items, ProbeLookup lookup,
                       double timeAveraging, ProbeHistory& history);

// What the shading pass takes from the probes, per pixel of the G-buffer.
struct ProbeLighting {
  cv::Mat irradiance;  // CV_32FC3: diffuse irradiance from the probes (>= 0), without the sun (shading adds it)
  cv::Mat reflection;  // CV_32FC3: the environment's radiance along the mirror ray (reflective materials only)
};

// Fills `out` (planes reallocated to g's size) for the pixels of g as seen by cam, tiles in
// parallel: bit-identical for any thread count and tile size.
void computeProbeLighting(ProbeLighting& out, const GBuffer& g, const Camera& cam, const Scene& scene,
                          const ProbeField& field, const ProbeFrame& frame);

}  // namespace s3d

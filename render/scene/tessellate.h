#pragma once
// Primitives to triangle meshes (render/scene/mesh.h): object space, z up, counter-clockwise
// front faces with outward unit normals, uv in metres along the surface. The rasterizer culls
// back faces, so every mesh is either closed (box, sphere, cylinder, wall, car: every edge is
// shared by exactly two triangles once equal positions are merged) or meant to be seen from its
// front only (plane and ribbon, seen from above). Vertices on an edge shared by two faces are
// computed by the same expression, so they are bit-identical and rasterize without cracks.
// Who allocates: every function returns a new Mesh.

#include "render/scene/mesh.h"
#include "render/scene/scene.h"
#include "render/scene/spline.h"

#include <vector>

namespace s3d {

// A grid of ceil(size / cellM) cells per axis at z = 0, normal +z, uv = (x, y).
Mesh tessellatePlane(const PlanePrim& p);

// Six gridded faces (cells <= cellM), flat normals, uv = the face's two in-plane coordinates.
Mesh tessellateBox(const BoxPrim& b);

// UV sphere: `segments` around z (0 = automatic), segments / 2 rings, fans at the poles;
// uv = (longitude * radius, latitude arc from the south pole).
Mesh tessellateSphere(const SpherePrim& s);

// Side (smooth normals, uv = (angle * radius, z)) plus two flat caps (uv = (x, y)).
Mesh tessellateCylinder(const CylinderPrim& c);

// A car facing +y with its origin on the ground: body and cabin boxes, four wheels (cylinders
// on x axes touching z = 0), merged into one mesh.
Mesh tessellateCar(const CarPrim& c);

// The road surface along `curve` (world space), facing up, uv = (across, along) metres.
Mesh tessellateRibbon(const RibbonPrim& r, const SplineCurve& curve);

// The wall profile swept along `curve` (world space): top, both sides, bottom, and end caps
// when the curve is open; uv = (along, around the profile) metres.
Mesh tessellateWall(const WallPrim& w, const SplineCurve& curve);

// Dispatches on the primitive's kind; `curves` are the scene's splines by index.
Mesh tessellate(const Primitive& prim, const std::vector<SplineCurve>& curves);

// Appends `src` transformed by `m` (normals by its inverse transpose, renormalized) to `dst`.
void appendMesh(Mesh& dst, const Mesh& src, const cv::Matx44d& m);

inline std::size_t triangleCount(const Mesh& m) { return m.indices.size() / 3; }

}  // namespace s3d

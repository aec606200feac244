// Tessellated primitives must be what the rasterizer assumes: closed where they claim to be
// (every edge shared by exactly two triangles, in opposite directions), unit outward normals,
// counter-clockwise winding seen from the normal's side, uv in metres.
#include "render/scene/tessellate.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>

namespace s3d {
namespace {

using Key = std::array<float, 3>;

// Vertex ids after merging bit-identical positions (seams and face borders duplicate vertices).
std::vector<int> weld(const Mesh& m) {
  std::map<Key, int> ids;
  std::vector<int> out;
  for (const cv::Vec3f& p : m.positions) out.push_back(ids.emplace(Key{p[0], p[1], p[2]}, int(ids.size())).first->second);
  return out;
}

// Closed and consistently wound: each directed edge once, and its reverse exactly once.
::testing::AssertionResult isClosed(const Mesh& m) {
  const std::vector<int> id = weld(m);
  std::map<std::pair<int, int>, int> directed;
  for (std::size_t t = 0; t < m.indices.size(); t += 3)
    for (int e = 0; e < 3; ++e) ++directed[{id[m.indices[t + e]], id[m.indices[t + (e + 1) % 3]]}];
  for (const auto& [edge, count] : directed) {
    if (count != 1) return ::testing::AssertionFailure() << "directed edge used " << count << " times";
    const auto rev = directed.find({edge.second, edge.first});
    if (rev == directed.end()) return ::testing::AssertionFailure() << "edge without a twin (a hole)";
  }
  return ::testing::AssertionSuccess();
}

cv::Vec3f faceNormal(const Mesh& m, std::size_t t) {
  const cv::Vec3f a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
  return (b - a).cross(c - a);
}

// Unit vertex normals; every triangle's winding normal agrees with its vertex normals.
void expectNormalsAgreeWithWinding(const Mesh& m) {
  ASSERT_EQ(m.positions.size(), m.normals.size());
  ASSERT_EQ(m.positions.size(), m.uvs.size());
  ASSERT_EQ(m.indices.size() % 3, 0u);
  for (const cv::Vec3f& n : m.normals) ASSERT_NEAR(cv::norm(n), 1.0, 1e-5);
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const cv::Vec3f fn = faceNormal(m, t);
    ASSERT_GT(cv::norm(fn), 0) << "degenerate triangle " << t / 3;
    for (int k = 0; k < 3; ++k) ASSERT_GT(fn.dot(m.normals[m.indices[t + k]]), 0) << "triangle " << t / 3;
  }
}

// Outward: the normal points away from the centre for a convex primitive around the origin.
void expectOutward(const Mesh& m, const cv::Vec3f& centre) {
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    ASSERT_GT(m.normals[i].dot(m.positions[i] - centre), 0) << "vertex " << i;
}

TEST(SceneTessellate, BoxIsClosedWithOutwardFlatNormals) {
  const Mesh m = tessellateBox({{10, 3, 2}, 4});
  EXPECT_TRUE(isClosed(m));
  expectNormalsAgreeWithWinding(m);
  expectOutward(m, {0, 0, 0});
  // 10 m along x with 4 m cells: 3 cells; 3 m and 2 m: 1 cell. Faces: 2*(3*1 + 3*1 + 1*1) quads.
  EXPECT_EQ(triangleCount(m), 2u * 2u * 7u);
  for (const cv::Vec3f& p : m.positions) {
    EXPECT_LE(std::abs(p[0]), 5.0f);
    EXPECT_LE(std::abs(p[1]), 1.5f);
    EXPECT_LE(std::abs(p[2]), 1.0f);
  }
}

TEST(SceneTessellate, SphereIsClosedWithRadialNormals) {
  const Mesh m = tessellateSphere({2.0, 16});
  EXPECT_TRUE(isClosed(m));
  expectNormalsAgreeWithWinding(m);
  expectOutward(m, {0, 0, 0});
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_NEAR(cv::norm(m.positions[i]), 2.0, 1e-5);
    EXPECT_LT(cv::norm(m.normals[i] - m.positions[i] / 2.0f), 1e-5);
  }
  EXPECT_EQ(triangleCount(m), 16u * 2u * (8u - 1u));  // two fans plus 6 rings of quads
}

TEST(SceneTessellate, CylinderIsClosedWithCapsFacingOut) {
  const Mesh m = tessellateCylinder({0.5, 9.0, 10});
  EXPECT_TRUE(isClosed(m));
  expectNormalsAgreeWithWinding(m);
  expectOutward(m, {0, 0, 0});
  float zMin = 1e9f, zMax = -1e9f;
  for (const cv::Vec3f& p : m.positions) zMin = std::min(zMin, p[2]), zMax = std::max(zMax, p[2]);
  EXPECT_FLOAT_EQ(zMin, -4.5f);
  EXPECT_FLOAT_EQ(zMax, 4.5f);
}

TEST(SceneTessellate, PlaneHasAVertexEveryCellAndFacesUp) {
  const Mesh m = tessellatePlane({{100, 10}, 4});
  expectNormalsAgreeWithWinding(m);
  EXPECT_EQ(m.positions.size(), 26u * 4u);  // ceil(100/4) = 25 and ceil(10/4) = 3 cells
  for (std::size_t t = 0; t < m.indices.size(); t += 3) EXPECT_GT(faceNormal(m, t)[2], 0);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_EQ(m.uvs[i][0], m.positions[i][0]);  // uv in metres
    EXPECT_EQ(m.uvs[i][1], m.positions[i][1]);
  }
}

TEST(SceneTessellate, CarIsClosedAndStandsOnTheGround) {
  const CarPrim car;
  const Mesh m = tessellateCar(car);
  EXPECT_TRUE(isClosed(m));
  expectNormalsAgreeWithWinding(m);
  cv::Vec3f lo(1e9f, 1e9f, 1e9f), hi(-1e9f, -1e9f, -1e9f);
  for (const cv::Vec3f& p : m.positions)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  EXPECT_NEAR(lo[2], 0.0, 1e-5);  // wheels touch z = 0
  EXPECT_NEAR(hi[2], car.height, 1e-5);
  EXPECT_NEAR(hi[1] - lo[1], car.length, 1e-5);  // the body sets the length (+y forward)
  EXPECT_GE(hi[0] - lo[0], car.width);           // wheels may poke out of the sides
}

Spline squareLoop() {
  Spline s;
  s.name = "loop";
  s.closed = true;
  s.points = {{0, 0, 0}, {60, 0, 0}, {60, 60, 0}, {0, 60, 0}};
  return s;
}

TEST(SceneTessellate, RibbonFollowsTheSplineFacingUpWithMetreUv) {
  const SplineCurve curve = buildSplineCurve(squareLoop());
  const RibbonPrim r{"loop", 0, 8.0, 2.0};
  const Mesh m = tessellateRibbon(r, curve);
  expectNormalsAgreeWithWinding(m);
  for (std::size_t t = 0; t < m.indices.size(); t += 3) EXPECT_GT(faceNormal(m, t)[2], 0);
  float vMax = 0;
  for (std::size_t i = 0; i < m.uvs.size(); ++i) {
    EXPECT_LE(std::abs(m.uvs[i][0]), 4.0f + 1e-5f);  // across, metres from the centre line
    vMax = std::max(vMax, m.uvs[i][1]);
  }
  EXPECT_NEAR(vMax, curve.length, 1e-3);
  // Segments of at most 2 m along: ceil(length / 2) rings of quads, 2 columns for 8 m.
  EXPECT_EQ(triangleCount(m), std::size_t(std::ceil(curve.length / 2.0)) * 2u * 2u);
}

TEST(SceneTessellate, WallOnAClosedSplineIsClosed) {
  const SplineCurve curve = buildSplineCurve(squareLoop());
  const Mesh m = tessellateWall({"loop", 0, 7.0, 0.4, 0.9, 2.0}, curve);
  EXPECT_TRUE(isClosed(m));
  expectNormalsAgreeWithWinding(m);
}

TEST(SceneTessellate, WallOnAnOpenSplineIsClosedByEndCaps) {
  Spline s;
  s.name = "bend";
  s.points = {{0, 0, 0}, {20, 0, 0}, {35, 10, 0}};
  const SplineCurve curve = buildSplineCurve(s);
  const Mesh m = tessellateWall({"bend", 0, -9.0, 1.0, 6.5, 2.0}, curve);
  EXPECT_TRUE(isClosed(m));
  expectNormalsAgreeWithWinding(m);
}

TEST(SceneTessellate, AppendMeshKeepsFrontFacesUnderAMirror) {
  const Mesh box = tessellateBox({{1, 2, 3}, 4});
  Mesh mirrored;
  appendMesh(mirrored, box, cv::Matx44d(-1, 0, 0, 5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1));
  EXPECT_TRUE(isClosed(mirrored));
  expectNormalsAgreeWithWinding(mirrored);
  expectOutward(mirrored, {5, 0, 0});
}

}  // namespace
}  // namespace s3d

#include "render/internal/mesh_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace turnlab::render::internal {
namespace {

double TriangleArea(const Vec2& a, const Vec2& b, const Vec2& c) {
  return 0.5 * Cross(b - a, c - a);
}

TEST(Triangulate, LShapeIsCoveredByCounterClockwiseTrianglesOfItsArea) {
  // an L of area 3 (a 2x2 square without its top-right 1x1), given clockwise
  const std::vector<Vec2> l = {{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}};
  const auto tris = TriangulatePolygon(l);
  ASSERT_EQ(tris.size(), 4u);  // n - 2
  double area = 0.0;
  for (const auto& t : tris) {
    const double a = TriangleArea(l[t[0]], l[t[1]], l[t[2]]);
    EXPECT_GT(a, 0.0);
    area += a;
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
}

TEST(Triangulate, DegenerateOutlinesAreRejected) {
  EXPECT_THROW(TriangulatePolygon({{0, 0}, {1, 0}}), std::invalid_argument);
  EXPECT_THROW(TriangulatePolygon({{0, 0}, {1, 0}, {2, 0}}), std::invalid_argument);
}

TEST(Shade, UpFacingIsExactlyOneAndFacesAwayFromTheSunAreDarker) {
  EXPECT_EQ(Shade(0, 0, 1), 1.0f);
  EXPECT_LT(Shade(0, -1, 0), Shade(0, 1, 0));
  EXPECT_LT(Shade(0, -1, 0), 1.0f);
}

TEST(MeshBuilder, DashedLineOf10mWith3mDashAnd2mGapHasTwoFullDashes) {
  std::vector<Vertex> v;
  MeshBuilder mb(&v);
  // dashes [0, 3], [5, 8] and the stub [10, 10] (empty): two quads of 6 vertices
  mb.DashedRibbon({{0, 0}, {10, 0}}, 0.2, 3.0, 2.0, 0.0, Color{1, 1, 1, 1});
  ASSERT_EQ(v.size(), 12u);
  float max_x = 0.0f;
  for (const Vertex& p : v) max_x = std::max(max_x, p.x);
  EXPECT_FLOAT_EQ(max_x, 8.0f);
}

TEST(MeshBuilder, FlatColoursAreBakedUnshaded) {
  std::vector<Vertex> v;
  MeshBuilder mb(&v);
  mb.FlatPolygon({{0, 0}, {1, 0}, {1, 1}}, 0.0, Color{0.2f, 0.4f, 0.6f, 1.0f});
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].r, 51);
  EXPECT_EQ(v[0].g, 102);
  EXPECT_EQ(v[0].b, 153);
}

}  // namespace
}  // namespace turnlab::render::internal

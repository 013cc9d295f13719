// The cheapest route through movable objects (motion/crossing_route.hpp): a
// wall of fixed objects with two doors, movable boxes in them, priced per
// object and per depth by the test.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ctamp/motion/crossing_route.hpp"

using namespace ctamp;
using namespace ctamp::motion;
using geometry::Isometry;
using geometry::Shape;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Grid travel is priced at cos(pi/8) of its length: a lower bound of the line's.
const double kLine = std::cos(M_PI / 8.0);

Isometry at(double x, double y, double z) {
  Isometry p = Isometry::Identity();
  p.translation() << x, y, z;
  return p;
}

// A wall along x = 0 from y = -4 to 4 with a door at y = 0 (1 m wide) and one
// at y = 2.5 (1 m wide); the floor [-4, 4] x [-4, 4] at 5 cm.
geometry::CollisionWorld two_doors() {
  geometry::CollisionWorld w;
  w.add_object("south", Shape::box(0.2, 3.5, 1.0), at(0, -2.25, 0.5), false);  // y in [-4, -0.5]
  w.add_object("mid", Shape::box(0.2, 1.5, 1.0), at(0, 1.25, 0.5), false);     // y in [0.5, 2]
  w.add_object("north", Shape::box(0.2, 1.0, 1.0), at(0, 3.5, 0.5), false);    // y in [3, 4]
  return w;
}

CrossingQuery query() {
  CrossingQuery q;
  q.from = {-3.0, 0.0};
  q.to = {3.0, 0.0};
  q.grid = {-4.0, -4.0, 0.05, 160, 160};
  q.radius = 0.2;
  q.per_metre = 2.0;  // 0.5 m/s
  return q;
}

}  // namespace

TEST(CrossingRoute, FreeDoorNeedsNoObjectAndCostsItsTravel) {
  const CrossingRoute r = cheapest_crossing(two_doors(), query(), [](const std::string&, double) { return 1.0; });
  ASSERT_TRUE(r.found());
  EXPECT_TRUE(r.objects.empty());
  EXPECT_NEAR(r.length, 6.0, 0.1);
  EXPECT_NEAR(r.cost, kLine * 2.0 * r.length, 1e-9);
  EXPECT_LE(r.cost, 2.0 * 6.0);  // never above the straight line's travel
}

// Two boxes in series in the direct door, one in the side door: at a price of
// 4 each, the side door (about 1.8 m longer on the grid, 3.3 of travel) is
// cheaper than crossing both; at a price of 1 each, the direct door is.
TEST(CrossingRoute, FewerOrCheaperObjectsBeatTheShorterWay) {
  geometry::CollisionWorld w = two_doors();
  w.add_object("first", Shape::box(0.3, 0.9, 0.5), at(-0.5, 0.0, 0.25), true);
  w.add_object("second", Shape::box(0.3, 0.9, 0.5), at(0.5, 0.0, 0.25), true);
  w.add_object("side", Shape::box(0.3, 0.9, 0.5), at(-0.5, 2.5, 0.25), true);
  const CrossingRoute dear = cheapest_crossing(w, query(), [](const std::string&, double) { return 4.0; });
  ASSERT_TRUE(dear.found());
  EXPECT_EQ(dear.objects, std::vector<std::string>{"side"});
  const CrossingRoute cheap = cheapest_crossing(w, query(), [](const std::string&, double) { return 1.0; });
  ASSERT_TRUE(cheap.found());
  EXPECT_EQ(cheap.objects, (std::vector<std::string>{"first", "second"}));  // in path order
  EXPECT_NEAR(cheap.cost, kLine * 2.0 * cheap.length + 2.0, 1e-9);
  // The side door's box priced out of reach: a wall, the direct door it is.
  const CrossingRoute walled = cheapest_crossing(w, query(), [](const std::string& name, double) {
    return name == "side" ? kInf : 4.0;
  });
  ASSERT_TRUE(walled.found());
  EXPECT_EQ(walled.objects, (std::vector<std::string>{"first", "second"}));
}

// A price that grows with depth: a box half in the direct door is crossed at
// its edge, where a slide of a few centimetres would do, not at its centre.
TEST(CrossingRoute, ADeepCrossingCostsMoreThanAnEdge) {
  geometry::CollisionWorld w = two_doors();
  w.add_object("crate", Shape::box(0.6, 0.8, 0.5), at(-0.45, 0.2, 0.25), true);  // y in [-0.2, 0.6]
  double deepest = 0.0;
  const CrossingRoute r = cheapest_crossing(w, query(), [&](const std::string&, double depth) {
    deepest = std::max(deepest, depth);
    return 10.0 * depth;
  });
  ASSERT_TRUE(r.found());
  ASSERT_EQ(r.objects, std::vector<std::string>{"crate"});
  // The robot's centre passes the door at y > -0.3 (the wall grown by its
  // 0.2 m), where the crate's grown edge is at -0.4: about 0.1 m deep, where
  // the centre is 0.5 m deep.
  EXPECT_LT(r.cost - kLine * 2.0 * r.length, 10.0 * 0.2);
  EXPECT_GT(deepest, 0.45);  // the floor has deeper cells than the route took
}

TEST(CrossingRoute, NoRouteWhereOnlyWallsAndUnmovablesLeadOn) {
  geometry::CollisionWorld w = two_doors();
  w.add_object("a", Shape::box(0.3, 1.0, 0.5), at(-0.5, 0.0, 0.25), true);
  w.add_object("b", Shape::box(0.3, 1.0, 0.5), at(-0.5, 2.5, 0.25), true);
  EXPECT_FALSE(cheapest_crossing(w, query(), [](const std::string&, double) { return kInf; }).found());
  // An end inside a wall, or off the grid.
  CrossingQuery q = query();
  q.to = {0.0, -2.0};
  EXPECT_FALSE(cheapest_crossing(w, q, [](const std::string&, double) { return 1.0; }).found());
  q.to = {9.0, 0.0};
  EXPECT_FALSE(cheapest_crossing(w, q, [](const std::string&, double) { return 1.0; }).found());
}

TEST(CrossingRoute, AnAttachedObjectIsNotOnTheFloor) {
  geometry::CollisionWorld w = two_doors();
  w.add_object("door_box", Shape::box(0.3, 1.0, 0.5), at(-0.5, 0.0, 0.25), true);
  w.add_object("side_box", Shape::box(0.3, 1.0, 0.5), at(-0.5, 2.5, 0.25), true);
  const CrossingRoute both = cheapest_crossing(w, query(), [](const std::string&, double) { return 5.0; });
  ASSERT_EQ(both.objects, std::vector<std::string>{"door_box"});
  geometry::RobotBody body;
  body.link = 0;
  body.shape = Shape::sphere(0.05);
  w.set_robot({body}, 1);
  w.attach("door_box", 0, {Isometry::Identity()});
  const CrossingRoute held = cheapest_crossing(w, query(), [](const std::string&, double) { return 5.0; });
  ASSERT_TRUE(held.found());
  EXPECT_TRUE(held.objects.empty());
}

// A path known from elsewhere, priced the same way: its length, and each
// object at the deepest point reached, in the order met.
TEST(CrossingRoute, APathIsPricedAtItsDeepestPoints) {
  geometry::CollisionWorld w = two_doors();
  w.add_object("first", Shape::box(0.3, 0.9, 0.5), at(-0.5, 0.0, 0.25), true);
  w.add_object("aside", Shape::box(0.3, 0.9, 0.5), at(-2.0, 3.0, 0.25), true);
  w.add_object("second", Shape::box(0.3, 0.9, 0.5), at(0.5, 0.1, 0.25), true);
  const CrossingRoute r = price_route(w, query(), {{-3.0, 0.0}, {3.0, 0.0}}, [](const std::string&, double depth) {
    return 10.0 * depth;
  });
  ASSERT_TRUE(r.found());
  EXPECT_EQ(r.objects, (std::vector<std::string>{"first", "second"}));
  EXPECT_NEAR(r.length, 6.0, 1e-9);
  // Through both centres' lines: first 0.15 + 0.2 deep, second (0.1 off its centre) 0.35 too.
  EXPECT_NEAR(r.cost, 2.0 * 6.0 + 10.0 * 0.35 + 10.0 * 0.35, 0.05);
  EXPECT_FALSE(price_route(w, query(), {{-3.0, 0.0}, {3.0, 0.0}}, [](const std::string& name, double) {
    return name == "second" ? kInf : 1.0;
  }).found());
}

TEST(BaseGrid, SignedDistanceIsNegativeInside) {
  const std::vector<Eigen::Vector2d> square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_NEAR(signed_distance_to_polygon(square, {1.0, 1.0}), -1.0, 1e-12);
  EXPECT_NEAR(signed_distance_to_polygon(square, {0.5, 1.0}), -0.5, 1e-12);
  EXPECT_NEAR(signed_distance_to_polygon(square, {3.0, 1.0}), 1.0, 1e-12);
  const auto cells = cells_near(square, 0.1, {0.0, 0.0, 0.5, 4, 4});
  EXPECT_EQ(cells.size(), 16u);  // every centre of the 2 m square's cells lies inside it
  for (const auto& [k, d] : cells) {
    (void)k;
    EXPECT_NEAR(d, -0.25, 0.5);
  }
}

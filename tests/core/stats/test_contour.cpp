// Unit tests of marching-squares iso-lines and the free-fall arch (core/stats/contour.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "core/stats/contour.h"

namespace sg {
namespace {

using Point = Polyline::Point;
using Field = std::function<double(double x, double z)>;
using Mask = std::function<bool(double x, double z)>;

const double kContourPi = std::acos(-1.0);

// A grid of nx × nz cells of size `cell` from (x0, z0), sampled from f at the cell centres.
Grid2D sample(double x0, double z0, double cell, int nx, int nz, const Field& f, const Mask& ok = nullptr) {
  Grid2D g{x0, z0, cell, nx, nz, {}, {}};
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      g.value.push_back(f(g.x_centre(i), g.z_centre(k)));
      if (ok) g.valid.push_back(ok(g.x_centre(i), g.z_centre(k)) ? 1 : 0);
    }
  return g;
}

double dist(const Point& p, double cx, double cz) { return std::hypot(p.x - cx, p.z - cz); }

// Signed area by the shoelace formula; the polyline is taken as closed.
double area(const Polyline& l) {
  double a = 0;
  for (std::size_t s = 0; s + 1 < l.points.size(); ++s)
    a += l.points[s].x * l.points[s + 1].z - l.points[s + 1].x * l.points[s].z;
  return 0.5 * a;
}

// True if open segments p–q and r–s cross properly (shared end points and touching do not count).
bool cross(const Point& p, const Point& q, const Point& r, const Point& s) {
  auto orient = [](const Point& a, const Point& b, const Point& c) {
    return (b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x);
  };
  const double d1 = orient(p, q, r), d2 = orient(p, q, s), d3 = orient(r, s, p), d4 = orient(r, s, q);
  return ((d1 > 1e-12 && d2 < -1e-12) || (d1 < -1e-12 && d2 > 1e-12)) &&
         ((d3 > 1e-12 && d4 < -1e-12) || (d3 < -1e-12 && d4 > 1e-12));
}

// Smoothed indicator of a disc of radius r around (cx, cz): 1 inside, 0 outside, 0.5 on the rim.
double disc(double x, double z, double cx, double cz, double r, double smooth = 0.05) {
  return 0.5 * (1.0 - std::tanh((std::hypot(x - cx, z - cz) - r) / smooth));
}

// [SECTION] Marching squares

TEST(Contour, CircleIsOneClosedChainWithinHalfACell) {
  const double cell = 0.1, cx = 0.23, cz = -0.41, r = 1.3;
  const Grid2D g = sample(-2, -2.5, cell, 40, 40, [&](double x, double z) { return std::hypot(x - cx, z - cz); });
  const std::vector<Polyline> lines = iso_lines(g, r);
  ASSERT_EQ(lines.size(), 1u);
  const Polyline& c = lines[0];
  EXPECT_TRUE(c.closed);
  ASSERT_GT(c.points.size(), 50u);
  EXPECT_EQ(c.points.front().x, c.points.back().x);
  EXPECT_EQ(c.points.front().z, c.points.back().z);
  for (const Point& p : c.points) EXPECT_NEAR(dist(p, cx, cz), r, 0.5 * cell) << p.x << ", " << p.z;
  EXPECT_NEAR(std::abs(area(c)), kContourPi * r * r, 0.02 * kContourPi * r * r);
  // The top of the circle, read at the centre line.
  EXPECT_NEAR(height_at_centre(c, cx), cz + r, 0.5 * cell);
}

TEST(Contour, HalfPlaneGivesOneStraightOpenLine) {
  // f = 0 on the tilted line z = 0.3 x + 0.17; a linear field is interpolated exactly.
  const double cell = 0.05;
  const Grid2D g = sample(-1, -1, cell, 40, 40, [](double x, double z) { return z - 0.3 * x - 0.17; });
  const std::vector<Polyline> lines = iso_lines(g, 0.0);
  ASSERT_EQ(lines.size(), 1u);
  const Polyline& l = lines[0];
  EXPECT_FALSE(l.closed);
  for (const Point& p : l.points) EXPECT_NEAR(p.z, 0.3 * p.x + 0.17, 1e-12);
  // It runs across the whole sampled width, first to last cell centre.
  const auto [lo, hi] = std::minmax(l.points.front().x, l.points.back().x);
  EXPECT_NEAR(lo, g.x_centre(0), 1e-12);
  EXPECT_NEAR(hi, g.x_centre(g.nx - 1), 1e-12);
}

TEST(Contour, MaskedCellsBreakTheCurve) {
  const double cell = 0.1;
  // Horizontal line z = 0.02 across 30 columns, with column 12 masked.
  const Grid2D g = sample(
      0, -1, cell, 30, 20, [](double, double z) { return z - 0.02; },
      [&](double x, double) { return std::abs(x - (12 + 0.5) * cell) > 0.25 * cell; });
  const std::vector<Polyline> lines = iso_lines(g, 0.0);
  ASSERT_EQ(lines.size(), 2u);
  for (const Polyline& l : lines) {
    EXPECT_FALSE(l.closed);
    for (const Point& p : l.points) {
      EXPECT_NEAR(p.z, 0.02, 1e-12);
      // Nothing inside the dual squares that touch the masked column's centres.
      EXPECT_FALSE(p.x > g.x_centre(11) + 1e-12 && p.x < g.x_centre(13) - 1e-12) << p.x;
    }
  }
  // A NaN (no samples) masks a cell just like `valid` does.
  Grid2D nan_grid = sample(0, -1, cell, 30, 20, [](double, double z) { return z - 0.02; });
  for (int k = 0; k < nan_grid.nz; ++k) nan_grid.value[k * nan_grid.nx + 12] = std::nan("");
  const std::vector<Polyline> nan_lines = iso_lines(nan_grid, 0.0);
  EXPECT_EQ(nan_lines.size(), 2u);
  for (const Polyline& l : nan_lines)
    for (const Point& p : l.points) {
      EXPECT_NEAR(p.z, 0.02, 1e-12);
      EXPECT_FALSE(p.x > g.x_centre(11) + 1e-12 && p.x < g.x_centre(13) - 1e-12) << p.x;
    }
}

TEST(Contour, SaddleFollowsTheMeanOfTheCorners) {
  // Corners: lower left 1, lower right 0, upper right 1, upper left 0. Mean 0.5.
  Grid2D g{0, 0, 1, 2, 2, {1, 0, 0, 1}, {}};
  // Level 0.4: the middle is inside, so the segments cut off the outside corners (1, 0) and (0, 1)
  // (cell centres at 0.5 and 1.5).
  auto nearest_corner = [](const Polyline& l) {
    const Point m{0.5 * (l.points.front().x + l.points.back().x), 0.5 * (l.points.front().z + l.points.back().z)};
    return Point{m.x < 1 ? 0.5 : 1.5, m.z < 1 ? 0.5 : 1.5};
  };
  for (double level : {0.4, 0.6}) {
    const std::vector<Polyline> lines = iso_lines(g, level);
    ASSERT_EQ(lines.size(), 2u) << level;
    for (const Polyline& l : lines) {
      ASSERT_EQ(l.points.size(), 2u);
      const Point c = nearest_corner(l);
      const bool corner_inside = g.at(c.x < 1 ? 0 : 1, c.z < 1 ? 0 : 1) >= level;
      EXPECT_EQ(corner_inside, level > 0.5) << "level " << level << ", corner " << c.x << ", " << c.z;
    }
    EXPECT_FALSE(cross(lines[0].points[0], lines[0].points[1], lines[1].points[0], lines[1].points[1]));
  }
}

TEST(Contour, RandomFieldFullOfSaddlesHasNoCrossingSegments) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  Grid2D g{0, 0, 1, 24, 24, {}, {}};
  for (int c = 0; c < g.nx * g.nz; ++c) g.value.push_back(u(rng));
  const std::vector<Polyline> lines = iso_lines(g, 0.5);
  std::vector<std::pair<Point, Point>> seg;
  for (const Polyline& l : lines)
    for (std::size_t s = 0; s + 1 < l.points.size(); ++s) seg.emplace_back(l.points[s], l.points[s + 1]);
  ASSERT_GT(seg.size(), 100u);
  int crossings = 0;
  for (std::size_t a = 0; a < seg.size(); ++a)
    for (std::size_t b = a + 1; b < seg.size(); ++b)
      crossings += cross(seg[a].first, seg[a].second, seg[b].first, seg[b].second);
  EXPECT_EQ(crossings, 0);
}

TEST(Contour, RejectsAGridWhoseSizesDisagree) {
  Grid2D g{0, 0, 1, 3, 3, std::vector<double>(8, 0.0), {}};
  EXPECT_FALSE(g.validate().empty());
  EXPECT_THROW(iso_lines(g, 0.5), std::invalid_argument);
}

// [SECTION] Free-fall arch

constexpr double kHalfWidth = 0.5;  // outlet half-width D0/2, m
constexpr double kCell = 0.05;      // m

// A free-fall fraction over a flat-bottomed outlet at z = 0: 1 inside a dome of radius `r`, 0 in the
// dense flow above and beside it. Below the outlet plane only the jet |x| < D0/2 holds grains (free
// fall); with `jet_only`, cells beside the jet are masked, otherwise they are empty-valued 0.
Field dome(double r) {
  return [r](double x, double z) {
    if (z < 0) return std::abs(x) < kHalfWidth ? 1.0 : 0.0;
    return disc(x, z, 0, 0, r);
  };
}
Grid2D hopper_grid(const Field& f, bool jet_only = true) {
  const Mask ok = [](double x, double z) { return z >= 0 || std::abs(x) < kHalfWidth; };
  return sample(-2, -0.5, kCell, 80, 60, f, jet_only ? ok : Mask{});
}

TEST(Arch, FindsTheDomeOverTheOutlet) {
  for (double r : {0.5, 0.62, 0.8}) {
    for (bool jet_only : {true, false}) {
      const std::vector<Polyline> lines = iso_lines(hopper_grid(dome(r), jet_only), 0.5);
      const std::optional<Polyline> arch = arch_spanning_outlet(lines, kHalfWidth, 0.0, kCell);
      ASSERT_TRUE(arch) << "r " << r << ", jet_only " << jet_only;
      EXPECT_NEAR(height_at_centre(*arch), r, 0.5 * kCell);
      // Foot to foot on opposite sides, and nothing of the jet below the outlet plane.
      EXPECT_LE(std::min(arch->points.front().x, arch->points.back().x), -0.8 * kHalfWidth);
      EXPECT_GE(std::max(arch->points.front().x, arch->points.back().x), 0.8 * kHalfWidth);
      for (const Point& p : arch->points) {
        EXPECT_GE(p.z, -0.5 * kCell);
        EXPECT_NEAR(dist(p, 0, 0), r, 0.5 * kCell);
      }
      // The cell size estimated from the lines gives the same arch.
      const std::optional<Polyline> guessed = arch_spanning_outlet(lines, kHalfWidth, 0.0);
      ASSERT_TRUE(guessed);
      EXPECT_EQ(height_at_centre(*guessed), height_at_centre(*arch));
    }
  }
}

TEST(Arch, IgnoresABlobAboveOrBesideTheOutlet) {
  // A pocket of free fall straight above the arch (its line crosses x = 0 twice) and another beside
  // it; neither rests on the outlet edges, so neither is a candidate.
  const double r = 0.6;
  const Field f = [&](double x, double z) {
    return std::max({dome(r)(x, z), disc(x, z, 0, 1.6, 0.3), disc(x, z, 1.3, 0.9, 0.25)});
  };
  const std::vector<Polyline> lines = iso_lines(hopper_grid(f), 0.5);
  ASSERT_EQ(lines.size(), 3u);
  const std::optional<Polyline> arch = arch_spanning_outlet(lines, kHalfWidth, 0.0, kCell);
  ASSERT_TRUE(arch);
  EXPECT_NEAR(height_at_centre(*arch), r, 0.5 * kCell);

  // Without the dome, only the blobs are left and there is no arch.
  const Field blobs_only = [&](double x, double z) {
    return std::max(disc(x, z, 0, 1.6, 0.3), disc(x, z, 1.3, 0.9, 0.25));
  };
  EXPECT_FALSE(arch_spanning_outlet(iso_lines(hopper_grid(blobs_only), 0.5), kHalfWidth, 0.0, kCell));
}

TEST(Arch, TakesTheLowestOfNestedSpanningContours) {
  // Free fall inside r < 0.6 and again in a band 1.0 < r < 1.3: three spanning iso-lines.
  const Field f = [](double x, double z) {
    if (z < 0) return std::abs(x) < kHalfWidth ? 1.0 : 0.0;
    return disc(x, z, 0, 0, 0.6) + disc(x, z, 0, 0, 1.3) - disc(x, z, 0, 0, 1.0);
  };
  std::vector<Polyline> lines = iso_lines(hopper_grid(f), 0.5);
  ASSERT_GE(lines.size(), 3u);
  // The choice must not depend on the order the lines come in.
  for (int order = 0; order < 2; ++order) {
    const std::optional<Polyline> arch = arch_spanning_outlet(lines, kHalfWidth, 0.0, kCell);
    ASSERT_TRUE(arch);
    EXPECT_NEAR(height_at_centre(*arch), 0.6, 0.5 * kCell) << "order " << order;
    std::reverse(lines.begin(), lines.end());
  }
}

TEST(Arch, AHookWithBothFeetOnOneSideIsNotAnArch) {
  // Rises from the left edge, passes over x = 0 and comes back down to the left edge.
  const Polyline hook{{{-0.6, 0.0}, {-0.3, 0.3}, {0.2, 0.3}, {0.2, 0.2}, {-0.7, 0.05}}, false};
  EXPECT_TRUE(std::isfinite(height_at_centre(hook)));
  EXPECT_FALSE(arch_spanning_outlet({hook}, kHalfWidth, 0.0, kCell));
}

TEST(Arch, ALineThatMissesTheOutletEdgesIsNotAnArch) {
  // A dome over the middle of the outlet only, sampled above the outlet plane: its line ends at
  // |x| = 0.3 < 0.8 D0/2. (With a jet of 1 below it the line would run along the outlet plane out to
  // the edges, and rightly count as spanning.)
  const Grid2D g = sample(-2, 0, kCell, 80, 50, [](double x, double z) { return disc(x, z, 0, 0, 0.3); });
  EXPECT_FALSE(arch_spanning_outlet(iso_lines(g, 0.5), kHalfWidth, 0.0, kCell));

  // A line over the outlet whose way to the edges dives below the outlet plane first.
  const Polyline dive{{{-0.6, -0.1}, {-0.6, -0.5}, {-0.2, -0.5}, {-0.2, 0.3}, {0.2, 0.3}, {0.2, -0.5},
                       {0.6, -0.5}, {0.6, -0.1}},
                      false};
  EXPECT_FALSE(arch_spanning_outlet({dive}, kHalfWidth, 0.0, kCell));
  // The same shape kept above the plane is an arch of height 0.3.
  Polyline kept = dive;
  for (Point& p : kept.points) p.z = std::max(p.z, 0.0);
  const std::optional<Polyline> arch = arch_spanning_outlet({kept}, kHalfWidth, 0.0, kCell);
  ASSERT_TRUE(arch);
  EXPECT_NEAR(height_at_centre(*arch), 0.3, 1e-12);
}

TEST(Arch, HeightAtCentreTakesTheHighestCrossing) {
  Polyline zig{{{-1, 0}, {1, 0.2}, {-1, 0.7}, {1, 0.4}}, false};
  EXPECT_NEAR(height_at_centre(zig), 0.55, 1e-12);
  EXPECT_NEAR(height_at_centre(zig, 0.5), 0.475, 1e-12);
  EXPECT_TRUE(std::isnan(height_at_centre(zig, 2.0)));
}

TEST(Arch, IdealArchIsTheSemicircleOverTheOutlet) {
  const Polyline a = ideal_arch(kHalfWidth, 33);
  ASSERT_EQ(a.points.size(), 33u);
  EXPECT_NEAR(a.points.front().x, -kHalfWidth, 1e-12);
  EXPECT_NEAR(a.points.back().x, kHalfWidth, 1e-12);
  for (const Point& p : a.points) {
    EXPECT_NEAR(dist(p, 0, 0), kHalfWidth, 1e-12);
    EXPECT_GE(p.z, -1e-12);
  }
  EXPECT_NEAR(height_at_centre(a), kHalfWidth, 1e-12);
  // The ideal arch over the outlet is itself an arch spanning it.
  EXPECT_TRUE(arch_spanning_outlet({a}, kHalfWidth, 0.0, kCell));
  EXPECT_THROW(ideal_arch(kHalfWidth, 1), std::invalid_argument);
  EXPECT_THROW(ideal_arch(0.0, 10), std::invalid_argument);
}

}  // namespace
}  // namespace sg

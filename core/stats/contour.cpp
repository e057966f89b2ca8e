#include "core/stats/contour.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace sg {

using Point = Polyline::Point;

// [SECTION] Grid2D

bool Grid2D::is_valid(int i, int k) const {
  const std::size_t c = static_cast<std::size_t>(k) * nx + i;
  return (valid.empty() || valid[c] != 0) && std::isfinite(value[c]);
}

std::vector<std::string> Grid2D::validate() const {
  std::vector<std::string> msgs;
  if (nx < 1 || nz < 1)
    msgs.push_back("grid has " + std::to_string(nx) + " x " + std::to_string(nz) + " cells; it needs at least 1 x 1");
  if (!(cell > 0) || !std::isfinite(cell))
    msgs.push_back("grid cell size is " + std::to_string(cell) + " m; it must be > 0");
  const std::size_t n = static_cast<std::size_t>(std::max(nx, 0)) * static_cast<std::size_t>(std::max(nz, 0));
  if (value.size() != n)
    msgs.push_back("grid has " + std::to_string(value.size()) + " values for nx * nz = " + std::to_string(n) +
                   " cells");
  if (!valid.empty() && valid.size() != n)
    msgs.push_back("grid mask has " + std::to_string(valid.size()) + " entries for nx * nz = " +
                   std::to_string(n) + " cells (leave it empty to mark every cell valid)");
  return msgs;
}

// [SECTION] Marching squares

namespace {

// The crossings and segments of one level, before they are chained. A crossing lives on a dual edge
// and is keyed by it, so the two squares that share an edge share its crossing: that is what links
// their segments. Each edge holds at most one crossing and each square at most one segment per edge,
// so a crossing has at most two neighbours.
struct ContourGraph {
  std::vector<Point> point;               // crossing positions, m
  std::vector<std::array<int, 2>> nbr;    // neighbouring crossings, -1 = none
  std::unordered_map<std::int64_t, int> by_edge;

  int crossing(std::int64_t edge, const Point& p) {
    const auto [it, inserted] = by_edge.try_emplace(edge, static_cast<int>(point.size()));
    if (inserted) {
      point.push_back(p);
      nbr.push_back({-1, -1});
    }
    return it->second;
  }
  void link(int a, int b) {
    (nbr[a][0] < 0 ? nbr[a][0] : nbr[a][1]) = b;
    (nbr[b][0] < 0 ? nbr[b][0] : nbr[b][1]) = a;
  }
};

// Walk every chain of the graph once: open chains from their ends first, then the loops left over.
std::vector<Polyline> chain(const ContourGraph& g) {
  const int n = static_cast<int>(g.point.size());
  std::vector<char> seen(n, 0);
  std::vector<Polyline> out;
  auto walk = [&](int start) {
    Polyline line;
    int prev = -1, cur = start;
    while (cur >= 0 && !seen[cur]) {
      seen[cur] = 1;
      line.points.push_back(g.point[cur]);
      const int next = g.nbr[cur][0] != prev ? g.nbr[cur][0] : g.nbr[cur][1];
      prev = cur;
      cur = next;
    }
    if (cur == start) {  // came back round: a loop
      line.closed = true;
      line.points.push_back(g.point[start]);
    }
    // A level equal to a corner value puts two crossings on that corner; drop the zero-length steps.
    line.points.erase(std::unique(line.points.begin(), line.points.end(),
                                  [](const Point& a, const Point& b) { return a.x == b.x && a.z == b.z; }),
                      line.points.end());
    if (line.points.size() >= 2) out.push_back(std::move(line));
  };
  for (int c = 0; c < n; ++c)
    if (!seen[c] && (g.nbr[c][0] < 0 || g.nbr[c][1] < 0)) walk(c);
  for (int c = 0; c < n; ++c)
    if (!seen[c]) walk(c);
  return out;
}

}  // namespace

std::vector<Polyline> iso_lines(const Grid2D& grid, double level) {
  const std::vector<std::string> problems = grid.validate();
  if (!problems.empty()) throw std::invalid_argument("iso_lines: " + problems.front());

  // Corners of the dual square (i, k), counter-clockwise from lower left, and its edges as corner pairs:
  // e0 bottom, e1 right, e2 top, e3 left. Each corner is cut off by the two edges that touch it.
  constexpr int di[4] = {0, 1, 1, 0}, dk[4] = {0, 0, 1, 1};
  constexpr int edge_end[4][2] = {{0, 1}, {1, 2}, {3, 2}, {0, 3}};
  constexpr int corner_edges[4][2] = {{0, 3}, {0, 1}, {1, 2}, {2, 3}};

  ContourGraph g;
  for (int k = 0; k + 1 < grid.nz; ++k) {
    for (int i = 0; i + 1 < grid.nx; ++i) {
      double v[4];
      bool in[4];
      bool usable = true;
      for (int c = 0; c < 4 && usable; ++c) {
        usable = grid.is_valid(i + di[c], k + dk[c]);
        if (usable) v[c] = grid.at(i + di[c], k + dk[c]);
      }
      if (!usable) continue;
      for (int c = 0; c < 4; ++c) in[c] = v[c] >= level;

      // Crossing on each edge whose ends disagree, linearly interpolated from the edge's first corner.
      int node[4] = {-1, -1, -1, -1};
      int crossed = 0;
      for (int e = 0; e < 4; ++e) {
        const int a = edge_end[e][0], b = edge_end[e][1];
        if (in[a] == in[b]) continue;
        const double t = (level - v[a]) / (v[b] - v[a]);  // in [0, 1]; v[a] != v[b] since they disagree
        const double xa = grid.x_centre(i + di[a]), za = grid.z_centre(k + dk[a]);
        const double xb = grid.x_centre(i + di[b]), zb = grid.z_centre(k + dk[b]);
        // Key: 2 × (index of the edge's first corner) + 1 if the edge runs along z.
        const bool vertical = (e == 1 || e == 3);
        const std::int64_t key =
            2 * (static_cast<std::int64_t>(k + dk[a]) * grid.nx + (i + di[a])) + (vertical ? 1 : 0);
        node[e] = g.crossing(key, {xa + t * (xb - xa), za + t * (zb - za)});
        ++crossed;
      }
      if (crossed == 2) {
        int a = -1, b = -1;
        for (int e = 0; e < 4; ++e)
          if (node[e] >= 0) (a < 0 ? a : b) = node[e];
        g.link(a, b);
      } else if (crossed == 4) {
        // Saddle: inside corners on one diagonal. If the square's mean is inside, the inside corners
        // connect through the middle and the segments cut off the two outside corners; otherwise the
        // reverse. Both segments then hug opposite corners and cannot cross.
        const bool middle_in = 0.25 * (v[0] + v[1] + v[2] + v[3]) >= level;
        for (int c = 0; c < 4; ++c)
          if (in[c] != middle_in) g.link(node[corner_edges[c][0]], node[corner_edges[c][1]]);
      }
    }
  }
  return chain(g);
}

// [SECTION] Free-fall arch

namespace {

// z where segment a–b crosses the vertical x = x_line. Half-open in x so that a vertex lying exactly on
// the line is counted by one of its two segments, not both.
bool crossing_z(const Point& a, const Point& b, double x_line, double& z) {
  if ((a.x < x_line) == (b.x < x_line)) return false;
  z = a.z + (x_line - a.x) / (b.x - a.x) * (b.z - a.z);
  return true;
}

}  // namespace

double height_at_centre(const Polyline& line, double x) {
  double best = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t s = 0; s + 1 < line.points.size(); ++s) {
    double z;
    if (crossing_z(line.points[s], line.points[s + 1], x, z) && !(z <= best)) best = z;
  }
  return best;
}

std::optional<Polyline> arch_spanning_outlet(const std::vector<Polyline>& lines, double outlet_half_width,
                                             double z_bottom, double cell) {
  const double w = outlet_half_width;
  if (!(cell > 0)) {
    cell = 0;
    for (const Polyline& l : lines)
      for (std::size_t s = 0; s + 1 < l.points.size(); ++s)
        cell = std::max(cell, std::hypot(l.points[s + 1].x - l.points[s].x, l.points[s + 1].z - l.points[s].z));
  }
  const double tol = 1.5 * cell + 0.2 * w;  // m: how far a foot may sit from the outlet plane
  auto is_foot = [&](const Point& p) { return std::abs(p.x) >= 0.8 * w && std::abs(p.z - z_bottom) <= tol; };

  std::optional<Polyline> best;
  double best_h = std::numeric_limits<double>::infinity();
  for (const Polyline& l : lines) {
    const std::vector<Point>& p = l.points;
    if (p.size() < 2) continue;
    // A closed line repeats its first point: walk its m distinct points cyclically.
    const long m = static_cast<long>(l.closed ? p.size() - 1 : p.size());
    auto at = [&](long j) -> const Point& { return p[static_cast<std::size_t>(((j % m) + m) % m)]; };
    auto in_range = [&](long j) { return l.closed || (j >= 0 && j < m); };

    // From the vertex j, step by `dir` to the first foot; fails below the outlet plane or at an open end.
    auto find_foot = [&](long j, long dir, long& foot) {
      for (long steps = 0; steps < m && in_range(j); ++steps, j += dir) {
        if (at(j).z < z_bottom - tol) return false;
        if (is_foot(at(j))) {
          foot = j;
          return true;
        }
      }
      return false;
    };

    const long segments = l.closed ? m : m - 1;
    for (long s = 0; s < segments; ++s) {
      double zc;
      if (!crossing_z(at(s), at(s + 1), 0.0, zc) || !(zc > z_bottom)) continue;
      long a, b;
      if (!find_foot(s, -1, a) || !find_foot(s + 1, +1, b)) continue;
      if ((at(a).x < 0) == (at(b).x < 0)) continue;  // both feet on one side: not spanning
      if (b - a >= m) continue;                       // a loop walked all the way round onto itself
      Polyline arc;
      for (long j = a; j <= b; ++j) arc.points.push_back(at(j));
      const double h = height_at_centre(arc) - z_bottom;
      if (h < best_h) {
        best_h = h;
        best = std::move(arc);
      }
    }
  }
  return best;
}

Polyline ideal_arch(double outlet_half_width, int points) {
  if (points < 2) throw std::invalid_argument("ideal_arch: needs at least 2 points, got " + std::to_string(points));
  if (!(outlet_half_width > 0))
    throw std::invalid_argument("ideal_arch: outlet half-width must be > 0 m, got " +
                                std::to_string(outlet_half_width));
  Polyline arch;
  arch.points.reserve(points);
  const double pi = std::acos(-1.0);
  for (int j = 0; j < points; ++j) {
    const double angle = pi * (1.0 - static_cast<double>(j) / (points - 1));  // π (left) → 0 (right)
    arch.points.push_back({outlet_half_width * std::cos(angle), outlet_half_width * std::sin(angle)});
  }
  return arch;
}

}  // namespace sg

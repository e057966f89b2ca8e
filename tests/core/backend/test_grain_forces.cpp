// The shared per-grain routines (grain_forces.h, grain_motion.h) on hand-built arrays: the force of one
// contact against the contact law evaluated directly, Newton's third law to the bit, and the same
// result whether a list row and the wall springs are packed (the CPU's layout) or column-major (the
// CUDA backend's layout).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/backend/grain_forces.h"
#include "core/backend/grain_motion.h"
#include "support/paths.h"

namespace sg {
namespace {

// Three grains: 0 and 1 overlap (and move against each other, 0 spins), 2 is alone and touches the
// floor plane z = 0 while sliding along x. Arrays are owned here; arrays() points GrainArrays at them.
struct ThreeGrains {
  static constexpr int n = 3;
  std::vector<double> x{0.0, 0.0019, 0.01}, y{0, 0.0002, 0}, z{0.01, 0.0101, 0.00095};
  std::vector<double> vx{0.1, -0.05, 0.05}, vy{0, 0, 0}, vz{0, 0.02, -0.1};
  std::vector<double> wx{0, 0, 0}, wy{3.0, 0, 0}, wz{0, 0, 0};
  std::vector<double> fx = std::vector<double>(n), fy = fx, fz = fx, tx = fx, ty = fx, tz = fx;
  std::vector<double> radius{0.001, 0.001, 0.001}, mass{1.1e-5, 1.1e-5, 1.1e-5};
  std::vector<std::int32_t> material{0, 0, 0}, id{10, 11, 12}, contacts{0, 0, 0};
  std::vector<double> x_ref = x, y_ref = y, z_ref = z;
  std::vector<std::uint8_t> reset{0, 0, 0};

  GrainArrays<double> arrays() {
    GrainArrays<double> g;
    g.n = n;
    g.x = x.data(), g.y = y.data(), g.z = z.data(), g.vx = vx.data(), g.vy = vy.data(), g.vz = vz.data();
    g.wx = wx.data(), g.wy = wy.data(), g.wz = wz.data(), g.fx = fx.data(), g.fy = fy.data(), g.fz = fz.data();
    g.tx = tx.data(), g.ty = ty.data(), g.tz = tz.data(), g.radius = radius.data(), g.mass = mass.data();
    g.material = material.data(), g.id = id.data(), g.contacts = contacts.data();
    g.x_ref = x_ref.data(), g.y_ref = y_ref.data(), g.z_ref = z_ref.data(), g.reset = reset.data();
    return g;
  }
};

struct Model {
  std::vector<PairMaterial<double>> pairs{with_damping(PairMaterial<double>{7e9, 2.6e9, -0.2, 0.5})};
  std::vector<Wall<double>> walls{Wall<double>{}};  // the plane z = 0, normal +z
  GrainForceModel<double> model() const {
    GrainForceModel<double> m;
    m.gravity = {0, 0, -9.81}, m.dt = 1e-6, m.n_materials = 1, m.grain_pairs = pairs.data();
    m.n_walls = 1, m.walls = walls.data(), m.wall_pairs = pairs.data();
    return m;
  }
};

TEST(GrainForces, OneContactIsTheContactLawPlusGravityAndTheSidesAreExactOpposites) {
  ThreeGrains s;
  const GrainArrays<double> g = s.arrays();
  const Model m;
  // Packed rows: 0 lists 1, 1 lists 0, 2 lists nobody; springs start at a value to be advanced.
  std::vector<std::int32_t> partner{1, 0}, partner_id{11, 10};
  std::vector<Vec3<double>> spring{{1e-7, 0, 0}, {-1e-7, 0, 0}};
  std::vector<Vec3<double>> wall_spring(3, Vec3<double>{0, 0, 0});
  for (int i = 0; i < 3; ++i) {
    const NeighborRow<double> row{partner.data() + (i == 1), partner_id.data() + (i == 1), spring.data() + (i == 1), 1,
                                  i < 2 ? 1 : 0};
    grain_forces<double, true, true, false>(g, i, row, {wall_spring.data() + i, 1}, m.model());
  }
  // The contact law on its own, from grain 0's side.
  ContactPoint<double> c;
  ASSERT_TRUE(grain_grain_contact<double>({s.x[0], s.y[0], s.z[0]}, {s.vx[0], s.vy[0], s.vz[0]}, {0, 3.0, 0}, 0.001,
                                          1.1e-5, {s.x[1], s.y[1], s.z[1]}, {s.vx[1], s.vy[1], s.vz[1]}, {0, 0, 0},
                                          0.001, 1.1e-5, c));
  Vec3<double> xi{1e-7, 0, 0};
  const ContactForce<double> f = hertz_mindlin(c, m.pairs[0], xi, 1e-6, false);
  EXPECT_EQ(s.fx[0], f.force.x + 0.0);
  EXPECT_EQ(s.fz[0], (1.1e-5 * -9.81) + f.force.z);
  EXPECT_EQ(s.tx[0], f.torque.x);
  EXPECT_EQ(s.ty[0], f.torque.y);
  EXPECT_EQ(s.tz[0], f.torque.z);
  EXPECT_EQ(spring[0], xi);
  // Newton's third law to the last bit (the contact forces, gravity aside).
  EXPECT_EQ(s.fx[0], -s.fx[1]);
  EXPECT_EQ(s.fy[0], -s.fy[1]);
  EXPECT_NE(s.fy[0], 0.0);
  EXPECT_EQ(s.contacts[0], 1);
  EXPECT_EQ(s.contacts[1], 1);
  // Grain 2 rests on the floor only.
  EXPECT_EQ(s.contacts[2], 1);
  EXPECT_GT(s.fz[2], 0.0);
  EXPECT_NE(wall_spring[2], (Vec3<double>{0, 0, 0}));
}

TEST(GrainForces, PackedAndColumnMajorStorageGiveTheSameBits) {
  ThreeGrains a, b;
  const Model m;
  // Packed: rows one after another. Column-major with capacity 2: entry k of grain i at k * 3 + i.
  std::vector<std::int32_t> p_partner{1, 0}, p_id{11, 10};
  std::vector<Vec3<double>> p_spring{{1e-7, 2e-8, 0}, {-1e-7, -2e-8, 0}}, p_wall(3, Vec3<double>{0, 0, 0});
  std::vector<std::int32_t> c_partner(6, -1), c_id(6, -1);
  std::vector<Vec3<double>> c_spring(6, Vec3<double>{9, 9, 9}), c_wall(3, Vec3<double>{0, 0, 0});
  c_partner[0] = 1, c_id[0] = 11, c_spring[0] = p_spring[0];
  c_partner[1] = 0, c_id[1] = 10, c_spring[1] = p_spring[1];
  const int counts[3] = {1, 1, 0};
  for (int step = 0; step < 3; ++step)
    for (int i = 0; i < 3; ++i) {
      const int off = i == 1 ? 1 : 0;
      grain_forces<double, true, true, false>(a.arrays(), i,
                                              {p_partner.data() + off, p_id.data() + off, p_spring.data() + off, 1,
                                               counts[i]},
                                              {p_wall.data() + i, 1}, m.model());
      grain_forces<double, true, true, false>(b.arrays(), i,
                                              {c_partner.data() + i, c_id.data() + i, c_spring.data() + i, 3,
                                               counts[i]},
                                              {c_wall.data() + i, 3}, m.model());
    }
  EXPECT_EQ(a.fx, b.fx);
  EXPECT_EQ(a.fy, b.fy);
  EXPECT_EQ(a.fz, b.fz);
  EXPECT_EQ(a.tx, b.tx);
  EXPECT_EQ(a.ty, b.ty);
  EXPECT_EQ(a.tz, b.tz);
  EXPECT_EQ(p_spring[0], c_spring[0]);
  EXPECT_EQ(p_spring[1], c_spring[1]);
  EXPECT_EQ(c_spring[3], (Vec3<double>{9, 9, 9}));  // beyond the row: untouched
}

TEST(GrainForces, AnOpenedContactDropsItsSpringAndTheFrictionlessVariantTouchesNoSpring) {
  ThreeGrains s;
  s.x[1] = 0.01;  // grain 1 far from grain 0
  const Model m;
  std::vector<std::int32_t> partner{1}, partner_id{11};
  std::vector<Vec3<double>> spring{{1e-7, 0, 0}}, wall_spring(3, Vec3<double>{0, 0, 0});
  grain_forces<double, false, false, false>(s.arrays(), 0, {partner.data(), partner_id.data(), spring.data(), 1, 1},
                                            {wall_spring.data(), 1}, m.model());
  EXPECT_EQ(spring[0], (Vec3<double>{1e-7, 0, 0}));  // frictionless: no spring traffic
  EXPECT_EQ(s.contacts[0], 0);
  grain_forces<double, true, true, false>(s.arrays(), 0, {partner.data(), partner_id.data(), spring.data(), 1, 1},
                                          {wall_spring.data(), 1}, m.model());
  EXPECT_EQ(spring[0], (Vec3<double>{0, 0, 0}));
  EXPECT_EQ(s.fz[0], 1.1e-5 * -9.81);
}

TEST(GrainMotion, TwoHalfKicksAreTwoAdditionsAndTheDriftReportsTheDisplacementSinceTheRebuild) {
  ThreeGrains a, b;
  a.fx = b.fx = {1e-4, 0, 0}, a.ty = b.ty = {2e-9, 0, 0};
  const double h = 5e-7;
  kick_grain<double, true, false>(a.arrays(), 0, h, 2, true);
  kick_grain<double, true, false>(b.arrays(), 0, h, 1, true);
  kick_grain<double, true, false>(b.arrays(), 0, h, 1, true);
  EXPECT_EQ(a.vx[0], b.vx[0]);
  EXPECT_EQ(a.wy[0], b.wy[0]);
  const double dv = (h * (1.0 / 1.1e-5)) * 1e-4;
  EXPECT_EQ(a.vx[0], (0.1 + dv) + dv);
  EXPECT_GT(a.wy[0], 3.0);
  // Rotation off: ω is not integrated even by the general variant.
  ThreeGrains c;
  c.ty = {2e-9, 0, 0};
  kick_grain<double, true, false>(c.arrays(), 0, h, 1, false);
  EXPECT_EQ(c.wy[0], 3.0);
  // Drift: x += dt v, and the squared distance from x_ref.
  ThreeGrains d;
  const double d2 = drift_grain<double, false>(d.arrays(), 0, {0.1, 0, 0}, 1e-3);
  EXPECT_EQ(d.x[0], 0.0 + 1e-3 * 0.1);
  EXPECT_EQ(d2, (1e-3 * 0.1) * (1e-3 * 0.1));
}

// walls_within marks the walls within reach of a grain's surface; wall_contacts looking at those only
// gives the force, torque, contact count and springs of looking at every wall, to the bit.
TEST(GrainForces, WallsWithinReachAreAllThatAGrainCanTouch) {
  ThreeGrains s;
  Model m;
  Wall<double> side;  // the plane x = 0.02, normal −x: 9 mm from grain 2's surface
  side.origin = {0.02, 0, 0}, side.normal = {-1, 0, 0};
  m.walls.push_back(side);
  m.pairs.push_back(m.pairs[0]);  // [material 0 x 2 walls]
  GrainForceModel<double> model = m.model();
  model.n_walls = 2, model.walls = m.walls.data(), model.wall_pairs = m.pairs.data();
  const Vec3<double> x2{s.x[2], s.y[2], s.z[2]};
  EXPECT_EQ(walls_within(model, x2, s.radius[2], 0.001), 1u) << "the floor it touches only";
  EXPECT_EQ(walls_within(model, x2, s.radius[2], 0.0095), 3u) << "and the side within 9.5 mm";
  EXPECT_EQ(walls_within(model, Vec3<double>{0.01, 0, 0.01}, 0.001, 0.001), 0u) << "grain 0 is far from both";
  const GrainArrays<double> g = s.arrays();
  const GrainAtContact<double> a = grain_at_contact<double, true, false>(g, 2, model);
  for (double reach : {0.001, 0.0095}) {
    std::vector<Vec3<double>> all_walls(2, Vec3<double>{1e-7, 0, 0}), near_walls = all_walls;
    all_walls[1] = near_walls[1] = Vec3<double>{0, 0, 0};  // no history with the side it does not touch
    Vec3<double> f_all{0, 0, 0}, t_all{0, 0, 0}, f_near{0, 0, 0}, t_near{0, 0, 0};
    const int c_all = wall_contacts<double, true, true>(a, {all_walls.data(), 1}, model, f_all, t_all);
    const int c_near = wall_contacts<double, true, true>(a, {near_walls.data(), 1}, model, f_near, t_near,
                                                         walls_within(model, x2, s.radius[2], reach));
    EXPECT_EQ(c_all, 1);
    EXPECT_EQ(c_near, c_all);
    EXPECT_EQ(f_near, f_all);
    EXPECT_EQ(t_near, t_all);
    EXPECT_EQ(near_walls, all_walls);
  }
}

TEST(GrainMotion, ARelocatedGrainIsAtRestFeelsOnlyGravityAndLosesItsHistory) {
  ThreeGrains s;
  s.fx[1] = 5, s.tz[1] = 7, s.contacts[1] = 4;
  std::vector<Vec3<double>> wall_spring(6, Vec3<double>{1, 1, 1});  // column-major, 2 walls x 3 grains
  relocate_grain(s.arrays(), 1, Vec3<double>{0.02, 0, 0.05}, Vec3<double>{0, 0, -9.81}, wall_spring.data() + 1, 3, 2);
  EXPECT_EQ(s.x[1], 0.02);
  EXPECT_EQ(s.z[1], 0.05);
  EXPECT_EQ(s.vx[1], 0.0);
  EXPECT_EQ(s.vz[1], 0.0);
  EXPECT_EQ(s.fx[1], 0.0);
  EXPECT_EQ(s.fz[1], 1.1e-5 * -9.81);
  EXPECT_EQ(s.tz[1], 0.0);
  EXPECT_EQ(s.contacts[1], 0);
  EXPECT_EQ(s.reset[1], 1);
  EXPECT_EQ(wall_spring[1], (Vec3<double>{0, 0, 0}));
  EXPECT_EQ(wall_spring[4], (Vec3<double>{0, 0, 0}));
  EXPECT_EQ(wall_spring[0], (Vec3<double>{1, 1, 1}));  // another grain's
}

}  // namespace
}  // namespace sg

namespace sg {
namespace {

// The loops are written once: no backend source calls the contact law or the wall contact itself, they
// all go through grain_forces(). (A source that did would be a second copy of the force loop.)
TEST(GrainForces, NoBackendSourceCallsTheContactLawDirectly) {
  const std::filesystem::path root = std::filesystem::path(sg::test::source_dir()) / "core/backend";
  int sources = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".cpp" && ext != ".cu" && ext != ".cuh" && ext != ".h") continue;
    if (entry.path().filename() == "grain_forces.h") continue;
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const char* call : {"hertz_mindlin(", "hertz_normal_force(", "grain_grain_contact", "grain_wall_contact"})
      EXPECT_EQ(text.find(call), std::string::npos) << entry.path() << " calls " << call;
    ++sources;
  }
  EXPECT_GT(sources, 20);  // both backends were read
}

}  // namespace
}  // namespace sg

// Chung & Ooi (2011) impact benchmarks 1, 2, 3, 5, 6 and 7, run from the scene files in
// assets/scenes/validation through the scene loader and the CPU backend, against the expected values
// in tests/data/chung_ooi_reference.toml.
#include <gtest/gtest.h>

#include <cmath>
#include <toml++/toml.h>

#include "support/impact_harness.h"

namespace sg::test {
namespace {

const toml::table& reference() {
  static const toml::table ref = toml::parse_file(source_path("tests/data/chung_ooi_reference.toml"));
  return ref;
}
double expected(const std::string& path) { return reference().at_path(path).value<double>().value(); }
std::vector<double> ref_list(const std::string& path) {
  std::vector<double> out;
  for (const auto& v : *reference().at_path(path).as_array()) out.push_back(v.value<double>().value());
  return out;
}

Scene validation_scene(const std::string& file) { return load_repo_scene("assets/scenes/validation/" + file); }

// Set e (or μ) of every material and pair of the scene.
void set_restitution(Scene& s, double e) {
  for (auto& m : s.materials) m.restitution = e;
  for (auto& v : s.pair_restitution) v = e;
}

#define EXPECT_REL(actual, expected, tol) \
  EXPECT_NEAR((actual) / (expected), 1.0, (tol)) << #actual " = " << (actual) << ", expected " << (expected)

// ---- Test 1: two identical spheres, head-on, elastic -------------------------------------------
class Test1 : public ::testing::TestWithParam<std::string> {};
TEST_P(Test1, HertzPeakAndDurationAndElasticRebound) {
  const std::string mat = GetParam();
  const ImpactRecord r = run_impact(validation_scene("chung_ooi_1_" + mat + ".toml"));
  ASSERT_TRUE(r.separated);
  const double tol = expected("test1.tolerance_relative");
  EXPECT_REL(r.max_overlap * 1e6, expected("test1." + mat + ".delta_max_um"), tol);
  EXPECT_REL(r.max_force * 1e-3, expected("test1." + mat + ".f_max_kn"), tol);
  EXPECT_REL(r.contact_time * 1e6, expected("test1." + mat + ".t_c_us"), tol);
  const double rebound = r.after.vx[1] - r.after.vx[0];
  EXPECT_REL(rebound, 20.0, expected("test1.rebound_tolerance_relative"));
}
INSTANTIATE_TEST_SUITE_P(ChungOoi, Test1, ::testing::Values("glass", "limestone"));

// ---- Test 2: sphere on a rigid plane, normal, elastic --------------------------------------------
class Test2 : public ::testing::TestWithParam<std::string> {};
TEST_P(Test2, HertzPeakAndDurationOnRigidPlane) {
  const std::string mat = GetParam();
  const ImpactRecord r = run_impact(validation_scene("chung_ooi_2_" + mat + ".toml"));
  ASSERT_TRUE(r.separated);
  const double tol = expected("test2.tolerance_relative");
  EXPECT_REL(r.max_overlap * 1e6, expected("test2." + mat + ".delta_max_um"), tol);
  EXPECT_REL(r.max_force * 1e-3, expected("test2." + mat + ".f_max_kn"), tol);
  EXPECT_REL(r.contact_time * 1e6, expected("test2." + mat + ".t_c_us"), tol);
}
INSTANTIATE_TEST_SUITE_P(ChungOoi, Test2, ::testing::Values("al_alloy", "mg_alloy"));

// ---- Test 3: normal impact with restitution ------------------------------------------------------
// Both normal laws rebound at e: the default non-attractive one through its matched β, LIGGGHTS'
// attractive one through β = ln e / √(ln²e + π²).
struct Test3Case { std::string material; NormalForceModel model; };
class Test3 : public ::testing::TestWithParam<Test3Case> {};
TEST_P(Test3, ReboundRatioEqualsRestitutionForEveryE) {
  const double tol = expected("test3.tolerance_absolute");
  for (double e : ref_list("test3.restitution")) {
    Scene s = validation_scene("chung_ooi_3_" + GetParam().material + ".toml");
    s.normal_model = GetParam().model;
    set_restitution(s, e);
    const ImpactRecord r = run_impact(s);
    ASSERT_TRUE(r.separated) << "e = " << e;
    EXPECT_NEAR(r.after.vz[0] / 3.9, e, tol) << "e_in = " << e;
  }
}
INSTANTIATE_TEST_SUITE_P(ChungOoi, Test3,
                         ::testing::Values(Test3Case{"al_oxide", NormalForceModel::NonAttractive},
                                           Test3Case{"cast_iron", NormalForceModel::NonAttractive},
                                           Test3Case{"al_oxide", NormalForceModel::Attractive},
                                           Test3Case{"cast_iron", NormalForceModel::Attractive}),
                         [](const ::testing::TestParamInfo<Test3Case>& i) {
                           return i.param.material +
                                  (i.param.model == NormalForceModel::Attractive ? "_attractive" : "_non_attractive");
                         });

// ---- Test 5: oblique impact, gross sliding --------------------------------------------------------
class Test5 : public ::testing::TestWithParam<std::string> {};
TEST_P(Test5, GrossSlidingMatchesRigidBodyImpulseTheory) {
  const double mu = 0.3, vn = 5.0, e = 1.0, tol = expected("test5.tolerance_relative");
  for (double psi : ref_list("test5.psi")) {
    Scene s = validation_scene("chung_ooi_5_" + GetParam() + ".toml");
    s.grains[0].velocity = {psi * mu * vn, 0.0, -vn};
    const ImpactRecord r = run_impact(s);
    ASSERT_TRUE(r.separated) << "psi = " << psi;
    const double vn_out = r.after.vz[0];
    const double psi_out = r.after.vx[0] / (mu * vn_out);
    const double spin_out = s.grains[0].radius * r.after.wy[0] / (mu * vn);
    EXPECT_REL(psi_out, (psi - (1 + e)) / e, tol) << "psi = " << psi;
    EXPECT_REL(spin_out, 2.5 * (1 + e), tol) << "psi = " << psi;
  }
}
INSTANTIATE_TEST_SUITE_P(ChungOoi, Test5, ::testing::Values("steel", "polyethylene"));

// ---- Test 6: spinning sphere, normal impact --------------------------------------------------------
class Test6 : public ::testing::TestWithParam<std::string> {};
TEST_P(Test6, SpinTurnsIntoTangentialRebound) {
  const double tol = expected("test6.tolerance_relative");
  for (double w0 : ref_list("test6.omega0")) {
    Scene s = validation_scene("chung_ooi_6_" + GetParam() + ".toml");
    s.grains[0].angular_velocity = {0.0, w0, 0.0};
    const ImpactRecord r = run_impact(s);
    ASSERT_TRUE(r.separated) << "omega0 = " << w0;
    // Spin +y: the lowest point slides along −x, friction pushes the grain along +x.
    EXPECT_REL(r.after.vx[0], expected("test6.tangential_rebound"), tol) << "omega0 = " << w0;
    EXPECT_REL(r.after.wy[0], w0 - expected("test6.spin_loss"), tol) << "omega0 = " << w0;
    EXPECT_REL(r.after.vz[0], expected("test6.normal_rebound"), expected("test6.normal_rebound_tolerance_relative"));
  }
}
// With LIGGGHTS' attractive law the pull near separation still loads the friction cap μ|F_n|, so the
// grain leaves faster than μ(1+e)v_n: the reason the non-attractive law is the default.
TEST_P(Test6, AttractiveLawAddsFrictionImpulse) {
  Scene s = validation_scene("chung_ooi_6_" + GetParam() + ".toml");
  s.normal_model = NormalForceModel::Attractive;
  const ImpactRecord r = run_impact(s);
  ASSERT_TRUE(r.separated);
  EXPECT_GT(r.after.vx[0], (1 + expected("test6.tolerance_relative")) * expected("test6.tangential_rebound"));
}
INSTANTIATE_TEST_SUITE_P(ChungOoi, Test6, ::testing::Values("al_alloy", "nylon"));

// ---- Test 7: two spinning spheres head-on -------------------------------------------------------
class Test7 : public ::testing::TestWithParam<std::string> {};
TEST_P(Test7, CounterSpinDoesNotSlip) {
  Scene s = validation_scene("chung_ooi_7_" + GetParam() + ".toml");
  const double w = 10.0;
  s.grains[0].angular_velocity = {0, 0, w};
  s.grains[1].angular_velocity = {0, 0, -w};
  const ImpactRecord r = run_impact(s);
  ASSERT_TRUE(r.separated);
  const double tol = expected("test7.unchanged_tolerance_relative");
  EXPECT_NEAR(r.after.wz[0] / w, 1.0, tol);
  EXPECT_NEAR(r.after.wz[1] / -w, 1.0, tol);
  EXPECT_NEAR(r.after.vy[0] / 0.2, 0.0, tol);
  EXPECT_NEAR(r.after.vy[1] / 0.2, 0.0, tol);
  EXPECT_REL(r.after.vx[1] - r.after.vx[0], 0.5 * 0.4, expected("test7.normal_rebound_tolerance_relative"));
}
TEST_P(Test7, CoSpinSlidesApart) {
  const double tol = expected("test7.tolerance_relative");
  for (double w : ref_list("test7.omega")) {
    Scene s = validation_scene("chung_ooi_7_" + GetParam() + ".toml");
    s.grains[0].angular_velocity = {0, 0, w};
    s.grains[1].angular_velocity = {0, 0, w};
    const ImpactRecord r = run_impact(s);
    ASSERT_TRUE(r.separated) << "omega = " << w;
    EXPECT_REL(-r.after.vy[0], expected("test7.tangential_rebound"), tol) << "omega = " << w;
    EXPECT_REL(r.after.vy[1], expected("test7.tangential_rebound"), tol) << "omega = " << w;
    EXPECT_REL(r.after.wz[0], w - expected("test7.spin_loss"), tol) << "omega = " << w;
    EXPECT_REL(r.after.wz[1], w - expected("test7.spin_loss"), tol) << "omega = " << w;
  }
}
INSTANTIATE_TEST_SUITE_P(ChungOoi, Test7, ::testing::Values("al_alloy", "copper"));

}  // namespace
}  // namespace sg::test

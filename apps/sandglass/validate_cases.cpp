// The benchmarks of `sandglass validate` (validate_cases.h), with the embedded data they read and the
// analytical values they compare against.
//
// Index
//  [SECTION] Embedded data                   the validation scenes and the reference table
//  [SECTION] Measured and analytical values  after separation; Hertz, rigid-body impulse theory
//  [SECTION] The benchmarks                  one function per test, each appending its rows
#include "apps/sandglass/validate_cases.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "apps/sandglass/embedded_files.h"
#include "core/physics/material.h"
#include "core/physics/sphere.h"
#include "core/physics/timestep.h"
#include "core/scene/scene_loader.h"

namespace sg::app::validation {

namespace {

// ψ = v_t / (μ v_n) of the test-5 curve. Chung & Ooi plot 0 … 20; the reference table's own ψ values
// (gross sliding) are added to these.
const double kTest5Curve[] = {0.25, 0.5, 0.75, 1, 1.25, 1.5, 2,  2.5, 3,  3.5, 4,  4.5, 5,  5.5, 6,
                              6.5,  7,   7.5,  8, 9,    10,  11, 12,  13, 14,  15, 16,  17, 18,  20};

// ---------------------------------------------------------------------------------------------------
// [SECTION] Embedded data
// ---------------------------------------------------------------------------------------------------

const char* embedded_text(const std::string& name) {
  const char* text = embedded_file(name);
  if (!text) throw std::runtime_error("validate: " + name + " is not embedded in this binary (rebuild sandglass)");
  return text;
}

// The tabulated value must be the formula's for the scene actually run, else the validation would
// compare against a different impact: a data error, reported as such (not as a physics failure).
void require_consistent(const std::string& what, double tabulated, double formula) {
  if (std::abs(tabulated / formula - 1.0) > 1e-3) {
    std::ostringstream s;
    s << "validate: " << kReferenceFile << ": " << what << " = " << tabulated << " but the scene gives " << formula
      << " (formula in the file's header); the reference table and the validation scenes disagree";
    throw std::runtime_error(s.str());
  }
}

}  // namespace

Scene validation_scene(const std::string& file) {
  return load_scene_string(embedded_text(file), "<embedded " + file + ">").scene;
}

Reference::Reference()
    : table_(toml::parse(std::string_view(embedded_text(kReferenceFile)), std::string_view(kReferenceFile))) {}

double Reference::number(const std::string& path) const {
  const auto v = table_.at_path(path).value<double>();
  if (!v)
    throw std::runtime_error(std::string("validate: ") + kReferenceFile + ": " + path + " is missing or not a number");
  return *v;
}

std::vector<double> Reference::list(const std::string& path) const {
  const toml::array* a = table_.at_path(path).as_array();
  if (!a || a->empty())
    throw std::runtime_error(std::string("validate: ") + kReferenceFile + ": " + path + " is missing or not a list");
  std::vector<double> out;
  for (std::size_t k = 0; k < a->size(); ++k) out.push_back(number(path + "[" + std::to_string(k) + "]"));
  return out;
}

// ---------------------------------------------------------------------------------------------------
// [SECTION] Measured and analytical values
// ---------------------------------------------------------------------------------------------------

namespace {

// A value of the state after separation; NaN when the grains never separated (the row then fails).
double after(const ImpactRecord& r, std::vector<double> ParticleState::*field, std::size_t grain) {
  return r.separated ? (r.after.*field)[grain] : kNaN;
}
double when_separated(const ImpactRecord& r, double v) { return r.separated ? v : kNaN; }

double grain_mass(const Scene& s, int grain) {
  const ExplicitGrain& g = s.grains[grain];
  return sphere_mass(s.materials[g.material].density, g.radius);
}

// Partner of grain 0 in the scene's one contact: grain 1, or the first wall.
int partner_material(const Scene& s) { return s.grains.size() >= 2 ? s.grains[1].material : s.walls[0].material; }
double pair_e(const Scene& s) { return s.pair_e(s.grains[0].material, partner_material(s)); }
double pair_mu(const Scene& s) { return s.pair_mu(s.grains[0].material, partner_material(s)); }

// Approach speed along the line of centres (two grains) or the wall normal, m/s.
double approach_speed(const Scene& s) {
  const ExplicitGrain& g0 = s.grains[0];
  if (s.grains.size() >= 2) {
    const ExplicitGrain& g1 = s.grains[1];
    const Vec3d n = glm::normalize(g1.position - g0.position);
    return glm::dot(g0.velocity - g1.velocity, n);
  }
  return -glm::dot(g0.velocity, s.walls[0].normal);
}

// The elastic Hertz impact of the scene's contact (Chung & Ooi tests 1 and 2).
struct HertzImpact {
  double delta_max;  // m
  double f_max;      // N
  double t_c;        // s
};
HertzImpact hertz_impact(const Scene& s) {
  const Material& a = s.materials[s.grains[0].material];
  const Material& b = s.materials[partner_material(s)];
  const double e_star = 1.0 / (normal_compliance(a) + normal_compliance(b));
  double r_star = s.grains[0].radius, m_star = grain_mass(s, 0);
  if (s.grains.size() >= 2) {
    const double r1 = s.grains[1].radius, m1 = grain_mass(s, 1);
    r_star = r_star * r1 / (r_star + r1);
    m_star = m_star * m1 / (m_star + m1);
  }
  const double v = approach_speed(s);
  HertzImpact h;
  h.delta_max = hertz_max_overlap(m_star, r_star, e_star, v);
  h.f_max = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(h.delta_max, 1.5);
  h.t_c = hertz_contact_time(m_star, r_star, e_star, v);
  return h;
}

void set_restitution(Scene& s, double e) {
  for (auto& m : s.materials) m.restitution = e;
  for (auto& v : s.pair_restitution) v = e;
}

const char* law_name(NormalForceModel m) { return m == NormalForceModel::Attractive ? "attractive" : "non_attractive"; }

}  // namespace

// ---------------------------------------------------------------------------------------------------
// [SECTION] The benchmarks
// ---------------------------------------------------------------------------------------------------

// Tests 1 (two spheres) and 2 (sphere on a rigid plane): elastic normal impact against Hertz theory.
void hertz_test(const Context& cx, const std::string& test, const std::vector<std::string>& materials, bool rebound) {
  const std::string key = "test" + test;
  const double tol = cx.ref.number(key + ".tolerance_relative");
  for (const auto& mat : materials) {
    const Scene s = validation_scene("chung_ooi_" + test + "_" + mat + ".toml");
    const HertzImpact h = hertz_impact(s);
    const double delta_um = cx.ref.number(key + "." + mat + ".delta_max_um");
    const double f_kn = cx.ref.number(key + "." + mat + ".f_max_kn");
    const double t_us = cx.ref.number(key + "." + mat + ".t_c_us");
    require_consistent(key + "." + mat + ".delta_max_um", delta_um, h.delta_max * 1e6);
    require_consistent(key + "." + mat + ".f_max_kn", f_kn, h.f_max * 1e-3);
    require_consistent(key + "." + mat + ".t_c_us", t_us, h.t_c * 1e6);

    const ImpactRecord r = cx.run(s);
    const Case c{test, mat, "non_attractive", "", kNaN};
    cx.out.check(c, "delta_max_um", when_separated(r, r.max_overlap * 1e6), delta_um, Tolerance::Relative, tol);
    cx.out.check(c, "f_max_kN", when_separated(r, r.max_force * 1e-3), f_kn, Tolerance::Relative, tol);
    cx.out.check(c, "t_c_us", when_separated(r, r.contact_time * 1e6), t_us, Tolerance::Relative, tol);
    if (rebound) {  // elastic: the grains part as fast as they met
      const double v_out = after(r, &ParticleState::vx, 1) - after(r, &ParticleState::vx, 0);
      cx.out.check(c, "rebound_ratio", v_out / approach_speed(s), pair_e(s), Tolerance::Relative,
                   cx.ref.number(key + ".rebound_tolerance_relative"));
    }
  }
}

// Test 3: normal impact on a rigid plane, rebound/approach speed = e for every e, both normal laws.
void test3(const Context& cx) {
  const double tol = cx.ref.number("test3.tolerance_absolute");
  for (const char* mat : {"al_oxide", "cast_iron"}) {
    for (NormalForceModel law : {NormalForceModel::NonAttractive, NormalForceModel::Attractive}) {
      for (double e : cx.ref.list("test3.restitution")) {
        Scene s = validation_scene(std::string("chung_ooi_3_") + mat + ".toml");
        s.normal_model = law;
        set_restitution(s, e);
        const ImpactRecord r = cx.run(s);
        const double ratio = after(r, &ParticleState::vz, 0) / approach_speed(s);
        cx.out.check(Case{"3", mat, law_name(law), "e", e}, "rebound_ratio", ratio, e, Tolerance::Absolute, tol);
      }
    }
  }
}

// Test 5: oblique impact at constant v_n and v_t = ψ μ v_n. In gross sliding, ψ ≥ 7/2 (1 + e), rigid-body
// impulse theory gives ψ′ = v_t′/(μ v_n′) = (ψ − (1 + e))/e and Ω′ = R ω′/(μ v_n) = 5/2 (1 + e); below it
// the grain sticks part of the time and there is no closed form: those rows are informative.
void test5(const Context& cx, std::vector<CurvePoint>& curve) {
  const double tol = cx.ref.number("test5.tolerance_relative");
  std::vector<double> psis(std::begin(kTest5Curve), std::end(kTest5Curve));
  for (double p : cx.ref.list("test5.psi")) psis.push_back(p);
  std::sort(psis.begin(), psis.end());
  psis.erase(std::unique(psis.begin(), psis.end()), psis.end());

  for (const char* mat : {"steel", "polyethylene"}) {
    const Scene base = validation_scene(std::string("chung_ooi_5_") + mat + ".toml");
    const double mu = pair_mu(base), e = pair_e(base), vn = approach_speed(base), radius = base.grains[0].radius;
    const double gross_sliding = 3.5 * (1 + e);
    for (double psi : psis) {
      Scene s = base;
      s.grains[0].velocity = {psi * mu * vn, 0.0, -vn};
      const ImpactRecord r = cx.run(s);
      const double vn_out = after(r, &ParticleState::vz, 0), vt_out = after(r, &ParticleState::vx, 0);
      const double spin_out = after(r, &ParticleState::wy, 0);
      const double psi_out = vt_out / (mu * vn_out);
      const double omega_out = radius * spin_out / (mu * vn);
      curve.push_back({mat, psi, psi_out, omega_out, (vt_out - radius * spin_out) / (mu * vn_out)});
      const Case c{"5", mat, "non_attractive", "psi", psi};
      if (psi >= gross_sliding) {
        cx.out.check(c, "psi_out", psi_out, (psi - (1 + e)) / e, Tolerance::Relative, tol);
        cx.out.check(c, "Omega_out", omega_out, 2.5 * (1 + e), Tolerance::Relative, tol);
      } else {
        cx.out.info(c, "psi_out", psi_out);
        cx.out.info(c, "Omega_out", omega_out);
      }
    }
  }
}

// Test 6: a spinning sphere hits a rigid plane normally; friction slides throughout and turns spin into
// tangential rebound: v_t′ = μ (1 + e) v_n, ω′ = ω0 − 5/2 μ (1 + e) v_n / R, v_n′ = e v_n.
// The attractive law's rows are informative: its pull near separation still loads μ|F_n|.
void test6(const Context& cx) {
  const double tol = cx.ref.number("test6.tolerance_relative");
  const double vt_ref = cx.ref.number("test6.tangential_rebound"), loss_ref = cx.ref.number("test6.spin_loss");
  const double vn_ref = cx.ref.number("test6.normal_rebound");
  for (const char* mat : {"al_alloy", "nylon"}) {
    const Scene base = validation_scene(std::string("chung_ooi_6_") + mat + ".toml");
    const double mu = pair_mu(base), e = pair_e(base), vn = approach_speed(base), radius = base.grains[0].radius;
    require_consistent("test6.tangential_rebound", vt_ref, mu * (1 + e) * vn);
    require_consistent("test6.spin_loss", loss_ref, 2.5 * mu * (1 + e) * vn / radius);
    require_consistent("test6.normal_rebound", vn_ref, e * vn);
    for (NormalForceModel law : {NormalForceModel::NonAttractive, NormalForceModel::Attractive}) {
      for (double w0 : cx.ref.list("test6.omega0")) {
        Scene s = base;
        s.normal_model = law;
        s.grains[0].angular_velocity = {0.0, w0, 0.0};
        const ImpactRecord r = cx.run(s);
        const Case c{"6", mat, law_name(law), "omega0", w0};
        // Spin +y: the lowest point slides along −x, so friction pushes the grain along +x.
        const double vx = after(r, &ParticleState::vx, 0);
        if (law == NormalForceModel::Attractive) {
          cx.out.info(c, "vt_out_m_s", vx, vt_ref);
          continue;
        }
        cx.out.check(c, "vt_out_m_s", vx, vt_ref, Tolerance::Relative, tol);
        cx.out.check(c, "spin_out_rad_s", after(r, &ParticleState::wy, 0), w0 - loss_ref, Tolerance::Relative, tol);
        cx.out.check(c, "vn_out_m_s", after(r, &ParticleState::vz, 0), vn_ref, Tolerance::Relative,
                     cx.ref.number("test6.normal_rebound_tolerance_relative"));
      }
    }
  }
}

// Test 7: two spheres head-on along x, spinning about z. (a) Opposite spins: the contact points move
// together, nothing slips, spins and tangential velocities stay as they were. (b) Equal spins: the
// surfaces slide past each other throughout, as in test 6 with the pair's μ and e.
void test7(const Context& cx) {
  const double tol = cx.ref.number("test7.tolerance_relative");
  const double unchanged = cx.ref.number("test7.unchanged_tolerance_relative");
  const double rebound_tol = cx.ref.number("test7.normal_rebound_tolerance_relative");
  const double vt_ref = cx.ref.number("test7.tangential_rebound"), loss_ref = cx.ref.number("test7.spin_loss");
  for (const char* mat : {"al_alloy", "copper"}) {
    const Scene base = validation_scene(std::string("chung_ooi_7_") + mat + ".toml");
    const double mu = pair_mu(base), e = pair_e(base), v_rel = approach_speed(base), radius = base.grains[0].radius;
    const double v_each = 0.5 * v_rel;  // equal masses, equal and opposite velocities
    require_consistent("test7.tangential_rebound", vt_ref, mu * (1 + e) * v_each);
    require_consistent("test7.spin_loss", loss_ref, 2.5 * mu * (1 + e) * v_each / radius);
    auto rebound = [&](const ImpactRecord& r) {
      return (after(r, &ParticleState::vx, 1) - after(r, &ParticleState::vx, 0)) / v_rel;
    };

    // (a) at the scene's spin, reversed on grain 1
    {
      const double w = base.grains[0].angular_velocity.z;
      Scene s = base;
      s.grains[0].angular_velocity = {0, 0, w};
      s.grains[1].angular_velocity = {0, 0, -w};
      const ImpactRecord r = cx.run(s);
      const Case c{"7a", mat, "non_attractive", "omega", w};
      cx.out.check(c, "spin0_out_rad_s", after(r, &ParticleState::wz, 0), w, Tolerance::Relative, unchanged);
      cx.out.check(c, "spin1_out_rad_s", after(r, &ParticleState::wz, 1), -w, Tolerance::Relative, unchanged);
      cx.out.check(c, "vt0_out_m_s", after(r, &ParticleState::vy, 0), 0.0, Tolerance::Absolute, unchanged * v_each);
      cx.out.check(c, "vt1_out_m_s", after(r, &ParticleState::vy, 1), 0.0, Tolerance::Absolute, unchanged * v_each);
      cx.out.check(c, "rebound_ratio", rebound(r), e, Tolerance::Relative, rebound_tol);
    }
    // (b) both spin +ω: friction pushes grain 0 along −y and grain 1 along +y
    for (NormalForceModel law : {NormalForceModel::NonAttractive, NormalForceModel::Attractive}) {
      for (double w : cx.ref.list("test7.omega")) {
        Scene s = base;
        s.normal_model = law;
        s.grains[0].angular_velocity = {0, 0, w};
        s.grains[1].angular_velocity = {0, 0, w};
        const ImpactRecord r = cx.run(s);
        const Case c{"7b", mat, law_name(law), "omega", w};
        if (law == NormalForceModel::Attractive) {
          cx.out.info(c, "vt1_out_m_s", after(r, &ParticleState::vy, 1), vt_ref);
          continue;
        }
        cx.out.check(c, "vt0_out_m_s", after(r, &ParticleState::vy, 0), -vt_ref, Tolerance::Relative, tol);
        cx.out.check(c, "vt1_out_m_s", after(r, &ParticleState::vy, 1), vt_ref, Tolerance::Relative, tol);
        cx.out.check(c, "spin0_out_rad_s", after(r, &ParticleState::wz, 0), w - loss_ref, Tolerance::Relative, tol);
        cx.out.check(c, "spin1_out_rad_s", after(r, &ParticleState::wz, 1), w - loss_ref, Tolerance::Relative, tol);
        cx.out.check(c, "rebound_ratio", rebound(r), e, Tolerance::Relative, rebound_tol);
      }
    }
  }
}

void run_all_benchmarks(const Context& cx, std::vector<CurvePoint>& curve) {
  hertz_test(cx, "1", {"glass", "limestone"}, true);
  hertz_test(cx, "2", {"al_alloy", "mg_alloy"}, false);
  test3(cx);
  test5(cx, curve);
  test6(cx);
  test7(cx);
}

}  // namespace sg::app::validation

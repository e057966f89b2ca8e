#include "core/stats/beverloo.h"

#include <Eigen/Dense>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/io/json_text.h"
#include <sstream>
#include <stdexcept>

#include "core/stats/least_squares.h"

namespace sg {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

// The slot form's second factor t − k (t = T/d, in grain diameters) and its derivative in k; 1 and 0 for
// the other forms. false where t ≤ k: the law is undefined there.
struct SlotFactor {
  double t = 0;  // T/d, 0 when not a slot
  bool slot = false;
  bool at(double k, double& value, double& d_dk) const {
    value = slot ? t - k : 1.0;
    d_dk = slot ? -1.0 : 0.0;
    return value > 0;
  }
};
SlotFactor slot_factor(const BeverlooLaw& law) { return {law.slot ? law.thickness / law.diameter : 0.0, law.slot}; }

// W per unit C at D0/d − k = 1 (and T/d − k = 1 for the slot), kg/s: W = C scale (t − k)^m u^n.
double rate_scale(const BeverlooLaw& law) {
  return law.prefactor() * std::pow(law.diameter, law.exponent() + (law.slot ? 1.0 : 0.0));
}

// The free-exponent fit W = exp(α) (t − k)^m u^b, u = D0/d − k (m = 1 for the slot form, else 0),
// parameters (α, k, b); fills the *_free fields and returns a note.
std::string fit_free_exponent(const std::vector<double>& u0, const Eigen::VectorXd& y, const Eigen::VectorXd& sigma,
                              const BeverlooLaw& law, BeverlooFit& fit) {
  fit.b_free = fit.b_free_err = fit.C_free = fit.k_free = kNaN;
  if (!(fit.C > 0)) return "free-exponent fit skipped: it starts from ln C and C is not > 0";
  std::vector<double> widths = u0;
  std::sort(widths.begin(), widths.end());
  if (std::unique(widths.begin(), widths.end()) - widths.begin() < 3)
    return "free-exponent fit skipped: it needs at least 3 distinct outlet widths";
  const Eigen::Index n = y.size();
  const SlotFactor slot = slot_factor(law);
  const FitModel model = [&](const Eigen::VectorXd& p, Eigen::VectorXd& f, Eigen::MatrixXd& jac) {
    f.resize(n);
    jac.resize(n, 3);
    double s = 1, ds = 0;
    if (!slot.at(p(1), s, ds)) return false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double u = u0[i] - p(1);
      if (!(u > 0)) return false;
      f(i) = s * std::exp(p(0) + p(2) * std::log(u));
      jac(i, 0) = f(i);
      jac(i, 1) = -p(2) * f(i) / u + f(i) * ds / s;
      jac(i, 2) = f(i) * std::log(u);
    }
    return true;
  };
  // Start at the fixed-exponent optimum, written in grain diameters: W = C scale (t − k)^m u^n.
  const double n_law = law.exponent();
  Eigen::VectorXd p0(3);
  p0 << std::log(fit.C * rate_scale(law)), fit.k, n_law;
  const LmOutcome lm = levenberg_marquardt(model, p0, y, sigma);
  const double cap = std::min(*std::min_element(u0.begin(), u0.end()), slot.slot ? slot.t : HUGE_VAL);
  if (cap - lm.p(1) < 1e-6 || (!lm.converged && lm.blocked))
    return std::string("free-exponent fit failed: it pushes k d up to the smallest outlet width") +
           (slot.slot ? " or the slot's length" : "");
  const int dof = static_cast<int>(n) - 3;
  Eigen::MatrixXd cov;
  double scale = 1;
  if (!covariance(lm, dof, cov, scale)) return "free-exponent fit failed: singular normal matrix";
  fit.b_free = lm.p(2);
  fit.b_free_err = std::sqrt(cov(2, 2));
  fit.k_free = lm.p(1);
  // A = exp(α) / d^(b+m) in kg/s/m^(b+m), so that W = A (T − k d)^m (D0 − k d)^b.
  const double m = law.slot ? 1.0 : 0.0;
  fit.C_free = std::exp(lm.p(0) - (lm.p(2) + m) * std::log(law.diameter)) / law.prefactor();
  std::string note = "free-exponent fit: b = " + fmt(fit.b_free) + " +- " + fmt(fit.b_free_err);
  if (!lm.converged) note += " (not converged after " + std::to_string(lm.iterations) + " iterations)";
  if (dof == 0) note += " (exactly determined: error from the stated uncertainties)";
  if (scale > 1) note += " (error scaled by reduced chi2 = " + fmt(scale) + ")";
  return note;
}

void check_outlets(const std::vector<OutletRate>& outlets, const BeverlooLaw& law) {
  std::vector<std::string> problems = law.validate();
  if (outlets.size() < 3) problems.push_back("need at least 3 outlets, got " + std::to_string(outlets.size()));
  for (std::size_t i = 0; i < outlets.size(); ++i) {
    const OutletRate& o = outlets[i];
    const std::string at = "outlet " + std::to_string(i) + ": ";
    if (!(o.outlet_width > 0) || !std::isfinite(o.outlet_width))
      problems.push_back(at + "outlet width " + fmt(o.outlet_width) + " m is not > 0");
    if (!(o.rate > 0) || !std::isfinite(o.rate))
      problems.push_back(at + "rate " + fmt(o.rate) + " kg/s is not > 0 (a jammed outlet has no Beverloo rate)");
    if (!(o.uncertainty > 0) || !std::isfinite(o.uncertainty))
      problems.push_back(at + "uncertainty " + fmt(o.uncertainty) + " kg/s is not > 0");
  }
  if (problems.empty()) return;
  std::string msg = "fit_beverloo:";
  for (const auto& p : problems) msg += " " + p + ";";
  msg.pop_back();
  throw std::invalid_argument(msg);
}

}  // namespace

double BeverlooLaw::exponent() const { return three_d ? 2.5 : 1.5; }

double BeverlooLaw::prefactor() const {
  return bulk_density * std::sqrt(gravity) * (three_d || slot ? 1.0 : thickness);
}

double BeverlooLaw::rate(double C, double k, double outlet_width) const {
  const double gap = outlet_width - k * diameter;             // m
  const double length = slot ? thickness - k * diameter : 1;  // the slot's length less the annulus, m
  return gap > 0 && length > 0 ? C * prefactor() * length * std::pow(gap, exponent()) : kNaN;
}

std::string BeverlooLaw::equation() const {
  if (slot) return "W = C rho_b sqrt(g) (T - k d) (D0 - k d)^(3/2)";
  return three_d ? "W = C rho_b sqrt(g) (D0 - k d)^(5/2)" : "W = C rho_b T sqrt(g) (D0 - k d)^(3/2)";
}

std::string BeverlooLaw::form() const { return slot ? "slot" : three_d ? "3d" : "2d"; }

std::vector<std::string> BeverlooLaw::validate() const {
  std::vector<std::string> out;
  auto positive = [&out](double v, const std::string& what) {
    if (!(v > 0) || !std::isfinite(v)) out.push_back(what + " " + fmt(v) + " is not > 0");
  };
  positive(bulk_density, "bulk density (kg/m^3)");
  positive(diameter, "grain diameter (m)");
  positive(gravity, "gravity (m/s^2)");
  if (!three_d) positive(thickness, "hopper thickness (m) of the 2D law");
  if (slot && three_d) out.push_back("the slot form is for quasi-2D hoppers, not the 3D law");
  return out;
}

BeverlooFit fit_beverloo(const std::vector<OutletRate>& outlets, const BeverlooLaw& law) {
  check_outlets(outlets, law);
  const Eigen::Index n = static_cast<Eigen::Index>(outlets.size());
  const double n_law = law.exponent();
  const double scale_w = rate_scale(law);
  const SlotFactor slot = slot_factor(law);
  std::vector<double> u0(outlets.size());  // D0/d
  Eigen::VectorXd y(n), sigma(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    u0[i] = outlets[i].outlet_width / law.diameter;
    y(i) = outlets[i].rate;
    sigma(i) = outlets[i].uncertainty;
  }
  const double u_min = *std::min_element(u0.begin(), u0.end());
  const double u_max = *std::max_element(u0.begin(), u0.end());
  if (!(u_max > u_min))
    throw std::invalid_argument("fit_beverloo: need at least 2 distinct outlet widths to separate C from k");
  // k must stay below the smallest outlet (and, for the slot, below T/d).
  const double k_cap = slot.slot ? std::min(u_min, slot.t) : u_min;

  // Start: W^{1/n} = s (D0/d − k) with s = (C scale_w)^{1/n} is a straight line; weighted by the
  // propagated σ(W^{1/n}) = W^{1/n} σ / (n W), it is exact for noiseless data of the 2D and 3D forms.
  Eigen::MatrixXd design(n, 2);
  Eigen::VectorXd rhs(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double root = std::pow(y(i), 1.0 / n_law);
    const double w = 1.0 / (root * sigma(i) / (n_law * y(i)));
    design(i, 0) = w;
    design(i, 1) = w * u0[i];
    rhs(i) = w * root;
  }
  const Eigen::Vector2d line = design.colPivHouseholderQr().solve(rhs);
  if (!(line(1) > 0)) throw std::invalid_argument("fit_beverloo: the rates do not grow with the outlet width");
  double k0 = -line(0) / line(1);
  double c0 = std::pow(line(1), n_law) / scale_w;
  // The straight line puts k d past the smallest outlet (or the slot's length): start inside instead.
  const bool clamped = !(k_cap - k0 > 0);
  if (clamped) k0 = k_cap - 0.25 * (u_max - u_min);
  if (clamped || slot.slot) {
    // The best C at that k (the slot's factor (t − k) is not in the straight line).
    double num = 0, den = 0, s = 1, ds = 0;
    slot.at(k0, s, ds);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double base = scale_w * s * std::pow(u0[i] - k0, n_law) / sigma(i);
      num += base * y(i) / sigma(i);
      den += base * base;
    }
    c0 = num / den;
  }

  // W = C scale_w (t − k)^m u^n with u = D0/d − k.
  const FitModel model = [&](const Eigen::VectorXd& p, Eigen::VectorXd& f, Eigen::MatrixXd& jac) {
    f.resize(n);
    jac.resize(n, 2);
    double s = 1, ds = 0;
    if (!slot.at(p(1), s, ds)) return false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double u = u0[i] - p(1);
      if (!(u > 0)) return false;
      const double base = scale_w * s * std::pow(u, n_law);
      f(i) = p(0) * base;
      jac(i, 0) = base;
      jac(i, 1) = -n_law * f(i) / u + f(i) * ds / s;
    }
    return true;
  };
  const LmOutcome lm = levenberg_marquardt(model, Eigen::Vector2d(c0, k0), y, sigma);
  if (k_cap - lm.p(1) < 1e-6 || (!lm.converged && lm.blocked)) {
    const bool by_slot = slot.slot && slot.t < u_min;
    const double edge = (by_slot ? slot.t : u_min) * law.diameter;
    throw std::domain_error("fit_beverloo: the fit pushes k d up to " +
                            std::string(by_slot ? "the slot's length T = " : "the smallest outlet width D0 = ") +
                            fmt(edge) + " m (k = " + fmt(lm.p(1)) + ", k d = " + fmt(lm.p(1) * law.diameter) +
                            " m); the Beverloo law needs D0 > k d at every outlet" + (slot.slot ? " and T > k d" : "") +
                            ": drop the smallest outlets or check their rates");
  }

  BeverlooFit fit;
  fit.dof = static_cast<int>(n) - 2;
  fit.chi2 = lm.chi2;
  fit.converged = lm.converged;
  fit.C = lm.p(0);
  fit.k = lm.p(1);
  Eigen::MatrixXd cov;
  double scale = 1;
  if (!covariance(lm, fit.dof, cov, scale))
    throw std::invalid_argument("fit_beverloo: singular normal matrix: C and k cannot be separated by these widths");
  fit.C_err = std::sqrt(cov(0, 0));
  fit.k_err = std::sqrt(cov(1, 1));
  fit.cov_Ck = cov(0, 1);

  fit.note = (lm.converged ? "converged after " : "NOT converged after ") + std::to_string(lm.iterations) +
             " iterations; reduced chi2 = " + (fit.dof > 0 ? fmt(fit.chi2 / fit.dof) : std::string("n/a")) +
             (scale > 1 ? " > 1: C_err, k_err and cov_Ck scaled by it (scatter exceeds the stated uncertainties)"
                        : ": errors from the stated uncertainties");
  fit.note += "; " + fit_free_exponent(u0, y, sigma, law, fit);
  return fit;
}

BeverlooFit fit_beverloo(const std::vector<OutletRate>& outlets, double bulk_density, double thickness, double diameter,
                         double gravity, bool three_d) {
  BeverlooLaw law;
  law.bulk_density = bulk_density;
  law.thickness = thickness;
  law.diameter = diameter;
  law.gravity = gravity;
  law.three_d = three_d;
  return fit_beverloo(outlets, law);
}

std::string beverloo_csv(const std::vector<OutletRate>& outlets, const BeverlooFit& fit, const BeverlooLaw& law) {
  std::string out = "outlet_width_m,outlet_over_diameter,rate_kg_per_s,uncertainty_kg_per_s,fitted_rate_kg_per_s,"
                    "residual_kg_per_s,normalised_residual\n";
  // 7 doubles of at most 24 characters each (sign, 17 digits, point, "e-308") plus separators.
  char row[256];
  for (const OutletRate& o : outlets) {
    const double fitted = law.rate(fit.C, fit.k, o.outlet_width);
    const double residual = o.rate - fitted;
    const double values[] = {o.outlet_width, o.outlet_width / law.diameter, o.rate, o.uncertainty, fitted,
                             residual,       residual / o.uncertainty};
    char* p = row;
    for (double v : values) {
      p = std::to_chars(p, row + sizeof row, v, std::chars_format::general, 17).ptr;
      *p++ = ',';
    }
    p[-1] = '\n';
    out.append(row, p);
  }
  return out;
}

std::string beverloo_json(const std::vector<OutletRate>& outlets, const BeverlooFit& fit, const BeverlooLaw& law) {
  nlohmann::ordered_json j;
  auto& l = j["law"];
  l["form"] = law.form();
  l["equation"] = law.equation();
  l["exponent"] = law.exponent();
  auto& in = j["inputs"];
  in["bulk_density_kg_per_m3"] = law.bulk_density;
  in["thickness_m"] = law.three_d ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(law.thickness);
  in["grain_diameter_m"] = law.diameter;
  in["gravity_m_per_s2"] = law.gravity;
  in["outlets"] = nlohmann::ordered_json::array();
  for (const OutletRate& o : outlets)
    in["outlets"].push_back({{"outlet_width_m", o.outlet_width},
                             {"rate_kg_per_s", o.rate},
                             {"uncertainty_kg_per_s", o.uncertainty}});
  auto& f = j["fit"];
  f["C"] = fit.C;
  f["C_err"] = fit.C_err;
  f["k"] = fit.k;
  f["k_err"] = fit.k_err;
  f["cov_Ck"] = fit.cov_Ck;
  f["chi2"] = fit.chi2;
  f["dof"] = fit.dof;
  f["reduced_chi2"] = fit.dof > 0 ? nlohmann::ordered_json(fit.chi2 / fit.dof) : nlohmann::ordered_json(nullptr);
  f["converged"] = fit.converged;
  f["note"] = fit.note;
  auto& b = j["free_exponent_fit"];
  b["equation"] = law.slot ? std::string("W = A (T - k d) (D0 - k d)^b, C = A / (rho_b sqrt(g))")
                           : std::string("W = A (D0 - k d)^b, C = A / ") +
                                 (law.three_d ? "(rho_b sqrt(g))" : "(rho_b T sqrt(g))");
  b["b"] = fit.b_free;
  b["b_err"] = fit.b_free_err;
  b["C"] = fit.C_free;
  b["k"] = fit.k_free;
  return json_file_text(j);
}

}  // namespace sg

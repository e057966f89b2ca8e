#include "core/stats/beverloo.h"

#include <Eigen/Dense>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace sg {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A fit's model at parameters p: predicted rates f (kg/s) and their Jacobian df/dp. Returns false
// where some outlet has D0 ≤ k d, so that the law is undefined there.
using Model = std::function<bool(const Eigen::VectorXd& p, Eigen::VectorXd& f, Eigen::MatrixXd& jac)>;

struct LmOutcome {
  Eigen::VectorXd p;
  Eigen::MatrixXd normal;      // Jᵀ Σ⁻¹ J at p; its inverse is the covariance for unit reduced χ²
  double chi2 = 0;
  int iterations = 0;
  bool converged = false;
  bool blocked = false;        // the last rejected step left the law's domain
};

// χ² reduction that a full Gauss–Newton step promises, gᵀ A⁻¹ g, computed with A scaled to a unit
// diagonal so that parameters of very different size (C ~ 1, ln W ~ −5) do not spoil the solve.
double gauss_newton_decrement(const Eigen::MatrixXd& a, const Eigen::VectorXd& g) {
  const Eigen::VectorXd s = a.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd as = s.asDiagonal() * a * s.asDiagonal();
  const Eigen::VectorXd gs = s.cwiseProduct(g);
  const double d = gs.dot(as.ldlt().solve(gs));
  return std::isfinite(d) ? d : std::numeric_limits<double>::infinity();
}

// Levenberg–Marquardt with Marquardt's diagonal damping (invariant to the parameters' units). p must
// be inside the model's domain; trial steps that leave it are rejected like steps that raise χ².
LmOutcome levenberg_marquardt(const Model& model, Eigen::VectorXd p, const Eigen::VectorXd& y,
                              const Eigen::VectorXd& sigma) {
  LmOutcome out;
  Eigen::VectorXd f, f_trial;
  Eigen::MatrixXd jac, jac_trial;
  model(p, f, jac);
  const Eigen::VectorXd w = sigma.cwiseInverse();
  auto normal_equations = [&](const Eigen::VectorXd& ff, const Eigen::MatrixXd& jj, Eigen::MatrixXd& a,
                              Eigen::VectorXd& g) {
    const Eigen::MatrixXd jw = w.asDiagonal() * jj;
    const Eigen::VectorXd r = (y - ff).cwiseProduct(w);
    a = jw.transpose() * jw;
    g = jw.transpose() * r;
    return r.squaredNorm();
  };
  Eigen::MatrixXd a;
  Eigen::VectorXd g;
  double chi2 = normal_equations(f, jac, a, g);
  double lambda = 1e-3;
  constexpr int kMaxIterations = 200;
  for (; out.iterations < kMaxIterations; ++out.iterations) {
    // Stationary: the best possible step would change χ² by a rounding-level amount.
    if (gauss_newton_decrement(a, g) <= 1e-12 * chi2 + 1e-24) {
      out.converged = true;
      break;
    }
    bool accepted = false;
    while (!accepted && lambda < 1e16) {
      Eigen::MatrixXd damped = a;
      damped.diagonal() += lambda * a.diagonal();
      const Eigen::VectorXd trial = p + damped.ldlt().solve(g);
      const bool inside = trial.allFinite() && model(trial, f_trial, jac_trial);
      Eigen::MatrixXd a_trial;
      Eigen::VectorXd g_trial;
      const double chi2_trial = inside ? normal_equations(f_trial, jac_trial, a_trial, g_trial) : kNaN;
      if (inside && chi2_trial < chi2) {
        p = trial;
        f = f_trial;
        chi2 = chi2_trial;
        a = a_trial;
        g = g_trial;
        lambda = std::max(lambda / 10, 1e-12);
        accepted = true;
      } else {
        out.blocked = !inside;
        lambda *= 10;
      }
    }
    if (!accepted) {
      // No step lowers χ²: at the optimum up to rounding, unless the domain's edge is in the way.
      out.converged = !out.blocked && gauss_newton_decrement(a, g) <= 1e-8 * (chi2 + 1);
      break;
    }
  }
  out.p = p;
  out.normal = a;
  out.chi2 = chi2;
  return out;
}

// Covariance with the reduced-χ² scaling rule; false if the normal matrix is singular.
bool covariance(const LmOutcome& lm, int dof, Eigen::MatrixXd& cov, double& scale) {
  Eigen::FullPivLU<Eigen::MatrixXd> lu(lm.normal);
  if (!lu.isInvertible()) return false;
  cov = lu.inverse();
  scale = (dof > 0 && lm.chi2 > dof) ? lm.chi2 / dof : 1.0;
  cov *= scale;
  return cov.allFinite();
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

// The free-exponent fit W = exp(α) u^b, u = D0/d − k, parameters (α, k, b); fills the *_free fields and
// returns a note.
std::string fit_free_exponent(const std::vector<double>& u0, const Eigen::VectorXd& y, const Eigen::VectorXd& sigma,
                              const BeverlooLaw& law, BeverlooFit& fit) {
  fit.b_free = fit.b_free_err = fit.C_free = fit.k_free = kNaN;
  if (!(fit.C > 0)) return "free-exponent fit skipped: it starts from ln C and C is not > 0";
  std::vector<double> widths = u0;
  std::sort(widths.begin(), widths.end());
  if (std::unique(widths.begin(), widths.end()) - widths.begin() < 3)
    return "free-exponent fit skipped: it needs at least 3 distinct outlet widths";
  const Eigen::Index n = y.size();
  const Model model = [&](const Eigen::VectorXd& p, Eigen::VectorXd& f, Eigen::MatrixXd& jac) {
    f.resize(n);
    jac.resize(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double u = u0[i] - p(1);
      if (!(u > 0)) return false;
      f(i) = std::exp(p(0) + p(2) * std::log(u));
      jac(i, 0) = f(i);
      jac(i, 1) = -p(2) * f(i) / u;
      jac(i, 2) = f(i) * std::log(u);
    }
    return true;
  };
  // Start at the fixed-exponent optimum, written in grain diameters: W = C P d^n u^n.
  const double n_law = law.exponent();
  Eigen::VectorXd p0(3);
  p0 << std::log(fit.C * law.prefactor() * std::pow(law.diameter, n_law)), fit.k, n_law;
  const LmOutcome lm = levenberg_marquardt(model, p0, y, sigma);
  const double u_min = *std::min_element(u0.begin(), u0.end()) - lm.p(1);
  if (u_min < 1e-6 || (!lm.converged && lm.blocked))
    return "free-exponent fit failed: it pushes k d up to the smallest outlet width";
  const int dof = static_cast<int>(n) - 3;
  Eigen::MatrixXd cov;
  double scale = 1;
  if (!covariance(lm, dof, cov, scale)) return "free-exponent fit failed: singular normal matrix";
  fit.b_free = lm.p(2);
  fit.b_free_err = std::sqrt(cov(2, 2));
  fit.k_free = lm.p(1);
  // A = exp(α) / d^b in kg/s/m^b, so that W = A (D0 − k d)^b.
  fit.C_free = std::exp(lm.p(0) - lm.p(2) * std::log(law.diameter)) / law.prefactor();
  std::string note = "free-exponent fit: b = " + fmt(fit.b_free) + " +- " + fmt(fit.b_free_err);
  if (!lm.converged) note += " (not converged after " + std::to_string(lm.iterations) + " iterations)";
  if (dof == 0) note += " (exactly determined: error from the stated uncertainties)";
  if (scale > 1) note += " (error scaled by reduced chi2 = " + fmt(scale) + ")";
  return note;
}

void check_outlets(const std::vector<OutletRate>& outlets, const BeverlooLaw& law) {
  std::vector<std::string> problems = law.validate();
  if (outlets.size() < 3)
    problems.push_back("need at least 3 outlets, got " + std::to_string(outlets.size()));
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
  return bulk_density * std::sqrt(gravity) * (three_d ? 1.0 : thickness);
}

double BeverlooLaw::rate(double C, double k, double outlet_width) const {
  const double gap = outlet_width - k * diameter;  // m
  return gap > 0 ? C * prefactor() * std::pow(gap, exponent()) : kNaN;
}

std::string BeverlooLaw::equation() const {
  return three_d ? "W = C rho_b sqrt(g) (D0 - k d)^(5/2)" : "W = C rho_b T sqrt(g) (D0 - k d)^(3/2)";
}

std::vector<std::string> BeverlooLaw::validate() const {
  std::vector<std::string> out;
  auto positive = [&out](double v, const std::string& what) {
    if (!(v > 0) || !std::isfinite(v)) out.push_back(what + " " + fmt(v) + " is not > 0");
  };
  positive(bulk_density, "bulk density (kg/m^3)");
  positive(diameter, "grain diameter (m)");
  positive(gravity, "gravity (m/s^2)");
  if (!three_d) positive(thickness, "hopper thickness (m) of the 2D law");
  return out;
}

BeverlooFit fit_beverloo(const std::vector<OutletRate>& outlets, const BeverlooLaw& law) {
  check_outlets(outlets, law);
  const Eigen::Index n = static_cast<Eigen::Index>(outlets.size());
  const double n_law = law.exponent();
  const double scale_w = law.prefactor() * std::pow(law.diameter, n_law);  // W per unit C at u = 1, kg/s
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

  // Start: W^{1/n} = s (D0/d − k) with s = (C scale_w)^{1/n} is a straight line; weighted by the
  // propagated σ(W^{1/n}) = W^{1/n} σ / (n W), it is exact for noiseless data.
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
  if (!(line(1) > 0))
    throw std::invalid_argument("fit_beverloo: the rates do not grow with the outlet width");
  double k0 = -line(0) / line(1);
  double c0 = std::pow(line(1), n_law) / scale_w;
  if (!(u_min - k0 > 0)) {
    // The straight line puts k d past the smallest outlet: start inside instead, with the best C there.
    k0 = u_min - 0.25 * (u_max - u_min);
    double num = 0, den = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double base = scale_w * std::pow(u0[i] - k0, n_law) / sigma(i);
      num += base * y(i) / sigma(i);
      den += base * base;
    }
    c0 = num / den;
  }

  // W = C scale_w u^n with u = D0/d − k.
  const Model model = [&](const Eigen::VectorXd& p, Eigen::VectorXd& f, Eigen::MatrixXd& jac) {
    f.resize(n);
    jac.resize(n, 2);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double u = u0[i] - p(1);
      if (!(u > 0)) return false;
      const double base = scale_w * std::pow(u, n_law);
      f(i) = p(0) * base;
      jac(i, 0) = base;
      jac(i, 1) = -n_law * f(i) / u;
    }
    return true;
  };
  const LmOutcome lm = levenberg_marquardt(model, Eigen::Vector2d(c0, k0), y, sigma);
  if (u_min - lm.p(1) < 1e-6 || (!lm.converged && lm.blocked)) {
    const double d0 = u_min * law.diameter;
    throw std::domain_error("fit_beverloo: the fit pushes k d up to the smallest outlet width D0 = " +
                            fmt(d0) + " m (k = " + fmt(lm.p(1)) + ", k d = " + fmt(lm.p(1) * law.diameter) +
                            " m); the Beverloo law needs D0 > k d at every outlet: drop the smallest outlets"
                            " or check their rates");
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

BeverlooFit fit_beverloo(const std::vector<OutletRate>& outlets, double bulk_density, double thickness,
                         double diameter, double gravity, bool three_d) {
  BeverlooLaw law;
  law.bulk_density = bulk_density;
  law.thickness = thickness;
  law.diameter = diameter;
  law.gravity = gravity;
  law.three_d = three_d;
  return fit_beverloo(outlets, law);
}

std::string beverloo_csv(const std::vector<OutletRate>& outlets, const BeverlooFit& fit, const BeverlooLaw& law) {
  std::string out =
      "outlet_width_m,outlet_over_diameter,rate_kg_per_s,uncertainty_kg_per_s,fitted_rate_kg_per_s,"
      "residual_kg_per_s,normalised_residual\n";
  // 7 doubles of at most 24 characters each (sign, 17 digits, point, "e-308") plus separators.
  char row[256];
  for (const OutletRate& o : outlets) {
    const double fitted = law.rate(fit.C, fit.k, o.outlet_width);
    const double residual = o.rate - fitted;
    const double values[] = {o.outlet_width, o.outlet_width / law.diameter, o.rate, o.uncertainty,
                             fitted,         residual,                      residual / o.uncertainty};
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
  l["form"] = law.three_d ? "3d" : "2d";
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
  b["equation"] =
      std::string("W = A (D0 - k d)^b, C = A / ") + (law.three_d ? "(rho_b sqrt(g))" : "(rho_b T sqrt(g))");
  b["b"] = fit.b_free;
  b["b_err"] = fit.b_free_err;
  b["C"] = fit.C_free;
  b["k"] = fit.k_free;
  return j.dump(2) + "\n";
}

}  // namespace sg

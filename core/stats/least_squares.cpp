#include "core/stats/least_squares.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sg {

namespace {

// χ² reduction that a full Gauss–Newton step promises, gᵀ A⁻¹ g, computed with A scaled to a unit
// diagonal so that parameters of very different size (C ~ 1, ln W ~ −5) do not spoil the solve.
double gauss_newton_decrement(const Eigen::MatrixXd& a, const Eigen::VectorXd& g) {
  const Eigen::VectorXd s = a.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd as = s.asDiagonal() * a * s.asDiagonal();
  const Eigen::VectorXd gs = s.cwiseProduct(g);
  const double d = gs.dot(as.ldlt().solve(gs));
  return std::isfinite(d) ? d : std::numeric_limits<double>::infinity();
}

}  // namespace

LmOutcome levenberg_marquardt(const FitModel& model, Eigen::VectorXd p, const Eigen::VectorXd& y,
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
      const double chi2_trial = inside ? normal_equations(f_trial, jac_trial, a_trial, g_trial)
                                       : std::numeric_limits<double>::quiet_NaN();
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

bool covariance(const LmOutcome& lm, int dof, Eigen::MatrixXd& cov, double& scale) {
  Eigen::FullPivLU<Eigen::MatrixXd> lu(lm.normal);
  if (!lu.isInvertible()) return false;
  cov = lu.inverse();
  scale = (dof > 0 && lm.chi2 > dof) ? lm.chi2 / dof : 1.0;
  cov *= scale;
  return cov.allFinite();
}

}  // namespace sg

// Weighted nonlinear least squares for the fits of core/stats (beverloo.h): Levenberg–Marquardt over a
// model with a domain (steps that leave it are rejected), and the parameters' covariance. Eigen types:
// for core's own sources (Eigen is private to sandglass_core).
#pragma once

#include <Eigen/Dense>
#include <functional>

namespace sg {

// A fit's model at parameters p: the predicted values f (one per data point) and their Jacobian df/dp.
// Returns false outside the model's domain (for the Beverloo law: some outlet has D0 ≤ k d).
using FitModel = std::function<bool(const Eigen::VectorXd& p, Eigen::VectorXd& f, Eigen::MatrixXd& jac)>;

// The outcome of levenberg_marquardt().
struct LmOutcome {
  Eigen::VectorXd p;
  Eigen::MatrixXd normal;  // Jᵀ Σ⁻¹ J at p; its inverse is the covariance for unit reduced χ²
  double chi2 = 0;
  int iterations = 0;
  bool converged = false;
  bool blocked = false;  // the last rejected step left the law's domain
};

// Levenberg–Marquardt with Marquardt's diagonal damping (invariant to the parameters' units), minimising
// Σ ((y − f(p))/σ)². p must be inside the model's domain; trial steps that leave it are rejected like
// steps that raise χ².
LmOutcome levenberg_marquardt(const FitModel& model, Eigen::VectorXd p, const Eigen::VectorXd& y,
                              const Eigen::VectorXd& sigma);

// The covariance of the parameters, inverse of the normal matrix, scaled by the reduced χ² = chi2/dof
// where that exceeds 1 (`scale` gets the factor used); false if the normal matrix is singular.
bool covariance(const LmOutcome& lm, int dof, Eigen::MatrixXd& cov, double& scale);

}  // namespace sg

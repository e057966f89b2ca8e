// Beverloo law fits: how the steady mass flow rate of a hopper or silo grows with its outlet width.
//
// The Beverloo correlation says the flow rate scales with the outlet width D0 reduced by an "empty
// annulus" of k grain diameters, to the power that dimensional analysis gives (W ~ ρ_b √g L^{d−1/2}):
//   quasi-2D hopper (slot of width D0 between plates a gap T apart): W = C ρ_b T √g (D0 − k d)^{3/2}
//   3D silo (circular outlet of diameter D0):                         W = C ρ_b   √g (D0 − k d)^{5/2}
// and, for the quasi-2D hopper, the slot form that takes the empty annulus off the slot's length T too
// (the rectangular-orifice law): W = C ρ_b √g (T − k d)(D0 − k d)^{3/2}; with T = a few d it matters.
// C (dimensionless, typically 0.5–0.7) and k (dimensionless, typically 1–3) are fitted to rates measured
// at several outlet widths, e.g. with estimate_flow_rate() (core/stats/flow_rate.h) over each run.
#pragma once

#include <string>
#include <vector>

namespace sg {

// One measured discharge: the outlet width and the steady mass flow rate through it.
struct OutletRate {
  double outlet_width;  // D0, m
  double rate;          // W, kg/s (> 0)
  double uncertainty;   // 1-σ standard error of W, kg/s (> 0; the fit weights each rate by 1/σ²)
};

// The material and geometry the law is written in, and which form of it applies.
struct BeverlooLaw {
  double bulk_density = 0;  // ρ_b, kg/m³: grain density × packing fraction of the flowing bed
  double thickness = 0;     // T, m: gap between the plates of a quasi-2D hopper; unused in 3D
  double diameter = 0;      // d, m: grain diameter
  double gravity = 9.81;    // g, m/s²
  bool three_d = false;     // false: the 2D form (exponent 3/2); true: the 3D form (exponent 5/2)
  bool slot = false;        // quasi-2D only: the slot form, (T − k d)(D0 − k d)^{3/2}

  double exponent() const;  // 3/2 (2D, slot) or 5/2 (3D)
  // ρ_b T √g (2D, kg/m^{3/2}/s) or ρ_b √g (3D and slot, kg/m^{5/2}/s), so that
  // W = C·prefactor·(D0 − k d)^n, times (T − k d) for the slot.
  double prefactor() const;
  // The law's flow rate, kg/s, for outlet width D0 (m); NaN where D0 ≤ k d, or for the slot T ≤ k d.
  double rate(double C, double k, double outlet_width) const;
  // "W = C rho_b T sqrt(g) (D0 - k d)^(3/2)" or its 3D or slot counterpart (ASCII, for files).
  std::string equation() const;
  std::string form() const;  // "2d", "3d" or "slot"
  // Problems a caller can act on (a density, diameter, gravity or 2D thickness that is not > 0 and
  // finite, a 3D slot); empty if fine.
  std::vector<std::string> validate() const;
};

// Result of fit_beverloo(). All *_err are 1-σ standard errors.
struct BeverlooFit {
  // Fixed-exponent fit (the law as written above).
  double C = 0, C_err = 0;  // discharge coefficient, dimensionless
  double k = 0, k_err = 0;  // empty-annulus width in grain diameters, dimensionless
  double cov_Ck = 0;        // covariance of C and k (> 0: a wider annulus k needs a larger C to keep W)
  double chi2 = 0;          // Σ ((W − W_fit)/σ)² at the optimum
  int dof = 0;              // outlets − 2
  bool converged = false;   // the iterations reached a stationary χ² (see note otherwise)
  std::string note;         // how the errors were obtained (scaled or not) and how the free fit went

  // Free-exponent fit W = A (D0 − k d)^b: tests whether the data follow the dimensional exponent.
  // NaN where that fit was impossible (fewer than 3 distinct widths, or it left the law's domain); the
  // note says why. Its b_free_err is scaled by its own reduced χ² when that exceeds 1, like C_err.
  double b_free = 0, b_free_err = 0;  // exponent, dimensionless (ideally 3/2 in 2D, 5/2 in 3D)
  double C_free = 0;                  // A / prefactor(): the C that A implies, dimensionless only if b = n
  double k_free = 0;                  // k of the free fit, grain diameters
};

// Weighted nonlinear least squares (Levenberg–Marquardt, weights 1/σ²) of the Beverloo law for C and k,
// started from the exact solution of the linearised law W^{1/n} = (C·prefactor)^{1/n} (D0 − k d) (for the
// slot form from its k, with the best C there).
// C_err, k_err and cov_Ck come from the inverse of the weighted normal matrix; when the reduced
// χ² = chi2/dof exceeds 1 (the scatter is larger than the stated σ) they are scaled by it, and the note
// says so. Then the free-exponent fit starts from this result.
// Throws std::invalid_argument for fewer than 3 outlets, a width, rate or uncertainty that is not > 0
// and finite, fewer than 2 distinct widths, rates that do not grow with the width, or law.validate()
// not empty; std::domain_error if the data push k d up to the smallest outlet width or, for the slot, to
// T (the law needs D0 > k d at every outlet, and the best fit sits on that boundary).
BeverlooFit fit_beverloo(const std::vector<OutletRate>& outlets, const BeverlooLaw& law);

// The same, with the law spelled out (thickness, m, is ignored for three_d).
BeverlooFit fit_beverloo(const std::vector<OutletRate>& outlets, double bulk_density, double thickness, double diameter,
                         double gravity, bool three_d);

// CSV with the header
//   outlet_width_m,outlet_over_diameter,rate_kg_per_s,uncertainty_kg_per_s,fitted_rate_kg_per_s,
//   residual_kg_per_s,normalised_residual
// and one row per outlet in the input order; residual = rate − fitted rate, normalised by the
// uncertainty. Numbers have 17 significant digits.
std::string beverloo_csv(const std::vector<OutletRate>& outlets, const BeverlooFit& fit, const BeverlooLaw& law);

// JSON object {"law": {...}, "inputs": {...}, "fit": {...}, "free_exponent_fit": {...}} with the law
// used, its material constants and the outlets, and the fitted parameters with their errors. NaN
// (a free fit that failed) is written as null.
std::string beverloo_json(const std::vector<OutletRate>& outlets, const BeverlooFit& fit, const BeverlooLaw& law);

}  // namespace sg

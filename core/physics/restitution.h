// Damping coefficient β of the Hertz–Mindlin normal law for a wanted restitution coefficient e.
//
// With β = ln e / √(ln²e + π²) (the linear-spring formula LIGGGHTS uses) a Hertz contact rebounds at e
// only if the normal force may turn attractive near separation. A non-attractive law (F_n ≥ 0) loses
// that tail and rebounds faster; it needs a larger |β| (Thornton et al. 2013). Because the damping
// γ_n ∝ √(S_n m*) ∝ δ^{1/4} makes the impact self-similar, the rebound ratio of either law depends on
// β alone, so the β that gives e is found once by integrating the dimensionless impact
//   x'' = −x^{3/2} − c x^{1/4} x',  x(0) = 0, x'(0) = 1,  c = −2√(5/4) β
// and bisecting on β. Host only; the result goes into PairMaterial::damping_beta.
#pragma once

namespace sg {

enum class NormalForceModel {
  NonAttractive,  // F_n ≥ 0, β matched to e numerically (default)
  Attractive,     // F_n may be < 0 near separation, β = ln e / √(ln²e + π²) (LIGGGHTS' default)
};

// Rebound ratio of the dimensionless impact for damping β (≤ 0) under the given law.
double hertz_rebound_ratio(double beta, NormalForceModel model);

// β that makes the law rebound at e, e in (0, 1]; e = 1 gives 0. Results are cached per e.
double damping_beta_for(double restitution, NormalForceModel model);

}  // namespace sg

# The χ² test of the fits the plots draw (tools/plot_study.py, tools/plot_statistics.py), and the Beverloo
# law's rates from a fit as beverloo.json records it (core/stats/beverloo.h). Standard library only, so
# that its numbers can be checked without matplotlib.
#
# A fit is rejected when the probability p of a χ² at least as large as the fit's, were the model right
# and the stated errors the true ones, is below REJECT_P. Sandglass's fits scale their parameter errors by
# √(χ²/dof) when χ²/dof > 1, which keeps the errors honest but does not make a rejected model a good one:
# the plots say so beside the numbers.
import math

REJECT_P = 0.01  # p-value below which a fit is rejected by its χ² (1 %: a 1-in-100 chance for a right model)


def regularized_upper_gamma(a, x):
    """Q(a, x) = Γ(a, x) / Γ(a) for a > 0, x ≥ 0 (series below a + 1, continued fraction above)."""
    if x <= 0:
        return 1.0
    log_front = -x + a * math.log(x) - math.lgamma(a)
    if x < a + 1:  # P(a, x) by its series, Q = 1 − P
        term = total = 1.0 / a
        n = a
        while abs(term) > 1e-17 * abs(total):
            n += 1
            term *= x / n
            total += term
        return max(0.0, 1.0 - total * math.exp(log_front))
    # Lentz's continued fraction for Q (Numerical Recipes' gcf)
    tiny = 1e-300
    b = x + 1 - a
    c, d = 1 / tiny, 1 / b
    h = d
    for i in range(1, 10000):
        an = -i * (i - a)
        b += 2
        d = an * d + b
        d = tiny if abs(d) < tiny else d
        c = b + an / c
        c = tiny if abs(c) < tiny else c
        d = 1 / d
        step = d * c
        h *= step
        if abs(step - 1) < 1e-15:
            break
    return math.exp(log_front) * h


def chi2_p_value(chi2, dof):
    """P(χ²_dof ≥ chi2); NaN without degrees of freedom or with a χ² that is not a finite number ≥ 0."""
    if dof is None or dof <= 0 or chi2 is None or not math.isfinite(chi2) or chi2 < 0:
        return math.nan
    return regularized_upper_gamma(0.5 * dof, 0.5 * chi2)


def chi2_verdict(chi2, dof):
    """'χ²/dof = 127.4/5 = 25.5, p = 8.6e-26: rejected by its χ² (p < 0.01)', or
    '…: not rejected (p ≥ 0.01)'."""
    p = chi2_p_value(chi2, dof)
    if not math.isfinite(p):
        return f"χ² = {chi2:.3g} with {dof} degrees of freedom: no χ² test"
    p_text = "p < 1e-300" if p < 1e-300 else f"p = {p:.2g}"
    head = f"χ²/dof = {chi2:.4g}/{dof} = {chi2 / dof:.3g}, {p_text}"
    if p < REJECT_P:
        return f"{head}: rejected by its χ² (p < {REJECT_P:g})"
    return f"{head}: not rejected (p ≥ {REJECT_P:g})"


def short_verdict(chi2, dof):
    """'χ²/dof = 25.5, rejected' for a small legend; 'no χ² test' without degrees of freedom."""
    p = chi2_p_value(chi2, dof)
    if not math.isfinite(p):
        return "no χ² test"
    return f"χ²/dof = {chi2 / dof:.3g}, {'rejected' if p < REJECT_P else 'not rejected'}"


def rejected(chi2, dof):
    p = chi2_p_value(chi2, dof)
    return math.isfinite(p) and p < REJECT_P


# [SECTION] Beverloo's law as beverloo.json records it


def beverloo_points(entry):
    """[(D0/d, W kg/s, σ kg/s)] of the outlets a beverloo.json entry was fitted to."""
    d = entry["inputs"]["grain_diameter_m"]
    return [(o["outlet_width_m"] / d, o["rate_kg_per_s"], o["uncertainty_kg_per_s"])
            for o in entry["inputs"]["outlets"]]


def beverloo_rate(entry, x, free=False):
    """The fitted rate (kg/s) at D0/d = x of the fixed-exponent fit, or of the free-exponent one; NaN where
    D0 ≤ k d (or, for the slot, T ≤ k d), or for a free fit that failed (b null)."""
    law, inputs = entry["law"], entry["inputs"]
    d, rho, g = inputs["grain_diameter_m"], inputs["bulk_density_kg_per_m3"], inputs["gravity_m_per_s2"]
    fit = entry["free_exponent_fit"] if free else entry["fit"]
    C, k = fit.get("C"), fit.get("k")
    b = fit.get("b") if free else law["exponent"]
    if C is None or k is None or b is None or x <= k:
        return math.nan
    thickness = inputs.get("thickness_m") or 0.0
    length = {"slot": thickness - k * d, "2d": thickness}.get(law["form"], 1.0)  # T − k d, T, or 1 (3D)
    if length <= 0:
        return math.nan
    return C * rho * math.sqrt(g) * length * ((x - k) * d) ** b


def beverloo_chi2(entry, free=False):
    """(χ², dof) of the fixed-exponent fit (2 parameters: C, k) or the free one (3: C, k, b), from the
    recorded outlets and the recorded fit; (NaN, dof) where the fit gives no rate at an outlet."""
    points = beverloo_points(entry)
    chi2 = sum(((w - beverloo_rate(entry, x, free)) / s) ** 2 for x, w, s in points)
    return chi2, len(points) - (3 if free else 2)


def beverloo_residuals(entry, free=False):
    """(W − W_fit)/σ per outlet, in the recorded order."""
    return [(w - beverloo_rate(entry, x, free)) / s for x, w, s in beverloo_points(entry)]

# The Beverloo panels of a sweep (beverloo.json) and of a study (study.json's fits.beverloo): the measured
# rates, each fit's curve with its parameters, χ²/dof, p-value and verdict (tools/plot_fits.py), and the
# residuals of the fixed- and the free-exponent fit in units of the rates' errors.
#
# Forms whose curves coincide at every outlet (the 2D and the slot form with the dimensional exponent:
# the slot's T − k d is a constant factor, so only C differs) are drawn as one curve whose label gives
# each form's C.
import math

import plot_fits
from plot_common import POINTS, label_axes, np

LAW_MATHTEXT = {
    "2d": r"$W = C\,\rho_b\,T\,\sqrt{g}\,(D_0 - k\,d)^{3/2}$",
    "slot": r"$W = C\,\rho_b\,\sqrt{g}\,(T - k\,d)\,(D_0 - k\,d)^{3/2}$",
    "3d": r"$W = C\,\rho_b\,\sqrt{g}\,(D_0 - k\,d)^{5/2}$",
}
FORM_NAME = {"2d": "2D", "slot": "slot", "3d": "3D"}
SAME_CURVE = 1e-6  # relative difference of two forms' rates below which their curves are one


def law_text(entry):
    form = entry["law"]["form"]
    return f"{FORM_NAME.get(form, form)}: {LAW_MATHTEXT.get(form, entry['law'].get('equation', ''))}"


def exponent_text(n):
    return {1.5: "3/2", 2.5: "5/2"}.get(n, f"{n:g}")


def same_curve(a, b, free):
    for x, _, _ in plot_fits.beverloo_points(a):
        u, v = plot_fits.beverloo_rate(a, x, free), plot_fits.beverloo_rate(b, x, free)
        if not (math.isfinite(u) and math.isfinite(v) and abs(u - v) <= SAME_CURVE * abs(u)):
            return False
    return True


def curve_groups(entries, free):
    """The entries in groups whose curves coincide (first-seen order)."""
    groups = []
    for e in entries:
        for g in groups:
            if same_curve(g[0], e, free):
                g.append(e)
                break
        else:
            groups.append([e])
    return groups


def forms_text(group):
    names = [FORM_NAME.get(e["law"]["form"], e["law"]["form"]) for e in group]
    return "" if len(group) == 1 else f" ({' and '.join(names)} forms: one curve)"


def fixed_label(group):
    f = group[0]["fit"]
    if len(group) == 1:
        c_text = f"C = {f['C']:.3f} ± {f['C_err']:.3f}"
    else:
        c_text = "C = " + ", ".join(f"{e['fit']['C']:.3f} ± {e['fit']['C_err']:.3f} ({FORM_NAME[e['law']['form']]})"
                                    for e in group)
    verdict = plot_fits.chi2_verdict(*plot_fits.beverloo_chi2(group[0]))
    return (f"Beverloo, exponent {exponent_text(group[0]['law']['exponent'])}{forms_text(group)}:\n"
            f"{c_text}, k = {f['k']:.2f} ± {f['k_err']:.2f}\n{verdict}")


def free_label(group):
    f = group[0]["free_exponent_fit"]
    verdict = plot_fits.chi2_verdict(*plot_fits.beverloo_chi2(group[0], free=True))
    return (f"free exponent{forms_text(group)}:\nb = {f['b']:.3f} ± {f['b_err']:.3f}, k = {f['k']:.2f}\n{verdict}")


def draw_beverloo(top, bottom, entries, points_label):
    """Draw the rates and the fits of `entries` (beverloo.json objects of one data set) on `top`, their
    residuals on `bottom`; forms that were not fitted or whose free fit failed are named in the legend."""
    fitted = [e for e in entries if e.get("fitted", True)]
    for e in entries:
        if e not in fitted:
            top.plot([], [], " ", label=f"{FORM_NAME.get(e['law']['form'], e['law']['form'])} form: not fitted "
                                        f"({e.get('note', 'see study.json')})")
    if not fitted:
        label_axes(top, "", "mass flow rate $W$ (kg/s)")
        return
    x, w, s = (np.array(c) for c in zip(*plot_fits.beverloo_points(fitted[0])))
    relative = 100 * s / w  # %: errors this small hide under any marker; the residual panel shows them
    top.errorbar(x, w, yerr=s, color="k", zorder=3, label=f"{points_label} (errors {relative.min():.1f}–"
                 f"{relative.max():.1f} %: the lower panel shows them)", **POINTS)
    k_low = min(e["fit"]["k"] for e in fitted)
    grid = np.linspace(max(k_low, 0.0) + 1e-3, 1.1 * x.max(), 300)
    styles = []  # (free, group, colour)
    for i, group in enumerate(curve_groups(fitted, free=False)):
        styles.append((False, group, f"C{2 * i}"))
    with_free = [e for e in fitted if e["free_exponent_fit"].get("b") is not None]
    for e in fitted:
        if e not in with_free:
            top.plot([], [], " ", label=f"{FORM_NAME[e['law']['form']]} form, free exponent: no fit "
                                        f"({e['fit'].get('note', '')})")
    for i, group in enumerate(curve_groups(with_free, free=True)):
        styles.append((True, group, f"C{2 * i + 1}"))
    for j, (free, group, colour) in enumerate(styles):
        rate = [plot_fits.beverloo_rate(group[0], g, free) for g in grid]
        top.plot(grid, rate, "--" if free else "-", color=colour, lw=1.5,
                 label=free_label(group) if free else fixed_label(group))
        offset = 0.06 * (j - 0.5 * (len(styles) - 1))
        name = "free exponent" if free else f"exponent {exponent_text(group[0]['law']['exponent'])}"
        verdict = plot_fits.short_verdict(*plot_fits.beverloo_chi2(group[0], free))
        bottom.plot(x + offset, plot_fits.beverloo_residuals(group[0], free), "s" if free else "o", color=colour,
                    mfc="none" if free else colour, ms=5, label=f"{name}: {verdict}")
    label_axes(top, "", "mass flow rate $W$ (kg/s)", legend=False)
    top.legend(fontsize=8, loc="upper left")
    bottom.axhline(0.0, color="grey")
    label_axes(bottom, "outlet width $D_0/d$", r"$(W - W_{fit})/\sigma$")

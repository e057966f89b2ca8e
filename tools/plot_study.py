# The plots of a study folder (`sandglass study`), called by tools/plot_statistics.py STUDY_DIR:
#   study_beverloo.png      W against D0/d (mean ± standard error over seeds) with each Beverloo fit and
#                           its free-exponent fit, their χ²/dof, p-value and verdict (plot_fits.py), and
#                           the residuals in units of the rates' errors (plot_beverloo.py)
#   study_arch_heights.png  h/D0 of the three arch definitions (± se) and of the statistical arch, the
#                           fitted lines h = a + b D0 with a, b, R², χ²/dof (a line rejected by its χ²
#                           is not drawn; the legend says so), the ideal semicircle's 1/2
#   study_arches.png        the statistical free-fall arch of every outlet in x/D0, z/D0 with the band
#                           of the seeds' arches (mean ± sd) and the ideal semicircle
#   study_profiles.png      the horizontal profiles (v_z/√(g D0), packing, free-fall share, contacts) at
#                           each height, all outlets on one axis
#   study_centerline.png    the centre line up to 1.5 D0 above the outlet (higher, in the shallow beds of
#                           the wide outlets, recycled grains rain through the bed's top), v_z/√(g D0)
#                           against z/D0, with the free fall from the arch
#   study_flux.png          the flow rate from the fields against the counted one
import math
import os

import plot_fits
from plot_beverloo import draw_beverloo as plot_beverloo_panels, law_text
from plot_common import (ARCH_STYLE, POINTS, InputError, label_axes, on_white, read_json, read_table, save_png,
                         scene_name, plt, np)

BEVERLOO_PX = (1200, 900)
HEIGHTS_PX = (1000, 650)
ARCHES_PX = (1000, 700)
PROFILES_PX = (1800, 1400)
CENTERLINE_PX = (900, 700)
FLUX_PX = (1200, 550)
CENTERLINE_TOP_OVER_D0 = 1.5
PROFILE_COLUMNS = [("vz_over_sqrt_gD0", r"$v_z / \sqrt{g D_0}$"), ("packing_fraction", "packing fraction"),
                   ("free_fall_fraction", "free-fall fraction"), ("contacts_per_grain", "contacts per grain")]


def value(x):
    """A JSON number, or NaN for null."""
    return math.nan if x is None else float(x)


def colour(i):
    return plt.get_cmap("tab10")(i % 10)


def seeds_text(study):
    seeds = study.get("seeds")
    return f"mean ± se over {len(seeds)} seeds" if isinstance(seeds, list) else "mean ± se over seeds"


def outlet_means(study, path):
    try:
        return [(o["label"], o["outlet_over_d"], o) for o in study["outlets"]]
    except (KeyError, TypeError) as e:
        raise InputError(f"{path}: missing key {e}")


def plot_beverloo(folder, study, path):
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, height_ratios=[3, 1], constrained_layout=True)
    entries = study["fits"]["beverloo"]
    plot_beverloo_panels(top, bottom, entries, "mean ± se over seeds")
    top.set_title(f"{scene_name(folder)}: flow rate against outlet width, {seeds_text(study)}\n" +
                  ";   ".join(law_text(e) for e in entries), fontsize=10)
    save_png(fig, os.path.join(folder, "study_beverloo.png"), BEVERLOO_PX)


def line_label(line, name):
    """The legend text of one fitted line h = a + b D0, and whether it is drawn (not rejected by χ²)."""
    a, a_err = 1e3 * line["intercept_m"], 1e3 * line["intercept_err_m"]
    fit = (f"a = {a:.2f} ± {a_err:.2f} mm, b = {line['slope']:.3f} ± {line['slope_err']:.3f}, "
           f"$R^2$ = {line['r2']:.3f}")
    verdict = plot_fits.chi2_verdict(line["chi2"], line["dof"])
    if plot_fits.rejected(line["chi2"], line["dof"]):
        return f"{name}: line $h = a + b\\,D_0$ not drawn,\n{verdict}\n({fit})", False
    return f"{name}: $h = a + b\\,D_0$, {fit}\n{verdict}", True


def plot_heights(folder, study, path):
    fig, ax = plt.subplots(constrained_layout=True)
    outlets = outlet_means(study, path)
    x = np.array([o[1] for o in outlets])
    d = study.get("grain_diameter_m")
    for name in ("free_fall", "contact_number", "velocity"):
        label, c, style = ARCH_STYLE[name]
        c = on_white(c)
        h = np.array([value(o[2]["arch_height_over_D0"][name]["mean"]) for o in outlets])
        e = np.array([value(o[2]["arch_height_over_D0"][name]["standard_error"]) for o in outlets])
        ax.errorbar(x, h, yerr=np.nan_to_num(e), color=c, zorder=3, label=f"{label} (mean ± se)", **POINTS)
        for line in study["fits"]["arch_height_lines"]:
            if line["definition"] != name:
                continue
            if not line["fitted"]:
                ax.plot([], [], " ", label=f"{label}: no line fitted ({line.get('note', '')})")
                continue
            text, drawn = line_label(line, label)
            if drawn and d and len(x):
                grid = np.linspace(x.min(), x.max(), 100)
                ax.plot(grid, line["slope"] + line["intercept_m"] / (grid * d), style, color=c, label=text)
            else:
                ax.plot([], [], " ", label=text)
    ens = np.array([value(o[2]["ensemble_arch_height_m"]["free_fall"]) / o[2]["outlet_width_m"] for o in outlets])
    ax.plot(x, ens, "s", mfc="none", color="grey", ms=10, label="statistical (ensemble-averaged) free-fall arch")
    ax.axhline(0.5, color="grey", ls=":", label="ideal semicircle, $h = D_0/2$")
    label_axes(ax, "outlet width $D_0/d$", "arch height $h/D_0$",
               f"{scene_name(folder)}: arch heights, {seeds_text(study)}", legend=False)
    # Each definition's points, then what became of its line; then the rest.
    handles, labels = ax.get_legend_handles_labels()
    rank = {name: i for i, name in enumerate(ARCH_STYLE)}

    def key(label):
        return next((rank[n] for n, style in ARCH_STYLE.items() if label.startswith(style[0])), len(rank)), \
            "(mean ± se)" not in label
    pairs = sorted(zip(handles, labels), key=lambda hl: key(hl[1]))
    ax.legend([h for h, _ in pairs], [lb for _, lb in pairs], fontsize=7, loc="lower left")
    save_png(fig, os.path.join(folder, "study_arch_heights.png"), HEIGHTS_PX)


def plot_arches(folder, study, path):
    fig, ax = plt.subplots(constrained_layout=True)
    for i, (label, _, o) in enumerate(outlet_means(study, path)):
        if not o["steady_seeds"]:  # no ensemble fields, no arch
            continue
        d0 = o["outlet_width_m"]
        arch = read_table(os.path.join(folder, label, "arch.csv"), ["definition", "x_m", "z_m"])
        band = read_table(os.path.join(folder, label, "arch_band.csv"),
                          ["definition", "x_m", "seeds_mean_z_m", "seeds_std_z_m"])
        sel = arch["definition"] == "free_fall"
        xa, za = arch["x_m"][sel].astype(float) / d0, arch["z_m"][sel].astype(float) / d0
        found = "statistical arch" if np.isfinite(xa).any() else "no statistical arch found"
        ax.plot(xa, za, "-", color=colour(i), lw=2, label=f"$D_0$ = {o['outlet_over_d']:g} d, {found}")
        b = band["definition"] == "free_fall"
        xb, mean, sd = (band[c][b].astype(float) for c in ("x_m", "seeds_mean_z_m", "seeds_std_z_m"))
        ok = np.isfinite(mean) & np.isfinite(sd)
        ax.fill_between(xb[ok] / d0, (mean[ok] - sd[ok]) / d0, (mean[ok] + sd[ok]) / d0, color=colour(i), alpha=0.2,
                        lw=0)
    t = np.linspace(0.0, math.pi, 100)
    ax.plot(0.5 * np.cos(t), 0.5 * np.sin(t), ":", color="k", label="ideal semicircle")
    ax.axhline(0.0, color="grey", lw=0.8)
    ax.set_xlim(-0.8, 0.8)
    ax.set_aspect("equal")
    label_axes(ax, "$x/D_0$", "$z/D_0$",
               f"{scene_name(folder)}: statistical free-fall arches (shaded: seeds' mean ± sd)")
    save_png(fig, os.path.join(folder, "study_arches.png"), ARCHES_PX)


def plot_profiles(folder):
    t = read_table(os.path.join(folder, "profiles.csv"), ["outlet_over_d", "z_over_D0", "x_over_D0"] +
                   [c for c, _ in PROFILE_COLUMNS] + [c + "_se" for c, _ in PROFILE_COLUMNS])
    heights, outlets = np.unique(t["z_over_D0"]), np.unique(t["outlet_over_d"])
    fig, axes = plt.subplots(len(PROFILE_COLUMNS), len(heights), sharex=True, squeeze=False, constrained_layout=True)
    for j, z in enumerate(heights):
        for i, (column, name) in enumerate(PROFILE_COLUMNS):
            ax = axes[i][j]
            for k, o in enumerate(outlets):
                sel = (t["z_over_D0"] == z) & (t["outlet_over_d"] == o)
                x, y, e = t["x_over_D0"][sel], t[column][sel], np.nan_to_num(t[column + "_se"][sel])
                ax.plot(x, y, "-o", ms=2, color=colour(k), label=f"$D_0$ = {o:g} d")
                ax.fill_between(x, y - e, y + e, color=colour(k), alpha=0.2, lw=0)
            ax.set_xlim(-1.5, 1.5)
            ax.grid(alpha=0.3)
            if i == 0:
                ax.set_title(f"$z$ = {z:g} $D_0$")
            if j == 0:
                ax.set_ylabel(name)
            if i == len(PROFILE_COLUMNS) - 1:
                ax.set_xlabel("$x/D_0$")
    axes[0][0].legend(fontsize=8)
    fig.suptitle(f"{scene_name(folder)}: horizontal profiles at heights $z$ above the outlet, mean ± se over seeds "
                 "(shaded)")
    save_png(fig, os.path.join(folder, "study_profiles.png"), PROFILES_PX)


def plot_centerline(folder):
    t = read_table(os.path.join(folder, "centerline.csv"), ["outlet_over_d", "z_over_D0", "vz_over_sqrt_gD0",
                                                            "vz_over_sqrt_gD0_se", "free_fall_prediction_over_sqrt_gD0"])
    fig, ax = plt.subplots(constrained_layout=True)
    for k, o in enumerate(np.unique(t["outlet_over_d"])):
        sel = (t["outlet_over_d"] == o) & (t["z_over_D0"] <= CENTERLINE_TOP_OVER_D0)
        z = t["z_over_D0"][sel]
        ax.errorbar(t["vz_over_sqrt_gD0"][sel], z, xerr=np.nan_to_num(t["vz_over_sqrt_gD0_se"][sel]), color=colour(k),
                    label=f"$D_0$ = {o:g} d (mean ± se)", **dict(POINTS, ms=4))
        ax.plot(t["free_fall_prediction_over_sqrt_gD0"][sel], z, "-", color=colour(k))
    ax.plot([], [], "-", color="grey", label=r"free fall from rest at the arch, $-\sqrt{2\,(h - z)/D_0}$")
    label_axes(ax, r"$v_z / \sqrt{g\,D_0}$", "$z/D_0$",
               f"{scene_name(folder)}: centre line, measured $v_z$ and free fall from the arch")
    save_png(fig, os.path.join(folder, "study_centerline.png"), CENTERLINE_PX)


def plot_flux(folder, study, path):
    outlets = outlet_means(study, path)
    x = np.array([o[1] for o in outlets])
    get = [(value(o[2]["flux_check"][k]["mean"]), value(o[2]["flux_check"][k]["standard_error"]))
           for o in outlets for k in ("field_flow_rate_kg_per_s", "counted_flow_rate_kg_per_s",
                                      "relative_difference")]
    field, counted, diff = (np.array(get[i::3]) for i in range(3))
    fig, (left, right) = plt.subplots(1, 2, constrained_layout=True)
    left.errorbar(counted[:, 0], field[:, 0], xerr=np.nan_to_num(counted[:, 1]), yerr=np.nan_to_num(field[:, 1]),
                  color="C0", label="outlets (mean ± se)", **POINTS)
    top = np.nanmax(np.concatenate([counted[:, 0], field[:, 0], [1e-12]]))
    left.plot([0, 1.1 * top], [0, 1.1 * top], ":", color="grey", label="equal")
    label_axes(left, "counted $W$ (kg/s)", "$W_{fields}$ through the outlet plane (kg/s)")
    right.errorbar(x, 100 * diff[:, 0], yerr=100 * np.nan_to_num(diff[:, 1]), color="C0", **POINTS)
    right.axhline(0.0, color="grey")
    label_axes(right, "outlet width $D_0/d$", "$W_{fields}/W - 1$ (%)", legend=False)
    fig.suptitle(f"{scene_name(folder)}: mass-flux cross-check, fields against counted flow rate, {seeds_text(study)}")
    save_png(fig, os.path.join(folder, "study_flux.png"), FLUX_PX)


def plot_study(folder):
    path = os.path.join(folder, "study.json")
    study = read_json(path)
    if not isinstance(study.get("outlets"), list) or not study["outlets"] or "fits" not in study:
        raise InputError(f"{path}: no outlets or no fits in it (write it with `sandglass study`)")
    if not any(o.get("steady_seeds") for o in study["outlets"]):
        raise InputError(f"{path}: no outlet has a steady seed, so there is nothing to plot (study.md says why)")
    try:
        plot_beverloo(folder, study, path)
        plot_heights(folder, study, path)
        plot_arches(folder, study, path)
        plot_flux(folder, study, path)
    except (KeyError, TypeError) as e:
        raise InputError(f"{path}: missing or malformed key {e}")
    plot_profiles(folder)
    plot_centerline(folder)
    for label, x, o in outlet_means(study, path):
        w = o["flow_rate_kg_per_s"]
        h = o["arch_height_over_D0"]["free_fall"]
        print(f"{label}: W = {value(w['mean']):.4g} ± {value(w['standard_error']):.2g} kg/s, "
              f"h/D0 (free-fall) = {value(h['mean']):.3f} ± {value(h['standard_error']):.2g}, "
              f"{o['steady_seeds']}/{o['seeds']} seeds steady")

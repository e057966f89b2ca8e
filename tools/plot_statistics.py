#!/usr/bin/python3
# PNG plots of Sandglass's outputs, from the files a run, a sweep or a study writes.
#
#   tools/plot_statistics.py RUN_DIR     discharge.png (discharged mass and flow rate against time, with the
#                                        measured rate's window and W ± σ: any run, plot_discharge.py) and,
#                                        where the run has fields.csv, fields.png (free-fall fraction,
#                                        contacts per grain and mean v_z as heat maps with the three arch
#                                        contours and the ideal semicircle) and centerline.png (the free-fall
#                                        test)
#   tools/plot_statistics.py SWEEP_DIR   beverloo.png (rates with error bars, the fixed- and free-exponent
#                                        fits with χ²/dof and the χ² test, residuals: plot_beverloo.py) and
#                                        arch_heights.png (h/D0 against D0), then the run plots of every
#                                        outlet_*/ folder in it
#   tools/plot_statistics.py STUDY_DIR   the study_*.png of tools/plot_study.py (W and h/D0 against D0
#                                        with the fits, the arches, profiles, centre line, flux check),
#                                        then the run plots of every outlet_*/ (its ensemble fields)
#
# Debian's own python3 (/usr/bin/python3) is named on purpose: python3-matplotlib and python3-numpy
# are installed for it, not for a pyenv or venv interpreter that may come first on PATH. Without them
# the script names the Debian package to install and exits 2 before it reads anything.
# Every PNG is written under a temporary name in the same folder, then renamed over the final name, so
# an interrupted run never leaves a half-written plot. Exit codes: 0 success, 2 bad or missing input
# (the message names the file and what is wrong) or a missing plotting package.
import argparse
import glob
import importlib
import math
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in tools/ for the modules below
PLOT_PACKAGES = [("numpy", "python3-numpy"), ("matplotlib", "python3-matplotlib")]  # module, Debian package


def require_plot_packages():
    """Exit 2, naming the Debian packages to install, when this Python cannot import numpy or matplotlib."""
    missing = []
    for module, package in PLOT_PACKAGES:
        try:
            importlib.import_module(module)
        except ImportError as e:
            missing.append((module, package, str(e)))
    if missing:
        for module, package, why in missing:
            print(f"plot_statistics: error: {sys.executable} cannot import {module} ({why}): it comes with "
                  f"Debian's {package}", file=sys.stderr)
        print(f"plot_statistics: install with: sudo apt-get install {' '.join(p for _, p, _ in missing)}",
              file=sys.stderr)
        sys.exit(2)


require_plot_packages()
import plot_common  # noqa: E402
import plot_fits  # noqa: E402
import plot_study  # noqa: E402
from plot_beverloo import draw_beverloo, law_text  # noqa: E402
from plot_common import (ARCH_STYLE, InputError, label_axes, read_arches, read_json, read_table,  # noqa: E402
                         on_white, save_png, scene_name, plt, np)
from plot_discharge import plot_discharge  # noqa: E402

FIELDS_SIZE_PX = (1800, 640)
CENTERLINE_SIZE_PX = (1200, 600)
BEVERLOO_SIZE_PX = (1200, 900)
ARCH_HEIGHTS_SIZE_PX = (900, 600)

# [SECTION] One run


def field_image(t, column, min_samples):
    """(x edges, z edges, 2D masked array) of a fields.csv column; r–z grids are mirrored to x = ±r."""
    radial = "r_m" in t
    u = t["r_m" if radial else "x_m"]
    us, zs = np.unique(u), np.unique(t["z_m"])
    cell = zs[1] - zs[0] if len(zs) > 1 else (us[1] - us[0] if len(us) > 1 else 1.0)
    img = np.full((len(zs), len(us)), np.nan)
    iu, iz = np.searchsorted(us, u), np.searchsorted(zs, t["z_m"])
    img[iz, iu] = np.where(t["samples"] >= min_samples, t[column], np.nan)
    if radial:
        img = np.concatenate([img[:, ::-1], img], axis=1)
        us = np.concatenate([-us[::-1], us])
    xe = np.concatenate([us - 0.5 * cell, [us[-1] + 0.5 * cell]])
    ze = np.concatenate([zs - 0.5 * cell, [zs[-1] + 0.5 * cell]])
    return xe, ze, np.ma.masked_invalid(img)


def free_fall_column(t, epsilon):
    name = f"free_fall_fraction_eps_{epsilon:g}"
    if name in t:
        return name
    have = [c for c in t if c.startswith("free_fall_fraction_eps_")]
    raise InputError(f"fields.csv: no column {name} for --epsilon {epsilon:g} (have {', '.join(have) or 'none'})")


def plot_run(run_dir, epsilon, min_samples, full):
    """discharge.png where the run has timeseries.csv; fields.png and centerline.png where it has fields."""
    if os.path.isfile(os.path.join(run_dir, "timeseries.csv")):
        plot_discharge(run_dir)
    if os.path.isfile(os.path.join(run_dir, "fields.csv")):
        plot_fields(run_dir, epsilon, min_samples, full)
    else:
        print(f"{run_dir}: no fields.csv (the run had no statistics, or its steady window had no samples: "
              "outputs.md), so no fields.png or centerline.png")


def fields_title(run_dir):
    """The scene and, for a study's outlet folder (ensemble fields, no summary.json), the outlet."""
    if os.path.isfile(os.path.join(run_dir, "summary.json")):
        return scene_name(run_dir)
    parent = os.path.dirname(os.path.abspath(run_dir))
    if os.path.isfile(os.path.join(parent, "study.json")):
        return f"{scene_name(parent)}, {os.path.basename(os.path.abspath(run_dir))} (fields of all steady seeds)"
    return scene_name(run_dir)


def plot_fields(run_dir, epsilon, min_samples, full):
    fields_path = os.path.join(run_dir, "fields.csv")
    t = read_table(fields_path, ["z_m", "samples", "mean_vz_m_s", "contacts_per_grain"])
    if "x_m" not in t and "r_m" not in t:
        raise InputError(f"{fields_path}: neither an x_m nor an r_m column")
    ff = free_fall_column(t, epsilon)
    arches, d0 = read_arches(os.path.join(run_dir, "arch.csv"))
    panels = [(ff, f"free-fall fraction (ε = {epsilon:g})", "viridis", (0, 1), "share of grains in free fall (0–1)"),
              ("contacts_per_grain", "contacts per grain", "magma", None, "mean contacts per grain (count)"),
              ("mean_vz_m_s", "mean $v_z$", "coolwarm_r", None, "mean vertical velocity $v_z$ (m/s)")]
    fig, axes = plt.subplots(1, 3, sharey=True, constrained_layout=True)
    view_x, view_z = (math.inf, math.inf) if full else (2.5 * d0, 3.0 * d0)
    for ax, (column, title, cmap, limits, unit) in zip(axes, panels):
        xe, ze, img = field_image(t, column, min_samples)
        # Colour limits from the cells in view (the recycled grains' fall above the bed is far faster).
        xc, zc = 0.5 * (xe[1:] + xe[:-1]), 0.5 * (ze[1:] + ze[:-1])
        seen = img[np.ix_(zc <= view_z, np.abs(xc) <= view_x)]
        if column == "mean_vz_m_s":
            span = max(1e-9, float(np.max(np.abs(seen)))) if seen.count() else 1.0
            limits = (-span, span)
        elif limits is None and seen.count():
            limits = (float(seen.min()), float(seen.max()))
        mesh = ax.pcolormesh(xe * 1e3, ze * 1e3, img, cmap=cmap, shading="flat",
                             vmin=limits[0] if limits else None, vmax=limits[1] if limits else None)
        fig.colorbar(mesh, ax=ax, shrink=0.85, label=unit)
        for name, (h, x, z) in arches.items():
            if name.startswith("free_fall_eps_"):  # the free-fall arch at each sampled ε: thin, unlabelled but for ε
                label, colour, style = (f"free-fall arch at ε = {name[len('free_fall_eps_'):]}", "silver", ":")
            else:
                label, colour, style = ARCH_STYLE.get(name, (name, "grey", "-"))
            if np.all(np.isnan(x)):
                label += " (none found)"
            else:
                label += f", h = {h * 1e3:.1f} mm = {h / d0:.2f} $D_0$"
            ax.plot(x * 1e3, z * 1e3, style, color=colour, lw=2, label=label)
        ax.axhline(0.0, color="grey", lw=0.8)
        ax.set_title(title)
        ax.set_xlabel("$x$ (mm)")
        if not full:
            ax.set_xlim(-view_x * 1e3, view_x * 1e3)
            ax.set_ylim(ze[0] * 1e3, min(ze[-1], view_z) * 1e3)
        ax.set_aspect("equal")
        ax.set_facecolor("0.85")  # masked (sparse) cells
    axes[0].set_ylabel("$z$ above the outlet (mm)")
    axes[0].legend(loc="upper left", fontsize=8, framealpha=0.8)
    fig.suptitle(f"{fields_title(run_dir)}: time-averaged fields near the outlet, $D_0$ = {d0 * 1e3:.1f} mm "
                 f"(grey: fewer than {min_samples:g} samples)")
    save_png(fig, os.path.join(run_dir, "fields.png"), FIELDS_SIZE_PX)
    plot_centerline(run_dir, arches, d0, full)


def plot_centerline(run_dir, arches, d0, full):
    path = os.path.join(run_dir, "centerline.csv")
    c = read_table(path, ["z_m", "samples", "mean_vz_m_s", "free_fall_fraction", "free_fall_prediction_vz_m_s"])
    if not full:  # the bed near the outlet, not the recycled grains' fall above it
        keep = c["z_m"] <= 4.0 * d0
        c = {name: values[keep] for name, values in c.items()}
    fig, (left, right) = plt.subplots(1, 2, sharey=True, constrained_layout=True)
    z = c["z_m"] * 1e3
    left.plot(c["mean_vz_m_s"], z, "o", ms=4, mfc="none", label="measured mean $v_z$")
    left.plot(c["free_fall_prediction_vz_m_s"], z, "-", lw=2,
              label=r"free fall $-\sqrt{v_{arch}^2 + 2g(h - z)}$")
    left.set_xlabel("$v_z$ (m/s)")
    left.set_ylabel("$z$ above the outlet (mm)")
    left.set_title(f"{fields_title(run_dir)}: centre line, free-fall test below the arch")
    right.plot(c["free_fall_fraction"], z, "o-", ms=3, label="free-fall fraction")
    if "mean_flow_acceleration_over_g" in c:
        right.plot(c["mean_flow_acceleration_over_g"], z, "s-", ms=3, label="mean-flow acceleration $/g$")
    right.set_xlabel("share, or acceleration in units of g")
    right.set_title("centre line: free fall and acceleration")
    right.set_xlim(-0.2, 1.3)
    for ax in (left, right):
        for name, (h, _, _) in arches.items():
            if math.isfinite(h) and name != "ideal_semicircle" and not name.startswith("free_fall_eps_"):
                label, colour, style = ARCH_STYLE.get(name, (name, "grey", "-"))
                ax.axhline(h * 1e3, color=on_white(colour), ls=style, lw=1, label=f"{label} h")
        ax.axhline(0.5 * d0 * 1e3, color="grey", ls=":", lw=1, label="$D_0/2$")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    save_png(fig, os.path.join(run_dir, "centerline.png"), CENTERLINE_SIZE_PX)


# [SECTION] A sweep


def plot_beverloo(sweep_dir):
    path = os.path.join(sweep_dir, "beverloo.json")
    j = read_json(path)
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, height_ratios=[3, 1], constrained_layout=True)
    try:
        draw_beverloo(top, bottom, [j], "measured (1 σ)")
        top.set_title(f"{scene_name(sweep_dir)}: flow rate against outlet width, {law_text(j)}")
        fit, free, n = j["fit"], j["free_exponent_fit"], j["law"]["exponent"]
        fixed_verdict = plot_fits.chi2_verdict(*plot_fits.beverloo_chi2(j))
        free_text = (f"b = {free['b']:.3f} ± {free['b_err']:.2g}, "
                     f"{plot_fits.chi2_verdict(*plot_fits.beverloo_chi2(j, free=True))}"
                     if free.get("b") is not None and free.get("b_err") is not None else "failed")
        summary = (f"Beverloo ({j['law']['equation']}): C = {fit['C']:.4g} ± {fit['C_err']:.2g}, "
                   f"k = {fit['k']:.4g} ± {fit['k_err']:.2g}, {fixed_verdict}; free exponent {free_text} "
                   f"(dimensional {n:g})")
    except (KeyError, TypeError) as e:
        plt.close(fig)
        raise InputError(f"{path}: missing or malformed key {e}")
    save_png(fig, os.path.join(sweep_dir, "beverloo.png"), BEVERLOO_SIZE_PX)
    print(summary)


def plot_arch_heights(sweep_dir):
    t = read_table(os.path.join(sweep_dir, "sweep.csv"), ["outlet_over_d", "outlet_width_m", "flow_rate_kg_s",
                                                          "uncertainty_kg_s", "free_fall_arch_h_m"])
    fig, ax = plt.subplots(constrained_layout=True)
    for column, name in [("free_fall_arch_h_m", "free_fall"), ("contact_arch_h_m", "contact_number"),
                         ("velocity_arch_h_m", "velocity")]:
        if column in t:
            label, colour, style = ARCH_STYLE[name]
            ax.plot(t["outlet_over_d"], t[column] / t["outlet_width_m"], "o" + style, ms=5, mfc="none",
                    color=on_white(colour), label=f"{label} (one run per outlet)")
    ax.axhline(0.5, color="grey", ls=":", label="ideal semicircle, $h = D_0/2$")
    label_axes(ax, "outlet width $D_0/d$", "arch height $h/D_0$", f"{scene_name(sweep_dir)}: arch heights")
    save_png(fig, os.path.join(sweep_dir, "arch_heights.png"), ARCH_HEIGHTS_SIZE_PX)
    print("D0/d  W (kg/s)            h/D0: free-fall  contact  velocity")
    for i in range(len(t["outlet_over_d"])):
        h = [t[c][i] / t["outlet_width_m"][i] if c in t else math.nan
             for c in ("free_fall_arch_h_m", "contact_arch_h_m", "velocity_arch_h_m")]
        print(f"{t['outlet_over_d'][i]:4g}  {t['flow_rate_kg_s'][i]:.4g} ± {t['uncertainty_kg_s'][i]:.2g}"
              f"      {h[0]:9.3f}  {h[1]:7.3f}  {h[2]:8.3f}")


def main(argv):
    p = argparse.ArgumentParser(description=__doc__ or "Plots of a Sandglass run or sweep folder.")
    p.add_argument("folder", help="a run folder (with timeseries.csv or fields.csv), a sweep folder (with "
                                  "sweep.csv) or a study folder (with study.json)")
    p.add_argument("--epsilon", type=float, default=0.1, help="ε of the free-fall fraction shown (default 0.1)")
    p.add_argument("--min-samples", type=float, default=20, help="mask cells with fewer samples (default 20)")
    p.add_argument("--full", action="store_true", help="show the whole grid, not just around the outlet")
    p.add_argument("--legends", action="store_true", help="print each plot's titles and legend entries after it "
                                                          "(the fitted numbers, as the plot shows them)")
    a = p.parse_args(argv)
    plot_common.print_text = a.legends
    try:
        if not os.path.isdir(a.folder):
            raise InputError(f"{a.folder}: not a folder")
        if os.path.isfile(os.path.join(a.folder, "study.json")):
            plot_study.plot_study(a.folder)
            for run in sorted(glob.glob(os.path.join(a.folder, "outlet_*"))):
                if os.path.isfile(os.path.join(run, "fields.csv")):  # no fields: no seed became steady
                    plot_run(run, a.epsilon, a.min_samples, a.full)
        elif os.path.isfile(os.path.join(a.folder, "sweep.csv")):
            plot_beverloo(a.folder)
            plot_arch_heights(a.folder)
            runs = sorted(glob.glob(os.path.join(a.folder, "outlet_*")))
            for run in runs:
                plot_run(run, a.epsilon, a.min_samples, a.full)
        elif any(os.path.isfile(os.path.join(a.folder, f)) for f in ("timeseries.csv", "fields.csv")):
            plot_run(a.folder, a.epsilon, a.min_samples, a.full)
        else:
            raise InputError(f"{a.folder}: neither study.json (a study), sweep.csv (a sweep) nor timeseries.csv or "
                             "fields.csv (a run) is there")
    except InputError as e:
        print(f"plot_statistics: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

# discharge.png of any run folder (tools/plot_statistics.py RUN_DIR): the discharged mass and the flow
# rate against time from timeseries.csv, with the flow rate that summary.json measured (its window and
# W ± σ), the detected steady state and the rates of its two halves.
#
# The rate against time is the discharged mass's difference over blocks of the steady-state detection's
# length (steady_state.block_s, 0.1 s by default; at least two rows of timeseries.csv), plotted at each
# block's middle: the curve the steady-state criterion looks at.
import math
import os

from plot_common import InputError, label_axes, read_json, read_table, save_png, scene_name, plt, np

DISCHARGE_PX = (1100, 800)
DEFAULT_BLOCK_S = 0.1


def number(x):
    """A JSON number, or NaN for null or a missing key."""
    return float(x) if isinstance(x, (int, float)) and not isinstance(x, bool) else math.nan


def block_rates(t, m, start, block):
    """(block middles s, rates kg/s) of the mass m(t) over blocks of `block` s from `start` on, one per row."""
    starts = t[(t >= start) & (t + block <= t[-1] + 1e-12)]
    return starts + 0.5 * block, (np.interp(starts + block, t, m) - np.interp(starts, t, m)) / block


def plot_discharge(run_dir):
    series_path = os.path.join(run_dir, "timeseries.csv")
    summary_path = os.path.join(run_dir, "summary.json")
    ts = read_table(series_path, ["time_s", "discharged_mass_kg"])
    summary = read_json(summary_path)
    flow, steady = summary.get("mean_flow_rate"), summary.get("steady_state") or {}
    if not isinstance(flow, dict):
        raise InputError(f"{summary_path}: no mean_flow_rate object (write it with `sandglass run`)")
    t, m = ts["time_s"], ts["discharged_mass_kg"]
    opened = number(summary.get("outlet_open_time_s"))
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, height_ratios=[1, 1], constrained_layout=True)
    top.plot(t, m, "-", color="k", lw=1.5, label="discharged mass (timeseries.csv)")

    # The rate over blocks, from the opening (or the start) on.
    rows = np.diff(t)
    block = number(steady.get("block_s"))
    block = max(block if math.isfinite(block) and block > 0 else DEFAULT_BLOCK_S, 2 * float(np.median(rows))
                if len(rows) else 0.0)
    if len(t) > 2:
        mid, rate = block_rates(t, m, opened if math.isfinite(opened) else t[0], block)
        bottom.plot(mid, rate, "-", color="k", lw=1.2, label=f"rate over {block:g} s blocks (timeseries.csv)")

    # The measured rate: its window, W ± σ, and the line of slope W through the mass in that window.
    W, sigma = number(flow.get("kg_per_s")), number(flow.get("uncertainty_kg_per_s"))
    w0, w1 = number(flow.get("window_start_s")), number(flow.get("window_end_s"))
    if flow.get("valid") and math.isfinite(W) and math.isfinite(w0) and math.isfinite(w1):
        text = f"measured $W$ = {W:.4g} ± {sigma:.2g} kg/s (1 σ) over {w0:.3g}–{w1:.3g} s"
        for ax in (top, bottom):
            ax.axvspan(w0, w1, color="C0", alpha=0.12, lw=0, label="flow-rate window (summary.json)")
        inside = (t >= w0) & (t <= w1)
        if inside.any():
            offset = float(np.mean(m[inside] - W * t[inside]))
            top.plot([w0, w1], [offset + W * w0, offset + W * w1], "--", color="C0", lw=2,
                     label=f"slope $W$ = {W:.4g} kg/s through the mass in the window")
        bottom.fill_between([w0, w1], [W - sigma] * 2, [W + sigma] * 2, color="C0", alpha=0.35, lw=0)
        bottom.plot([w0, w1], [W, W], "-", color="C0", lw=2, label=f"{text}, band ± σ")
    else:
        why = flow.get("note") or "no steady window"
        bottom.plot([], [], " ", label=f"no flow rate measured: {why}")

    # The steady state the summary detected, and the rates of its two halves.
    if steady.get("detected"):
        s0, s1 = number(steady.get("start_s")), number(steady.get("window_end_s"))
        for ax in (top, bottom):
            ax.axvline(s0, color="C2", ls=":", lw=1.5, label=f"steady from {s0:.3g} s" if ax is bottom else None)
        rates = [number(steady.get(f"{h}_half_kg_per_s")) for h in ("first", "second")]
        errors = [number(steady.get(f"{h}_half_uncertainty_kg_per_s")) for h in ("first", "second")]
        if all(math.isfinite(v) for v in rates + errors):
            # Each half's rate ± σ as a cross spanning its half of the steady window.
            quarter = 0.25 * (s1 - s0)
            drift = "drifting" if steady.get("drifting") else "not drifting"
            bottom.errorbar([s0 + quarter, s1 - quarter], rates, yerr=errors, xerr=quarter, fmt="s", ms=5, mfc="none",
                            color="C2", capsize=3, barsabove=True,
                            label=f"halves of the steady window ({drift}): {rates[0]:.4g} ± {errors[0]:.2g}, "
                                  f"{rates[1]:.4g} ± {errors[1]:.2g} kg/s")
    elif "detected" in steady:
        bottom.plot([], [], " ", label=f"no steady state detected: {steady.get('criterion', '')}")
    if math.isfinite(opened):
        for ax in (top, bottom):
            ax.axvline(opened, color="grey", ls="--", lw=1,
                       label=f"outlet opens at {opened:.3g} s" if ax is top else None)
    label_axes(top, "", "discharged mass (kg)",
               f"{scene_name(run_dir)}: discharged mass and flow rate against time")
    top.legend(fontsize=8, loc="upper left")
    label_axes(bottom, "time $t$ (s)", "mass flow rate $W$ (kg/s)", legend=False)
    bottom.legend(fontsize=8, loc="best")
    save_png(fig, os.path.join(run_dir, "discharge.png"), DISCHARGE_PX)
    if flow.get("valid") and math.isfinite(W):
        print(f"{run_dir}: W = {W:.4g} ± {sigma:.2g} kg/s over {w0:.3g}–{w1:.3g} s")

#!/usr/bin/env python3
"""Plot run time against error from the accuracy.csv that `sandglass accuracy` writes.

    python3 tools/plot_accuracy.py accuracy.csv accuracy.png

One panel per case, log-log: |relative error| against wall seconds, one marker per backend and
precision, the Pareto front (no configuration both faster and more accurate) joined by a line.
Hollow markers: the error is within its statistical uncertainty, so the point says nothing; the bar
above a point reaches |error| + uncertainty. Points with zero error (the reference run) are left out.
The PNG is written to a temporary file beside the target and renamed (atomic). Without matplotlib it
names the Debian package to install (python3-matplotlib) and exits 2.
"""
import csv
import math
import os
import sys

# Without matplotlib, name the Debian package and exit 2 (this file runs alone beside accuracy.csv, so it
# does not share tools/plot_statistics.py's check).
try:
    import matplotlib
except ImportError as e:
    sys.stderr.write(f"plot_accuracy: error: {sys.executable} cannot import matplotlib ({e}): it comes with "
                     "Debian's python3-matplotlib (sudo apt-get install python3-matplotlib)\n")
    sys.exit(2)

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import ticker  # noqa: E402


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def main(csv_path, png_path):
    with open(csv_path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["role"] == "sweep"]
    cases = sorted({r["case"] for r in rows}, key=lambda c: (not c.startswith("impact"), c))
    if not cases:
        sys.exit(f"{csv_path}: no sweep rows to plot")
    fig, axes = plt.subplots(1, len(cases), figsize=(5.2 * len(cases), 4.4), squeeze=False)
    markers = {"double": "o", "float": "s"}
    for ax, case in zip(axes[0], cases):
        points = []
        for r in rows:
            if r["case"] != case:
                continue
            wall, err, unc = number(r["wall_s"]), abs(number(r["error"])), number(r["uncertainty"])
            if not (math.isfinite(wall) and math.isfinite(err)) or err <= 0:
                continue
            points.append((wall, err, unc, r))
        series = sorted({(r["backend"], r["precision"]) for _, _, _, r in points})
        for backend, precision in series:
            sel = [p for p in points if (p[3]["backend"], p[3]["precision"]) == (backend, precision)]
            for wall, err, unc, r in sel:
                noisy = r["within_noise"] == "yes"
                face = "none" if noisy else None
                # Upper bar only: on a log axis |error| − uncertainty is often ≤ 0.
                ax.errorbar([wall], [err], yerr=[[0], [unc]] if math.isfinite(unc) else None,
                            fmt=markers.get(precision, "^"), mfc=face, color=f"C{series.index((backend, precision))}",
                            ms=6, capsize=2, lw=0.8)
                label = f"{float(r['dt_over_rayleigh']):g}"
                if case.startswith("hopper"):
                    label += f"/{float(r['skin_d']):g}" + ("" if r["rebuild"] == "half_skin" else "/r" + r["rebuild"].split("_")[0])
                ax.annotate(label,
                            (wall, err), textcoords="offset points", xytext=(4, 3), fontsize=7)
            ax.plot([], [], markers.get(precision, "^"), color=f"C{series.index((backend, precision))}",
                    label=f"{backend} ({precision})")
        front = sorted((p for p in points if p[3]["pareto_front"] == "yes"), key=lambda p: p[0])
        if front:
            ax.plot([p[0] for p in front], [p[1] for p in front], "k--", lw=1.2, label="Pareto front")
        ax.set_xscale("log")
        ax.set_yscale("log")
        # Plain numbers at 1, 2, 5 × 10^k, no labels on the other minor ticks (they overlap when the
        # points span less than a decade).
        for axis in (ax.xaxis, ax.yaxis):
            axis.set_major_locator(ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
            axis.set_major_formatter(ticker.FormatStrFormatter("%g"))
            axis.set_minor_formatter(ticker.NullFormatter())
        ax.set_xlabel("wall time, s")
        ax.set_ylabel("|relative error|" if case != "impact_restitution" else "|e' - e|")
        ax.set_title(case + ("  (labels: dt/T_R / skin d [/ rebuild trigger])" if case.startswith("hopper") else "  (labels: dt/T_R)"),
                     fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("sandglass accuracy: run time against error (hollow: within statistical noise)", fontsize=10)
    fig.tight_layout()
    tmp = f"{png_path}.tmp.{os.getpid()}.png"
    fig.savefig(tmp, dpi=130)
    os.replace(tmp, png_path)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_accuracy.py accuracy.csv accuracy.png")
    main(sys.argv[1], sys.argv[2])

# Shared by the plots of tools/plot_statistics.py: reading Sandglass's CSV and JSON outputs with errors
# that name the file, the arch and error-bar styles, the scene's name for titles, and writing a PNG
# atomically at an exact pixel size (optionally printing its titles and legend for a reader or a test).
import csv
import glob
import json
import os

import matplotlib

matplotlib.use("Agg")  # no display: files only
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 100
ARCH_STYLE = {  # definition in arch.csv -> (label, colour, line style)
    "free_fall": ("free-fall fraction arch", "white", "-"),
    "contact_number": ("contact-number arch", "magenta", "--"),
    "velocity": ("velocity (acceleration) arch", "cyan", "-."),
    "ideal_semicircle": ("ideal semicircle $D_0/2$", "black", ":"),
}
ON_WHITE = {"white": "black", "cyan": "darkcyan"}  # the arch colours of the heat maps, on a white plot


def on_white(colour):
    return ON_WHITE.get(colour, colour)


# Measured points with error bars: small hollow markers under the bars, with caps, so that a bar shorter
# than the marker still shows.
POINTS = dict(fmt="o", ms=5, mfc="none", mew=1.2, capsize=3, elinewidth=1.2, barsabove=True)
print_text = False  # set by plot_statistics.py --legends: print each PNG's titles and legend entries


class InputError(Exception):
    """A missing or malformed input file; the message says which and what is wrong."""


# [SECTION] Reading


def read_table(path, required):
    """The CSV at `path` as {column: float array}; every column in `required` must be there."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: missing (run `sandglass run`, `sandglass sweep` or `sandglass study` to write it)")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or not rows[0]:
        raise InputError(f"{path}: empty, expected a header with {', '.join(required)}")
    header, body = rows[0], rows[1:]
    missing = [c for c in required if c not in header]
    if missing:
        raise InputError(f"{path}: no column {', '.join(missing)} (header: {','.join(header)})")
    if not body:
        raise InputError(f"{path}: a header but no rows")
    table = {}
    for j, name in enumerate(header):
        values = []
        for line, row in enumerate(body, start=2):
            if len(row) != len(header):
                raise InputError(f"{path}:{line}: {len(row)} values for {len(header)} columns")
            try:
                values.append(float(row[j]))
            except ValueError:
                if name in required or name == "definition":
                    values.append(row[j])
                else:
                    raise InputError(f"{path}:{line}: column {name}: {row[j]!r} is not a number")
        table[name] = np.array(values, dtype=object if name == "definition" else float)
    return table


def read_json(path):
    if not os.path.isfile(path):
        raise InputError(f"{path}: missing")
    try:
        with open(path) as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not valid JSON ({e})")


def read_arches(path):
    """{definition: (height_m, x array, z array)} from arch.csv, and D0 (from the ideal semicircle)."""
    t = read_table(path, ["definition", "level", "height_m", "x_m", "z_m"])
    arches = {}
    for name in dict.fromkeys(t["definition"]):
        sel = t["definition"] == name
        arches[name] = (float(t["height_m"][sel][0]), t["x_m"][sel].astype(float), t["z_m"][sel].astype(float))
    if "ideal_semicircle" not in arches:
        raise InputError(f"{path}: no ideal_semicircle rows, so the outlet width is unknown")
    return arches, 2.0 * arches["ideal_semicircle"][0]


def scene_name(folder):
    """The scene's name for a title: from the folder's summary.json or study.json, else from the
    summary.json of its first outlet_*/ (a sweep), else the folder's own name."""
    candidates = [os.path.join(folder, f) for f in ("summary.json", "study.json")]
    candidates += sorted(glob.glob(os.path.join(folder, "outlet_*", "summary.json")))
    for path in candidates:
        try:
            with open(path) as f:
                name = json.load(f).get("scene")
            if isinstance(name, str) and name:
                return name
        except (OSError, ValueError, AttributeError):
            continue
    return os.path.basename(os.path.abspath(folder))


def figure_text(fig):
    """The titles and legend entries of `fig`, one string each, newlines as ' / '."""
    lines = [f"title: {fig._suptitle.get_text()}"] if fig._suptitle is not None else []
    for ax in fig.axes:
        lines += [f"title: {t}" for t in (ax.get_title(),) if t]
        legend = ax.get_legend()
        if legend is not None:
            lines += [f"legend: {t.get_text()}" for t in legend.get_texts()]
    return [line.replace("\n", " / ") for line in lines]


def save_png(fig, path, size_px):
    """Write `fig` at exactly size_px pixels to `path` atomically (temporary name, then rename)."""
    fig.set_size_inches(size_px[0] / DPI, size_px[1] / DPI)
    tmp = os.path.join(os.path.dirname(path) or ".", f".{os.path.basename(path)}.tmp-{os.getpid()}.png")
    text = figure_text(fig) if print_text else []
    try:
        fig.savefig(tmp, dpi=DPI, format="png")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
        plt.close(fig)
    print(f"wrote {path} ({size_px[0]}x{size_px[1]} px)")
    for line in text:
        print(f"  {line}")


def label_axes(ax, xlabel, ylabel, title=None, legend=True):
    """Axis labels, an optional title, the legend (small) and a light grid."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    if legend:
        ax.legend(fontsize=8)
    ax.grid(alpha=0.3)

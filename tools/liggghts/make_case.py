#!/usr/bin/env python3
"""The LIGGGHTS side of the CPU benchmark (docs/benchmarks.md, "CPU against LIGGGHTS").

Reads the settled fill that `sandglass run assets/scenes/bench/dense_bed_5000.toml --out FILL` wrote
(FILL/particles_final.csv: id, x, y, z, vx, vy, vz, wx, wy, wz, radius in SI units) and writes, into the
output folder, grains.data (LIGGGHTS read_data, atom_style granular: the same grains, velocities and
spins) and bottom.stl (the hopper's bottom plate with the open 6 d outlet, as two rectangles), beside
which dense_bed_5000.in runs the benchmark:  liggghts -in dense_bed_5000.in

Usage: make_case.py FILL/particles_final.csv OUTDIR
"""
import csv
import os
import sys

L, W = 0.16, 0.012      # hopper width and thickness, m (the scene's)
D0 = 0.024              # outlet width, m
DENSITY = 2500.0        # kg/m³
REMOVAL = 0.012         # grains 3 d below the bottom leave the box (Sandglass: removal_depth)
TOP = 0.40              # top of the box, m (above every grain)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    src, out = sys.argv[1], sys.argv[2]
    try:
        with open(src, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"{src}: cannot read: {e.strerror}")
    if not rows:
        sys.exit(f"{src}: no grains")
    missing = [k for k in ("x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "radius") if k not in rows[0]]
    if missing:
        sys.exit(f"{src}: no column {', '.join(missing)} (a Sandglass particles_final.csv has them)")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "grains.data"), "w") as f:
        f.write(f"LIGGGHTS data: {len(rows)} grains from {src}\n\n{len(rows)} atoms\n2 atom types\n\n")
        f.write(f"{-L / 2} {L / 2} xlo xhi\n0.0 {W} ylo yhi\n{-REMOVAL} {TOP} zlo zhi\n\nAtoms\n\n")
        for k, r in enumerate(rows, 1):
            f.write(f"{k} 1 {2 * float(r['radius'])!r} {DENSITY} {r['x']} {r['y']} {r['z']}\n")
        f.write("\nVelocities\n\n")
        for k, r in enumerate(rows, 1):
            f.write(f"{k} {r['vx']} {r['vy']} {r['vz']} {r['wx']} {r['wy']} {r['wz']}\n")
    # Two rectangles either side of the slot |x| < D0/2, each as two triangles, normals +z.
    with open(os.path.join(out, "bottom.stl"), "w") as f:
        f.write("solid bottom\n")
        for x0, x1 in ((-L / 2, -D0 / 2), (D0 / 2, L / 2)):
            for tri in (((x0, 0, 0), (x1, 0, 0), (x1, W, 0)), ((x0, 0, 0), (x1, W, 0), (x0, W, 0))):
                f.write("facet normal 0 0 1\nouter loop\n")
                for v in tri:
                    f.write("vertex {} {} {}\n".format(*v))
                f.write("endloop\nendfacet\n")
        f.write("endsolid bottom\n")
    print(f"wrote {out}/grains.data ({len(rows)} grains) and {out}/bottom.stl")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Writes the LAMMPS sample for bench/lammps/shear.in.

Two sources for the disks:

  --from-h5 SNAPSHOT.h5   a rollcd snapshot (rollcd shear ... writes
                          DIR/snapshots/snapshot_00000.h5): the same disks,
                          positions, box width and wall positions as rollcd,
                          so both programs shear the same settled packing.
  --n N --seed S          a fresh sample drawn like rollcd's (number density
                          of diameters ~ d^-2 on [d_min, d_max], box width
                          100 <d> sqrt(N / 7500)), placed loosely on a grid;
                          shear.in then has to compact it (a longer settle).

Walls: rollcd's walls are flat, with sliding and rolling inhibited for every
wall contact. LAMMPS cannot load a fix wall/gran plane with a constant force,
so each wall is a dense row of overlapping disks of radius WALL_RADIUS at a
spacing of about 0.3 d (the row's surface deviates from a plane by
spacing^2 / (8 a) ~ 0.011 d), which never rotate, with sliding and rolling
coefficients of 1e6 against the sample (set in the generated coefficients):
a disk touching the wall sticks to it tangentially and in rotation, like
rollcd's. The crests of the bottom row are at rollcd's y = 0, those of the top
row at rollcd's top wall height.

Outputs (in --out DIR):
  sample.data     LAMMPS data file (atom_style sphere, 2d)
  coeffs.in       pair_coeff lines (include'd by shear.in; they use the
                  variables ${kn} ${en} ${kt} ${xgt} ${kr} ${gr} ${mus} ${muw})
  sample.json     what shear.in and analyze.py need: N, <d>, L, wall rows,
                  types, and the rolling-coefficient mapping with its error

Rolling: rollcd's threshold is M_c = mu_r (R_i + R_j) f_n. LAMMPS's
`rolling sds` limits the rolling "force" |F_r| <= mu_roll |F_n| and applies the
torque R_eff n x F_r (equal and opposite on both disks) with
R_eff = R_i R_j / (R_i + R_j), so M_c = mu_roll R_eff |F_n|. Equal thresholds
need mu_roll = mu_r (R_i + R_j) / R_eff = mu_r (R_i + R_j)^2 / (R_i R_j), which
depends on the pair. LAMMPS's coefficients are per pair of atom types, so the
disks are sorted into NTYPES size classes (equal steps in log R) and each
pair of classes gets mu_roll from the mean radii of its classes.
"""
import argparse
import json
import math
import sys

import numpy as np


def draw_diameters(rng, n, d_min, d_max):
    """Number density ~ d^-2 on [d_min, d_max] by inverse CDF (rollcd's law,
    though not rollcd's random numbers)."""
    u = rng.random(n)
    return 1.0 / (1.0 / d_min - u * (1.0 / d_min - 1.0 / d_max))


def from_h5(path):
    import h5py

    with h5py.File(path, "r") as f:
        if f.attrs.get("format", b"") not in (b"rollcd-snapshot", "rollcd-snapshot"):
            sys.exit(f"{path}: not a rollcd snapshot")
        x = np.array(f["disks/x"], dtype=float)
        y = np.array(f["disks/y"], dtype=float)
        r = np.array(f["disks/radius"], dtype=float)
        L = float(f.attrs["box_width"])
        y_bottom = float(f.attrs["bottom_wall_y"])
        y_top = float(f.attrs["top_wall_y"])
        info = {
            "source": path,
            "rollcd_step": int(f.attrs["step"]),
            "rollcd_strain": float(f.attrs["strain"]),
            "rollcd_mu_s": float(f.attrs["mu_s"]),
            "rollcd_mu_r": float(f.attrs["mu_r"]),
        }
    return x % L, y - y_bottom, r, L, y_top - y_bottom, info


def loose_grid(n, seed, d_min, d_max):
    rng = np.random.default_rng(seed)
    d = draw_diameters(rng, n, d_min, d_max)
    r = 0.5 * d
    L = 100.0 * d.mean() * math.sqrt(n / 7500.0)
    L = max(L, 2.0 * (d.max() + 0.1))
    cell = d.max() * 1.02
    per_row = max(1, int(L // cell))
    dx = L / per_row
    order = rng.permutation(n)
    x = np.empty(n)
    y = np.empty(n)
    for k, i in enumerate(order):
        x[i] = (k % per_row + 0.5) * dx
        y[i] = (k // per_row + 0.5) * cell
    y_top = (n // per_row + 1) * cell
    info = {"source": f"loose grid, seed {seed}", "rollcd_step": None}
    return x, y, r, L, y_top, info


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--from-h5", help="rollcd snapshot to start from")
    p.add_argument("--n", type=int, default=1000)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--d-min", type=float, default=0.6)
    p.add_argument("--d-max", type=float, default=2.4)
    p.add_argument("--mu-r", type=float, default=0.3, help="rollcd's mu_r")
    p.add_argument("--ntypes", type=int, default=40, help="size classes for the rolling coefficient")
    p.add_argument("--wall-radius", type=float, default=1.0)
    p.add_argument("--wall-spacing", type=float, default=0.3, help="target spacing of wall disks")
    p.add_argument("--wall-mass-per-width", type=float, default=1.0, help="rollcd's sample.top_wall_mass_per_width")
    p.add_argument("--headroom", type=float, default=8.0, help="box room above the top wall")
    p.add_argument("--out", required=True)
    a = p.parse_args()

    if a.from_h5:
        x, y, r, L, h, info = from_h5(a.from_h5)
    else:
        x, y, r, L, h, info = loose_grid(a.n, a.seed, a.d_min, a.d_max)
    n = len(r)
    mean_d = 2.0 * r.mean()

    # Size classes: equal steps in log R between the smallest and largest disk.
    K = a.ntypes
    lo, hi = math.log(r.min()), math.log(r.max())
    edges = np.linspace(lo, hi, K + 1)
    cls = np.clip(np.searchsorted(edges, np.log(r), side="right") - 1, 0, K - 1)
    used = sorted(set(cls.tolist()))
    remap = {c: t + 1 for t, c in enumerate(used)}  # only classes that hold disks
    types = np.array([remap[c] for c in cls])
    nt = len(used)
    rmean = np.array([r[types == t].mean() for t in range(1, nt + 1)])
    t_bottom, t_top = nt + 1, nt + 2

    def mu_roll(ri, rj):
        return a.mu_r * (ri + rj) ** 2 / (ri * rj)

    # Error of the class mapping over every pair of disk sizes in the sample
    # (the threshold LAMMPS applies relative to rollcd's, for each possible pair).
    rs = r[:, None]
    exact = mu_roll(rs, r[None, :])
    mapped = mu_roll(rmean[types - 1][:, None], rmean[types - 1][None, :])
    rel = mapped / exact - 1.0

    # Wall rows.
    nw = max(1, int(round(L / a.wall_spacing)))
    sw = L / nw
    aw = a.wall_radius
    wall_mass = a.wall_mass_per_width * L / nw
    wall_density = wall_mass / (math.pi * aw * aw)  # areal (set density/disc)
    xw = (np.arange(nw) + 0.5) * sw
    y_bot_c = -aw
    y_top_c = h + aw

    ylo = y_bot_c - aw - 1.0
    yhi = y_top_c + aw + a.headroom

    import os

    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "sample.data"), "w") as f:
        f.write(f"rollcd sample for LAMMPS ({info['source']})\n\n")
        f.write(f"{n + 2 * nw} atoms\n{nt + 2} atom types\n\n")
        f.write(f"0.0 {L!r} xlo xhi\n{ylo!r} {yhi!r} ylo yhi\n-0.5 0.5 zlo zhi\n\n")
        f.write("Atoms # sphere\n\n")
        # id type diameter density x y z  (density is reset by shear.in with set density/disc)
        k = 0
        for i in range(n):
            k += 1
            f.write(f"{k} {types[i]} {2 * r[i]!r} 1.0 {x[i]!r} {y[i]!r} 0.0\n")
        for i in range(nw):
            k += 1
            f.write(f"{k} {t_bottom} {2 * aw!r} 1.0 {xw[i]!r} {y_bot_c!r} 0.0\n")
        for i in range(nw):
            k += 1
            f.write(f"{k} {t_top} {2 * aw!r} 1.0 {xw[i]!r} {y_top_c!r} 0.0\n")

    base = "hooke ${kn} ${en} tangential linear_history ${kt} ${xgt} %s rolling sds ${kr} ${gr} %s damping tsuji limit_damping"
    with open(os.path.join(a.out, "coeffs.in"), "w") as f:
        f.write("# generated by make_data.py: mu_roll(I,J) = mu_r (R_I + R_J)^2 / (R_I R_J), R_I the mean radius of class I\n")
        f.write(f"# mu_r = {a.mu_r}; walls: sliding and rolling coefficients ${{muw}} (inhibited)\n")
        for i in range(1, nt + 1):
            for j in range(i, nt + 1):
                m = mu_roll(rmean[i - 1], rmean[j - 1])
                f.write(f"pair_coeff {i} {j} " + base % ("${mus}", f"{m:.10g}") + "\n")
        for w in (t_bottom, t_top):
            f.write(f"pair_coeff 1*{nt} {w} " + base % ("${muw}", "${muw}") + "\n")
        f.write(f"pair_coeff {t_bottom} {t_bottom} " + base % ("${muw}", "${muw}") + "\n")
        f.write(f"pair_coeff {t_bottom} {t_top} " + base % ("${muw}", "${muw}") + "\n")
        f.write(f"pair_coeff {t_top} {t_top} " + base % ("${muw}", "${muw}") + "\n")

    meta = {
        "n_disks": n,
        "mean_diameter": mean_d,
        "box_width": L,
        "height": h,
        "box_width_over_mean_d": L / mean_d,
        "solid_area": float(np.sum(np.pi * r * r)),
        "n_types_disks": nt,
        "type_bottom_wall": t_bottom,
        "type_top_wall": t_top,
        "class_mean_radii": rmean.tolist(),
        "wall_disks_per_row": nw,
        "wall_radius": aw,
        "wall_spacing": sw,
        "wall_bump_depth": aw - math.sqrt(aw * aw - 0.25 * sw * sw),
        "wall_disk_mass": wall_mass,
        "wall_disk_density_disc": wall_density,
        "top_wall_mass": wall_mass * nw,
        "y_bottom_wall_surface": 0.0,
        "y_bottom_row_centres": y_bot_c,
        "y_top_row_centres": y_top_c,
        "mu_r": a.mu_r,
        "mu_roll_equal_disks": 4.0 * a.mu_r,
        "mu_roll_range_in_coeffs": [float(mapped.min()), float(mapped.max())],
        "mu_roll_class_error_max": float(np.abs(rel).max()),
        "mu_roll_class_error_rms": float(np.sqrt(np.mean(rel * rel))),
        **info,
    }
    with open(os.path.join(a.out, "sample.json"), "w") as f:
        json.dump(meta, f, indent=2)
        f.write("\n")
    print(json.dumps({k: meta[k] for k in ("n_disks", "mean_diameter", "box_width", "height", "n_types_disks",
                                           "wall_disks_per_row", "mu_roll_class_error_max",
                                           "mu_roll_class_error_rms")}))


if __name__ == "__main__":
    main()

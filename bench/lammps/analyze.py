#!/usr/bin/python3
"""Extracts the results of a shear.in run: bench/lammps/analyze.py DIR

Reads DIR/sample.json, DIR/log.lammps, DIR/timeseries.dat, DIR/fmax.dat,
DIR/atoms.dump and DIR/contacts.dump; writes DIR/results.json,
DIR/results.csv (one row) and DIR/frames.csv (one row per stress frame).

Measured as rollcd does (src/lab/shear.c, src/analysis/stress.c):
  strain        sum over steps of v_wall / h(t) dt (per-interval averages)
  wall ratio    -F_x / F_y of the disks on the top wall, averaged over every
                step with strain > (1 - steady) gmax
  mu*           -sigma_xy / sigma_yy, sigma_ab = (1/V) sum_c l_c F_a n_b
                (F the force on a disk, n the unit vector towards it, l the
                centre distance for two disks and R - overlap/2 (centre to
                contact point) for a disk on a wall disk; V = L h), averaged
                over the frames (every gsample of strain) with strain >=
                (1 - steady) gmax
  overlap       R_i + R_j - |x_i - x_j| over all contacts of every frame, and
                max F_n / kn sampled every ovl_every steps (all steps)
"""
import csv
import json
import math
import os
import re
import sys

import numpy as np


def frames(path):
    """Yields (step, header columns, rows as a float array) of a LAMMPS dump."""
    with open(path) as f:
        while True:
            line = f.readline()
            if not line:
                return
            if not line.startswith("ITEM: TIMESTEP"):
                continue
            step = int(f.readline())
            f.readline()
            count = int(f.readline())
            for _ in range(5):  # BOX BOUNDS, its 3 lines, then the column header
                head = f.readline()
            cols = head.split()[2:]
            rows = [f.readline() for _ in range(count)]
            data = np.loadtxt(rows, ndmin=2) if count else np.zeros((0, len(cols)))
            yield step, cols, data


def parse_log(path):
    text = open(path).read()
    out = {}
    m = re.search(r"^SHEAR_START h0 (\S+) vw (\S+) dt (\S+) tc (\S+) nchunk (\d+) settle_steps (\d+)", text, re.M)
    if not m:
        sys.exit(f"{path}: no SHEAR_START line")
    out.update(h0=float(m[1]), vw=float(m[2]), dt=float(m[3]), tc=float(m[4]), nchunk=int(m[5]),
               settle_steps=int(m[6]))
    m = re.search(r"^SHEAR_END strain (\S+) steps (\d+)", text, re.M)
    out["finished"] = bool(m)
    if m:
        out["strain_end"] = float(m[1])
        out["shear_steps"] = int(m[2])
    loops = []
    lines = text.splitlines()
    for k, line in enumerate(lines):
        m = re.match(r"Loop time of (\S+) on \d+ procs for (\d+) steps", line)
        if m:
            cpu = next((float(c[: c.index("%")]) for c in lines[k + 1:k + 5] if "% CPU use" in c), 100.0)
            loops.append((float(m[1]), int(m[2]), cpu))
    # first loop: settling; then a 0-step run; then one loop per interval
    out["settle_loop_s"] = loops[0][0]
    out["shear_loop_s"] = sum(t for t, n, c in loops[2:])
    out["shear_loop_cpu_s"] = sum(t * c / 100.0 for t, n, c in loops[2:])
    out["shear_loop_steps"] = sum(n for t, n, c in loops[2:])
    strains = [(float(a), int(b), float(c), float(d)) for a, b, c, d in
               re.findall(r"^STRAIN (\S+) step (\d+) h \S+ ratio_chunk \S+ Fx (\S+) Fy (\S+)$", text, re.M)]
    out["strain_lines"] = strains
    m = re.search(r"Total wall time: (\d+):(\d+):(\d+)", text)
    if m:
        out["lammps_total_wall_s"] = int(m[1]) * 3600 + int(m[2]) * 60 + int(m[3])
    m = re.search(r"^LAMMPS \((.*)\)", text, re.M)
    out["lammps_version"] = m[1] if m else None
    m = re.search(r"^PARAMS (.*)$", text, re.M)
    if not m:
        sys.exit(f"{path}: no PARAMS line")
    words = m[1].split()
    out["params"] = {words[k]: float(words[k + 1]) for k in range(0, len(words), 2)}
    return out


def main():
    d = sys.argv[1]
    s = json.load(open(os.path.join(d, "sample.json")))
    run = json.load(open(os.path.join(d, "run.json"))) if os.path.exists(os.path.join(d, "run.json")) else {}
    log = parse_log(os.path.join(d, "log.lammps"))
    L, mean_d, aw = s["box_width"], s["mean_diameter"], s["wall_radius"]
    nt, tb, tt = s["n_types_disks"], s["type_bottom_wall"], s["type_top_wall"]
    prm = log["params"]
    gmax, steady, kn, mus = prm["gmax"], prm["steady"], prm["kn"], prm["mus"]
    mu_r = s["mu_r"]
    steady_start = (1.0 - steady) * gmax

    # Time series: per-interval averages.
    ts = np.loadtxt(os.path.join(d, "timeseries.dat"), ndmin=2)
    dt, nchunk = log["dt"], log["nchunk"]
    rate, ratio = ts[:, 1], ts[:, 2]
    strain_end = np.cumsum(rate * nchunk * dt)
    strain_start = strain_end - rate * nchunk * dt
    sel = strain_start >= steady_start - 1e-9
    wall_ratio = float(ratio[sel].mean()) if sel.any() else None
    wall_ratio_err = float(ratio[sel].std(ddof=1) / math.sqrt(sel.sum())) if sel.sum() > 1 else None
    inertial = float(rate[sel].mean() * mean_d) if sel.any() else None

    fm = np.loadtxt(os.path.join(d, "fmax.dat"), ndmin=2)
    fmax_overlap = float(fm[:, 1].max() / kn) if len(fm) else None

    # Stress frames.
    strain_at_step = {0: 0.0}
    for k in range(len(ts)):
        strain_at_step[int(ts[k, 0])] = float(strain_end[k])
    rows = []
    check = []
    thr_ratio_all = []
    for (sa, ca, A), (sc, cc, C) in zip(frames(os.path.join(d, "atoms.dump")),
                                          frames(os.path.join(d, "contacts.dump"))):
        if sa != sc:
            sys.exit(f"dumps out of step: {sa} {sc}")
        col = {n: k for k, n in enumerate(ca)}
        ids = A[:, col["id"]].astype(int)
        order = np.argsort(ids)
        ids = ids[order]
        typ = A[order, col["type"]].astype(int)
        x, y, r = A[order, col["x"]], A[order, col["y"]], A[order, col["radius"]]
        ytop = y[typ == tt].mean() - aw
        ybot = y[typ == tb].mean() + aw
        hh = ytop - ybot
        V = L * hh
        if len(C) == 0:
            continue
        i = np.searchsorted(ids, C[:, 0].astype(int))
        j = np.searchsorted(ids, C[:, 1].astype(int))
        dx = x[i] - x[j]
        dx -= L * np.round(dx / L)
        dy = y[i] - y[j]
        dist = np.hypot(dx, dy)
        nx, ny = dx / dist, dy / dist
        Fx = C[:, 2] + C[:, 4]
        Fy = C[:, 3] + C[:, 5]
        Fn = C[:, 2] * nx + C[:, 3] * ny
        Ft = np.hypot(C[:, 4], C[:, 5])
        ov = r[i] + r[j] - dist
        wi = typ[i] > nt
        wj = typ[j] > nt
        both = ~wi & ~wj
        lev = np.where(both, dist, np.where(wi, r[j] - 0.5 * ov, r[i] - 0.5 * ov))
        sxx = np.sum(lev * Fx * nx) / V
        sxy = np.sum(lev * Fx * ny) / V
        syx = np.sum(lev * Fy * nx) / V
        syy = np.sum(lev * Fy * ny) / V
        mu_star = -sxy / syy if syy > 0 else float("nan")
        # Disk-disk contacts: rolling torque against rollcd's threshold.
        Reff = r[i] * r[j] / (r[i] + r[j])
        M = Reff * np.hypot(C[:, 6], C[:, 7])
        thr = mu_r * (r[i] + r[j]) * np.abs(Fn)
        live = both & (Fn > 0)
        rolling = live & (M >= 0.99 * thr)
        sliding = live & (Ft >= 0.99 * mus * np.abs(Fn))
        if live.any():
            thr_ratio_all.append(np.max(M[live] / thr[live]))
        # Top wall: force of the disks on it (check against the fix's sum).
        on_top_i = typ[i] == tt
        on_top_j = typ[j] == tt
        Ftop_x = np.sum(Fx[on_top_i]) - np.sum(Fx[on_top_j])
        Ftop_y = np.sum(Fy[on_top_i]) - np.sum(Fy[on_top_j])
        check.append((sa, Ftop_x, Ftop_y))
        rows.append({
            "step": sa,
            "strain": strain_at_step.get(sa, float("nan")),
            "h": hh,
            "solid_fraction": s["solid_area"] / V,
            "sigma_xx": sxx, "sigma_xy": sxy, "sigma_yx": syx, "sigma_yy": syy,
            "mu_star": mu_star,
            "wall_ratio_frame": -Ftop_x / Ftop_y if Ftop_y != 0 else float("nan"),
            "contacts": int(np.sum(Fn > 0)),
            "z": 2.0 * np.sum(live) / s["n_disks"],
            "sliding_fraction": float(np.sum(sliding) / max(1, np.sum(live))),
            "rolling_fraction": float(np.sum(rolling) / max(1, np.sum(live))),
            "max_overlap": float(ov.max()),
            "max_overlap_over_d": float(ov.max() / mean_d),
            "mean_overlap_over_d": float(ov[Fn > 0].mean() / mean_d),
        })

    with open(os.path.join(d, "frames.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)

    st = np.array([r_["strain"] for r_ in rows])
    mus_ = np.array([r_["mu_star"] for r_ in rows])
    fsel = st >= steady_start - 1e-9
    mu_star = float(mus_[fsel].mean()) if fsel.any() else None
    mu_star_err = float(mus_[fsel].std(ddof=1) / math.sqrt(fsel.sum())) if fsel.sum() > 1 else None
    frame_overlap = max(r_["max_overlap"] for r_ in rows)

    # Fix sums against the contact sums at the frames (sign convention check).
    fix_by_step = {b: (fx, fy) for a, b, fx, fy in log["strain_lines"]}
    diffs = [max(abs(cx - fix_by_step[sstep][0]), abs(cy - fix_by_step[sstep][1]))
             for sstep, cx, cy in check if sstep in fix_by_step]

    res = {
        "program": "LAMMPS " + (log["lammps_version"] or "?"),
        "finished": log["finished"],
        "strain": float(strain_end[-1]) if len(strain_end) else 0.0,
        "gmax": gmax,
        "steady_start": steady_start,
        "shear_steps": int(ts[-1, 0]) if len(ts) else 0,
        "settle_steps": log["settle_steps"],
        "dt": dt,
        "contact_time": log["tc"],
        "h0": log["h0"],
        "wall_velocity": log["vw"],
        "shear_loop_wall_s": log["shear_loop_s"],
        "shear_loop_cpu_s": log["shear_loop_cpu_s"],
        "settle_loop_wall_s": log["settle_loop_s"],
        "lammps_total_wall_s": log.get("lammps_total_wall_s"),
        "process_wall_s": run.get("lmp_wall_s"),
        "wall_s_per_step": log["shear_loop_s"] / max(1, log["shear_loop_steps"]),
        "wall_ratio": wall_ratio,
        "wall_ratio_error": wall_ratio_err,
        "mu_star": mu_star,
        "mu_star_error": mu_star_err,
        "steady_frames": int(fsel.sum()),
        "steady_intervals": int(sel.sum()),
        "inertial_number_mean": inertial,
        "max_overlap_frames_over_d": frame_overlap / mean_d,
        "max_fn_over_kn_over_d": fmax_overlap / mean_d if fmax_overlap is not None else None,
        "max_rolling_torque_over_rollcd_threshold": float(max(thr_ratio_all)) if thr_ratio_all else None,
        "top_wall_force_check_max_abs_diff": float(max(diffs)) if diffs else None,
        "kn": kn,
        "params": prm,
        "mean_diameter": mean_d,
        "n_disks": s["n_disks"],
        "box_width": L,
    }
    if sel.any():
        res["steady_mean_solid_fraction"] = float(np.mean([r_["solid_fraction"] for r_, k in zip(rows, fsel) if k]))
        res["steady_mean_sliding_fraction"] = float(np.mean([r_["sliding_fraction"] for r_, k in zip(rows, fsel) if k]))
        res["steady_mean_rolling_fraction"] = float(np.mean([r_["rolling_fraction"] for r_, k in zip(rows, fsel) if k]))
    if res["strain"] > 0:
        res["extrapolated_strain1_shear_wall_s"] = res["shear_loop_wall_s"] / res["strain"]
        res["extrapolated_strain1_steps"] = res["shear_steps"] / res["strain"]
    with open(os.path.join(d, "results.json"), "w") as f:
        json.dump(res, f, indent=2)
        f.write("\n")
    keys = ["program", "strain", "shear_steps", "shear_loop_wall_s", "shear_loop_cpu_s", "wall_s_per_step", "mu_star", "mu_star_error",
            "wall_ratio", "wall_ratio_error", "max_overlap_frames_over_d", "max_fn_over_kn_over_d", "dt", "kn"]
    with open(os.path.join(d, "results.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        w.writerow([res[k] for k in keys])
    print(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""The quasi-static benchmark's table (docs/PERFORMANCE.md): for each run
of bench/quasistatic/run.sh's CSV, the mean over its windows of the time a
step takes by stage, the sweeps, the memory, and one article case projected
from them (settling plus 5e6 steps), against issue 36's targets. With
--paired, paired.sh's CSV instead: per run, each window's fastest round of
either build, whether their sweeps agree, and the ratio of the means.

    /usr/bin/python3 bench/quasistatic/summarize.py [--paired] RESULT.csv
"""
import csv
import math
import sys

ARTICLE_STEPS = 5_000_000
# Issue 36's targets: a 7,500-disk article case within 3 h on one core and
# 2 h on two threads; a 1,000-disk step within 0.25 ms on one core.
TARGETS = {("7500", "1"): ("article case", 3.0), ("7500", "2"): ("article case", 2.0),
           ("1000", "1"): ("step", 0.25)}
STAGES = ["detect_ms", "build_ms", "solve_ms", "closing_ms", "residual_ms", "integrate_ms", "other_ms", "measure_ms"]


def mean_and_error(values):
    m = sum(values) / len(values)
    if len(values) < 2:
        return m, float("nan")
    var = sum((v - m) ** 2 for v in values) / (len(values) - 1)
    return m, math.sqrt(var / len(values))


def main(path):
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    runs = {}
    for row in csv.DictReader(lines):
        runs.setdefault(row["label"], []).append(row)
    print("| run | disks | threads | windows × steps | sweeps a step | ms a step | "
          "solve share | stages outside the solve (ms) | memory (B a disk) | largest overlap / ⟨d⟩ | "
          "settling (s) | article case (h) | target |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for label, rows in runs.items():
        n, threads = rows[0]["disks"], rows[0]["threads"]
        step, step_err = mean_and_error([float(r["step_ms"]) for r in rows])
        sweeps, sweeps_err = mean_and_error([float(r["sweeps_per_step"]) for r in rows])
        stage = {s: sum(float(r[s]) for r in rows) / len(rows) for s in STAGES}
        solve = stage["solve_ms"]
        outside = ", ".join(f"{s[:-3]} {stage[s]:.3f}" for s in STAGES if s != "solve_ms")
        settle = float(rows[0]["settle_s"])
        hours = (settle + ARTICLE_STEPS * step / 1e3) / 3600
        hours_err = ARTICLE_STEPS * step_err / 1e3 / 3600
        memory = max(int(r["memory_bytes"]) for r in rows) / int(n)
        overlap = max(float(r["max_overlap_d"]) for r in rows)
        what, target = TARGETS.get((n, threads), ("", None))
        if what == "step":
            verdict = f"≤ {target} ms: {'met' if step <= target else 'not met'}"
        elif what:
            verdict = f"≤ {target} h: {'met' if hours <= target else 'not met'}"
        else:
            verdict = "-"
        print(f"| {label} | {n} | {threads} | {len(rows)} × {rows[0]['steps']} | {sweeps:.1f} ± {sweeps_err:.1f} | "
              f"{step:.3f} ± {step_err:.3f} | {solve / step:.0%} | {outside} | {memory:.0f} | {overlap:.2e} | "
              f"{settle:.0f} | {hours:.1f} ± {hours_err:.1f} | {verdict} |")


def paired(path):
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    best = {}  # (side, run) -> window -> fastest row
    for row in csv.DictReader(lines):
        side, _, rest = row["label"].partition("-")
        run = rest.rsplit("-r", 1)[0]
        windows = best.setdefault((side, run), {})
        w = int(row["window"])
        if w not in windows or float(row["step_ms"]) < float(windows[w]["step_ms"]):
            windows[w] = row
    print("| run | windows | sweeps a step | base ms a step | new ms a step | new / base | the same sweeps |")
    print("|---|---|---|---|---|---|---|")
    for (side, run), base in best.items():
        if side != "base" or ("new", run) not in best:
            continue
        new = best[("new", run)]
        ws = sorted(set(base) & set(new))
        b = sum(float(base[w]["step_ms"]) for w in ws) / len(ws)
        n = sum(float(new[w]["step_ms"]) for w in ws) / len(ws)
        sweeps = sum(float(base[w]["sweeps_per_step"]) for w in ws) / len(ws)
        same = all(base[w]["sweeps_per_step"] == new[w]["sweeps_per_step"] for w in ws)
        print(f"| {run} | {len(ws)} | {sweeps:.1f} | {b:.3f} | {n:.3f} | {n / b:.3f} | {'yes' if same else 'no'} |")


if __name__ == "__main__":
    if sys.argv[1] == "--paired":
        paired(sys.argv[2])
    else:
        main(sys.argv[1])

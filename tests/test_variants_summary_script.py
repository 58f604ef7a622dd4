#!/usr/bin/python3
"""bench/variants/summarise.py on synthetic runs whose statistics are known.

Two variants at seeds 1-4. mu* is 0.40, 0.42, 0.44, 0.46 with the first and
0.01 more with the second: mean difference +0.0100 +- 0.0000, the same
spread (ratio 1.00, Levene's W 0, so every permutation is as extreme: p =
1). nu has the second variant's spread 3 times the first's. Each run's time
series alternates mu* 0.3 / 0.5 in its steady state (strain >= 0.5 of the
final 1.0: shear.steady_fraction = 0.5 in its config.ini, not the default
0.6) and holds 9.0 before it, which must not count. With labelled folders
(LABEL=OUT) the change of the paired difference between two labels is
checked on runs whose change is known. A folder without runs, a missing
folder, a run without its config.ini and a run found twice under one label
are refused with status 2. Run by ctest;
standard library only.
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile

from checks import check, failures

SOURCE = os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
SCRIPT = os.path.join(SOURCE, "bench", "variants", "summarise.py")
QUANTITIES = ["mu_star", "nu", "z", "sliding_fraction", "rolling_fraction", "anisotropy"]


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def write_run(folder, values):
    os.makedirs(folder)
    summary = {}
    for q in QUANTITIES:
        summary[q] = values[q]
        summary[q + "_error"] = 0.01
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(summary, f)
    with open(os.path.join(folder, "config.ini"), "w") as f:
        f.write("# rollcd resolved configuration\n[shear]\nsteady_fraction = 0.5\nstrain = 1\n")
    with open(os.path.join(folder, "timeseries.csv"), "w") as f:
        f.write("strain,mu_star\n")
        for k in range(1, 11):
            strain = k / 10
            mu = 9.0 if strain < 0.5 else (0.3 if k % 2 else 0.5)
            f.write(f"{strain:.6f},{mu}\n")


def write_pairs(folder, mu_shift):
    """Both variants at seeds 1-4; the coloured one's mu* mu_shift above the
    accelerated one's, its nu spread three times as wide."""
    for seed in range(1, 5):
        base = {"mu_star": 0.38 + 0.02 * seed, "nu": 0.78 + 0.001 * seed, "z": 1.5 + 0.01 * seed,
                "sliding_fraction": 0.3 + 0.001 * seed, "rolling_fraction": 0.5 + 0.002 * seed,
                "anisotropy": 0.4 + 0.003 * seed}
        other = dict(base, mu_star=base["mu_star"] + mu_shift, nu=0.78 + 0.003 * seed)
        write_run(os.path.join(folder, f"accelerated-seed{seed}"), base)
        write_run(os.path.join(folder, f"coloured-accelerated-seed{seed}"), other)
    return base


with tempfile.TemporaryDirectory() as tmp:
    base = write_pairs(tmp, 0.01)
    os.makedirs(os.path.join(tmp, "unfinished-seed5"))  # no summary.json: not a run
    run = run_script(tmp)
    out = run.stdout
    print(out)
    check(run.returncode == 0, f"status {run.returncode}: {run.stderr}")
    check("# accelerated: 4 seeds" in out and "# coloured-accelerated: 4 seeds" in out, "four seeds each")
    check("unfinished" not in out, "a folder without summary.json is skipped")
    sd = statistics.stdev([0.40, 0.42, 0.44, 0.46])
    check(f"mu_star: mean 0.4300 +- {sd / 2:.4f}, sd over seeds {sd:.4f}, rms batch-means error 0.0100" in out,
          "mean, its error, sd and rms error of mu*")
    within = statistics.stdev([0.3, 0.5, 0.3, 0.5, 0.3, 0.5])
    check(f"mean sd {within:.4f}" in out, "within-run sd over the steady state only")
    check("mu_star: difference +0.0100 +- 0.0000; sd ratio 1.00, Levene W 0.00, permutation p 1.0000" in out,
          "paired difference and equal spreads of mu*")
    # nu: absolute deviations from the medians 1.5, 0.5, 0.5, 1.5 and 4.5, 1.5, 1.5, 4.5 (1e-3), so
    # Levene's W = (8 - 2) / (2 - 1) * 8e-6 / 1e-5 = 4.8.
    check("nu: difference +0.0050 +- 0.0013; sd ratio 3.00, Levene W 4.80" in out,
          "nu's difference, spread ratio and Levene statistic")
    # Labelled folders: the same runs as "loose", and as "tight" with the
    # coloured variant's mu* 0.03 higher still and its nu unchanged, so that
    # its difference grows by 0.03 from loose to tight on every seed.
    tight = os.path.join(tmp, "tight")
    write_pairs(tight, 0.04)
    run = run_script(f"loose={tmp}", f"tight={tight}")
    print(run.stdout)
    check(run.returncode == 0, f"labelled: status {run.returncode}: {run.stderr}")
    check("# loose/accelerated: 4 seeds" in run.stdout and "# tight/coloured-accelerated: 4 seeds" in run.stdout,
          "labelled groups")
    check("# (tight/coloured-accelerated - tight/accelerated) - (loose/coloured-accelerated - loose/accelerated), "
          "4 common seeds" in run.stdout, "the change between labels is printed")
    check("mu_star: change +0.0300 +- 0.0000" in run.stdout, "mu*'s difference grows by 0.03")
    check("nu: change +0.0000 +- 0.0000" in run.stdout, "nu's difference does not change")
    run = run_script(f"loose={tmp}", f"loose={tight}")
    check(run.returncode == 2 and "found twice" in run.stderr, f"a run twice under one label: {run.returncode}")
    empty = os.path.join(tmp, "empty")
    os.makedirs(empty)
    run = run_script(empty)
    check(run.returncode == 2 and "no VARIANT-seedN folder" in run.stderr, f"empty folder: {run.returncode}")
    run = run_script(os.path.join(tmp, "missing"))
    check(run.returncode == 2 and "not a folder" in run.stderr, f"missing folder: {run.returncode}")
    bare = os.path.join(tmp, "bare")
    write_run(os.path.join(bare, "accelerated-seed1"), base)
    os.remove(os.path.join(bare, "accelerated-seed1", "config.ini"))
    run = run_script(bare)
    check(run.returncode == 2 and "no config.ini" in run.stderr, f"run without config.ini: {run.returncode}")

sys.exit(1 if failures else 0)

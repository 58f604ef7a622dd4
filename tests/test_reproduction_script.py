#!/usr/bin/python3
"""scripts/reproduction.py on a synthetic study table whose answers are known.

The table has the article's grid (mu_s 0..0.8, mu_r 0..0.6, steps 0.05),
with mu* = 0.15 + 0.5 min(mu_s, 0.3) + min(mu_r, 0.2), k = 4 (mu_r - mu_s)
clamped to [-1, 1], nu* = 0.8 - 0.5 mu_s - 0.4 mu_r, xi0 = 0 where
mu_s >= 0.6 and mu_r >= 0.25, and two cases left pending. Run by ctest;
standard library only.
"""
import csv
import os
import subprocess
import sys
import tempfile

from checks import check, check_refused, finish

SOURCE = os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
SCRIPT = os.path.join(SOURCE, "scripts", "reproduction.py")


def write_table(path):
    columns = ["case", "mu_s", "mu_r", "replica", "seed", "status", "mu_star", "mu_star_error", "k", "nu_star",
               "xi0", "max_overlap", "wall_time_s", "rollcd_version", "beta_n", "error"]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for i in range(17):
            for j in range(13):
                s, r = round(0.05 * i, 12), round(0.05 * j, 12)
                pending = (i, j) in ((16, 12), (3, 7))
                mu = 0.15 + 0.5 * min(s, 0.3) + min(r, 0.2)
                k = max(-1.0, min(1.0, 4.0 * (r - s)))
                xi0 = 0.0 if s >= 0.6 - 1e-9 and r >= 0.25 - 1e-9 else 0.5
                row = [f"mus{s:.2f}_mur{r:.2f}_r0", s, r, 0, 1, "pending" if pending else "done"]
                row += [""] * 9 if pending else [mu, 0.01, k, 0.8 - 0.5 * s - 0.4 * r, xi0, 1e-4 * (1 + i), 600, "0.1.0 (abc)",
                                                 1.8 - s - r]
                w.writerow(row + [""])


def main():
    work = tempfile.mkdtemp(prefix="rollcd-reproduction-")
    table = os.path.join(work, "study.csv")
    write_table(table)
    result = subprocess.run([sys.executable, SCRIPT, table], capture_output=True, text=True)
    check(result.returncode == 0, f"exit 0, got {result.returncode}: {result.stderr}")
    text = result.stdout
    expected = [
        "219 of 221 cases finished, 219 grid points",
        "engine: `0.1.0 (abc)`",
        # mu_r = 0: mu* = 0.15 + 0.5 min(mu_s, 0.3): plateau 0.3, within 0.03 from mu_s = 0.25.
        "| μr = 0, along μs | 17 | 0.300 | μs = 0.25 |",
        # mu_s = 0: 0.15 + min(mu_r, 0.2): plateau 0.35, within 0.03 from mu_r = 0.2 (0.15 off by 0.05).
        "| μs = 0, along μr | 13 | 0.350 | μr = 0.2 |",
        "μr = 0: largest μ* = 0.300 (at μs = 0.3), over 17 values of μs.",
        "μs = 0: μ* from 0.150 to 0.350",
        # k = 0 on the diagonal; |k| < 0.5 for |mu_r - mu_s| < 0.125, so 0.25 wide inside the grid.
        "| 0.3 | 0.300 | 0.175 – 0.425 | 0.250 |",
        # (0.8, 0.6) is pending: 0.8 - 0.4 - 0.22.
        "Lowest ν* = 0.180 at (μs, μr) = (0.8, 0.55)",
        # 0.8 - 0.5 mu_s - 0.4 mu_r, lowest first; (0.8, 0.6) is pending.
        "At 0.3 or below, lowest first: 0.180 at (0.8, 0.55), 0.185 at (0.75, 0.6), 0.200 at (0.8, 0.5),",
        # mu_s = 0.8: 0.38 at mu_r = 0.05 down to 0.18 at 0.55, 0.4 at 0; mu_s = 0.15: (0.15, 0.35) is pending.
        "- μs = 0.8: 0.180–0.380 at μr > 0 (11 points); 0.400 at μr = 0",
        "- μs = 0.15: 0.485–0.705 at μr > 0 (11 points); 0.725 at μr = 0",
        # 5 x 8 points at mu_s >= 0.6, mu_r >= 0.25, less the pending (0.8, 0.6).
        "39 of 219 points have ξ0 = 0. Without rolling resistance (μr = 0): 0 of them.",
        "- μr = 0.25: ξ0 = 0 at μs = 0.6, 0.65, 0.7, 0.75, 0.8",
        # 1e-4 (1 + i) at the i-th mu_s: above 1e-3 from i = 10, 7 x 13 points less the pending one.
        "Largest overlap 1.70e-03 ⟨d⟩ at (0.8, 0.55); 90 points above the 10⁻³⟨d⟩ target.",
        # The case table: (0.4, 0.1) is i = 8, mu* = 0.15 + 0.15 + 0.1, k = 4 (0.1 - 0.4) clamped, nu* = 0.56;
        # columns the table lacks are dashes.
        "| 0.4 | 0.1 | 0.400 ± 0.010 | — | -1.00 | — | 0.560 | 0.50 | 9.0e-04 | — | — | 600 |",
    ]
    # beta_n = 1.8 - mu_s - mu_r; the other exponents are not in the table.
    expected += [
        "| S1 (0.4, 0) | article | -0.17 | 1.80 | 0.17 | 1.10 | — | — |",
        "| | this table | — | 1.40 | — | — | — | — |",
        "| | this table | — | 0.60 | — | — | — | — |",
        # mu_r = 0: 1.8 - mu_s over the 17 mu_s; mu_r > 0: down to 1.8 - 0.8 - 0.55 (0.8, 0.6 pending).
        "- βn: μr = 0: 1.00–1.80, mean 1.40 (17 points); μr > 0: 0.45–1.75, mean",
    ]
    for line in expected:
        check(line in text, f"report has {line!r}")
    check("- αn:" not in text, "no range line for an exponent the table lacks")
    # Symmetry: mu*(a, b) - mu*(b, a) is known for every mirrored pair.
    check("mean signed (larger μs minus larger μr)" in text, "symmetry section filled")
    # 0.05 apart: mu*(s + 0.05, s) - mu*(s, s + 0.05) = 0.5 [min(s + 0.05, 0.3) - min(s, 0.3)]
    # - [min(s + 0.05, 0.2) - min(s, 0.2)]: -0.025 at s = 0.1 and 0.15, +0.025 at 0.2 and 0.25,
    # 0 from 0.3 to 0.55; a 2-2 split is p = 1.
    check("- 0.05 apart, both coefficients ≥ 0.1: 10; larger μs higher in 2, larger μr higher in 2, level"
          " (within 0.0005) in 6; two-sided sign test p = 1.00." in text, "0.05-apart pairs counted")
    check("(0.15, 0.1) 0.325 against 0.350: -0.025; (0.2, 0.15) 0.400 against 0.425: -0.025;" in text,
          "0.05-apart pairs listed")
    # 0.1 apart, s = 0.1 to 0.5: -0.05 at s = 0.1, 0 at 0.15, +0.05 at 0.2, +0.025 at 0.25, 0 beyond;
    # 2 against 1: p = 2 (3 + 1) / 8 = 1.
    check("- 0.1 apart, both coefficients ≥ 0.1: 9; larger μs higher in 2, larger μr higher in 1, level"
          " (within 0.0005) in 6; two-sided sign test p = 1.00." in text,
          "0.1-apart pairs counted")
    # The sign test itself: 7 of 8 one way is 2 (8 + 1) / 256; 5 of 5 is 2 / 32.
    sys.path.insert(0, os.path.dirname(SCRIPT))
    import reproduction
    check(abs(reproduction.sign_test(7, 1) - 18 / 256) < 1e-12, "sign test, 7 of 8")
    check(abs(reproduction.sign_test(0, 5) - 2 / 32) < 1e-12, "sign test, 0 of 5")
    check(reproduction.sign_test(0, 0) == 1.0 and reproduction.sign_test(3, 3) == 1.0, "sign test, even splits")
    # Map rows start with mu_r (at most 0.6), so only case rows start with mu_s = 0.8: 12, (0.8, 0.6) pending.
    check(sum(1 for line in text.splitlines() if line.startswith("| 0.8 | ")) == 12,
          "one case row per finished point at mu_s = 0.8")
    bad = subprocess.run([sys.executable, SCRIPT, os.path.join(work, "missing.csv")], capture_output=True,
                         text=True)
    check_refused(bad, "missing.csv", "a missing table")
    return finish("test_reproduction_script", work, text)


if __name__ == "__main__":
    sys.exit(main())

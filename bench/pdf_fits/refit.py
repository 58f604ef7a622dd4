#!/usr/bin/python3
"""The force and torque PDFs' fits, refitted with other windows and weights.

    /usr/bin/python3 bench/pdf_fits/refit.py DIR... > table.md

Each DIR is a run folder (its figures/pdf_*.dat) or a study case folder of
results/ (its pdf_*.dat). The pooled histogram is the one rollcd fitted
(docs/ANALYSIS.md, "PDFs of f_n, |f_t|, |M|"); this asks whether α and β
depend on the choices of that fit rather than on the data (issue 41):

- `rollcd`: the engine's fit, redone here from the stored bins (so it must
  give the values in the file's header: a check of this script);
- `unweighted`: every non-empty bin counts the same, so the sparse ends
  weigh as much as the bins near the mean;
- `α from 0.01`, `α from 0.1`: the power law fitted only above x = 0.01 or
  0.1 (the article's log-log plots, Figs. 14a–16a, show the weak forces
  over about two decades);
- `β to 3`, `β to 5`: the exponential fitted only up to x = 3 or 5, as in a
  log-linear plot that stops there (Figs. 14b–16b), so a few very large
  forces cannot bend it.

Counts are density × width (the file's normalisation: Σ density · width =
1), which is all a weighted fit needs. Standard library only.
"""
import math
import os
import sys

QUANTITIES = (("pdf_normal.dat", "n"), ("pdf_tangential.dat", "t"), ("pdf_torque.dat", "M"))
# name: (smallest x of the power-law fit, largest x of the exponential fit, weighted)
VARIANTS = (
    ("rollcd", 0.0, math.inf, True),
    ("unweighted", 0.0, math.inf, False),
    ("α from 0.01", 0.01, math.inf, True),
    ("α from 0.1", 0.1, math.inf, True),
    ("β to 3", 0.0, 3.0, True),
    ("β to 5", 0.0, 5.0, True),
)


def read(path):
    """The first curve of a pdf_*.dat: [(lower, upper, x, density)] and the
    header's fitted (alpha, beta) (None where the file has no fit line)."""
    bins, alpha, beta = [], None, None
    with open(path) as f:
        text = f.read()
    block = text.split("\n\n\n")[0]
    for line in block.splitlines():
        if line.startswith("# fit below the mean:"):
            # Written as x^-ALPHA, so a negative alpha reads x^--0.17.
            exponent = line.split("x^", 1)[1].strip()
            alpha = float(exponent[1:]) if exponent.startswith("-") else -float(exponent)
        elif line.startswith("# fit above the mean:"):
            beta = float(line.split("exp(")[1].split()[0])
        elif line and not line.startswith("#"):
            lower, upper, x, density = (float(v) for v in line.split())
            bins.append((lower, upper, x, density))
    return bins, alpha, beta


def slope(points, weighted):
    """Least-squares slope of v on u over [(u, v, count)]; None under two points."""
    if len(points) < 2:
        return None
    w = [c if weighted else 1.0 for _, _, c in points]
    sw = sum(w)
    mu = sum(wi * u for wi, (u, _, _) in zip(w, points)) / sw
    mv = sum(wi * v for wi, (_, v, _) in zip(w, points)) / sw
    suu = sum(wi * (u - mu) ** 2 for wi, (u, _, _) in zip(w, points))
    suv = sum(wi * (u - mu) * (v - mv) for wi, (u, v, _) in zip(w, points))
    return suv / suu if suu > 0 else None


def fit(bins, alpha_from, beta_to, weighted):
    """(alpha, beta) of one histogram: the first bin [0, x_min) is never
    fitted; the log bins end at x = 1, where the linear bins begin."""
    low, high = [], []
    for lower, upper, x, density in bins[1:]:
        if density <= 0:
            continue
        count = density * (upper - lower)
        if upper <= 1.0 + 1e-12:
            if lower >= alpha_from - 1e-12:
                low.append((math.log(x), math.log(density), count))
        elif upper <= beta_to + 1e-12:
            high.append((x, math.log(density), count))
    a, b = slope(low, weighted), slope(high, weighted)
    return (None if a is None else -a), (None if b is None else -b)


def folder_files(folder):
    for name, label in QUANTITIES:
        for path in (os.path.join(folder, name), os.path.join(folder, "figures", name)):
            if os.path.isfile(path):
                yield label, path
                break


def show(x):
    return "—" if x is None else f"{x:.2f}"


def main():
    folders = sys.argv[1:]
    if not folders:
        print("usage: refit.py DIR...", file=sys.stderr)
        return 2
    columns = [f"{g}{q}" for _, q in QUANTITIES for g in ("α", "β")]
    lines = ["| case | fit | " + " | ".join(columns) + " |", "|---" * (2 + len(columns)) + "|"]
    worst = 0.0
    for folder in folders:
        files = list(folder_files(folder))
        if not files:
            print(f"refit.py: {folder}: no pdf_*.dat there or in figures/", file=sys.stderr)
            return 2
        try:
            data = {label: read(path) for label, path in files}
        except (OSError, ValueError, IndexError) as error:
            print(f"refit.py: {folder}: {error}", file=sys.stderr)
            return 2
        for name, alpha_from, beta_to, weighted in VARIANTS:
            cells = []
            for _, q in QUANTITIES:
                if q not in data:
                    cells += ["—", "—"]
                    continue
                bins, alpha_file, beta_file = data[q]
                a, b = fit(bins, alpha_from, beta_to, weighted)
                if name == "rollcd":
                    for mine, theirs in ((a, alpha_file), (b, beta_file)):
                        if mine is not None and theirs is not None:
                            worst = max(worst, abs(mine - theirs))
                cells += [show(a), show(b)]
            lines.append(f"| {os.path.basename(os.path.normpath(folder))} | {name} | " + " | ".join(cells) + " |")
    print("\n".join(lines))
    # The header's numbers are printed to 6 significant digits.
    print(f"\nThe `rollcd` rows differ from the files' own fits by at most {worst:.1e}.")
    return 0


if __name__ == "__main__":
    sys.exit(main())

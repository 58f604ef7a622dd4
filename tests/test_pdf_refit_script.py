#!/usr/bin/python3
"""bench/pdf_fits/refit.py on histograms whose exponents are known.

A pure power law below the mean and a pure exponential above it, written
in the layout of rollcd's pdf_*.dat, must give back their α and β under
every window and weighting; a histogram whose tail bends (two exponentials)
must give a steeper β when the fit stops at x = 3. Run by ctest; standard
library only."""
import math
import os
import subprocess
import sys
import tempfile

from checks import check, check_refused, finish

SOURCE = os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
SCRIPT = os.path.join(SOURCE, "bench", "pdf_fits", "refit.py")


def write(path, alpha, beta, tail=None, x_max=8.0):
    """Bins as rcdForcePool_Pdf lays them out (one [0, 1e-3) bin, 15 log bins
    to 1, 25 linear bins to x_max); tail: (x, beta) beyond which the
    exponential changes to the gentler beta."""
    edges = [0.0] + [1e-3 * 1000 ** (k / 15) for k in range(15)] + [1 + (x_max - 1) * k / 25 for k in range(25)]
    edges.append(x_max)
    # The header as src/plot/figures.c writes it: x^-ALPHA, so x^--0.2 for a negative alpha.
    lines = ["# pdf_normal.dat: test", f"# fit below the mean: P = 1 x^-{alpha}",
             f"# fit above the mean: P = 1 exp({beta} (1 - x))"]
    for b in range(len(edges) - 1):
        lower, upper = edges[b], edges[b + 1]
        if b == 0:
            x, density = 0.5 * upper, 3.0
        elif upper <= 1.0 + 1e-12:
            x = math.sqrt(lower * upper)
            density = x ** -alpha
        else:
            x = 0.5 * (lower + upper)
            density = math.exp(beta * (1 - x))
            if tail and x > tail[0]:
                density = math.exp(beta * (1 - tail[0]) + tail[1] * (tail[0] - x))
        lines.append(f"{lower} {upper} {x} {density}")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def header_gap(text):
    """The largest difference refit.py reports between its fits and the headers' (inf if unreadable)."""
    try:
        return float(text.rsplit("by at most ", 1)[1].strip().rstrip("."))
    except (IndexError, ValueError):
        return float("inf")


def main():
    work = tempfile.mkdtemp(prefix="rollcd-refit-")
    exact, bent = os.path.join(work, "exact"), os.path.join(work, "bent")
    os.makedirs(os.path.join(exact, "figures"))
    os.makedirs(bent)
    write(os.path.join(exact, "figures", "pdf_normal.dat"), 0.3, 1.5)
    write(os.path.join(bent, "pdf_normal.dat"), -0.2, 1.8, tail=(3.0, 0.6))
    result = subprocess.run([sys.executable, SCRIPT, exact, bent], capture_output=True, text=True)
    check(result.returncode == 0, f"exit 0, got {result.returncode}: {result.stderr}")
    text = result.stdout
    for variant in ("rollcd", "unweighted", "α from 0.01", "α from 0.1", "β to 3", "β to 5"):
        check(f"| exact | {variant} | 0.30 | 1.50 | — | — | — | — |" in text, f"exact histogram, {variant}")
    # The bent tail: up to 3 the fit sees only the steep exponential.
    check("| bent | β to 3 | -0.20 | 1.80 |" in text, "bent tail fitted to 3 gives the steep part")
    rows = {line.split(" | ")[1]: line for line in text.splitlines() if line.startswith("| bent |")}
    full = float(rows.get("rollcd", "| | | 0 | 9 |").split(" | ")[3])
    check(full < 1.5, f"bent tail over the whole range is gentler than 1.8: {full}")
    # The bent histogram's header says 1.8 over the whole range, which its fit does not give back.
    check("differ from the files' own fits by at most" in text, "header comparison printed")
    alone = subprocess.run([sys.executable, SCRIPT, exact], capture_output=True, text=True).stdout
    check(header_gap(alone) < 1e-9, f"the exact histogram's header fits come back: {alone[-80:]!r}")
    negative = os.path.join(work, "negative")
    os.makedirs(negative)
    write(os.path.join(negative, "pdf_normal.dat"), -0.17, 1.8)
    result = subprocess.run([sys.executable, SCRIPT, negative], capture_output=True, text=True)
    check(result.returncode == 0 and "| negative | rollcd | -0.17 | 1.80 |" in result.stdout
          and header_gap(result.stdout) < 1e-9,
          f"a negative alpha is read from its header (x^--0.17): {result.returncode} {result.stderr!r}")
    bad = subprocess.run([sys.executable, SCRIPT, work], capture_output=True, text=True)
    check_refused(bad, "no pdf_*.dat", "a folder without PDFs")
    return finish("test_pdf_refit_script", work, text)


if __name__ == "__main__":
    sys.exit(main())

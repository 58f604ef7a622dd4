#!/usr/bin/python3
"""bench/lever/mean_from_sum.py on a synthetic study table: the rows come
back with mu_r doubled and the cases renamed, up to the original range or
--max-mu-r, and bad tables are refused in one line; the committed
bench/lever/results/reduced-as-mean.csv is what it makes of the reduced map. Run by ctest; standard
library only."""
import csv
import io
import os
import subprocess
import sys
import tempfile

from checks import check, check_refused, finish

SOURCE = os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
SCRIPT = os.path.join(SOURCE, "bench", "lever", "mean_from_sum.py")


def write(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def main():
    work = tempfile.mkdtemp(prefix="rollcd-lever-")
    table = os.path.join(work, "study.csv")
    header = ["case", "mu_s", "mu_r", "status", "mu_star", "k"]
    write(table, header, [["a", "0.4", "0", "done", "0.30", "-1"], ["b", "0.4", "0.05", "done", "0.36", "0.2"],
                          ["c", "0.4", "0.1", "done", "0.41", "0.5"], ["d", "0.2", "0.15", "pending", "", ""],
                          ["e", "0.4", "0.2", "done", "0.48", "0.7"]])
    result = subprocess.run([sys.executable, SCRIPT, table], capture_output=True, text=True)
    check(result.returncode == 0, f"exit 0, got {result.returncode}: {result.stderr}")
    rows = list(csv.DictReader(io.StringIO(result.stdout)))
    # Up to the table's own largest mu_r (0.2): a, b and c, doubled; d and e would pass it.
    check([(r["case"], r["mu_s"], r["mu_r"], r["mu_star"], r["k"]) for r in rows] ==
          [("a_as_mean", "0.4", "0", "0.30", "-1"), ("b_as_mean", "0.4", "0.1", "0.36", "0.2"),
           ("c_as_mean", "0.4", "0.2", "0.41", "0.5")], f"the doubled rows: {rows}")
    check(result.stdout.splitlines()[0] == ",".join(header), "the header kept in order")
    wide = subprocess.run([sys.executable, SCRIPT, table, "--max-mu-r", "0.4"], capture_output=True, text=True)
    cases = [r["case"] for r in csv.DictReader(io.StringIO(wide.stdout))]
    check(wide.returncode == 0 and cases == ["a_as_mean", "b_as_mean", "c_as_mean", "d_as_mean", "e_as_mean"],
          f"--max-mu-r 0.4 keeps all five: {cases}")

    no_column = os.path.join(work, "no-mu-r.csv")
    write(no_column, ["case", "mu_s", "status"], [["a", "0.4", "done"]])
    check_refused(subprocess.run([sys.executable, SCRIPT, no_column], capture_output=True, text=True), "'mu_r'",
                  "a table without mu_r")
    lever = os.path.join(work, "lever.csv")
    write(lever, header + ["rolling_lever"], [["a", "0.4", "0", "done", "0.3", "-1", "mean"]])
    check_refused(subprocess.run([sys.executable, SCRIPT, lever], capture_output=True, text=True), "lever column",
                  "a table that names its lever")
    text_mu_r = os.path.join(work, "text.csv")
    write(text_mu_r, header, [["a", "0.4", "high", "done", "0.3", "-1"]])
    check_refused(subprocess.run([sys.executable, SCRIPT, text_mu_r], capture_output=True, text=True),
                  "not a number", "a mu_r that is no number")
    converted = os.path.join(work, "converted.csv")
    with open(converted, "w") as f:
        f.write(result.stdout)
    check_refused(subprocess.run([sys.executable, SCRIPT, converted], capture_output=True, text=True),
                  "already the mean lever's", "the script's own output")
    check_refused(subprocess.run([sys.executable, SCRIPT, table, "--max-mu-r", "-1"], capture_output=True, text=True),
                  "--max-mu-r", "a negative --max-mu-r")
    study = os.path.join(work, "mean-study")
    os.makedirs(os.path.join(study, "cases", "a"))
    write(os.path.join(study, "study.csv"), header, [["a", "0.4", "0", "done", "0.3", "-1"]])
    with open(os.path.join(study, "cases", "a", "case.ini"), "w") as f:
        f.write("[material]\nmu_s = 0.4\nmu_r = 0\nrolling_lever = mean\n")
    check_refused(subprocess.run([sys.executable, SCRIPT, os.path.join(study, "study.csv")], capture_output=True,
                                 text=True), "rolling_lever = mean", "a study whose cases ran with the mean lever")
    check_refused(subprocess.run([sys.executable, SCRIPT, os.path.join(work, "none.csv")], capture_output=True,
                                 text=True), "none.csv", "a missing table")
    # The committed mean-lever table is the reduced map's, as the script makes it today.
    committed = os.path.join(SOURCE, "bench", "lever", "results", "reduced-as-mean.csv")
    again = subprocess.run([sys.executable, SCRIPT, os.path.join(SOURCE, "results", "estrada2008-reduced", "study.csv")],
                           capture_output=True, text=True)
    with open(committed) as f:
        check(again.returncode == 0 and again.stdout == f.read(),
              f"{committed} is not what the script makes of results/estrada2008-reduced/study.csv")
    return finish("test_lever_mean_from_sum_script", work)


if __name__ == "__main__":
    sys.exit(main())

"""rollcd sweep, without running a case: bad study files are refused with one
line naming the file, line and key, exit status 2 and no output folder; the
emitted Slurm script is valid bash and names every case.

Run by ctest (ROLLCD_BIN, ROLLCD_SOURCE_DIR set); Python standard library only.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

from checks import check, failures

BIN = os.environ["ROLLCD_BIN"]
SOURCE = os.environ["ROLLCD_SOURCE_DIR"]


def run(args, cwd):
    return subprocess.run([BIN] + args, cwd=cwd, capture_output=True, text=True, timeout=120)


# (study file text, what the one-line message must contain)
BAD = [
    ("[study]\nmu_s_lst = 0.1\n", "bad.ini:2: unknown key 'study.mu_s_lst'"),
    ("[study]\nmu_s_list = 0.1\n[material]\ncolour = red\n", "bad.ini:4: unknown key 'material.colour'"),
    ("[study]\nmu_s_from = 0.5\nmu_s_to = 0.2\nmu_s_step = 0.1\n",
     "bad.ini:3: key 'study.mu_s_to': 0.2 is below mu_s_from = 0.5: the grid is empty"),
    ("[study]\nmu_r_from = -0.1\nmu_r_to = 0.2\nmu_r_step = 0.1\n",
     "bad.ini:2: key 'study.mu_r_from': -0.1 is out of range"),
    ("[study]\nmu_s_from = 0\nmu_s_to = 0.2\nmu_s_step = 0\n", "bad.ini:4: key 'study.mu_s_step': 0 is out of range"),
    ("[study]\nmu_s_from = 0\nmu_s_to = 0.2\nmu_s_step = -0.05\n", "bad.ini:4: key 'study.mu_s_step'"),
    ("[study]\nmu_r_list =\n", "bad.ini:2: key 'study.mu_r_list': the list is empty: the grid is empty"),
    ("[study]\nmu_r_list = 0.1, 0.1\n", "bad.ini:2: key 'study.mu_r_list': 0.1 is given twice"),
    ("[study]\nmu_r_list = 0.1, abc\n", "bad.ini:2: key 'study.mu_r_list': 'abc' is not a finite number"),
    ("[study]\nmu_s_list = 0.1\nmu_s_from = 0\n", "bad.ini:2: key 'study.mu_s_list': give either"),
    ("[study]\nmu_r_from = 0\nmu_r_to = 0.3\n", "bad.ini:2: key 'study.mu_r_from': needs mu_r_from, mu_r_to and mu_r_step"),
    ("[study]\nreplicas = 0\n", "bad.ini:2: key 'study.replicas': 0 is out of range"),
    ("[study]\npairs = 0.1 0.15, 0.15\n",
     "bad.ini:2: key 'study.pairs': pair 2 has 1 values (each pair is mu_s mu_r, pairs separated by commas)"),
    ("[study]\npairs = 0.1 0.15 0.2, 0.3\n", "bad.ini:2: key 'study.pairs': pair 1 has 3 values"),
    ("[study]\nmirror = 1\nmu_s_list = 0.1\n", "bad.ini:2: key 'study.mirror': needs study.pairs"),
    ("[study]\npairs = " + ", ".join(f"0.{k:02d} 0.1" for k in range(11)) + "\nreplicas = 10000\n",
     "bad.ini:3: key 'study.replicas': the study would have 110000 cases (at most 100000)"),
    ("[study]\nmu_s_list = 0.2\npairs = 0.1 0.15\n",
     "bad.ini:3: key 'study.pairs': give either study.pairs or the mu_s and mu_r axes (study.mu_s_list is given too)"),
    ("[study]\npairs = 0.1 0.15, 0.4 0, 0.10 0.150\n", "bad.ini:2: key 'study.pairs': the pair 0.1 0.15 is given twice"),
    ("[study]\npairs = 0.1 0.2\nmirror = 1\npairs = 0.3 0.4\n", "bad.ini:4: key 'study.pairs': set again"),
    ("[study]\npairs = 0.1 -0.15\n", "bad.ini:2: key 'study.pairs': -0.15 is out of range"),
    ("[study]\nreplicas = 1.5\n", "bad.ini:2: key 'study.replicas': '1.5' is not an integer"),
    ("[study]\nmu_s_from = 0\nmu_s_to = 1000\nmu_s_step = 0.001\n", "key 'study.mu_s_step'"),
    ("[study]\nmu_s_list = 0.1\nmu_s_list = 0.2\n", "bad.ini:3: key 'study.mu_s_list': set again (first at line 2)"),
    ("[sample]\nn_particles = 10\n", "bad.ini: no [study] section"),
    ("[study\nmu_s_list = 0.1\n", "bad.ini:1: malformed line"),
    ("[study]\nmu_s_list = 0.1\n[sample]\nbox_width = 3\n", "key 'sample.box_width': 3 is too narrow"),
]


def main():
    work = tempfile.mkdtemp(prefix="rollcd-sweep-input-")
    try:
        for text, expected in BAD:
            with open(os.path.join(work, "bad.ini"), "w") as f:
                f.write(text)
            result = run(["sweep", "bad.ini"], work)
            message = result.stderr.strip()
            check(result.returncode == 2, f"exit status 2 for {text!r}, got {result.returncode}: {message}")
            check(expected in message, f"message for {text!r}: expected {expected!r}, got {message!r}")
            check(len(message.splitlines()) == 1, f"one line for {text!r}: {message!r}")
            check(not os.path.exists(os.path.join(work, "bad")), f"no output folder for {text!r}")
        for args, expected in [(["sweep"], "usage"), (["sweep", "a.ini", "b.ini"], "more than one study file"),
                               (["sweep", "x.ini", "-j", "0"], "-j: '0'"), (["sweep", "x.ini", "--frob"], "unknown option"),
                               (["sweep", "missing.ini"], "missing.ini: cannot open"),
                               (["sweep", "x.ini", "--collect", "--emit-slurm"], "separate steps")]:
            result = run(args, work)
            check(result.returncode == 2 and expected in result.stderr,
                  f"{args}: exit 2 and {expected!r}, got {result.returncode}: {result.stderr!r}")

        # The Slurm array: valid bash, one task per case, every case named.
        study = os.path.join(SOURCE, "examples", "study_tiny.ini")
        out = os.path.join(work, "slurm")
        result = run(["sweep", study, "-o", out, "--emit-slurm"], work)
        check(result.returncode == 0, f"--emit-slurm: {result.returncode} {result.stderr}")
        script = os.path.join(out, "sweep.slurm")
        syntax = subprocess.run(["bash", "-n", script], capture_output=True, text=True)
        check(syntax.returncode == 0, f"bash -n sweep.slurm: {syntax.stderr}")
        text = open(script).read()
        cases = sorted(os.listdir(os.path.join(out, "cases")))
        check(len(cases) == 4, f"4 case folders prepared, got {cases}")
        check("#SBATCH --array=0-3\n" in text, "the array has one task per case")
        for name in cases:
            check(re.search(r"^  %s$" % re.escape(name), text, re.M) is not None, f"the script names {name}")
            check(os.path.exists(os.path.join(out, "cases", name, "case.ini")), f"{name}/case.ini written")
        check("--case" in text and "SLURM_ARRAY_TASK_ID" in text, "tasks run their case by array index")
        # Outside a job array the script refuses to run rather than guess.
        outside = subprocess.run(["bash", script], capture_output=True, text=True, env={
            k: v for k, v in os.environ.items() if k != "SLURM_ARRAY_TASK_ID"})
        check(outside.returncode != 0 and "sbatch" in outside.stderr, "the script needs SLURM_ARRAY_TASK_ID")
        # A big study: the article's grid has 221 cases.
        article = os.path.join(SOURCE, "examples", "study_article.ini")
        result = run(["sweep", article, "-o", os.path.join(work, "article"), "--emit-slurm"], work)
        check(result.returncode == 0, f"article --emit-slurm: {result.stderr}")
        text = open(os.path.join(work, "article", "sweep.slurm")).read()
        check("#SBATCH --array=0-220\n" in text, "the article's grid is 221 cases")
        check("  mus0.35_mur0.15_r0\n" in text and "  mus0.80_mur0.60_r0\n" in text, "article case names")
        # The shipped studies of pairs: the mirrored one has 20 points of 3
        # seeds, S1, S2 and (0.3, 0.3) 3 of 3 at each rate; the lever studies the 20 mirrored cases
        # with their lever.
        mirrored = os.path.join(SOURCE, "examples", "study_mirrored_1e-4.ini")
        result = run(["sweep", mirrored, "-o", os.path.join(work, "mirrored"), "--emit-slurm"], work)
        check(result.returncode == 0, f"mirrored --emit-slurm: {result.stderr}")
        text = open(os.path.join(work, "mirrored", "sweep.slurm")).read()
        check("#SBATCH --array=0-59\n" in text, "the mirrored study is 60 cases")
        check(all(f"  {name}\n" in text for name in ("mus0.10_mur0.15_r0", "mus0.15_mur0.10_r2", "mus0.60_mur0.55_r1")),
              "mirrored case names")
        check("  mus0.40_mur0.40_r0\n" not in text, "mirror adds no diagonal twin")
        relaxed = os.path.join(SOURCE, "examples", "study_mirrored_relaxed_1e-4.ini")
        result = run(["sweep", relaxed, "-o", os.path.join(work, "relaxed"), "--emit-slurm"], work)
        text = open(os.path.join(work, "relaxed", "sweep.slurm")).read() if result.returncode == 0 else ""
        check("#SBATCH --array=0-59\n" in text and "  mus0.60_mur0.55_r2\n" in text,
              f"the relaxed mirrored study is the same 60 cases: {result.stderr}")
        # The mirror: none for a pair on the diagonal or one whose mirror is
        # given too, each right after its pair: the Slurm list is in the
        # runners' order, the pairs' own (test_sweep_runs.py checks the local
        # runner's).
        with open(os.path.join(work, "mirror.ini"), "w") as f:
            f.write("[study]\npairs = 0.3 0.3, 0.1 0.2, 0.2 0.1, 0.4 0\nmirror = 1\n")
        result = run(["sweep", "mirror.ini", "-o", os.path.join(work, "mirror"), "--emit-slurm"], work)
        text = open(os.path.join(work, "mirror", "sweep.slurm")).read() if result.returncode == 0 else ""
        names = re.findall(r"^  (mus\S+)$", text, re.M)
        check(names == ["mus0.30_mur0.30_r0", "mus0.10_mur0.20_r0", "mus0.20_mur0.10_r0", "mus0.40_mur0.00_r0",
                        "mus0.00_mur0.40_r0"], f"mirror: five cases, no twin of the diagonal or of a given mirror: {names} {result.stderr}")
        for rate in ("1e-4", "1e-3"):
            path = os.path.join(SOURCE, "examples", f"study_three_points_{rate}.ini")
            result = run(["sweep", path, "-o", os.path.join(work, rate), "--emit-slurm"], work)
            text = open(os.path.join(work, rate, "sweep.slurm")).read() if result.returncode == 0 else ""
            case_ini = (open(os.path.join(work, rate, "cases", "mus0.30_mur0.30_r2", "case.ini")).read()
                        if result.returncode == 0 else "")
            check("#SBATCH --array=0-8\n" in text and "  mus0.40_mur0.00_r2\n" in text and
                  "  mus0.70_mur0.50_r0\n" in text and f"inertial_number = {float(rate):g}\n" in case_ini,
                  f"S1, S2 and (0.3, 0.3) at I = {rate}: 9 cases: {result.stderr}")
        for lever in ("mean", "harmonic"):
            path = os.path.join(SOURCE, "examples", f"study_lever_{lever}_1e-4.ini")
            result = run(["sweep", path, "-o", os.path.join(work, lever), "--emit-slurm"], work)
            check(result.returncode == 0, f"lever {lever} --emit-slurm: {result.stderr}")
            text = open(os.path.join(work, lever, "sweep.slurm")).read()
            case_ini = open(os.path.join(work, lever, "cases", "mus0.55_mur0.60_r0", "case.ini")).read()
            check("#SBATCH --array=0-19\n" in text and f"rolling_lever = {'mean' if lever == 'mean' else 'harmonic_mean'}"
                  in case_ini, f"lever {lever}: 20 cases with the lever")
        # --case with a name or an index that is not in the study.
        result = run(["sweep", study, "-o", out, "--case", "mus9_mur9_r0"], work)
        check(result.returncode == 2 and "no case 'mus9_mur9_r0'" in result.stderr, "--case: unknown name")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if failures:
        print(f"{len(failures)} checks failed", file=sys.stderr)
        return 1
    print("test_sweep_input: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())

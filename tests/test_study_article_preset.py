#!/usr/bin/python3
"""examples/study_article.ini still describes the finished map: every case
the preset gives today (`rollcd sweep --emit-slurm`, no case run) resolves
to the configuration its committed case in results/estrada2008-reduced/
ran with, key for key, so that a case run again is the same case (the
engine pinned in ENGINE aside). The only differences allowed are keys added
since with the value that leaves the run as it was, and solver.threads,
which the accelerated variant does not read. A default changed without the
preset naming the old value (as solver.variant on 2026-12-24) fails here.
The same holds, exactly, for the finished cases of the I = 1e-4 map
(examples/study_article_1e-4.ini, results/estrada2008-I1e-4/).

Run by ctest (ROLLCD_BIN, ROLLCD_SOURCE_DIR set); Python standard library only.
"""
import glob
import os
import subprocess
import tempfile

from checks import check, failures

BIN = os.environ["ROLLCD_BIN"]
SOURCE = os.environ["ROLLCD_SOURCE_DIR"]
RESULTS = os.path.join(SOURCE, "results", "estrada2008-reduced", "cases")
# Keys the finished cases' binary did not have, with the values that keep
# its behaviour (docs/LAB.md: 0 and 'solver' mean the solver's own).
ADDED_SINCE = {"sample.settle_max_sweeps": "0", "sample.settle_time_step": "0", "sample.settle_variant": "solver",
               "output.progress_seconds": "60", "material.rolling_lever": "sum",
               "solver.overlap_relaxation": "0", "solver.overlap_slop": "0.0002"}
NOT_READ = {"solver.threads"}
# Keys retired since, at the old default the finished cases hold, and their
# replacements at the default that the config reader gives them for it
# (src/io/config.c, retired_keys): a fault rule that never tripped.
RETIRED = {"faults.max_speed_factor": ("100", "faults.max_speed", "10")}
REPLACEMENTS = {new: value for _, new, value in RETIRED.values()}


def resolved(path):
    """section.key -> value of a resolved case.ini, comments skipped."""
    keys, section = {}, ""
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line[0] in "#;":
                continue
            if line.startswith("["):
                section = line.strip("[]")
                continue
            key, _, value = line.partition("=")
            keys[section + "." + key.strip()] = value.strip()
    return keys


with tempfile.TemporaryDirectory() as work:
    r = subprocess.run([BIN, "sweep", os.path.join(SOURCE, "examples", "study_article.ini"), "--emit-slurm",
                        "-o", os.path.join(work, "study")], capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, f"--emit-slurm: status {r.returncode}, {r.stderr}")
    emitted = sorted(glob.glob(os.path.join(work, "study", "cases", "*", "case.ini")))
    committed = sorted(glob.glob(os.path.join(RESULTS, "*", "case.ini")))
    check(len(emitted) == 221, f"the preset gives {len(emitted)} cases, not 221")
    check([os.path.basename(os.path.dirname(p)) for p in emitted] ==
          [os.path.basename(os.path.dirname(p)) for p in committed], "the case names differ from the finished map's")
    differing, finished_variants = 0, set()
    for path in emitted:
        name = os.path.basename(os.path.dirname(path))
        finished_path = os.path.join(RESULTS, name, "case.ini")
        if not os.path.exists(finished_path):
            continue
        now, then = resolved(path), resolved(finished_path)
        finished_variants.add(then.get("solver.variant"))
        problems = []
        for key in sorted(set(now) | set(then)):
            if key in NOT_READ or now.get(key) == then.get(key):
                continue
            if key not in then and ADDED_SINCE.get(key) == now.get(key):
                continue
            if key not in now and key in RETIRED and RETIRED[key][0] == then.get(key):
                continue
            if key not in then and REPLACEMENTS.get(key) == now.get(key):
                continue
            problems.append(f"{key}: {then.get(key, '(absent)')} then, {now.get(key, '(absent)')} now")
        if problems:
            differing += 1
            if differing <= 3:
                check(False, f"case {name}: " + "; ".join(problems))
    check(differing == 0, f"{differing} of {len(emitted)} cases resolve differently from the finished map")
    # The parser reads the finished cases at all: every one names its variant.
    check(finished_variants == {"accelerated"}, f"the finished map's variants read as {finished_variants}")

# The I = 1e-4 map holds cases other studies ran (scripts/share_cases.py):
# each must resolve today exactly as examples/study_article_1e-4.ini gives
# it, so that a default changed since fails here rather than mixing a
# shared case with the map's own runs.
MAP_1E4 = os.path.join(SOURCE, "results", "estrada2008-I1e-4", "cases")
with tempfile.TemporaryDirectory() as work:
    r = subprocess.run([BIN, "sweep", os.path.join(SOURCE, "examples", "study_article_1e-4.ini"), "--emit-slurm",
                        "-o", os.path.join(work, "study")], capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, f"--emit-slurm of the I = 1e-4 map: status {r.returncode}, {r.stderr}")
    finished = sorted(glob.glob(os.path.join(MAP_1E4, "*", "case.ini")))
    check(len(finished) > 0, f"no finished case under {MAP_1E4}")
    for path in finished:
        name = os.path.basename(os.path.dirname(path))
        emitted = os.path.join(work, "study", "cases", name, "case.ini")
        if not check(os.path.exists(emitted), f"I = 1e-4 map: {name} is not a case of the study file"):
            continue
        now, then = resolved(emitted), resolved(path)
        differ = sorted(k for k in set(now) | set(then) if now.get(k) != then.get(k))
        check(not differ, f"I = 1e-4 map: case {name} resolves differently now: "
              + "; ".join(f"{k}: {then.get(k, '(absent)')} then, {now.get(k, '(absent)')} now" for k in differ[:3]))

print("test_study_article_preset:", "FAIL" if failures else "ok")
raise SystemExit(1 if failures else 0)

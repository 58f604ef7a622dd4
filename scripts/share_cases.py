#!/usr/bin/python3
"""Finished cases that one study shares with others: copy them instead of
running them again.

    share_cases.py --emitted DIR --engine COMMIT --results DIR [--repo DIR] FROM...

A case of the study in --results (its cases/NAME/case.ini as its pinned
engine COMMIT writes them, `rollcd sweep STUDY --emit-slurm -o DIR`, in
--emitted) is the same run as a finished case of another study's results
folder FROM when
- FROM's engine (FROM/ENGINE) has the same engine source as COMMIT: no
  difference under src/, include/, cmake/ or in CMakeLists.txt (`git diff`
  in --repo, default the current folder), so the binaries differ in their
  version string alone and the run is the same bit for bit;
- the two case.ini have the same resolved configuration, line for line
  (the comment lines, which name the study, aside).
Such a case is copied into --results/cases/NAME with a file shared_from that
names where it came from; its summary.json keeps its own rollcd_version. A
case --results has finished already is left alone; an unfinished one's
checkpoint gives way to the finished copy. Standard library only."""
import argparse
import os
import shutil
import subprocess
import sys

ENGINE_SOURCE = ["src", "include", "cmake", "CMakeLists.txt"]


def refuse(message):
    print(f"share_cases.py: {message}", file=sys.stderr)
    sys.exit(2)


def configuration(path):
    with open(path) as f:
        return [line.rstrip("\n") for line in f if not line.startswith("#")]


def engine_of(folder):
    path = os.path.join(folder, "ENGINE")
    try:
        with open(path) as f:
            engine = f.read().strip()
    except OSError:
        refuse(f"{path}: no such file (it names the engine commit of the study in {folder})")
    if not engine:
        refuse(f"{path}: empty (it names the engine commit of the study in {folder})")
    return engine


def same_engine_source(repo, a, b):
    result = subprocess.run(["git", "-C", repo, "diff", "--quiet", a, b, "--"] + ENGINE_SOURCE,
                            capture_output=True, text=True)
    if result.returncode > 1:
        refuse(f"git diff {a} {b} in {repo}: {result.stderr.strip().splitlines()[-1] if result.stderr else 'failed'}")
    return result.returncode == 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--emitted", required=True)
    parser.add_argument("--engine", required=True)
    parser.add_argument("--results", required=True)
    parser.add_argument("--repo", default=".")
    parser.add_argument("sources", nargs="+", metavar="FROM")
    args = parser.parse_args()
    emitted_cases = os.path.join(args.emitted, "cases")
    if not os.path.isdir(emitted_cases):
        refuse(f"{emitted_cases}: no such folder (rollcd sweep STUDY --emit-slurm -o {args.emitted} writes it)")
    wanted = {name: os.path.join(emitted_cases, name, "case.ini") for name in sorted(os.listdir(emitted_cases))
              if os.path.isfile(os.path.join(emitted_cases, name, "case.ini"))}
    target_cases = os.path.join(args.results, "cases")
    shared = 0
    for source in args.sources:
        if os.path.realpath(source) == os.path.realpath(args.results):
            refuse(f"{source}: the study's own results folder")
        engine = engine_of(source)
        if not same_engine_source(args.repo, args.engine, engine):
            print(f"{source}: skipped: its engine {engine[:7]} differs from {args.engine[:7]} in "
                  f"{', '.join(ENGINE_SOURCE)}")
            continue
        count = other = 0
        for name in sorted(os.listdir(os.path.join(source, "cases")) if os.path.isdir(os.path.join(source, "cases"))
                           else []):
            origin = os.path.join(source, "cases", name)
            if name not in wanted or not os.path.isfile(os.path.join(origin, "summary.json")):
                continue
            keep = os.path.join(target_cases, name)
            if os.path.isfile(os.path.join(keep, "summary.json")):
                continue
            if configuration(os.path.join(origin, "case.ini")) != configuration(wanted[name]):
                other += 1
                continue
            # A copy made whole beside the target and then renamed over it,
            # so that an interruption leaves the old folder or the new one.
            os.makedirs(target_cases, exist_ok=True)
            staging = os.path.join(target_cases, f".{name}.sharing")
            shutil.rmtree(staging, ignore_errors=True)
            shutil.copytree(origin, staging)
            with open(os.path.join(staging, "shared_from"), "w") as f:
                f.write(f"{origin}: finished by engine {engine}, whose engine source ({', '.join(ENGINE_SOURCE)}) "
                        f"is {args.engine}'s, with the same resolved configuration (case.ini)\n")
            shutil.rmtree(keep, ignore_errors=True)
            os.rename(staging, keep)
            count += 1
        shared += count
        print(f"{source}: {count} cases shared"
              + (f", {other} of the same name with another configuration left" if other else ""))
    print(f"share_cases.py: {shared} cases copied into {target_cases}")


if __name__ == "__main__":
    main()

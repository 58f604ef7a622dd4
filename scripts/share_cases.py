#!/usr/bin/python3
"""Finished cases that one study shares with others: copy them instead of
running them again.

    share_cases.py --emitted DIR --engine COMMIT --results DIR [--repo DIR] FROM...

A case of the study in --results (its cases/NAME/case.ini as its pinned
engine COMMIT writes them, `rollcd sweep STUDY --emit-slurm -o DIR`, in
--emitted) is the same run as a finished case of another study's results
folder FROM when
- every engine that ran the case (its summary.json's rollcd_version and
  each `rollcd X (REVISION)` in its log.txt, a piece each) has the same
  engine source as COMMIT: no difference under src/, include/, cmake/ or in
  CMakeLists.txt (`git diff` in --repo, default the current folder), which
  is all the rollcd binary is built from besides its version string;
- the two case.ini have the same resolved configuration, line for line
  (the comment lines, which name the study, aside).
It assumes what scripts/pinned-engine.sh does: every pinned engine built
the same way (a Release build) with the compiler and libraries of one
machine's scripts/setup.sh. Such a case is copied into --results/cases/NAME
with a file shared_from that names where it came from; its summary.json
keeps its own rollcd_version. A case --results has finished already is left
alone; an unfinished one's checkpoint gives way to the finished copy.
Standard library only."""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

ENGINE_SOURCE = ["src", "include", "cmake", "CMakeLists.txt"]
REVISION = re.compile(r"rollcd [0-9][^ ()]* \(([^()]*)\)")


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


class Engines:
    """Which revisions have the target engine's source, asked of git once each."""

    def __init__(self, repo, engine):
        self.repo, self.engine, self.known = repo, engine, {}
        if self.commit(engine) is None:
            refuse(f"--engine {engine}: not a commit of the repository {repo}")

    def commit(self, revision):
        result = subprocess.run(["git", "-C", self.repo, "rev-parse", "--verify", "--quiet", f"{revision}^{{commit}}"],
                                capture_output=True, text=True)
        return result.stdout.strip() if result.returncode == 0 else None

    def same_source(self, revision):
        if revision not in self.known:
            # A build from a tree with local changes ("-modified") or without
            # git ("unknown") is no commit at all, so it cannot be vouched for.
            commit = self.commit(revision) if re.fullmatch(r"[0-9a-f]{7,40}", revision) else None
            same = commit is not None and subprocess.run(
                ["git", "-C", self.repo, "diff", "--quiet", self.engine, commit, "--"] + ENGINE_SOURCE,
                capture_output=True).returncode == 0
            self.known[revision] = same
        return self.known[revision]


def revisions_of(case):
    """The engines that ran a finished case: its summary's and its log's."""
    found = set()
    try:
        with open(os.path.join(case, "summary.json")) as f:
            version = json.load(f).get("rollcd_version")
    except (OSError, ValueError):
        return None
    match = REVISION.match(f"rollcd {version}") if isinstance(version, str) else None
    if match is None:
        return None
    found.add(match.group(1))
    try:
        with open(os.path.join(case, "log.txt"), errors="replace") as f:
            for line in f:
                found.update(REVISION.findall(line))
    except OSError:
        pass
    return found


def copy_case(origin, keep, note):
    """A copy made whole beside the target, then swapped in with two renames,
    so that an interruption leaves the old folder, the new one or both, never
    a half copy under the case's name."""
    parent, name = os.path.split(keep)
    staging, old = os.path.join(parent, f".{name}.sharing"), os.path.join(parent, f".{name}.replaced")
    shutil.rmtree(staging, ignore_errors=True)
    try:
        shutil.copytree(origin, staging)
        with open(os.path.join(staging, "shared_from"), "w") as f:
            f.write(note)
    except OSError as error:
        shutil.rmtree(staging, ignore_errors=True)
        refuse(f"{origin}: cannot copy it to {staging}: {error.strerror or error}")
    shutil.rmtree(old, ignore_errors=True)
    if os.path.exists(keep):
        os.rename(keep, old)
    os.rename(staging, keep)
    shutil.rmtree(old, ignore_errors=True)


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
    engines = Engines(args.repo, args.engine)
    target_cases = os.path.join(args.results, "cases")
    shared = 0
    for source in args.sources:
        if os.path.realpath(source) == os.path.realpath(args.results):
            refuse(f"{source}: the study's own results folder")
        engine = engine_of(source)
        if engines.commit(engine) is None:
            refuse(f"{os.path.join(source, 'ENGINE')}: {engine} is not a commit of the repository {args.repo}")
        if not engines.same_source(engine):
            print(f"{source}: skipped: its engine {engine[:7]} differs from {args.engine[:7]} in "
                  f"{', '.join(ENGINE_SOURCE)}")
            continue
        count, left = 0, {}
        source_cases = os.path.join(source, "cases")
        for name in sorted(os.listdir(source_cases) if os.path.isdir(source_cases) else []):
            origin = os.path.join(source_cases, name)
            if name not in wanted or not os.path.isfile(os.path.join(origin, "summary.json")):
                continue
            keep = os.path.join(target_cases, name)
            if os.path.isfile(os.path.join(keep, "summary.json")):
                continue
            if not os.path.isfile(os.path.join(origin, "case.ini")):
                left.setdefault("without a case.ini", []).append(name)
                continue
            if configuration(os.path.join(origin, "case.ini")) != configuration(wanted[name]):
                left.setdefault("with another configuration", []).append(name)
                continue
            revisions = revisions_of(origin)
            if not revisions or not all(engines.same_source(r) for r in revisions):
                left.setdefault("run by another engine", []).append(name)
                continue
            os.makedirs(target_cases, exist_ok=True)
            copy_case(origin, keep,
                      f"{origin}: finished by engine {', '.join(sorted(revisions))} (folder pin {engine}), whose "
                      f"engine source ({', '.join(ENGINE_SOURCE)}) is {args.engine}'s, with the same resolved "
                      "configuration (case.ini)\n")
            count += 1
        shared += count
        print(f"{source}: {count} cases shared"
              + "".join(f"; {len(names)} left {why} ({', '.join(names)})" for why, names in left.items()))
    print(f"share_cases.py: {shared} cases copied into {target_cases}")


if __name__ == "__main__":
    main()

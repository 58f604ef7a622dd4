#!/usr/bin/python3
"""scripts/share_cases.py on synthetic results folders and a throwaway git
repository whose commits differ in the engine source or only beside it.
Run by ctest; standard library and git only."""
import os
import subprocess
import sys
import tempfile

from checks import check, check_refused, finish, write_file as write

SOURCE = os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
SCRIPT = os.path.join(SOURCE, "scripts", "share_cases.py")


def git(repo, *args):
    return subprocess.run(["git", "-C", repo, "-c", "user.name=t", "-c", "user.email=t@t", *args],
                          check=True, capture_output=True, text=True).stdout.strip()


def commit(repo, path, text):
    write(os.path.join(repo, path), text)
    git(repo, "add", "-A")
    git(repo, "commit", "-q", "-m", path)
    return git(repo, "rev-parse", "HEAD")


def case_ini(study, mu_s, lever="sum"):
    return (f"# rollcd sweep: a case of the study {study}\n# rollcd resolved configuration\n\n"
            f"[material]\nmu_s = {mu_s}\nrolling_lever = {lever}\n")


def case(results, name, ini, finished=True, version=None, log_versions=(), with_ini=True):
    folder = os.path.join(results, "cases", name)
    os.makedirs(folder, exist_ok=True)
    if with_ini:
        write(os.path.join(folder, "case.ini"), ini)
    if finished:
        write(os.path.join(folder, "summary.json"),
              '{"from": "%s", "rollcd_version": "0.2.0 (%s)"}\n' % (results, version))
        write(os.path.join(folder, "log.txt"), "".join(
            f"== rollcd sweep: shear {name} (host vm, sweep pid 1, rollcd 0.2.0 ({v})) ==\nprogress\n"
            for v in (log_versions or (version,))))
    else:
        write(os.path.join(folder, "checkpoint.h5"), "partial\n")


def read(path):
    with open(path) as f:
        return f.read()


def main():
    work = tempfile.mkdtemp(prefix="rollcd-share-")
    repo = os.path.join(work, "repo")
    os.makedirs(repo)
    git(repo, "init", "-q")
    engine = commit(repo, "src/law.c", "one\n")
    beside = commit(repo, "docs/STUDY.md", "only the docs move\n")
    header = commit(repo, "include/rollcd/law.h", "a public header\n")  # differs in include/ alone
    other = commit(repo, "src/law.c", "two\n")
    short = {c: c[:12] for c in (engine, beside, header, other)}

    # The target study's cases as its engine would write them.
    emitted = os.path.join(work, "emitted")
    for name, mu_s in (("a", 0.1), ("b", 0.2), ("c", 0.3), ("d", 0.4), ("e", 0.5), ("f", 0.6), ("g", 0.7),
                       ("h", 0.8)):
        write(os.path.join(emitted, "cases", name, "case.ini"), case_ini("map", mu_s))
    target = os.path.join(work, "target")
    write(os.path.join(target, "ENGINE"), engine + "\n")
    case(target, "a", case_ini("map", 0.1), finished=False)  # a checkpoint: gives way to a finished copy
    case(target, "e", case_ini("map", 0.5), version=short[engine])  # finished here: left alone

    same = os.path.join(work, "same")  # another study on an engine with the same source
    write(os.path.join(same, "ENGINE"), beside + "\n")
    b = short[beside]
    case(same, "a", case_ini("mirrored", 0.1), version=b)
    case(same, "b", case_ini("mirrored", 0.2, lever="mean"), version=b)  # another configuration
    case(same, "c", case_ini("mirrored", 0.3), finished=False)  # not finished
    case(same, "d", case_ini("mirrored", 0.4), version=short[other])  # finished before a re-pin, elsewhere
    case(same, "f", case_ini("mirrored", 0.6), version=b, log_versions=(short[header], b))  # a piece elsewhere
    case(same, "g", case_ini("mirrored", 0.7), version=b + "-modified")  # a build with local changes
    case(same, "h", "", version=b, with_ini=False)  # no case.ini to compare
    case(same, "e", case_ini("mirrored", 0.5), version=b)
    case(same, "z", case_ini("mirrored", 0.9), version=b)  # not a case of the target
    changed = os.path.join(work, "changed")  # a study on another engine source, in include/ alone
    write(os.path.join(changed, "ENGINE"), header + "\n")
    case(changed, "d", case_ini("three", 0.4), version=short[header])

    run = [sys.executable, SCRIPT, "--emitted", emitted, "--engine", engine, "--results", target, "--repo", repo]
    result = subprocess.run(run + [same, changed], capture_output=True, text=True)
    check(result.returncode == 0, f"exit 0, got {result.returncode}: {result.stderr}")
    check(f"{same}: 1 cases shared; 1 left with another configuration (b); 3 left run by another engine (d, f, g); "
          "1 left without a case.ini (h)" in result.stdout, f"the same-source study's account: {result.stdout!r}")
    check(f"{changed}: skipped: its engine {header[:7]} differs from {engine[:7]}" in result.stdout,
          f"the other engine skipped: {result.stdout!r}")
    check("share_cases.py: 1 cases copied" in result.stdout, f"the total: {result.stdout!r}")
    cases = os.path.join(target, "cases")
    check(os.path.isfile(os.path.join(cases, "a", "summary.json"))
          and '"from": "%s"' % same in read(os.path.join(cases, "a", "summary.json")),
          "a: the finished copy in place of the checkpoint")
    check(not os.path.exists(os.path.join(cases, "a", "checkpoint.h5")), "a: the checkpoint gone")
    shared_from = read(os.path.join(cases, "a", "shared_from")) if os.path.isfile(
        os.path.join(cases, "a", "shared_from")) else ""
    check(os.path.join(same, "cases", "a") in shared_from and b in shared_from and engine in shared_from,
          f"a: shared_from names the origin and both engines: {shared_from!r}")
    check(read(os.path.join(cases, "a", "case.ini")) == case_ini("mirrored", 0.1), "a: the origin's case.ini kept")
    for name, why in (("b", "another configuration"), ("c", "not finished there"), ("d", "another engine"),
                      ("f", "a piece on another engine"), ("g", "a modified build"), ("h", "no case.ini"),
                      ("z", "not a case of the target")):
        check(not os.path.exists(os.path.join(cases, name)), f"{name}: not shared ({why})")
    check('"from": "%s"' % target in read(os.path.join(cases, "e", "summary.json"))
          and not os.path.exists(os.path.join(cases, "e", "shared_from")), "e: the target's own finished case kept")
    check(not [n for n in os.listdir(cases) if n.startswith(".")], "no staging folder left")

    again = subprocess.run(run + [same], capture_output=True, text=True)
    check(again.returncode == 0 and "share_cases.py: 0 cases copied" in again.stdout,
          f"a second run copies nothing: {again.returncode} {again.stdout!r}")

    missing = os.path.join(work, "no-engine")
    os.makedirs(os.path.join(missing, "cases"))
    check_refused(subprocess.run(run + [missing], capture_output=True, text=True),
                  os.path.join(missing, "ENGINE"), "a study folder without ENGINE")
    unknown = os.path.join(work, "unknown-engine")
    write(os.path.join(unknown, "ENGINE"), "0123456789abcdef0123456789abcdef01234567\n")
    check_refused(subprocess.run(run + [unknown], capture_output=True, text=True),
                  os.path.join(unknown, "ENGINE"), "a study folder whose ENGINE is no commit")
    check_refused(subprocess.run([sys.executable, SCRIPT, "--emitted", emitted, "--engine", "no-such-commit",
                                  "--results", target, "--repo", repo, same], capture_output=True, text=True),
                  "--engine no-such-commit", "an --engine that is no commit")
    check_refused(subprocess.run(run + [target], capture_output=True, text=True), "the study's own results folder",
                  "the target as its own source")
    check_refused(subprocess.run([sys.executable, SCRIPT, "--emitted", os.path.join(work, "none"), "--engine", engine,
                                  "--results", target, "--repo", repo, same], capture_output=True, text=True),
                  os.path.join(work, "none", "cases"), "an emitted folder without cases")
    return finish("test_share_cases_script", work)


if __name__ == "__main__":
    sys.exit(main())

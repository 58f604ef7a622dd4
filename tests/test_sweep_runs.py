"""rollcd sweep, running the tiny study (examples/study_tiny.ini: 2 x 2 cases
of 100 disks, strain 0.1):

  * the local pool (-j 2) gives the reference table;
  * mpirun -n 2 and -n 3 give the same table (root and oversubscription
    allowed here), when rollcd was built with MPI;
  * a sweep killed (SIGKILL, children included) after its first finished
    case, then run again, finishes without rerunning the finished cases and
    ends with the same table;
  * failing cases (one killed as the OOM killer would, one whose folder
    refuses a file) are reported with their error while the others
    complete, the sweep exits 1, and the next run finishes them;
  * the Slurm path: every array task run by its script (--case), then
    --collect, gives the same table and the figures;
  * the run order: on a 3 x 3 grid with -j 1 the cases finish coarse grid
    first (both indices 0 or 2, then the rest, each in grid order).

Tables are compared without wall_time_s and its two parts
(settle_wall_time_s, shear_wall_time_s), the only columns that measure the
machine rather than the run. Run by ctest (ROLLCD_BIN, ROLLCD_SOURCE_DIR,
ROLLCD_HAVE_MPI); Python standard library only.
"""
import csv
import glob
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from checks import check, failures

BIN = os.environ["ROLLCD_BIN"]
SOURCE = os.environ["ROLLCD_SOURCE_DIR"]
HAVE_MPI = os.environ.get("ROLLCD_HAVE_MPI", "0") == "1"
STUDY = os.path.join(SOURCE, "examples", "study_tiny.ini")
TIMING_COLUMNS = {"wall_time_s", "settle_wall_time_s", "shear_wall_time_s"}


def sweep(out, *args, timeout=300):
    started = time.monotonic()
    result = subprocess.run([BIN, "sweep", STUDY, "-o", out, *args], capture_output=True, text=True,
                            timeout=timeout)
    print(f"  rollcd sweep -o {os.path.basename(out)} {' '.join(args)}: exit {result.returncode}, "
          f"{time.monotonic() - started:.1f} s")
    return result


def table(out):
    with open(os.path.join(out, "study.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    for row in rows:
        for column in TIMING_COLUMNS:
            row.pop(column, None)
    return rows


def same_table(out, reference, what):
    rows = table(out)
    if rows == reference:
        return True
    for mine, theirs in zip(rows, reference):
        for key in theirs:
            if mine.get(key) != theirs[key]:
                print(f"  {what}: {theirs['case']}.{key}: {mine.get(key)!r} != {theirs[key]!r}", file=sys.stderr)
                break
    return check(False, f"{what}: the table equals the pool's ({len(rows)} rows vs {len(reference)})")


def case_dirs(out):
    return sorted(glob.glob(os.path.join(out, "cases", "*")))


def summaries(out):
    return {os.path.basename(os.path.dirname(p)): os.stat(p).st_mtime_ns
            for p in glob.glob(os.path.join(out, "cases", "*", "summary.json"))}


def wait_for(condition, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.05)
    return check(False, f"timed out waiting for {what}")


def case_processes(case_name, out):
    """The pids of `rollcd shear OUT/cases/NAME/case.ini` processes: OUT in
    full, so that another run of this test on the machine is left alone."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
        except OSError:
            continue
        if b"shear" in argv and any(a == os.path.join(out, "cases", case_name, "case.ini").encode() for a in argv):
            found.append(int(entry))
    return found


def test_pool(work):
    out = os.path.join(work, "pool")
    result = sweep(out, "-j", "2")
    check(result.returncode == 0, f"pool: exit 0, got {result.returncode}: {result.stderr}")
    # Off a terminal the progress line follows each case as a line.
    progress = [line for line in result.stdout.splitlines() if line.startswith("sweep: ")]
    check(len(progress) == 4 and progress[-1].startswith("sweep: 4/4 done, 0 running, 0 failed, ")
          and "left" in progress[-1], f"pool: a progress line after each case: {progress}")
    rows = table(out)
    check(len(rows) == 4 and all(r["status"] == "done" for r in rows), f"pool: 4 done cases: {rows}")
    check([r["case"] for r in rows] == ["mus0.20_mur0.05_r0", "mus0.20_mur0.10_r0", "mus0.40_mur0.05_r0",
                                        "mus0.40_mur0.10_r0"], "pool: case names and order")
    for column in ["mu_star", "mu_star_error", "k", "k_error", "nu", "nu_star", "xi0", "mu_s_nr", "mu_ns_r_error"]:
        check(column in rows[0] and rows[0][column] != "", f"pool: column {column} filled")
    check(float(rows[3]["mu_star"]) > 0.0, "pool: mu* > 0")
    # Every case names the binary that ran it, as `rollcd --version` does.
    version = subprocess.run([BIN, "--version"], capture_output=True, text=True)
    check(version.returncode == 0 and re.fullmatch(r"rollcd \d+\.\d+\.\d+ \((\w+(-modified)?)\)\n", version.stdout),
          f"--version: 'rollcd X.Y.Z (revision)', got {version.stdout!r}")
    check(all("rollcd " + r["rollcd_version"] + "\n" == version.stdout for r in rows),
          f"pool: rollcd_version of every case is {version.stdout!r}: {[r['rollcd_version'] for r in rows]}")
    for name in ["mu_star_map", "mu_star_cuts", "partial_coefficients", "k_map", "nu_map", "nu_star_map",
                 "xi0_map"]:
        for suffix in [".dat", ".gp", ".png", ".svg"]:
            path = os.path.join(out, "figures", name + suffix)
            check(os.path.exists(path) and os.path.getsize(path) > 0, f"pool: figure {name}{suffix}")
    # Run again: nothing to do, nothing rerun.
    before = summaries(out)
    again = sweep(out, "-j", "2")
    check(again.returncode == 0 and summaries(out) == before, "pool: a finished study is not rerun")
    return rows


def test_mpi(work, reference):
    if not HAVE_MPI:
        print("  mpirun: skipped (rollcd built without MPI)")
        return
    if not shutil.which("mpirun"):
        check(False, "mpirun: rollcd has MPI but mpirun is not installed (Debian: openmpi-bin)")
        return
    # In a sanitizer build, LeakSanitizer reports what MPI_Init allocates
    # and never frees; Open MPI's libraries have no frame pointers and its
    # components are unloaded at MPI_Finalize, so no suppression can name
    # them. The sweep's own code is leak-checked by the runs without MPI.
    env = dict(os.environ, ASAN_OPTIONS=os.environ.get("ASAN_OPTIONS", "") + ":detect_leaks=0")
    for ranks in [2, 3]:
        out = os.path.join(work, f"mpi{ranks}")
        started = time.monotonic()
        result = subprocess.run(["mpirun", "--allow-run-as-root", "--oversubscribe", "-n", str(ranks), BIN, "sweep",
                                 STUDY, "-o", out], capture_output=True, text=True, timeout=300, env=env)
        print(f"  mpirun -n {ranks}: exit {result.returncode}, {time.monotonic() - started:.1f} s")
        check(result.returncode == 0, f"mpirun -n {ranks}: exit 0, got {result.returncode}: {result.stderr[-2000:]}")
        check(f"over {ranks - 1} MPI workers" in result.stdout, f"mpirun -n {ranks}: {ranks - 1} workers")
        same_table(out, reference, f"mpirun -n {ranks}")


def test_kill_and_resume(work, reference):
    out = os.path.join(work, "killed")
    # One case at a time: the kill lands after the first case has finished
    # and while the second runs.
    process = subprocess.Popen([BIN, "sweep", STUDY, "-o", out, "-j", "1"], stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        wait_for(lambda: len(summaries(out)) >= 1, 200, "the first finished case")
        second = os.path.join(out, "cases", "mus0.20_mur0.10_r0")
        wait_for(lambda: os.path.exists(os.path.join(second, "log.txt")), 30, "the second case to start")
        # Past its first checkpoint (output.checkpoint_strain), when it
        # writes one, so that the rerun resumes it.
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and not os.path.exists(os.path.join(second, "checkpoint.h5")):
            time.sleep(0.05)
        time.sleep(0.3)
    finally:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    checkpointed = os.path.exists(os.path.join(second, "checkpoint.h5")) and not os.path.exists(
        os.path.join(second, "summary.json"))
    finished = summaries(out)
    check(1 <= len(finished) < 4, f"killed: some cases finished, not all: {sorted(finished)}")
    rows = table(out)
    check(sum(r["status"] == "done" for r in rows) >= 1, "killed: the table was written after the first case")
    result = sweep(out, "-j", "2")
    check(result.returncode == 0, f"resumed: exit 0, got {result.returncode}: {result.stderr}")
    after = summaries(out)
    for name, mtime in finished.items():
        check(after.get(name) == mtime, f"resumed: {name} (finished before the kill) was not rerun")
        log = open(os.path.join(out, "cases", name, "log.txt")).read()
        check(log.count("== rollcd sweep") == 1, f"resumed: {name} was started once")
    for name in finished:
        check(name not in result.stdout, f"resumed: {name} is not reported as run again")
    log = open(os.path.join(second, "log.txt")).read()
    if checkpointed:
        check("resume mus0.20_mur0.10_r0 from its checkpoint" in log, "resumed: the interrupted case was resumed")
        # The sweep runs a case afresh when `rollcd resume` refuses its
        # checkpoint (or does not exist): the table stays right either way,
        # but checkpoints are written atomically, so a refusal is a bug.
        has_resume = subprocess.run([BIN, "resume", "--help"], capture_output=True).returncode == 0
        refusal = next((l for l in log.splitlines() if l.startswith("rollcd resume")), "")
        check(not has_resume or "resume refused the checkpoint" not in log,
              f"resumed: rollcd resume accepted the checkpoint ({refusal})")
    else:
        print("  note: the interrupted case had no checkpoint yet; it ran from the start")
    same_table(out, reference, "killed and resumed")


def test_failures(work, reference):
    out = os.path.join(work, "failing")
    victim, blocked = "mus0.20_mur0.10_r0", "mus0.40_mur0.05_r0"
    # A folder where the run's time series should go: the shear run fails
    # when it commits timeseries.csv, after the whole run.
    os.makedirs(os.path.join(out, "cases", blocked, "timeseries.csv", "in-the-way"))
    process = subprocess.Popen([BIN, "sweep", STUDY, "-o", out, "-j", "2"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        # The victim dies as under the OOM killer, while it runs: at once,
        # since a case of the tiny study now takes only about 0.4 s (a pause
        # of 0.3 s here let it finish first).
        if wait_for(lambda: case_processes(victim, out), 200, f"{victim} to run"):
            for pid in case_processes(victim, out):
                os.kill(pid, signal.SIGKILL)
        stdout, stderr = process.communicate(timeout=300)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
    check(process.returncode == 1, f"failing: exit 1 when cases failed, got {process.returncode}: {stderr}")
    check(f"{victim} FAILED" in stdout and "killed by signal 9" in stdout, f"failing: the killed case is reported: {stdout}")
    check(f"{blocked} FAILED" in stdout and "exit status" in stdout, f"failing: the blocked case is reported: {stdout}")
    check(f"failed: {victim}: killed by signal 9" in stdout, "failing: the closing list names the killed case")
    rows = {r["case"]: r for r in table(out)}
    check(rows[victim]["status"] == "failed" and "killed by signal 9" in rows[victim]["error"],
          f"failing: table row of {victim}: {rows[victim]['status']} {rows[victim]['error']!r}")
    check(rows[blocked]["status"] == "failed" and rows[blocked]["error"].startswith("exit status"),
          f"failing: table row of {blocked}: {rows[blocked]['status']} {rows[blocked]['error']!r}")
    others = [name for name in rows if name not in (victim, blocked)]
    check(all(rows[n]["status"] == "done" and rows[n]["error"] == "" for n in others), "failing: the others completed")
    # Clear the way: the next run finishes the failed cases, and only them.
    shutil.rmtree(os.path.join(out, "cases", blocked, "timeseries.csv"))
    before = summaries(out)
    result = sweep(out, "-j", "2")
    check(result.returncode == 0, f"failing, rerun: exit 0, got {result.returncode}: {result.stderr}")
    after = summaries(out)
    check(all(after[n] == before[n] for n in before), "failing, rerun: finished cases untouched")
    same_table(out, reference, "failed, then rerun")


def test_slurm(work, reference):
    out = os.path.join(work, "slurm")
    result = sweep(out, "--emit-slurm")
    check(result.returncode == 0, f"slurm: --emit-slurm: {result.stderr}")
    script = os.path.join(out, "sweep.slurm")
    check(subprocess.run(["bash", "-n", script]).returncode == 0, "slurm: the script is valid bash")
    # The array's tasks, two at a time, each as Slurm would start it.
    tasks = []
    for index in range(4):
        env = dict(os.environ, SLURM_ARRAY_TASK_ID=str(index))
        tasks.append(subprocess.Popen(["bash", script], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                      text=True))
        if len(tasks) % 2 == 0:
            for task in tasks[-2:]:
                task.wait(timeout=300)
    for index, task in enumerate(tasks):
        stdout, stderr = task.communicate()
        check(task.returncode == 0 and "done" in stdout, f"slurm: task {index}: {task.returncode} {stderr}")
    again = subprocess.run([BIN, "sweep", STUDY, "-o", out, "--case", "0"], capture_output=True, text=True)
    check(again.returncode == 0 and "finished already" in again.stdout, "slurm: --case on a finished case")
    collected = sweep(out, "--collect")
    check(collected.returncode == 0, f"slurm: --collect: {collected.returncode} {collected.stderr}")
    same_table(out, reference, "slurm --case and --collect")
    check(os.path.exists(os.path.join(out, "figures", "mu_star_map.png")), "slurm: --collect draws the figures")


def sweep_rewritten(work, name, replacements):
    """The tiny study with its text replaced (each replacement must apply),
    swept on one process into work/name; (result, out)."""
    with open(STUDY) as f:
        text = f.read()
    for old, new in replacements:
        check(old in text, f"{name}: study file rewritten ({old!r})")
        text = text.replace(old, new)
    study = os.path.join(work, f"{name}.ini")
    with open(study, "w") as f:
        f.write(text)
    out = os.path.join(work, name)
    result = subprocess.run([BIN, "sweep", study, "-o", out, "-j", "1"], capture_output=True, text=True,
                            timeout=300)
    check(result.returncode == 0, f"{name}: exit 0, got {result.returncode}: {result.stderr}")
    return result, out


def test_pairs(work, reference):
    # Two of the tiny grid's points as study.pairs: only they run, in the
    # order given, with the grid study's results, and the map is drawn.
    result, out = sweep_rewritten(work, "pairs", [("mu_s_list = 0.2, 0.4\nmu_r_list = 0.05, 0.1",
                                                   "pairs = 0.4 0.1, 0.2 0.05")])
    rows = table(out)
    check([r["case"] for r in rows] == ["mus0.20_mur0.05_r0", "mus0.40_mur0.10_r0"],
          f"pairs: study.csv holds the two pairs in grid order: {[r['case'] for r in rows]}")
    finished = [line.split()[1] for line in result.stdout.splitlines() if line.startswith("[") and " done in " in line]
    check(finished == ["mus0.40_mur0.10_r0", "mus0.20_mur0.05_r0"], f"pairs: run in the order given: {finished}")
    by_case = {r["case"]: r for r in reference}
    for row in rows:
        theirs = by_case.get(row["case"], {})
        check(bool(row.get("mu_star")) and all(row.get(key) == theirs.get(key) for key in ("mu_star", "steps", "z", "nu")),
              f"pairs: {row['case']} has the grid study's readings")
    check(os.path.exists(os.path.join(out, "figures", "mu_star_map.png")), "pairs: the map is drawn")


def test_run_order(work):
    # The tiny study's base on a 3 x 3 grid, shorter: only the order counts.
    result, out = sweep_rewritten(work, "order", [("mu_s_list = 0.2, 0.4", "mu_s_list = 0.2, 0.3, 0.4"),
                                                  ("mu_r_list = 0.05, 0.1", "mu_r_list = 0, 0.05, 0.1"),
                                                  ("strain = 0.05", "strain = 0.01")])
    grid = [r["case"] for r in table(out)]  # index order: mu_s outer, mu_r inner
    finished = [line.split()[1] for line in result.stdout.splitlines() if line.startswith("[") and " done in " in line]
    # Level of a grid index: times 2 divides it (0: always); a case takes
    # the lower of its two; higher levels first, grid order within one.
    expected = [grid[k] for k in (0, 2, 6, 8, 1, 3, 4, 5, 7)]
    check(len(grid) == 9 and finished == expected, f"order: coarse grid first: {finished} against {expected}")


def main():
    work = tempfile.mkdtemp(prefix="rollcd-sweep-runs-")
    started = time.monotonic()
    try:
        reference = test_pool(work)
        test_mpi(work, reference)
        test_kill_and_resume(work, reference)
        test_failures(work, reference)
        test_slurm(work, reference)
        test_run_order(work)
        test_pairs(work, reference)
    finally:
        if failures:
            print(f"(work folder kept: {work})", file=sys.stderr)
        else:
            shutil.rmtree(work, ignore_errors=True)
    print(f"test_sweep_runs: {time.monotonic() - started:.0f} s")
    if failures:
        print(f"{len(failures)} checks failed", file=sys.stderr)
        return 1
    print("test_sweep_runs: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())

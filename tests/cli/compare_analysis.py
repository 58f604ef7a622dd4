"""rollcd analyze on a run that stored a snapshot at every measurement must
give the run's own steady-state averages (the snapshots round-trip
exactly, and the same frames fall in the same window)."""
import json
import math
import sys

run = sys.argv[1]
summary = json.load(open(f"{run}/summary.json"))
analysis = json.load(open(f"{run}/analysis.json"))
assert analysis["steady_snapshots"] == summary["steady_snapshots"], (analysis["steady_snapshots"],
                                                                     summary["steady_snapshots"])
for key in ["mu_star", "mu_star_wall", "k", "nu", "nu_star", "z", "z_load", "anisotropy"]:
    assert math.isclose(analysis[key], summary[key], rel_tol=1e-9, abs_tol=1e-12), (key, analysis[key], summary[key])
for key in ["s_nr", "ns_r", "s_r", "ns_nr"]:
    assert math.isclose(analysis["mu_partial"][key], summary["mu_partial"][key], rel_tol=1e-9, abs_tol=1e-12), key
print("analyze reproduces the run's averages over", analysis["steady_snapshots"], "snapshots")

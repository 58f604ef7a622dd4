#!/usr/bin/python3
"""rollcd from Python: a small packing sheared at (mu_s, mu_r) = (0.4, 0.1),
its mu* printed as the run goes and at the end, the force network read as
numpy arrays, then a 2 x 2 map of (mu_s, mu_r) from a loop.

    /usr/bin/python3 examples/python/shear.py [--disks N] [--strain G]

(After `bash scripts/main.sh`, which installs the package; from a build
folder alone: ROLLCD_LIBRARY=build/librollcd.so.0 PYTHONPATH=python.)"""
import argparse

import numpy

import rollcd

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--disks", type=int, default=200)
parser.add_argument("--strain", type=float, default=0.3)
arguments = parser.parse_args()

config = rollcd.Config(set={
    "sample.n_particles": arguments.disks,
    "material.mu_s": 0.4,
    "material.mu_r": 0.1,
    "shear.inertial_number": 5e-3,
    "shear.strain": arguments.strain,
    "output.sample_strain": 0.02,
})
print(f"rollcd {rollcd.__version__} ({rollcd.source_revision}), {config}")
test = rollcd.ShearTest(config)
packing = test.packing
print(f"packing: {packing['disk_count']} disks, <d> = {packing['mean_diameter']:.4f}, "
      f"solid fraction {packing['solid_fraction']:.4f}")
test.run(on_sample=lambda row: print(f"  strain {row['strain']:.3f}  mu* {row['mu_star']:+.4f}  "
                                     f"z {row['z']:.3f}  sweeps {row['sweeps']:.0f}"))
summary = test.summary
print(f"mu* = {summary['mu_star']:.4f} +- {summary['mu_star_error']:.4f}, nu = {summary['nu']:.4f}, "
      f"k = {summary['k']:.3f}, xi0 = {summary['xi0']:.3f} ({summary['xi0_status']})")

# The force network of the final state, as record arrays (no copying per contact).
contacts = test.world.contacts()
between_disks = contacts[(contacts["body_i"] >= 0) & (contacts["body_j"] >= 0)]
carrying = between_disks[between_disks["normal_force"] > 0]
strong = carrying["normal_force"] > carrying["normal_force"].mean()
print(f"{len(carrying)} force-carrying contacts between disks, {strong.mean():.0%} of them strong, "
      f"{numpy.mean(carrying['sliding']):.0%} sliding")
test.close()

# A small map from a Python loop (rollcd sweep runs whole maps on many cores).
for summary in rollcd.study([0.2, 0.4], [0.0, 0.1], config, set={"shear.strain": arguments.strain / 2}):
    print(f"  mu_s = {summary['mu_s']:.1f}, mu_r = {summary['mu_r']:.1f}: mu* = {summary['mu_star']:.4f} "
          f"+- {summary['mu_star_error']:.4f}")

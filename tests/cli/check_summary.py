"""Reads a shear run folder with real parsers: summary.json by json, the
time series by csv, the resolved config by configparser; checks the keys
the issue names and the consistency of the values."""
import configparser
import csv
import json
import math
import sys

run = sys.argv[1]
summary = json.load(open(f"{run}/summary.json"))
required = ["mu_star", "mu_star_wall", "mu_partial", "k", "nu", "nu_star", "z", "z_load", "alpha_n", "beta_n",
            "alpha_t", "beta_t", "alpha_m", "beta_m", "anisotropy", "xi0", "inertial_number", "mean_diameter",
            "n_particles", "strain", "max_overlap", "sweeps_mean", "nonconverged_steps", "wall_time_s", "mu_s",
            "mu_r", "max_disk_speed", "wall_velocity"]
missing = [k for k in required if k not in summary]
assert not missing, f"missing keys {missing}"
# The wall time splits into the packing's settling and the shear.
settle, shear, wall = summary["settle_wall_time_s"], summary["shear_wall_time_s"], summary["wall_time_s"]
assert 0 < settle < wall and 0 < shear < wall, (settle, shear, wall)
assert math.isclose(settle + shear, wall, rel_tol=1e-9), (settle, shear, wall)
# Units: summary.json's object, timeseries_units.csv column for column.
assert summary["units"]["max_overlap"] == "<d>" and summary["units"]["other"] == "1", summary["units"]
assert summary["units"]["sigma_yy"] == summary["units"]["tau"] == "sigma", summary["units"]
units_rows = list(csv.reader(open(f"{run}/timeseries_units.csv")))
series_header = next(csv.reader(open(f"{run}/timeseries.csv")))
assert len(units_rows) == 2 and units_rows[0] == series_header and len(units_rows[1]) == len(series_header), units_rows
assert dict(zip(*units_rows))["sigma_yy"] == "sigma" and dict(zip(*units_rows))["y_wall"] == "d", units_rows
# xi0_status names the case of xi0: 0 exactly when a' was never negative.
assert summary["xi0_status"] in ("crossed", "never negative", "negative throughout"), summary["xi0_status"]
assert (summary["xi0_status"] == "never negative") == (summary["xi0"] == 0), (summary["xi0"], summary["xi0_status"])
# The overlap flag says whether max_overlap passed the bound of 1e-3 <d>.
assert summary["max_overlap_above_bound"] == (summary["max_overlap"] > 1e-3), summary
# The disks next to the top wall move with it; none may pass the runaway limit.
assert summary["wall_velocity"] > 0 and summary["wall_velocity"] <= summary["max_disk_speed"], summary
assert summary["max_disk_speed"] < summary["wall_velocity"] + 10, summary
assert set(summary["mu_partial"]) == {"s_nr", "ns_r", "s_r", "ns_nr"}
# The partial coefficients add up to mu* snapshot by snapshot, hence on average.
partial = sum(summary["mu_partial"].values())
assert math.isclose(partial, summary["mu_star"], rel_tol=1e-6, abs_tol=1e-9), (partial, summary["mu_star"])
assert summary["n_particles"] == int(sys.argv[2])
assert summary["strain"] >= float(sys.argv[3])
assert 0.5 < summary["nu"] < 0.95 and 0 < summary["nu_star"] <= summary["nu"]
rows = list(csv.DictReader(open(f"{run}/timeseries.csv")))
assert len(rows) >= 10, len(rows)
for column in ["strain", "wall_ratio", "mu_star", "volume_over_d2", "y_wall", "z", "sliding_fraction",
               "rolling_fraction", "sweeps", "residual", "max_overlap", "sigma_yy", "mu_s_nr", "mu_ns_r", "mu_s_r",
               "mu_ns_nr", "k", "nu", "nu_star", "z_load", "anisotropy", "signed_anisotropy",
               "load_carrying_fraction"]:
    assert column in rows[0], column
strains = [float(r["strain"]) for r in rows]
# Partial coefficients add up to mu* in every snapshot.
for r in rows:
    parts = sum(float(r[c]) for c in ("mu_s_nr", "mu_ns_r", "mu_s_r", "mu_ns_nr"))
    assert abs(parts - float(r["mu_star"])) < 1e-5, (parts, r["mu_star"])
assert strains == sorted(strains)
config = configparser.ConfigParser()
config.read(f"{run}/config.ini")
assert config["sample"]["n_particles"] == sys.argv[2]
print("summary, time series and config read back:", len(summary), "keys,", len(rows), "rows")

# Snapshots (h5py), their VTK twins and the ParaView index, and the figures.
import glob
import os
import xml.etree.ElementTree as ET

import h5py

snapshots = sorted(glob.glob(f"{run}/snapshots/snapshot_*.h5"))
assert snapshots, "no snapshot"
with h5py.File(snapshots[-1], "r") as f:
    assert f["disks/x"].shape == (int(sys.argv[2]),)
    assert math.isclose(float(f.attrs["strain"]), summary["strain"], rel_tol=1e-9)
for index in ("particles.pvd", "contacts.pvd"):
    files = [d.get("file") for d in ET.parse(f"{run}/{index}").getroot().iter("DataSet")]
    assert len(files) == len(snapshots), (index, files)
    assert all(os.path.getsize(f"{run}/{name}") > 0 for name in files)
for figure in ["strain_series", "displacement_profile", "packing", "load_network", "force_network", "pdf_normal",
               "pdf_tangential", "pdf_torque", "orientation", "force_levels"]:
    for extension in ("png", "svg", "gp", "dat"):
        path = f"{run}/figures/{figure}.{extension}"
        assert os.path.getsize(path) > 0, path
    assert open(f"{run}/figures/{figure}.png", "rb").read(8) == b"\x89PNG\r\n\x1a\n"
print("snapshots, VTK index and figures present:", len(snapshots), "snapshots")

# In the sheared sample the bulk stress tensor agrees with the walls within
# the fluctuations: sigma_yy with the applied pressure, mu* = tau/sigma_yy
# with tau_wall/sigma_wall (three standard errors of each mean).
def agree(a, a_error, b, b_error):
    return abs(a - b) <= 3.0 * math.hypot(a_error, b_error)
assert agree(summary["sigma_yy"], summary["sigma_yy_error"], summary["pressure"], 0.0), \
    (summary["sigma_yy"], summary["sigma_yy_error"])
assert agree(summary["mu_star"], summary["mu_star_error"], summary["mu_star_wall"], summary["mu_star_wall_error"]), \
    (summary["mu_star"], summary["mu_star_wall"])
print("sigma_yy = %.4f +- %.4f (sigma = %g), mu* = %.4f +- %.4f, wall %.4f +- %.4f" % (
    summary["sigma_yy"], summary["sigma_yy_error"], summary["pressure"], summary["mu_star"],
    summary["mu_star_error"], summary["mu_star_wall"], summary["mu_star_wall_error"]))

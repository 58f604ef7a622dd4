#!/usr/bin/env python3
"""Reads a rollcd snapshot with h5py, independently of the C reader.

usage: check_snapshot.py FILE N M [EXPECT ...]

Checks the format attributes, the units (each dataset's "units" attribute,
the root's "units" for the scalar attributes), that every dataset of /disks has N elements
and every dataset of /contacts M, their types, and the contact index range.
Each EXPECT is 'group/name:index=value' (a dataset element) or '@name=value'
(a root attribute); values are compared exactly (floats are given with 17
significant digits, which round-trip). Exit status: 0 pass, 1 fail, 77 when
h5py is not installed (the C test then skips this check)."""
import sys

try:
    import h5py
    import numpy as np
except ImportError as error:
    print(f"check_snapshot.py: skipped: {error}")
    sys.exit(77)

DISK_FIELDS = ["x", "y", "angle", "velocity_x", "velocity_y", "angular_velocity",
               "radius", "mass", "inertia"]
CONTACT_FLOATS = ["normal_x", "normal_y", "point_x", "point_y", "gap",
                  "normal_force", "tangential_force", "rolling_torque"]
FLOAT_ATTRIBUTES = ["time", "strain", "box_width", "mu_s", "mu_r", "wall_mu_s", "wall_mu_r",
                    "bottom_wall_y", "top_wall_y", "top_wall_velocity_x", "top_wall_velocity_y",
                    "top_wall_x_displacement", "bottom_wall_force_x", "bottom_wall_force_y",
                    "top_wall_force_x", "top_wall_force_y"]

failures = []


def fail(text):
    failures.append(text)


def check_dataset(f, path, count, kind):
    if path not in f:
        fail(f"missing {path}")
        return None
    d = f[path]
    if d.shape != (count,):
        fail(f"{path} has shape {d.shape}, expected ({count},)")
    if d.dtype.kind != kind[0] or d.dtype.itemsize != kind[1]:
        fail(f"{path} has dtype {d.dtype}, expected {kind}")
    units = d.attrs.get("units")
    if not isinstance(units, (bytes, str)) or not units:
        fail(f"{path} has no units attribute")
    return d[()]


def parse_value(text):
    try:
        return int(text)
    except ValueError:
        return float(text)


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 1
    name, n, m = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    with h5py.File(name, "r") as f:
        fmt = f.attrs.get("format")
        if isinstance(fmt, bytes):
            fmt = fmt.decode()
        if fmt != "rollcd-snapshot":
            fail(f"format attribute is {fmt!r}")
        if int(f.attrs.get("version", -1)) != 1:
            fail(f"version is {f.attrs.get('version')!r}")
        if int(f.attrs["disk_count"]) != n or int(f.attrs["contact_count"]) != m:
            fail(f"counts are {f.attrs['disk_count']}, {f.attrs['contact_count']}, expected {n}, {m}")
        units = f.attrs.get("units", b"")
        units = units.decode() if isinstance(units, bytes) else units
        named = dict(part.split(": ", 1) for part in units.split("; ") if ": " in part)
        if set(named) != set(FLOAT_ATTRIBUTES):
            fail(f"the file's units attribute names {sorted(named)}")
        if named.get("time") != "d sqrt(rho/sigma)" or named.get("top_wall_force_y") != "sigma d":
            fail(f"units: {units}")
        for a in FLOAT_ATTRIBUTES + ["step"]:
            if a not in f.attrs:
                fail(f"missing attribute {a}")
        for field in DISK_FIELDS:
            check_dataset(f, "disks/" + field, n, ("f", 8))
        radius = f["disks/radius"][()]
        if n and not np.all(radius > 0):
            fail("a radius is not positive")
        bodies = [check_dataset(f, "contacts/" + b, m, ("i", 4)) for b in ("body_i", "body_j")]
        for field in CONTACT_FLOATS:
            check_dataset(f, "contacts/" + field, m, ("f", 8))
        for flag in ("sliding", "rolling"):
            values = check_dataset(f, "contacts/" + flag, m, ("u", 1))
            if values is not None and m and values.max() > 1:
                fail(f"{flag} holds values other than 0 and 1")
        if m and bodies[0] is not None and bodies[1] is not None:
            bi, bj = bodies
            if not (np.all((bi == -1) | ((bi >= 0) & (bi < n))) and np.all((bj == -2) | ((bj >= 0) & (bj < n)))):
                fail("a contact index is out of range")
        for expect in sys.argv[4:]:
            key, _, text = expect.partition("=")
            want = parse_value(text)
            if key.startswith("@"):
                got = f.attrs[key[1:]]
            else:
                path, _, index = key.partition(":")
                got = f[path][int(index)]
            if isinstance(want, float) or isinstance(got, (float, np.floating)):
                same = float(got) == float(want) or (np.isinf(want) and float(got) == want)
            else:
                same = int(got) == want
            if not same:
                fail(f"{key} is {got!r}, expected {want!r}")
    for text in failures:
        print(f"check_snapshot.py: {name}: {text}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

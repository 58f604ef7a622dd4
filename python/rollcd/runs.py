"""Run folders (`rollcd shear -o DIR`, a study's cases/NAME/) read back as
dicts and numpy arrays: config.ini, timeseries.csv, summary.json and the
HDF5 snapshots (docs/LAB.md, "The run folder")."""
import configparser
import csv
import glob
import json
import os

import numpy

__all__ = ["Run", "load_run"]


class Run:
    """A run folder.

    config     config.ini as {section: {key: text}} (the resolved
               configuration; rollcd.Config(run.path + "/config.ini") parses
               and types it)
    series     timeseries.csv as {column: numpy array} (the partial series
               of an unfinished run, timeseries.csv.partial, if that is all
               there is)
    units      {column: unit} from timeseries_units.csv
    summary    summary.json as a dict; None for an unfinished run
    snapshots  the snapshot files, in order; snapshot(k) reads one
    finished   whether summary.json is there"""

    def __init__(self, path):
        self.path = os.fspath(path)
        if not os.path.isdir(self.path):
            raise FileNotFoundError(f"{self.path}: not a folder")
        config_path = os.path.join(self.path, "config.ini")
        if not os.path.exists(config_path):
            raise FileNotFoundError(f"{self.path}: no config.ini, not a rollcd run folder")
        parser = configparser.ConfigParser(inline_comment_prefixes=(";", "#"), interpolation=None)
        parser.read(config_path)
        self.config = {section: dict(parser[section]) for section in parser.sections()}
        self.series = _read_series(self.path)
        self.units = {}
        units_path = os.path.join(self.path, "timeseries_units.csv")
        if os.path.exists(units_path):
            with open(units_path, newline="") as file:
                rows = list(csv.reader(file))
            if len(rows) == 2:
                self.units = dict(zip(rows[0], rows[1]))
        summary_path = os.path.join(self.path, "summary.json")
        self.summary = None
        if os.path.exists(summary_path):
            with open(summary_path) as file:
                self.summary = json.load(file)
        self.finished = self.summary is not None
        self.snapshots = sorted(glob.glob(os.path.join(self.path, "snapshots", "snapshot_*.h5")))

    def snapshot(self, index=-1):
        """Snapshot `index` (default the last) as {"attributes": {...},
        "disks": {field: array}, "contacts": {field: array}}; the fields are
        those of rollcd/snapshot.h (x, y, radius, ..., normal_force, ...)."""
        try:
            import h5py
        except ImportError as error:
            raise ImportError("rollcd: reading snapshots needs h5py (Debian: apt-get install python3-h5py)") from error
        if not self.snapshots:
            raise IndexError(f"{self.path}: no snapshots")
        path = self.snapshots[index]
        with h5py.File(path, "r") as file:
            attributes = {key: _plain(value) for key, value in file.attrs.items()}
            return {"path": path, "attributes": attributes,
                    "disks": {name: numpy.array(data) for name, data in file["disks"].items()},
                    "contacts": {name: numpy.array(data) for name, data in file["contacts"].items()}}

    def __repr__(self):
        state = "finished" if self.finished else "unfinished"
        return f"<rollcd.Run {self.path}: {state}, {len(self.snapshots)} snapshots>"


def _plain(value):
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, numpy.generic):
        return value.item()
    return value


def _read_series(path):
    for name in ("timeseries.csv", "timeseries.csv.partial"):
        series_path = os.path.join(path, name)
        if os.path.exists(series_path):
            with open(series_path, newline="") as file:
                rows = list(csv.reader(file))
            if not rows:
                return {}
            header, data = rows[0], [row for row in rows[1:] if len(row) == len(rows[0])]
            columns = numpy.array(data, dtype=float).reshape(len(data), len(header))
            return {column: columns[:, k].copy() for k, column in enumerate(header)}
    return {}


def load_run(path):
    """The run folder at path as a Run."""
    return Run(path)

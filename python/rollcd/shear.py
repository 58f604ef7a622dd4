"""Shear tests from Python: the lab's in-memory test (rcdShearLab), the
same protocol and measurements as `rollcd shear`, without its files."""
import ctypes
import math

import numpy

from rollcd._library import (Closing, PackingReport, SERIES_COLUMN_COUNT, SUMMARY_VALUE_CAPACITY, SampleCallback,
                             ShearState, SummaryValue, RollcdError, lib, check, status_name)
from rollcd.config import Config
from rollcd.world import World, _record

__all__ = ["ShearTest", "shear", "run_case", "study", "SERIES_COLUMNS", "SERIES_UNITS"]

SERIES_COLUMNS = tuple(lib.rcdShearSeries_Column(k).contents.name.decode() for k in range(SERIES_COLUMN_COUNT))
"""The time series' columns, timeseries.csv's header: strain, wall_ratio, mu_star, ..."""
SERIES_UNITS = {name: lib.rcdShearSeries_Column(k).contents.unit.decode() for k, name in enumerate(SERIES_COLUMNS)}
"""Each column's unit: "1", "d", "<d>^2" or "sigma"."""


class _TestHead(ctypes.Structure):
    """The first members of rcdShearTest."""
    _fields_ = [("packing", PackingReport), ("state", ShearState)]


class ShearTest(Closing):
    """One simple-shear test under constant pressure, as `rollcd shear`
    runs it: building the object builds and settles the packing; run()
    shears it to shear.strain with a measurement every output.sample_strain.

        test = rollcd.ShearTest(rollcd.Config("examples/quick.ini"))
        test.run(on_sample=lambda row: print(row["strain"], row["mu_star"]))
        test.summary["mu_star"], test.series["mu_star"]

    on_sample(row) gets each measurement's row as a dict of the time
    series' columns (SERIES_COLUMNS, the same numbers as timeseries.csv); an
    exception it raises stops the run and comes out of run(). `world` is
    the test's world (the settled packing before run(), the sheared one
    after), valid while the test lives."""

    def __init__(self, config=None):
        config = (config or Config()).copy().validate()
        self.config = config
        definition = lib.rcdConfig_ShearLabDef(ctypes.byref(config.c))
        pointer = ctypes.c_void_p()
        check(lib.rcdShearLab_Create(ctypes.byref(definition), ctypes.byref(pointer)), "building the packing")
        self._lab = pointer
        self.world = World(lib.rcdShearLab_GetWorld(self._lab), owner=self)
        self.series = None
        self.summary = None

    def _head(self):
        return _TestHead.from_address(lib.rcdShearLab_GetTest(self._lab))

    @property
    def packing(self):
        """The packing report: disk_count, mean_diameter, box_width,
        solid_fraction, settle_steps, settled, ..."""
        return _record(self._head().packing)

    @property
    def state(self):
        """The protocol's state: strain, steps, wall_velocity, fault, ..."""
        return _record(self._head().state)

    def run(self, on_sample=None):
        """Shears to the target strain. Returns the summary (a dict with the
        numbers and flags of summary.json: mu_star and mu_star_error, ...,
        xi0, xi0_status, steps, max_overlap, ...)."""
        if not self._lab:
            raise ValueError("ShearTest: used after close()")
        rows = []
        failure = []

        def sample(world, row, user):
            values = dict(zip(SERIES_COLUMNS, row[:SERIES_COLUMN_COUNT]))
            rows.append(tuple(row[:SERIES_COLUMN_COUNT]))
            if on_sample is not None:
                try:
                    on_sample(values)
                except BaseException as error:  # handed back to the caller after the C side stops
                    failure.append(error)
                    return 1
            return 0

        callback = SampleCallback(sample)
        status = lib.rcdShearLab_Run(self._lab, callback, None)
        self.series = {name: numpy.array([r[k] for r in rows]) for k, name in enumerate(SERIES_COLUMNS)}
        if failure:
            raise failure[0]
        if status != 0:
            message = lib.rcdShearLab_GetMessage(self._lab).decode()
            raise RollcdError(f"shear: {message or status_name(status)}", status_name(status))
        values = (SummaryValue * SUMMARY_VALUE_CAPACITY)()
        count = min(lib.rcdShearLab_GetSummary(self._lab, values, SUMMARY_VALUE_CAPACITY), SUMMARY_VALUE_CAPACITY)
        summary = {}
        for value in values[:count]:
            summary[value.name.decode()] = bool(value.value) if value.flag else (
                None if math.isnan(value.value) else value.value)
        for key in ("n_particles", "steps", "nonconverged_steps", "steady_snapshots", "pdf_frames"):
            summary[key] = int(summary[key])
        summary["mu_partial"] = {k: summary[f"mu_{k}"] for k in ("s_nr", "ns_r", "s_r", "ns_nr")}
        summary["xi0_status"] = lib.rcdShearResults_Xi0Status(lib.rcdShearLab_GetResults(self._lab)).decode()
        summary["rollcd_version"] = f"{lib.rcdVersion_String().decode()} ({lib.rcdVersion_SourceRevision().decode()})"
        self.summary = summary
        return summary

    def close(self):
        """Releases the test and its world now (else when the object goes)."""
        if getattr(self, "_lab", None):
            lib.rcdShearLab_Destroy(self._lab)
        self._lab = None
        if getattr(self, "world", None) is not None:
            self.world._pointer = None



lib.rcdShearLab_GetResults.restype = ctypes.c_void_p
lib.rcdShearLab_GetResults.argtypes = [ctypes.c_void_p]
lib.rcdShearResults_Xi0Status.restype = ctypes.c_char_p
lib.rcdShearResults_Xi0Status.argtypes = [ctypes.c_void_p]


def shear(config=None, on_sample=None, set=None):
    """Builds, settles and shears one test; returns the finished ShearTest.
    config: a Config or a path to an INI file; set: overrides as in
    Config(set=...)."""
    if not isinstance(config, Config):
        config = Config(config)
    config = config.copy()
    for key, value in (set or {}).items():
        config.set(key, value)
    test = ShearTest(config)
    test.run(on_sample)
    return test


def run_case(mu_s, mu_r, config=None, set=None):
    """One (mu_s, mu_r) case of a study: the configuration (default: the
    defaults) with material.mu_s and material.mu_r set; returns the summary."""
    overrides = {"material.mu_s": mu_s, "material.mu_r": mu_r}
    overrides.update(set or {})
    test = shear(config, set=overrides)
    summary = test.summary
    test.close()
    return summary


def study(mu_s_values, mu_r_values, config=None, set=None, on_case=None):
    """Every (mu_s, mu_r) of the two lists, one after another in this
    process; returns the list of summaries (on_case(summary) after each).
    For a whole map on many cores use `rollcd sweep`."""
    summaries = []
    for mu_s in mu_s_values:
        for mu_r in mu_r_values:
            summary = run_case(mu_s, mu_r, config, set)
            summaries.append(summary)
            if on_case is not None:
                on_case(summary)
    return summaries

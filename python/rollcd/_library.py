"""The shared library librollcd.so.0 through ctypes: where it is found, the
C structures rollcd's functions take and return, and their prototypes.

The library is looked for, in this order: the file named by the
environment variable ROLLCD_LIBRARY; the one the installation recorded
(_installed.py, written by `cmake --install`); librollcd.so.0 in a build
folder `build/` beside this package's source tree; the system's linker
path (ctypes.util.find_library). The structures mirror include/rollcd/*.h
field for field; tests/test_python_package.py checks them against the
library's defaults and its own record sizes."""
import ctypes
import ctypes.util
import os

__all__ = ["lib", "library_path", "RollcdError", "check", "Closing"]


def _candidates():
    named = os.environ.get("ROLLCD_LIBRARY")
    if named:
        yield named
        return
    try:
        from rollcd import _installed  # written by cmake --install
        yield _installed.LIBRARY
    except ImportError:
        pass
    here = os.path.dirname(os.path.abspath(__file__))
    yield os.path.join(here, "..", "..", "build", "librollcd.so.0")
    found = ctypes.util.find_library("rollcd")
    if found:
        yield found


def _load():
    tried = []
    for path in _candidates():
        if os.path.sep in path and not os.path.exists(path):
            tried.append(path)
            continue
        try:
            return ctypes.CDLL(path), path
        except OSError as error:
            tried.append(f"{path} ({error})")
    raise ImportError("rollcd: librollcd.so.0 not found (tried: " + ", ".join(tried) +
                      "); build it (bash scripts/main.sh installs it) or set ROLLCD_LIBRARY to its path")


lib, library_path = _load()


class RollcdError(Exception):
    """A failure reported by the C library: `status` is rcdStatus's name
    ("invalid argument", "numerical", ...), the message is the C side's one
    line (naming the file, line or key where there is one)."""

    def __init__(self, message, status=None):
        super().__init__(message)
        self.status = status


lib.rcdStatus_String.restype = ctypes.c_char_p
lib.rcdStatus_String.argtypes = [ctypes.c_int]


def status_name(status):
    return lib.rcdStatus_String(status).decode()


def check(status, what, message=None):
    """Raises RollcdError for a status other than RCD_OK (0)."""
    if status != 0:
        detail = message.value.decode(errors="replace") if message is not None and message.value else ""
        # The C message names its file, line or key itself.
        raise RollcdError(detail or f"{what}: {status_name(status)}", status_name(status))


class Closing:
    """An object owning C memory: close() releases it now, a with block at
    its end, garbage collection otherwise."""

    def close(self):
        raise NotImplementedError

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    def __enter__(self):
        return self

    def __exit__(self, *exception):
        self.close()


c_double, c_int, c_bool, c_int64, c_uint64 = ctypes.c_double, ctypes.c_int, ctypes.c_bool, ctypes.c_int64, ctypes.c_uint64


class WorldDef(ctypes.Structure):
    _fields_ = [("box_width", c_double), ("bottom_wall_y", c_double), ("top_wall_y", c_double),
                ("top_wall_enabled", c_bool), ("top_wall_mass", c_double), ("top_wall_velocity_x", c_double),
                ("top_wall_force_y", c_double), ("gravity_x", c_double), ("gravity_y", c_double),
                ("time_step", c_double), ("theta", c_double), ("mu_s", c_double), ("mu_r", c_double),
                ("wall_mu_s", c_double), ("wall_mu_r", c_double), ("alert_distance", c_double),
                ("tolerance", c_double), ("max_sweeps", c_int), ("warm_start", c_bool), ("contact_rule", c_int),
                ("solver_variant", c_int), ("solver_threads", c_int), ("closing_rounds", c_int),
                ("rolling_lever", c_int), ("overlap_relaxation", c_double), ("overlap_slop", c_double)]


class PackingDef(ctypes.Structure):
    _fields_ = [("disk_count", c_int), ("seed", c_uint64), ("d_min", c_double), ("d_max", c_double),
                ("box_width", c_double), ("pressure", c_double), ("top_wall_mass_per_width", c_double),
                ("settle_quench_interval", c_int), ("settle_speed_cap", c_double),
                ("settle_displacement", c_double), ("settle_max_steps", c_int), ("settle_tolerance", c_double),
                ("settle_max_sweeps", c_int), ("settle_time_step", c_double), ("settle_variant", c_int),
                ("settle_progress", ctypes.c_void_p), ("settle_progress_user", ctypes.c_void_p)]


class ShearDef(ctypes.Structure):
    _fields_ = [("inertial_number", c_double), ("strain", c_double), ("pressure", c_double),
                ("mean_diameter", c_double), ("steady_fraction", c_double), ("observe_interval", c_int),
                ("max_speed", c_double), ("max_nonconverged_streak", c_int), ("max_detached_steps", c_int),
                ("observe_every_step", c_bool)]


class ShearLabDef(ctypes.Structure):
    _fields_ = [("packing", PackingDef), ("world", WorldDef), ("shear", ShearDef), ("sample_strain", c_double),
                ("pdf_strain", c_double)]


CONFIG_KEY_CAPACITY = 64
STUDY_LIST_CAPACITY = 1000


class StudyList(ctypes.Structure):
    _fields_ = [("count", c_int), ("values", c_double * STUDY_LIST_CAPACITY)]


class StudyConfig(ctypes.Structure):
    _fields_ = [("present", c_bool), ("name", ctypes.c_char * 64)] + [
        (name, c_double) for name in ("mu_s_from", "mu_s_to", "mu_s_step", "mu_r_from", "mu_r_to", "mu_r_step")] + [
        ("mu_s_list", StudyList), ("mu_r_list", StudyList), ("pairs", StudyList), ("mirror", c_int),
        ("replicas", c_int), ("seed_stride", c_uint64),
        ("figure_mu_s", c_double), ("figure_mu_r", c_double)]


class Config(ctypes.Structure):
    _fields_ = [("packing", PackingDef), ("world", WorldDef), ("shear", ShearDef), ("sample_strain", c_double),
                ("snapshot_strain", c_double), ("pdf_strain", c_double), ("checkpoint_strain", c_double),
                ("checkpoint_seconds", c_double), ("progress_seconds", c_double), ("preset", ctypes.c_char * 32),
                ("study", StudyConfig), ("origin_line", c_int * CONFIG_KEY_CAPACITY),
                ("origin_file", ctypes.c_char * 256)]


class PackingReport(ctypes.Structure):
    _fields_ = [("disk_count", c_int), ("mean_diameter", c_double), ("box_width", c_double),
                ("deposited_height", c_double), ("initial_solid_fraction", c_double), ("solid_fraction", c_double),
                ("settle_steps", c_int), ("settle_nonconverged_steps", c_int64), ("settled", c_bool)]


class StepStats(ctypes.Structure):
    _fields_ = [("sweeps", c_int), ("contact_rounds", c_int), ("converged", c_bool), ("change", c_double),
                ("residual", c_double), ("contact_count", c_int), ("candidate_count", c_int),
                ("broad_phase_rebuilt", c_bool), ("max_overlap", c_double)] + [
                   (name, c_double) for name in ("broad_phase_seconds", "solver_seconds", "detect_seconds",
                                                 "build_seconds", "solve_seconds", "closing_seconds",
                                                 "residual_seconds", "integrate_seconds")]


class Counters(ctypes.Structure):
    _fields_ = [(name, c_int64) for name in ("steps", "nonconverged_steps", "sweeps", "broad_phase_rebuilds",
                                             "contact_updates")]


class WallState(ctypes.Structure):
    _fields_ = [(name, c_double) for name in ("top_y", "top_velocity_y", "top_x_displacement", "top_velocity_x",
                                              "bottom_y", "bottom_force_x", "bottom_force_y", "top_force_x",
                                              "top_force_y")]


class DiskDef(ctypes.Structure):
    _fields_ = [(name, c_double) for name in ("x", "y", "angle", "velocity_x", "velocity_y", "angular_velocity",
                                              "radius", "density")]


class DiskState(ctypes.Structure):
    _fields_ = [(name, c_double) for name in ("x", "y", "angle", "velocity_x", "velocity_y", "angular_velocity",
                                              "radius", "mass", "inertia")]


class ContactData(ctypes.Structure):
    _fields_ = [("body_i", c_int), ("body_j", c_int)] + [
        (name, c_double) for name in ("normal_x", "normal_y", "point_x", "point_y", "gap", "normal_force",
                                      "tangential_force", "rolling_torque")] + [("sliding", c_bool),
                                                                                ("rolling", c_bool)]


class ShearState(ctypes.Structure):
    _fields_ = [("wall_velocity", c_double), ("initial_height", c_double), ("strain", c_double), ("steps", c_int64),
                ("steady_steps", c_int64), ("ratio_sum", c_double), ("rate_sum", c_double),
                ("height_sum", c_double), ("max_overlap", c_double), ("max_residual", c_double),
                ("max_disk_speed", c_double), ("sweeps_at_start", c_int64), ("nonconverged_at_start", c_int64),
                ("nonconverged_streak", c_int64), ("detached_streak", c_int64), ("closing_rounds", c_int64),
                ("fault", c_int), ("fault_value", c_double), ("fault_limit", c_double)]


class SeriesColumn(ctypes.Structure):
    _fields_ = [("name", ctypes.c_char_p), ("unit", ctypes.c_char_p), ("format", ctypes.c_char_p)]


class SummaryValue(ctypes.Structure):
    _fields_ = [("name", ctypes.c_char_p), ("value", c_double), ("flag", c_bool)]


SERIES_COLUMN_COUNT = 23
SUMMARY_VALUE_CAPACITY = 96
SampleCallback = ctypes.CFUNCTYPE(c_int, ctypes.c_void_p, ctypes.POINTER(c_double), ctypes.c_void_p)

_P = ctypes.POINTER
_voidp, _charp, _size = ctypes.c_void_p, ctypes.c_char_p, ctypes.c_size_t
_prototypes = {
    "rcdVersion_String": (_charp, []),
    "rcdVersion_SourceRevision": (_charp, []),
    "rcdSolverVariant_String": (_charp, [c_int]),
    "rcdShearFault_String": (_charp, [c_int]),
    "rcdDefaultWorldDef": (WorldDef, []),
    "rcdDefaultPackingDef": (PackingDef, []),
    "rcdDefaultShearDef": (ShearDef, []),
    "rcdDefaultShearLabDef": (ShearLabDef, []),
    "rcdDefaultConfig": (Config, []),
    "rcdConfig_ApplyPreset": (c_int, [_P(Config), _charp, _charp, _size]),
    "rcdConfig_LoadFile": (c_int, [_P(Config), _charp, _charp, _size]),
    "rcdConfig_LoadString": (c_int, [_P(Config), _charp, _size, _charp, _charp, _charp, _size]),
    "rcdConfig_Set": (c_int, [_P(Config), _charp, _charp, _size]),
    "rcdConfig_Validate": (c_int, [_P(Config), _charp, _size]),
    "rcdConfig_Print": (c_int, [_P(Config), _voidp]),
    "rcdConfig_ShearLabDef": (ShearLabDef, [_P(Config)]),
    "rcdWorld_Create": (c_int, [_P(WorldDef), _P(_voidp)]),
    "rcdWorld_Destroy": (None, [_voidp]),
    "rcdWorld_AddDisk": (c_int, [_voidp, _P(DiskDef), _P(c_int)]),
    "rcdDefaultDiskDef": (DiskDef, []),
    "rcdWorld_Step": (c_int, [_voidp, _P(StepStats)]),
    "rcdWorld_GetCounters": (Counters, [_voidp]),
    "rcdWorld_GetDiskCount": (c_int, [_voidp]),
    "rcdWorld_GetDef": (_P(WorldDef), [_voidp]),
    "rcdWorld_GetTime": (c_double, [_voidp]),
    "rcdWorld_GetDisks": (c_int, [_voidp, c_int, c_int, _voidp]),
    "rcdWorld_GetContactCount": (c_int, [_voidp]),
    "rcdWorld_GetContacts": (c_int, [_voidp, c_int, c_int, _voidp]),
    "rcdWorld_GetWallState": (WallState, [_voidp]),
    "rcdPacking_Create": (c_int, [_P(PackingDef), WorldDef, _P(_voidp), _P(PackingReport)]),
    "rcdShearLab_Create": (c_int, [_P(ShearLabDef), _P(_voidp)]),
    "rcdShearLab_Run": (c_int, [_voidp, SampleCallback, _voidp]),
    "rcdShearLab_GetWorld": (_voidp, [_voidp]),
    "rcdShearLab_GetSummary": (c_int, [_voidp, _P(SummaryValue), c_int]),
    "rcdShearLab_GetMessage": (_charp, [_voidp]),
    "rcdShearLab_Destroy": (None, [_voidp]),
    "rcdShearSeries_Column": (_P(SeriesColumn), [c_int]),
}
for _name, (_restype, _argtypes) in _prototypes.items():
    _function = getattr(lib, _name)
    _function.restype = _restype
    _function.argtypes = _argtypes

# The packing report is the first member of the test (rcdShearTest); its
# state follows it.
lib.rcdShearLab_GetTest.restype = ctypes.c_void_p
lib.rcdShearLab_GetTest.argtypes = [ctypes.c_void_p]

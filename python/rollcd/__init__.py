"""rollcd from Python: contact dynamics of rigid disks with sliding friction
and rolling resistance, over the shared library librollcd (ctypes).

    import rollcd
    test = rollcd.shear("examples/quick.ini", set={"shear.strain": 0.3})
    print(test.summary["mu_star"], test.summary["mu_star_error"])
    disks = test.world.disks()          # numpy record array: x, y, radius, ...
    contacts = test.world.contacts()    # body_i, body_j, normal_force, ...
    run = rollcd.load_run("out/main")   # a run folder of the rollcd command

Configurations (Config) are the command's INI files and --set overrides,
checked by the C library; its errors are RollcdError with the C message.
Needs numpy (Debian: python3-numpy); snapshots need h5py (python3-h5py).
Example: examples/python/shear.py."""
try:
    import numpy  # noqa: F401
except ImportError as error:  # the one missing piece named, not an ImportError deep inside
    raise ImportError("rollcd needs numpy: apt-get install python3-numpy (and run Debian's /usr/bin/python3)") \
        from error

from rollcd._library import RollcdError, lib, library_path
from rollcd.config import Config
from rollcd.world import BOTTOM_WALL, CONTACT_DTYPE, DISK_DTYPE, TOP_WALL, World, build_packing
from rollcd.shear import SERIES_COLUMNS, SERIES_UNITS, ShearTest, run_case, shear, study
from rollcd.runs import Run, load_run

__version__ = lib.rcdVersion_String().decode()
"""The library's release, "MAJOR.MINOR.PATCH"."""
source_revision = lib.rcdVersion_SourceRevision().decode()
"""The git revision the library was built from ("-modified" with local changes)."""

__all__ = ["__version__", "source_revision", "library_path", "RollcdError", "Config", "World", "build_packing",
           "DISK_DTYPE", "CONTACT_DTYPE", "BOTTOM_WALL", "TOP_WALL", "ShearTest", "shear", "run_case", "study",
           "SERIES_COLUMNS", "SERIES_UNITS", "Run", "load_run"]

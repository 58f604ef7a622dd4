"""Worlds (rcdWorld): disks between two walls, stepped by the engine, and
their bodies and contacts as numpy arrays."""
import ctypes

import numpy

from rollcd._library import (Closing, ContactData, DiskState, PackingReport, StepStats, lib, check)

__all__ = ["World", "build_packing", "DISK_DTYPE", "CONTACT_DTYPE", "BOTTOM_WALL", "TOP_WALL"]

BOTTOM_WALL, TOP_WALL = -1, -2


def _dtype(structure):
    """The numpy record type laid out as the C structure is (align=True
    follows the C compiler's padding; the sizes are checked below)."""
    kinds = {ctypes.c_double: "f8", ctypes.c_int: "i4", ctypes.c_bool: "?"}
    dtype = numpy.dtype([(name, kinds[kind]) for name, kind in structure._fields_], align=True)
    if dtype.itemsize != ctypes.sizeof(structure):
        raise ImportError(f"rollcd: {structure.__name__} is {ctypes.sizeof(structure)} bytes in C, "
                          f"{dtype.itemsize} as a numpy record")
    return dtype


DISK_DTYPE = _dtype(DiskState)
"""One disk (rcdDiskState): x, y, angle, velocity_x, velocity_y,
angular_velocity, radius, mass, inertia."""
CONTACT_DTYPE = _dtype(ContactData)
"""One enforced contact (rcdContactData): body_i, body_j (disk indices, or
BOTTOM_WALL / TOP_WALL), normal_x, normal_y, point_x, point_y, gap,
normal_force, tangential_force, rolling_torque, sliding, rolling."""


def _record(structure):
    return {name: getattr(structure, name) for name, _ in structure._fields_}


class World(Closing):
    """An engine world. Made by build_packing (a settled packing), by
    World.create (an empty box), or lent by a ShearTest (world of the test;
    it lives as long as the test does).

    Bodies and contacts come as numpy record arrays that the C library
    writes in one call each, into memory numpy owns (no per-element copy):
    world.disks()["x"], world.contacts()["normal_force"]."""

    def __init__(self, pointer, owner=None):
        if not pointer:
            raise ValueError("World: a null world")
        self._pointer = ctypes.c_void_p(pointer)
        self._owner = owner  # None: this object destroys the world

    @classmethod
    def create(cls, **fields):
        """An empty world from rcdDefaultWorldDef() with these fields
        changed (box_width=20, mu_s=0.4, top_wall_force_y=-20, ...)."""
        definition = lib.rcdDefaultWorldDef()
        for name, value in fields.items():
            if not hasattr(definition, name):
                raise TypeError(f"World.create: no field {name!r} in rcdWorldDef")
            setattr(definition, name, value)
        pointer = ctypes.c_void_p()
        check(lib.rcdWorld_Create(ctypes.byref(definition), ctypes.byref(pointer)), "rcdWorld_Create")
        return cls(pointer.value)

    def close(self):
        """Destroys the world now (else when the object goes)."""
        if self._owner is None and self._pointer:
            lib.rcdWorld_Destroy(self._pointer)
        self._pointer = None


    @property
    def pointer(self):
        if not self._pointer:
            raise ValueError("World: used after close()")
        return self._pointer

    def add_disk(self, x, y, radius, density=1.0, **fields):
        """Appends a disk; returns its index."""
        disk = lib.rcdDefaultDiskDef()
        disk.x, disk.y, disk.radius, disk.density = x, y, radius, density
        for name, value in fields.items():
            setattr(disk, name, value)
        index = ctypes.c_int()
        check(lib.rcdWorld_AddDisk(self.pointer, ctypes.byref(disk), ctypes.byref(index)), "rcdWorld_AddDisk")
        return index.value

    def step(self, count=1):
        """Advances count time steps; returns the last step's statistics
        (sweeps, converged, residual, contact_count, max_overlap, ...)."""
        stats = StepStats()
        for _ in range(count):
            check(lib.rcdWorld_Step(self.pointer, ctypes.byref(stats)), "rcdWorld_Step")
        return _record(stats)

    @property
    def disk_count(self):
        return lib.rcdWorld_GetDiskCount(self.pointer)

    @property
    def time(self):
        return lib.rcdWorld_GetTime(self.pointer)

    @property
    def definition(self):
        """The world's rcdWorldDef as a dict (box_width, time_step, mu_s, ...)."""
        return _record(lib.rcdWorld_GetDef(self.pointer).contents)

    def disks(self, out=None):
        """Every disk as a DISK_DTYPE record array; out: an array of that
        type and length to fill instead of a new one."""
        n = self.disk_count
        if out is None:
            out = numpy.empty(n, dtype=DISK_DTYPE)
        elif out.dtype != DISK_DTYPE or out.shape != (n,) or not out.flags.c_contiguous:
            raise ValueError(f"disks(out=): a contiguous array of {n} DISK_DTYPE records")
        lib.rcdWorld_GetDisks(self.pointer, 0, n, out.ctypes.data_as(ctypes.c_void_p))
        return out

    def contacts(self):
        """The enforced contacts of the last step as a CONTACT_DTYPE record
        array (forces are impulses over the time step)."""
        n = lib.rcdWorld_GetContactCount(self.pointer)
        out = numpy.empty(n, dtype=CONTACT_DTYPE)
        lib.rcdWorld_GetContacts(self.pointer, 0, n, out.ctypes.data_as(ctypes.c_void_p))
        return out

    def walls(self):
        """The walls' positions, velocities and the forces the disks exert on them."""
        return _record(lib.rcdWorld_GetWallState(self.pointer))

    def counters(self):
        """Steps, sweeps, non-converged steps, broad-phase rebuilds, contact updates so far."""
        return _record(lib.rcdWorld_GetCounters(self.pointer))


def build_packing(config):
    """A packing built and settled under the configuration's pressure (its
    [sample] keys, with its solver settings and coefficients): returns
    (World, report), the report a dict (disk_count, mean_diameter,
    box_width, solid_fraction, settle_steps, settled, ...)."""
    pointer = ctypes.c_void_p()
    report = PackingReport()
    check(lib.rcdPacking_Create(ctypes.byref(config.c.packing), config.c.world, ctypes.byref(pointer),
                                ctypes.byref(report)), "building the packing")
    return World(pointer.value), _record(report)

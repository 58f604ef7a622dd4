#!/usr/bin/env python3
"""Reads rollcd VTK output with VTK's own XML reader (python3-vtk9).

usage: check_vtk.py JOB [-- JOB ...], each JOB one of
  particles FILE N NAMES [EXPECT ...]
  contacts FILE M MAX_LENGTH NAMES [EXPECT ...]
  pvd FILE [TIME ...]

NAMES is the comma-separated set of point (particles) or cell (contacts)
arrays the file must hold, no more, no less. particles: N points and N
vertex cells; contacts: 2 M points, M line cells, each no longer than
MAX_LENGTH. EXPECT is 'P:array:index:component=value' (point data),
'C:array:index:component=value' (cell data) or 'X:index:component=value'
(point coordinates), compared exactly. pvd: a collection whose DataSets
carry the given timesteps in order, each file existing (relative to the
.pvd's folder) and readable as PolyData. Exit status: 0 pass, 1 fail,
77 when VTK's Python bindings are not installed."""
import math
import os
import sys
import xml.etree.ElementTree as ET

try:
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
except ImportError as error:
    print(f"check_vtk.py: skipped: {error}")
    sys.exit(77)

failures = []


def fail(text):
    failures.append(text)


class ErrorObserver:
    def __init__(self):
        self.errors = []

    def __call__(self, caller, event):
        self.errors.append(event)


def read_polydata(name):
    reader = vtkXMLPolyDataReader()
    observer = ErrorObserver()
    reader.AddObserver("ErrorEvent", observer)
    reader.GetExecutive().AddObserver("ErrorEvent", observer)
    if not reader.CanReadFile(name):
        fail(f"{name}: vtkXMLPolyDataReader cannot read it")
        return None
    reader.SetFileName(name)
    reader.Update()
    if observer.errors:
        fail(f"{name}: reader reported errors")
        return None
    return reader.GetOutput()


def array_names(data):
    return {data.GetArrayName(k) for k in range(data.GetNumberOfArrays())}


def check_names(kind, data, names):
    want = set(names.split(",")) if names else set()
    got = array_names(data)
    if got != want:
        fail(f"{kind} arrays are {sorted(got)}, expected {sorted(want)}")


def check_expectations(poly, expectations):
    for expect in expectations:
        key, _, text = expect.partition("=")
        want = float(text)
        parts = key.split(":")
        try:
            if parts[0] == "X":
                got = poly.GetPoint(int(parts[1]))[int(parts[2])]
            else:
                data = poly.GetPointData() if parts[0] == "P" else poly.GetCellData()
                array = data.GetArray(parts[1])
                if array is None:
                    fail(f"{key}: no such array")
                    continue
                got = array.GetComponent(int(parts[2]), int(parts[3]))
        except (IndexError, ValueError) as error:
            fail(f"{key}: bad expectation ({error})")
            continue
        if got != want:
            fail(f"{key} is {got!r}, expected {want!r}")


def particles(args):
    name, n, names = args[0], int(args[1]), args[2]
    poly = read_polydata(name)
    if poly is None:
        return
    if poly.GetNumberOfPoints() != n or poly.GetNumberOfCells() != n or poly.GetNumberOfVerts() != n:
        fail(f"{poly.GetNumberOfPoints()} points, {poly.GetNumberOfCells()} cells, expected {n} of each")
    data = poly.GetPointData()
    check_names("point", data, names)
    velocity = data.GetArray("velocity")
    if velocity is not None and velocity.GetNumberOfComponents() != 3:
        fail("velocity does not have 3 components")
    for k in range(data.GetNumberOfArrays()):
        if data.GetArray(k).GetNumberOfTuples() != n:
            fail(f"point array {data.GetArrayName(k)} has {data.GetArray(k).GetNumberOfTuples()} tuples")
    check_expectations(poly, args[3:])


def contacts(args):
    name, m, max_length, names = args[0], int(args[1]), float(args[2]), args[3]
    poly = read_polydata(name)
    if poly is None:
        return
    if poly.GetNumberOfPoints() != 2 * m or poly.GetNumberOfCells() != m or poly.GetNumberOfLines() != m:
        fail(f"{poly.GetNumberOfPoints()} points, {poly.GetNumberOfLines()} lines, expected {2 * m}, {m}")
    data = poly.GetCellData()
    check_names("cell", data, names)
    for k in range(data.GetNumberOfArrays()):
        if data.GetArray(k).GetNumberOfTuples() != m:
            fail(f"cell array {data.GetArrayName(k)} has {data.GetArray(k).GetNumberOfTuples()} tuples")
    longest = 0.0
    for c in range(poly.GetNumberOfCells()):
        cell = poly.GetCell(c)
        if cell.GetNumberOfPoints() != 2:
            fail(f"cell {c} has {cell.GetNumberOfPoints()} points")
            continue
        a = poly.GetPoint(cell.GetPointId(0))
        b = poly.GetPoint(cell.GetPointId(1))
        longest = max(longest, math.dist(a, b))
    if longest > max_length:
        fail(f"the longest line is {longest}, more than {max_length}")
    check_expectations(poly, args[4:])


def pvd(args):
    name, times = args[0], [float(t) for t in args[1:]]
    try:
        # ParaView's reader; plain VTK does not ship it, hence the fallback.
        from vtkmodules.vtkIOXML import vtkPVDReader  # type: ignore
    except ImportError:
        vtkPVDReader = None
    root = ET.parse(name).getroot()
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        fail(f"root is <{root.tag} type={root.get('type')!r}>, not a VTK collection")
        return
    collection = root.find("Collection")
    sets = [] if collection is None else collection.findall("DataSet")
    got = [float(s.get("timestep")) for s in sets]
    if got != times:
        fail(f"timesteps are {got}, expected {times}")
    folder = os.path.dirname(os.path.abspath(name))
    for s in sets:
        path = os.path.join(folder, s.get("file"))
        if not os.path.isfile(path):
            fail(f"{s.get('file')} does not exist")
        elif read_polydata(path) is None:
            fail(f"{s.get('file')} cannot be read")
    if vtkPVDReader is not None:
        reader = vtkPVDReader()
        reader.SetFileName(name)
        reader.Update()
        if reader.GetNumberOfTimeSteps() != len(times):
            fail(f"vtkPVDReader sees {reader.GetNumberOfTimeSteps()} time steps")


def main():
    jobs, job = [], []
    for arg in sys.argv[1:]:
        if arg == "--":
            jobs.append(job)
            job = []
        else:
            job.append(arg)
    jobs.append(job)
    status = 0
    for job in jobs:
        if len(job) < 2 or job[0] not in ("particles", "contacts", "pvd"):
            print(__doc__)
            return 1
        failures.clear()
        {"particles": particles, "contacts": contacts, "pvd": pvd}[job[0]](job[1:])
        for text in failures:
            print(f"check_vtk.py: {job[1]}: {text}")
        if failures:
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())

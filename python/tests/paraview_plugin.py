"""The ParaView plugin against `tviv project`: run by pvpython (ctest `paraview_plugin`).

Each case runs the plugin (through paraview.simple as a loaded plugin, or as a plain VTK
algorithm) and `tviv project` on the same input, reads the command's .vtu back with VTK and
compares: cell count, points, connectivity, every point and cell array of the file (by name), and
the class histogram of `--json` against the plugin's field data and table. Nothing is expected
from a stored result: the command is the reference. The comparison is shown to fail on a wrong
alpha, a dropped time step and a step range the input does not have.

Exit 0: passed; 1: a difference; 77: skipped (not pvpython, or TVIV_BIN unset). The shared data
case is skipped with a message when TVIV_DATA_DIR has no viscous-fingers steps.
"""
import json
import os
import pathlib
import runpy
import shutil
import subprocess
import sys
import tempfile
import time

try:
    import paraview  # noqa: F401  (Debian python3-paraview: pvpython)
except ImportError:
    print("paraview_plugin: skipped: no ParaView Python here (run with pvpython; Debian "
          "python3-paraview)")
    sys.exit(77)

# Not in python/paraview/ beside the plugin: ParaView loads every .py of a PV_PLUGIN_PATH folder
# as a plugin. Not named test_*.py: pytest (python_pytest) would collect it.
HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "paraview"))
import numpy as np  # noqa: E402
import tviv_paraview_plugin as plugin  # noqa: E402  (adds inspect.getargspec for ParaView 5.11)
from paraview import servermanager  # noqa: E402
from paraview import simple  # noqa: E402
from paraview.modules.vtkPVVTKExtensionsIOCore import vtkPVDReader  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader  # noqa: E402

TVIV = os.environ.get("TVIV_BIN", "")
if not TVIV or not os.path.exists(TVIV):
    print("paraview_plugin: skipped: TVIV_BIN (the tviv program) is not set: run through ctest")
    sys.exit(77)


def tviv(*args):
    p = subprocess.run([TVIV, *args], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"tviv {' '.join(args)}: exit {p.returncode}: {p.stderr.strip()}")
    return p.stdout


def cli_project(data, alpha, beta, out, *extra):
    """`tviv project` of data: (the .vtu read back, the --json report)."""
    report = json.loads(tviv("project", "--data", str(data), "--alpha", repr(alpha), "--beta",
                             repr(beta), "-o", str(out), "--no-validate", "--quiet", "--json",
                             *extra))
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(out))
    reader.Update()
    return reader.GetOutput(), report


def arrays(attributes):
    return {attributes.GetArrayName(i): vtk_to_numpy(attributes.GetArray(i))
            for i in range(attributes.GetNumberOfArrays()) if attributes.GetArray(i) is not None}


def histogram(grid):
    field = grid.GetFieldData()
    names = field.GetAbstractArray("class_name")
    counts = field.GetArray("class_histogram")
    if names is None or counts is None:
        return None
    return {names.GetValue(i): int(counts.GetValue(i)) for i in range(names.GetNumberOfValues())}


def differences(ours, theirs, report):
    """What differs between the plugin's grid and the command's file (empty: nothing)."""
    out = []
    if ours.GetNumberOfCells() != theirs.GetNumberOfCells():
        return [f"cells {ours.GetNumberOfCells()} vs the command's {theirs.GetNumberOfCells()}"]
    if ours.GetNumberOfPoints() != theirs.GetNumberOfPoints():
        return [f"points {ours.GetNumberOfPoints()} vs the command's {theirs.GetNumberOfPoints()}"]
    if ours.GetNumberOfCells() == 0:
        return ["no cells (an empty interval is no test)"]
    if not np.array_equal(vtk_to_numpy(ours.GetPoints().GetData()),
                          vtk_to_numpy(theirs.GetPoints().GetData())):
        out.append("point coordinates")
    for what, a, b in (("connectivity", ours.GetCells().GetConnectivityArray(),
                        theirs.GetCells().GetConnectivityArray()),
                       ("offsets", ours.GetCells().GetOffsetsArray(), theirs.GetCells().GetOffsetsArray()),
                       ("cell types", ours.GetCellTypesArray(), theirs.GetCellTypesArray())):
        if not np.array_equal(vtk_to_numpy(a), vtk_to_numpy(b)):
            out.append(what)
    for kind, mine, file in (("point", arrays(ours.GetPointData()), arrays(theirs.GetPointData())),
                             ("cell", arrays(ours.GetCellData()), arrays(theirs.GetCellData()))):
        if set(mine) != set(file):
            out.append(f"{kind} arrays {sorted(mine)} vs the command's {sorted(file)}")
        for name in sorted(set(mine) & set(file)):
            # Compared in the file's type: the file may store an integer array as Float32
            # (source_simplex), so equal means "what the file can hold of the plugin's values".
            if not np.array_equal(mine[name].astype(file[name].dtype), file[name]):
                differing = mine[name].astype(file[name].dtype) != file[name]
                out.append(f"{kind} array {name}: {np.count_nonzero(differing)} values differ")
                if name == "class":  # an encoding change shows as pairs (plugin value, file value)
                    pairs = np.unique(np.stack([mine[name][differing].astype(np.float64),
                                                file[name][differing].astype(np.float64)]), axis=1)
                    out.append("class (plugin, command) pairs: " +
                               ", ".join(f"({a:g}, {b:g})" for a, b in pairs.T[:8]))
    if histogram(ours) != report["class_histogram"]:
        out.append(f"class histogram {histogram(ours)} vs the command's {report['class_histogram']}")
    return out


failures = []
timings = []


def cpu_seconds():
    """CPU time of this process and the finished `tviv` runs (the test's cost on a loaded machine)."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def check(name, found, expect_equal=True):
    ok = (not found) if expect_equal else bool(found)
    status = "ok" if ok else "FAIL"
    detail = "equal" if not found else "; ".join(found)
    print(f"{status:4} {name}: {detail} [cpu {cpu_seconds():.1f} s]")
    if not ok:
        failures.append(name)


def fetch(proxy, port=0):
    proxy.UpdatePipeline()
    return servermanager.Fetch(proxy, idx=port)


def table_histogram(table):
    names, counts = table.GetColumnByName("class_name"), table.GetColumnByName("class_histogram")
    return {names.GetValue(i): int(counts.GetValue(i)) for i in range(table.GetNumberOfRows())}


plugin.load(globals())  # tvivProject, tvivProjectSeries
work = pathlib.Path(tempfile.mkdtemp(prefix="tviv-paraview-"))

# 1. Synthetic series written as .pvd by `tviv synth` (no data needed): a regular grid of three
#    steps (two pairs: the pairs' order matters), a curvilinear and a tetrahedral grid.
for field, steps, alpha, beta in (("ramp", 3, 8.0, 12.0), ("tapered-cylinder", 2, 0.7, 0.9),
                                  ("tet-box", 2, 20.0, 40.0)):
    pvd = work / f"{field}.pvd"
    tviv("synth", field, "--steps", str(steps), "-o", str(pvd), "--quiet")
    theirs, report = cli_project(pvd, alpha, beta, work / f"{field}-cli.vtu")
    t0 = time.perf_counter()
    reader = simple.PVDReader(FileName=str(pvd))
    ours = tvivProject(Input=reader, Alpha=alpha, Beta=beta)  # noqa: F821 (from the plugin)
    grid = fetch(ours)
    timings.append((f"filter {field}", time.perf_counter() - t0))
    check(f"tvivProject on {field} ({steps} steps, [{alpha:g}, {beta:g}]) vs tviv project", differences(grid, theirs, report))
    if field == "ramp":
        check("histogram table (output 1) vs tviv project --json",
              [] if table_histogram(fetch(ours, 1)) == report["class_histogram"] else ["differs"])
        # The comparison can fail: a wrong alpha, and a dropped step (two of the three).
        ours.Alpha = alpha + 0.5
        check("a wrong alpha is caught", differences(fetch(ours), theirs, report), expect_equal=False)
        ours.Alpha = alpha
        ours.LastStep = 2
        check("a dropped step is caught", differences(fetch(ours), theirs, report), expect_equal=False)
        ours.LastStep = 0
        check("back to all steps", differences(fetch(ours), theirs, report))
        # Steps 2..3 equal `tviv project --steps 2:3`.
        ours.FirstStep = 2
        sub, sub_report = cli_project(pvd, alpha, beta, work / "ramp-2-3.vtu", "--steps", "2:3")
        check("FirstStep 2 vs tviv project --steps 2:3", differences(fetch(ours), sub, sub_report))
        ours.FirstStep = 1
        simple.Delete(ours)

        # The same filter as a plain VTK algorithm, on ParaView's .pvd reader class.
        vtk_reader = vtkPVDReader()
        vtk_reader.SetFileName(str(pvd))
        vtk_filter = plugin.TvivProject()
        vtk_filter.SetInputConnection(vtk_reader.GetOutputPort())
        vtk_filter.SetAlpha(alpha)
        vtk_filter.SetBeta(beta)
        vtk_filter.Update()
        check("TvivProject as a plain VTK algorithm vs tviv project",
              differences(vtk_filter.GetOutputDataObject(0), theirs, report))
        # An interval above the data: an empty grid and a warning, as the command gives.
        vtk_filter.SetAlpha(1000.0)
        vtk_filter.SetBeta(1001.0)
        status = vtk_filter.GetExecutive().Update()
        empty = vtk_filter.GetOutputDataObject(0)
        check("an empty interval gives an empty grid",
              [] if status == 1 and empty.GetNumberOfCells() == 0 and histogram(empty)["flat"] == 0
              else [f"update {status}, {empty.GetNumberOfCells()} cells"])
        vtk_filter.SetAlpha(alpha)
        vtk_filter.SetBeta(beta)
        # Bad settings: one error line each, the update fails.
        vtk_filter.SetArrayName("nope")
        status = vtk_filter.GetExecutive().Update()
        check("ArrayName nope is refused, naming the arrays there",
              [] if status == 0 and "no point array 'nope' (arrays: " in (vtk_filter.last_error or "")
              else [f"update {status}, error {vtk_filter.last_error!r}"])
        vtk_filter.SetArrayName("")
        vtk_filter.SetLastStep(5)
        status = vtk_filter.GetExecutive().Update()
        expected = "steps 1:5: must satisfy 1 <= first <= last <= 3"
        check("LastStep 5 of 3 steps is refused",
              [] if status == 0 and vtk_filter.last_error and expected in vtk_filter.last_error
              else [f"update {status}, error {vtk_filter.last_error!r}"])

# 2. The source: tviv project --data NAME as a proxy (a synthetic name, so no file at all), and
#    its kernel: on `linear` the naive double kernel decides some simplices otherwise.
theirs, report = cli_project("linear", 1.0, 2.0, work / "linear-cli.vtu")
t0 = time.perf_counter()
source = tvivProjectSeries(Data="linear", Alpha=1.0, Beta=2.0)  # noqa: F821
check("tvivProjectSeries Data=linear vs tviv project --data linear", differences(fetch(source), theirs, report))
timings.append(("source linear", time.perf_counter() - t0))
naive, naive_report = cli_project("linear", 1.0, 2.0, work / "linear-naive-cli.vtu", "--kernel", "naive")
source.Kernel = "naive"
check("Kernel naive vs tviv project --kernel naive", differences(fetch(source), naive, naive_report))
check("Kernel naive differs from the filtered kernel's file", differences(fetch(source), theirs, report),
      expect_equal=False)
simple.Delete(source)

# 3. The shared data: viscous-fingers steps 1-2 (64^3, about 400,000 tetrahedra) as a .pvd with
#    times 1, 2 (two steps keep the test short; the order of several pairs is the ramp's case).
data = pathlib.Path(os.environ.get("TVIV_DATA_DIR", "../shared/data")) / "viscous-fingers"
files = [data / f"00{k}_density_00{k}_064_2.0.vti" for k in (1, 2)]
if all(f.exists() for f in files):
    pvd = work / "viscous-fingers.pvd"
    pvd.write_text('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1"><Collection>\n' +
                   "".join(f'<DataSet timestep="{k + 1}" file="{f}"/>\n' for k, f in enumerate(files)) +
                   "</Collection></VTKFile>\n")
    theirs, report = cli_project(pvd, 30.0, 32.0, work / "vf-cli.vtu")
    t0 = time.perf_counter()
    ours = tvivProject(Input=simple.PVDReader(FileName=str(pvd)), Alpha=30.0, Beta=32.0)  # noqa: F821
    check("tvivProject on viscous-fingers steps 1-2, [30, 32] vs tviv project",
          differences(fetch(ours), theirs, report))
    timings.append(("filter viscous-fingers", time.perf_counter() - t0))
else:
    print(f"skip viscous-fingers: {files[0]} not found (TVIV_DATA_DIR={data.parent})")

# 4. examples/paraview_project.py (run in this interpreter): its saved .vtu is the command's.
example = HERE.parents[1] / "examples" / "paraview_project.py"
theirs, report = cli_project(work / "ramp.pvd", 8.0, 12.0, work / "ramp-example-cli.vtu")
saved = work / "ramp-example.vtu"
argv, sys.argv = sys.argv, [str(example), str(work / "ramp.pvd"), "8", "12", str(saved)]
runpy.run_path(str(example), run_name="__main__")
sys.argv = argv
reader = vtkXMLUnstructuredGridReader()
reader.SetFileName(str(saved))
reader.Update()
check("examples/paraview_project.py's .vtu vs tviv project's", differences(reader.GetOutput(), theirs, report))

shutil.rmtree(work, ignore_errors=True)
print("timings: " + ", ".join(f"{name} {seconds:.2f} s" for name, seconds in timings))
if failures:
    print(f"paraview_plugin: {len(failures)} failed: {', '.join(failures)}")
    sys.exit(1)
print("paraview_plugin: passed")

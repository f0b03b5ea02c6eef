"""tviv in ParaView: the projected tetrahedra of a time series' interval volume, with t and dt.

Two algorithms, both ParaView plugin proxies (LoadPlugin this file) and plain VTK algorithms:

- ``TvivProject`` (filter): its input is a time-varying source (any reader or source with
  TIME_STEPS whose output is a vtkImageData, vtkStructuredGrid or a tetrahedral
  vtkUnstructuredGrid, e.g. ParaView's .pvd reader). It asks the input for each time step in
  turn, takes one point array (ArrayName; empty: the first one-component point array, as
  ``tviv --data`` does) and hands the steps to the tviv module.
- ``TvivProjectSeries`` (source): opens a series as ``tviv project --data`` does (a .pvd, a
  .csv step list, a .vti, a PLOT3D pair, a synthetic name such as ``ramp``).

Both extract the interval volume alpha <= f <= beta and project it along +t as ``tviv project``
does (``tviv.project_series``: the same library calls in the same order). Output 0 is a
vtkUnstructuredGrid of tetrahedra with point arrays ``t``, ``dt`` and cell arrays ``class``,
``source_simplex``, the arrays of ``tviv project -o x.vtu`` with the same names and values; its
field data holds the class histogram (``class_name``, ``class_histogram``: 4-simplices per
projection class). Output 1 is the same histogram as a vtkTable.

Loading: see the README (section "ParaView"). Debian 12's ParaView 5.11.0 cannot load any Python
plugin under Python 3.11 on its own (its paraview/detail/pythonalgorithm.py imports
inspect.getargspec, removed in 3.11); importing this module first adds that function back, so
``import tviv_paraview_plugin; tviv_paraview_plugin.load()`` works where ``LoadPlugin`` alone
fails.
"""
import inspect
import os
import sys

# ParaView 5.11.0 (Debian 12) imports inspect.getargspec, which Python 3.11 removed; the only use
# is `.args` of the result, which getfullargspec gives too. Added only where it is missing.
if not hasattr(inspect, "getargspec"):
    inspect.getargspec = inspect.getfullargspec

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import (
    vtkDoubleArray, vtkIdTypeArray, vtkOutputWindow, vtkPoints, vtkStringArray)
from vtkmodules.vtkCommonDataModel import (
    VTK_TETRA, vtkCellArray, vtkDataObject, vtkImageData, vtkStructuredGrid, vtkTable,
    vtkUnstructuredGrid)
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as _sddp

try:  # inside ParaView (pvpython, pvbatch, the GUI): the proxy decorators
    from paraview.util.vtkAlgorithm import VTKPythonAlgorithmBase, smdomain, smhint, smproperty, smproxy
except ImportError:  # plain VTK: the same algorithms, without the ParaView proxy definitions
    from vtkmodules.util.vtkAlgorithm import VTKPythonAlgorithmBase

    class _NoProxy:
        def __getattr__(self, _name):
            return lambda *args, **kwargs: (lambda f: f)

    smdomain = smhint = smproperty = smproxy = _NoProxy()


def _import_tviv():
    """The tviv module: from sys.path (PYTHONPATH=build/python), else TVIV_PYTHON_DIR, else the
    build/python folder of the checkout this file is in."""
    try:
        import tviv
        return tviv
    except ImportError:
        here = os.path.dirname(os.path.abspath(__file__))
        for folder in (os.environ.get("TVIV_PYTHON_DIR"),
                       os.path.join(here, "..", "..", "build", "python")):
            if folder and os.path.isdir(folder) and folder not in sys.path:
                sys.path.insert(0, folder)
        try:
            import tviv
        except ImportError as error:
            raise ImportError(
                f"tviv_paraview_plugin: the tviv Python module is not found ({error}): build it "
                "(cmake --build build --target tviv_python) and start ParaView with "
                "PYTHONPATH=build/python or TVIV_PYTHON_DIR=build/python") from error
        return tviv


tviv = _import_tviv()

paraview_plugin_name = "tviv"
paraview_plugin_version = "1.0"

KERNELS = ("filtered", "exact", "naive")
_KERNEL_DOMAIN = """<EnumerationDomain name="enum">
  <Entry value="0" text="filtered"/><Entry value="1" text="exact"/><Entry value="2" text="naive"/>
</EnumerationDomain>"""


def load(ns=None, remote=True):
    """Loads this file as a ParaView plugin (paraview.simple.LoadPlugin) after the getargspec fix
    above. The proxies' constructors tvivProject (the filter) and tvivProjectSeries (the source)
    go into paraview.simple and into `ns` when given (globals() after `from paraview.simple
    import *`); returned as a dict too."""
    from paraview import simple
    simple.LoadPlugin(os.path.abspath(__file__), remote=remote)
    constructors = {name: getattr(simple, name) for name in ("tvivProject", "tvivProjectSeries")}
    if ns is not None:
        ns.update(constructors)
    return constructors


# --- VTK data -> tviv series ---

def _one_component(data, array_name, step_label):
    arrays = data.GetPointData()
    if array_name:
        array = arrays.GetArray(array_name)  # numeric arrays only
        if array is None:
            names = [arrays.GetArrayName(i) for i in range(arrays.GetNumberOfArrays())]
            raise ValueError(f"{step_label}: no point array '{array_name}' (arrays: {', '.join(names)})")
    else:
        array = next((arrays.GetArray(i) for i in range(arrays.GetNumberOfArrays())
                      if arrays.GetArray(i) is not None
                      and arrays.GetArray(i).GetNumberOfComponents() == 1), None)
        if array is None:
            raise ValueError(f"{step_label}: no one-component point array")
    if array.GetNumberOfComponents() != 1:
        raise ValueError(f"{step_label}: point array '{array.GetName()}' has "
                         f"{array.GetNumberOfComponents()} components, expected one")
    return array.GetName(), vtk_to_numpy(array)


class _Grid:
    """The grid of the first step, to check every later step against and to build the series."""

    def __init__(self, data, label):
        if isinstance(data, vtkImageData):
            direction = [data.GetDirectionMatrix().GetElement(i, j) for i in range(3) for j in range(3)]
            if direction != [1, 0, 0, 0, 1, 0, 0, 0, 1]:
                raise ValueError(f"{label}: an image with a direction matrix other than the identity")
            extent = data.GetExtent()
            spacing = data.GetSpacing()
            # tviv's .vti reader: the grid starts at the extent's first index (origin + e0 spacing).
            self.key = ("image", tuple(data.GetDimensions()),
                        tuple(data.GetOrigin()[a] + extent[2 * a] * spacing[a] for a in range(3)),
                        tuple(spacing))
        elif isinstance(data, vtkStructuredGrid):
            self.key = ("structured", tuple(data.GetDimensions()))
            self.points = np.array(vtk_to_numpy(data.GetPoints().GetData()), np.float64)
        elif isinstance(data, vtkUnstructuredGrid):
            types = vtk_to_numpy(data.GetCellTypesArray())
            if types.size == 0 or np.any(types != VTK_TETRA):
                raise ValueError(f"{label}: an unstructured grid of tetrahedra only "
                                 f"({np.count_nonzero(types != VTK_TETRA)} other cells)")
            self.key = ("tetrahedra",)
            self.points = np.array(vtk_to_numpy(data.GetPoints().GetData()), np.float64)
            self.tets = np.array(vtk_to_numpy(data.GetCells().GetConnectivityArray()),
                                 np.int64).reshape(-1, 4)
        else:
            raise ValueError(f"{label}: a {data.GetClassName()}; tviv takes image data, structured "
                             "grids and tetrahedral unstructured grids")
        self.node_count = data.GetNumberOfPoints()

    def check_same(self, data, label):
        other = _Grid(data, label)
        same = other.key == self.key and other.node_count == self.node_count
        if same and hasattr(self, "points"):
            same = np.array_equal(other.points, self.points)
        if same and hasattr(self, "tets"):
            same = np.array_equal(other.tets, self.tets)
        if not same:
            raise ValueError(f"{label}: its grid differs from the first step's")

    def series(self, values, times, name):
        if self.key[0] == "image":
            dims, origin, spacing = self.key[1], self.key[2], self.key[3]
            return tviv.from_numpy(values.reshape(len(times), dims[2], dims[1], dims[0]), times=times,
                                   origin=origin, spacing=spacing, name=name)
        if self.key[0] == "structured":
            return tviv.from_mesh(self.points, values, dims=self.key[1], times=times, name=name)
        return tviv.from_mesh(self.points, values, tets=self.tets, times=times, name=name)


def _selected_steps(count, first, last):
    """0-based step indices of the 1-based inclusive range first..last (last 0: the last step)."""
    last = count if last == 0 else last
    if not 1 <= first <= last <= count:
        raise ValueError(f"steps {first}:{last}: must satisfy 1 <= first <= last <= {count} "
                         f"(the input has {count} time steps)")
    return list(range(first - 1, last))


# --- tviv tetrahedra -> VTK data ---

def _vtk_owned(vtk_array, shape, fill):
    """A VTK array with memory of its own, filled through a NumPy view of it (one copy)."""
    vtk_array.SetNumberOfComponents(shape[1] if len(shape) > 1 else 1)
    vtk_array.SetNumberOfTuples(shape[0])
    fill(vtk_to_numpy(vtk_array).reshape(shape))
    return vtk_array


def tets_to_vtk(tets, output):
    """Fills the vtkUnstructuredGrid `output` with the tetrahedra of a tviv.Tets and the arrays of
    `tviv project`'s .vtu. Every array is VTK's own memory, filled from the C++ mesh's NumPy views
    in one copy (the world points are origin + relative, the connectivity 64-bit as VTK needs):
    a VTK array over NumPy memory is only safe while that array object lives, and VTK shares
    buffers without the array (vtkCellArray::SetData, vtkDataArray::ShallowCopy in downstream
    filters), so a zero-copy array could be freed under a ParaView pipeline."""
    origin = np.asarray(tets.origin, np.float64)
    count = len(tets)
    points = vtkPoints()
    points.SetData(_vtk_owned(vtkDoubleArray(), tets.points.shape,
                              lambda view: np.add(tets.points, origin, out=view)))
    output.SetPoints(points)  # world coordinates, as the command's file

    def fill_connectivity(view):
        view[:] = tets.tets.reshape(-1)

    def fill_offsets(view):
        view[:] = np.arange(0, 4 * count + 1, 4)

    connectivity = _vtk_owned(vtkIdTypeArray(), (4 * count,), fill_connectivity)
    offsets = _vtk_owned(vtkIdTypeArray(), (count + 1,), fill_offsets)
    cells = vtkCellArray()
    cells.SetData(offsets, connectivity)
    output.SetCells(VTK_TETRA, cells)

    def add(attributes, name, values):
        array = numpy_support.create_vtk_array(numpy_support.get_vtk_array_type(values.dtype))
        _vtk_owned(array, values.shape, lambda view: np.copyto(view, values))
        array.SetName(name)
        attributes.AddArray(array)

    add(output.GetPointData(), "t", tets.t)
    add(output.GetPointData(), "dt", tets.dt)
    add(output.GetPointData(), "f", tets.f)
    add(output.GetCellData(), "class", class_values(tets))
    add(output.GetCellData(), "subclass", tets.subclass)
    add(output.GetCellData(), "source_simplex", tets.tet_source)

    names, counts = _histogram_arrays(tets)
    output.GetFieldData().AddArray(names)
    output.GetFieldData().AddArray(counts)
    return output


def class_values(tets):
    """The `class` cell array as `tviv project` writes it: the paper's class number of each
    tetrahedron's source 4-simplex (1, 2, 3, 4, 5; 3(a) and 3(b) are both 3, told apart by the
    `subclass` array: 1 = a, 2 = b, 0 otherwise; geometry/project.hpp "Class numbers in files").
    Should the command write another encoding, this is the one place to follow it (the plugin's
    test compares the two files and prints the code-to-value pairs it sees)."""
    return tets.paper_class


def _histogram_arrays(tets):
    histogram = tets.class_histogram  # 4-simplices per class, in the library's class order
    names = vtkStringArray()
    names.SetName("class_name")
    counts = vtkIdTypeArray()
    counts.SetName("class_histogram")
    for name, count in histogram.items():
        names.InsertNextValue(name)
        counts.InsertNextValue(count)
    return names, counts


def histogram_table(tets, table):
    names, counts = _histogram_arrays(tets)
    table.AddColumn(names)
    table.AddColumn(counts)
    return table


def _report(algorithm, error):
    """One error line in ParaView's output window (or on stderr), naming the algorithm."""
    vtkOutputWindow.GetInstance().DisplayErrorText(f"{type(algorithm).__name__}: {error}\n")
    algorithm.last_error = str(error)


# --- the algorithms ---

class _ProjectionProperties:
    """alpha, beta, kernel and direction, as `tviv project --alpha --beta --kernel --direction`.
    ParaView reads a proxy's properties from the class's own __dict__ only, so each algorithm
    binds these setters in its body (SetAlpha = _ProjectionProperties.SetAlpha, ...)."""

    def _init_properties(self):
        self._alpha, self._beta = 0.0, 1.0
        self._kernel = "filtered"
        self._direction = (0.0, 0.0, 0.0, 1.0)
        self.last_error = None

    @smproperty.doublevector(name="Alpha", default_values=0.0)
    def SetAlpha(self, value):
        if value != self._alpha:
            self._alpha = value
            self.Modified()

    @smproperty.doublevector(name="Beta", default_values=1.0)
    def SetBeta(self, value):
        if value != self._beta:
            self._beta = value
            self.Modified()

    @smproperty.intvector(name="Kernel", default_values=0)
    @smdomain.xml(_KERNEL_DOMAIN)
    def SetKernel(self, value):
        name = KERNELS[value] if isinstance(value, int) and 0 <= value < len(KERNELS) else str(value)
        if name not in KERNELS:
            raise ValueError(f"kernel '{value}': one of {', '.join(KERNELS)}")
        if name != self._kernel:
            self._kernel = name
            self.Modified()

    @smproperty.doublevector(name="Direction", default_values=[0.0, 0.0, 0.0, 1.0])
    def SetDirection(self, x, y, z, t):
        if (x, y, z, t) != self._direction:
            self._direction = (x, y, z, t)
            self.Modified()

    def _progress(self, done, total):
        self.UpdateProgress(done / max(total, 1))

    def _project(self, series):
        tets = tviv.project_series(series, self._alpha, self._beta, kernel=self._kernel,
                                   direction=self._direction, progress=self._progress)
        if tets.simplex_count == 0:  # as `tviv project` warns
            vtkOutputWindow.GetInstance().DisplayWarningText(
                f"{type(self).__name__}: warning: the interval [{self._alpha:.10g}, "
                f"{self._beta:.10g}] contains no part of the data (0 4-simplices); the result is "
                "empty\n")
        return tets

    def _fill(self, outInfo, tets):
        tets_to_vtk(tets, vtkUnstructuredGrid.GetData(outInfo.GetInformationObject(0)))
        histogram_table(tets, vtkTable.GetData(outInfo.GetInformationObject(1)))

    @staticmethod
    def _steady_output(outInfo):
        # The tetrahedra cover the whole interval of steps: the output has no time steps.
        for port in range(outInfo.GetNumberOfInformationObjects()):
            info = outInfo.GetInformationObject(port)
            info.Remove(_sddp.TIME_STEPS())
            info.Remove(_sddp.TIME_RANGE())


@smproxy.filter(name="TvivProject", label="tviv Project")
@smhint.xml('<ShowInMenu category="tviv"/>')
@smproperty.input(name="Input", port_index=0)
@smdomain.datatype(dataTypes=["vtkImageData", "vtkStructuredGrid", "vtkUnstructuredGrid"],
                   composite_data_supported=False)
@smdomain.xml('<InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>')
class TvivProject(_ProjectionProperties, VTKPythonAlgorithmBase):
    """The interval volume of the input's time steps (FirstStep..LastStep, 1-based; LastStep 0:
    the last), projected: the tetrahedra with t and dt, and the class histogram."""

    def __init__(self):
        VTKPythonAlgorithmBase.__init__(self, nInputPorts=1, nOutputPorts=2,
                                        outputType="vtkUnstructuredGrid")
        self._init_properties()
        self._array = ""
        self._first, self._last = 1, 0
        self._pending = []  # 0-based indices of the steps still to request in this update
        self._iterating = False  # between the first and the last step of one update
        self._collected = None

    SetAlpha = _ProjectionProperties.SetAlpha
    SetBeta = _ProjectionProperties.SetBeta
    SetKernel = _ProjectionProperties.SetKernel
    SetDirection = _ProjectionProperties.SetDirection

    def FillInputPortInformation(self, port, info):
        info.Set(self.INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet")
        return 1

    def FillOutputPortInformation(self, port, info):
        info.Set(vtkDataObject.DATA_TYPE_NAME(), "vtkUnstructuredGrid" if port == 0 else "vtkTable")
        return 1

    @smproperty.stringvector(name="ArrayName", default_values="")
    @smdomain.xml("""<ArrayListDomain name="array_list" attribute_type="Scalars"
                         input_domain_name="input_array">
                       <RequiredProperties><Property name="Input" function="Input"/></RequiredProperties>
                     </ArrayListDomain>""")
    def SetArrayName(self, name):
        if name != self._array:
            self._array = name
            self.Modified()

    @smproperty.intvector(name="FirstStep", default_values=1)
    def SetFirstStep(self, value):
        if value != self._first:
            self._first = value
            self.Modified()

    @smproperty.intvector(name="LastStep", default_values=0)
    def SetLastStep(self, value):
        if value != self._last:
            self._last = value
            self.Modified()

    def _input_times(self, inInfoVec):
        info = inInfoVec[0].GetInformationObject(0)
        return list(info.Get(_sddp.TIME_STEPS()) or []) if info.Has(_sddp.TIME_STEPS()) else []

    def RequestInformation(self, request, inInfoVec, outInfoVec):
        self._steady_output(outInfoVec)
        return 1

    def RequestUpdateExtent(self, request, inInfoVec, outInfoVec):
        times = self._input_times(inInfoVec)
        if not self._iterating:  # a new update: every selected step, first to last
            try:
                self._pending = _selected_steps(len(times), self._first, self._last)
            except ValueError:
                self._pending = []  # RequestData reports it
            self._collected = None
        if self._pending:
            inInfoVec[0].GetInformationObject(0).Set(_sddp.UPDATE_TIME_STEP(), times[self._pending[0]])
        return 1

    def RequestData(self, request, inInfoVec, outInfoVec):
        try:
            times = self._input_times(inInfoVec)
            if len(times) < 2:
                raise ValueError(f"the input has {len(times)} time steps; projection needs at least two")
            steps = _selected_steps(len(times), self._first, self._last)
            if len(steps) < 2:
                raise ValueError(f"steps {self._first}:{self._last} select one time step; "
                                 "projection needs at least two")
            step = self._pending.pop(0)
            self._collect(inInfoVec, steps, step, times[step])
            if self._pending:  # ask the pipeline to run this filter again for the next step
                self._iterating = True
                request.Set(_sddp.CONTINUE_EXECUTING(), 1)
                return 1
            self._iterating = False
            request.Remove(_sddp.CONTINUE_EXECUTING())
            grid, name, values = self._collected
            self._collected = None
            series = grid.series(values, [float(times[k]) for k in steps], name)
            self._fill(outInfoVec, self._project(series))
            self.last_error = None
            return 1
        except (ValueError, RuntimeError) as error:
            self._pending, self._collected, self._iterating = [], None, False
            request.Remove(_sddp.CONTINUE_EXECUTING())
            _report(self, error)
            return 0

    def _collect(self, inInfoVec, steps, step, time):
        data = vtkDataObject.GetData(inInfoVec[0].GetInformationObject(0))
        label = f"time step {step + 1} (t = {time:g})"
        if data is None:
            raise ValueError(f"{label}: no input data set")
        if self._collected is None:  # the first step: its grid and array name hold for all
            grid = _Grid(data, label)
            name, values = _one_component(data, self._array, label)
            # The steps' values in one (steps, nodes) block: the one conversion from the reader's
            # arrays (a reader may reuse its buffer for the next step); tviv copies it once more.
            block = np.empty((len(steps), grid.node_count), np.float64)
            self._collected = (grid, name, block)
        else:
            grid, name, block = self._collected
            grid.check_same(data, label)
            _, values = _one_component(data, name, label)
        block[steps.index(step)] = values


@smproxy.source(name="TvivProjectSeries", label="tviv Project Series")
@smhint.xml('<ShowInMenu category="tviv"/>')
class TvivProjectSeries(_ProjectionProperties, VTKPythonAlgorithmBase):
    """`tviv project --data Data [--array ArrayName] [--steps Steps]` as a source."""

    def __init__(self):
        VTKPythonAlgorithmBase.__init__(self, nInputPorts=0, nOutputPorts=2,
                                        outputType="vtkUnstructuredGrid")
        self._init_properties()
        self._data = ""
        self._array = ""
        self._steps = ""

    SetAlpha = _ProjectionProperties.SetAlpha
    SetBeta = _ProjectionProperties.SetBeta
    SetKernel = _ProjectionProperties.SetKernel
    SetDirection = _ProjectionProperties.SetDirection

    def FillOutputPortInformation(self, port, info):
        info.Set(vtkDataObject.DATA_TYPE_NAME(), "vtkUnstructuredGrid" if port == 0 else "vtkTable")
        return 1

    @smproperty.stringvector(name="Data", default_values="ramp")
    @smdomain.filelist()
    @smhint.filechooser(extensions="pvd csv vti vts vtu vtk series", file_description="tviv series")
    def SetData(self, data):
        if data != self._data:
            self._data = data
            self.Modified()

    @smproperty.stringvector(name="ArrayName", default_values="")
    def SetArrayName(self, name):
        if name != self._array:
            self._array = name
            self.Modified()

    @smproperty.stringvector(name="Steps", default_values="")
    def SetSteps(self, steps):
        if steps != self._steps:
            self._steps = steps
            self.Modified()

    def RequestData(self, request, inInfoVec, outInfoVec):
        try:
            series = tviv.read_series(self._data, array=self._array or None, steps=self._steps or None)
            self._fill(outInfoVec, self._project(series))
            self.last_error = None
            return 1
        except (ValueError, RuntimeError) as error:
            _report(self, error)
            return 0

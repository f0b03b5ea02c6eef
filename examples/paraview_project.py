"""tviv in a ParaView pipeline, headless: read a time series with ParaView's own reader, project
its interval volume with the tviv plugin, save the tetrahedra and print the class histogram.

    PYTHONPATH=build/python pvpython examples/paraview_project.py SERIES.pvd ALPHA BETA OUT.vtu

(pvbatch works the same.) The .vtu has the arrays of `tviv project -o OUT.vtu` (t, dt, f per point;
class, subclass and source_simplex per tetrahedron); open it in ParaView, colour by dt.
"""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "python" / "paraview"))
import tviv_paraview_plugin  # noqa: E402  (first: it lets Debian's ParaView 5.11 load the plugin)
from paraview import servermanager  # noqa: E402
from paraview.simple import PVDReader, SaveData  # noqa: E402

if len(sys.argv) != 5:
    sys.exit(__doc__)
series, alpha, beta, output = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]

tviv = tviv_paraview_plugin.load()  # the proxies' constructors tvivProject, tvivProjectSeries
reader = PVDReader(FileName=series)
print(f"{series}: time steps {list(reader.TimestepValues)}")
tets = tviv["tvivProject"](Input=reader, Alpha=alpha, Beta=beta)
tets.UpdatePipeline()
SaveData(output, proxy=tets)  # output 0: the tetrahedra (1: the histogram table)
grid = servermanager.Fetch(tets)
names, counts = grid.GetFieldData().GetAbstractArray("class_name"), grid.GetFieldData().GetArray("class_histogram")
print(f"{output}: {grid.GetNumberOfCells()} tetrahedra, {grid.GetNumberOfPoints()} points")
print("4-simplices per class: " + ", ".join(
    f"{names.GetValue(i)}: {int(counts.GetValue(i))}" for i in range(names.GetNumberOfValues())))

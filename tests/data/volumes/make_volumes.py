#!/usr/bin/python3
"""Writes 3D interval volumes with VTK's own filters, for tests/validate/external_volume_vtk_test.cpp.

Needs Debian's python3-vtk9 (apt-get install python3-vtk9); the tests do not: they read the
committed files. Run from anywhere: /usr/bin/python3 tests/data/volumes/make_volumes.py.

Each volume is {alpha <= f <= beta} of one point field, made as ParaView's "Clip, Clip,
Tetrahedralize" would make it: vtkTableBasedClipDataSet keeping f >= alpha, a second one
keeping f <= beta (InsideOut), then vtkDataSetTriangleFilter (wedges, pyramids and hexahedra to
tetrahedra). The data each was cut from is written beside it by VTK's XML writers.

  regular:      vtkImageData 5 x 5 x 5 nodes, origin 0, spacing 0.25 (the unit cube)
  curvilinear:  vtkStructuredGrid 5 x 5 x 5, node (i, j, k) at
                (0.25 i + 0.03 j k, 0.25 j + 0.04 i, 0.25 k + 0.02 i j) (sheared, still valid)
  tetrahedral:  the regular grid through vtkDataSetTriangleFilter (5 or 6 tetrahedra a voxel)

  linear field  f = x + 0.7 y + 0.4 z,        alpha 0.55, beta 1.25
  curved field  f = x^2 + y^2 + z^2,          alpha 0.30, beta 0.80  (regular grid only)
  bilinear      h = 2 x y + z + 0.3 x z,       alpha 0.50, beta 1.10  (regular grid only)

The linear and the curved field are linear inside each cell (the trilinear interpolant of a sum
g(x) + h(y) + k(z) is), so any piecewise-linear reading of them agrees with the data's; the
bilinear field is not, and there VTK's second clip, which cuts the first clip's cells along their
own edges (not only grid edges) and values each crossing linearly along them, puts vertices where
the data's trilinear field is off the isovalue.

Files (points as VTK's clip filters write them: Float32 from the image data, Float64 from the
curvilinear grid's double points):
  vtk_regular_data.vti, vtk_regular_linear.vtu, vtk_regular_linear.vtk (legacy ASCII),
  vtk_regular_curved.vtu (same data file, array 'g'), vtk_regular_bilinear.vtu (array 'h'),
  vtk_curvilinear_data.vts, vtk_curvilinear_linear.vtu,
  vtk_tets_data.vtu, vtk_tets_linear.vtu,
  broken, made with VTK's API from vtk_regular_linear:
  vtk_regular_linear_dropped.vtu  (cell 7 removed with vtkExtractCells),
  vtk_regular_linear_flipped.vtu  (cell 11's first two point ids swapped via
                                   vtkCellArray.ReplaceCellAtId).
"""
import os

import vtk

HERE = os.path.dirname(os.path.abspath(__file__))
ALPHA, BETA = 0.55, 1.25
CURVED_ALPHA, CURVED_BETA = 0.30, 0.80


def out(name):
    return os.path.join(HERE, name)


def linear(p):
    return p[0] + 0.7 * p[1] + 0.4 * p[2]


def curved(p):
    return p[0] * p[0] + p[1] * p[1] + p[2] * p[2]


def bilinear(p):
    return 2 * p[0] * p[1] + p[2] + 0.3 * p[0] * p[2]


def add_field(data, name, fn):
    a = vtk.vtkDoubleArray()
    a.SetName(name)
    for i in range(data.GetNumberOfPoints()):
        a.InsertNextValue(fn(data.GetPoint(i)))
    data.GetPointData().AddArray(a)


def regular():
    g = vtk.vtkImageData()
    g.SetDimensions(5, 5, 5)
    g.SetOrigin(0, 0, 0)
    g.SetSpacing(0.25, 0.25, 0.25)
    return g


def curvilinear():
    pts = vtk.vtkPoints()
    pts.SetDataTypeToDouble()
    for k in range(5):
        for j in range(5):
            for i in range(5):
                pts.InsertNextPoint(0.25 * i + 0.03 * j * k, 0.25 * j + 0.04 * i, 0.25 * k + 0.02 * i * j)
    g = vtk.vtkStructuredGrid()
    g.SetDimensions(5, 5, 5)
    g.SetPoints(pts)
    return g


def tetrahedral():
    t = vtk.vtkDataSetTriangleFilter()
    t.SetInputData(regular())
    t.Update()
    return t.GetOutput()


def interval_volume(data, array, alpha, beta):
    data.GetPointData().SetActiveScalars(array)
    lo = vtk.vtkTableBasedClipDataSet()
    lo.SetInputData(data)
    lo.SetValue(alpha)  # keeps f >= alpha
    lo.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, array)
    hi = vtk.vtkTableBasedClipDataSet()
    hi.SetInputConnection(lo.GetOutputPort())
    hi.SetValue(beta)
    hi.InsideOutOn()  # keeps f <= beta
    hi.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, array)
    tets = vtk.vtkDataSetTriangleFilter()
    tets.SetInputConnection(hi.GetOutputPort())
    tets.Update()
    result = tets.GetOutput()
    for c in range(result.GetNumberOfCells()):
        assert result.GetCellType(c) == vtk.VTK_TETRA, result.GetCellType(c)
    return result


def write(writer_class, data, name):
    w = writer_class()
    w.SetFileName(out(name))
    w.SetInputData(data)
    w.SetDataModeToBinary()  # inline base64, zlib: a few KB
    w.SetCompressorTypeToZLib()
    assert w.Write() == 1, name
    print(name, data.GetNumberOfPoints(), "points", data.GetNumberOfCells(), "cells")


def dropped(volume, cell):
    ids = vtk.vtkIdList()
    for c in range(volume.GetNumberOfCells()):
        if c != cell:
            ids.InsertNextId(c)
    e = vtk.vtkExtractCells()
    e.SetInputData(volume)
    e.SetCellList(ids)
    e.Update()
    return e.GetOutput()


def flipped(volume, cell):
    v = vtk.vtkUnstructuredGrid()
    v.DeepCopy(volume)
    ids = vtk.vtkIdList()
    v.GetCellPoints(cell, ids)
    a, b = ids.GetId(0), ids.GetId(1)
    ids.SetId(0, b)
    ids.SetId(1, a)
    v.GetCells().ReplaceCellAtId(cell, ids)
    return v


def main():
    r = regular()
    add_field(r, "f", linear)
    add_field(r, "g", curved)
    add_field(r, "h", bilinear)
    write(vtk.vtkXMLImageDataWriter, r, "vtk_regular_data.vti")
    lin = interval_volume(r, "f", ALPHA, BETA)
    write(vtk.vtkXMLUnstructuredGridWriter, lin, "vtk_regular_linear.vtu")
    legacy = vtk.vtkUnstructuredGridWriter()
    legacy.SetFileName(out("vtk_regular_linear.vtk"))
    legacy.SetInputData(lin)
    assert legacy.Write() == 1
    write(vtk.vtkXMLUnstructuredGridWriter, interval_volume(r, "g", CURVED_ALPHA, CURVED_BETA),
          "vtk_regular_curved.vtu")
    write(vtk.vtkXMLUnstructuredGridWriter, interval_volume(r, "h", 0.5, 1.1),
          "vtk_regular_bilinear.vtu")
    write(vtk.vtkXMLUnstructuredGridWriter, dropped(lin, 7), "vtk_regular_linear_dropped.vtu")
    write(vtk.vtkXMLUnstructuredGridWriter, flipped(lin, 11), "vtk_regular_linear_flipped.vtu")

    c = curvilinear()
    add_field(c, "f", linear)
    write(vtk.vtkXMLStructuredGridWriter, c, "vtk_curvilinear_data.vts")
    write(vtk.vtkXMLUnstructuredGridWriter, interval_volume(c, "f", ALPHA, BETA),
          "vtk_curvilinear_linear.vtu")

    t = tetrahedral()
    add_field(t, "f", linear)
    write(vtk.vtkXMLUnstructuredGridWriter, t, "vtk_tets_data.vtu")
    write(vtk.vtkXMLUnstructuredGridWriter, interval_volume(t, "f", ALPHA, BETA),
          "vtk_tets_linear.vtu")


if __name__ == "__main__":
    main()

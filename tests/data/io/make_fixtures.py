#!/usr/bin/python3
"""Writes the reader test fixtures in this folder with programs other than tviv.

  VTK XML and legacy files: VTK 9 through Debian's python3-vtk9 (apt-get install python3-vtk9)
  PLOT3D: gfortran unformatted I/O (record markers as Fortran writes them), checked by VTK's
          vtkMultiBlockPLOT3DReader
  NRRD:   teem's unu (apt-get install teem-apps: teem-unu)
  raw:    numpy tofile

Run from anywhere: /usr/bin/python3 tests/data/io/make_fixtures.py. The tests do not need any
of these programs; they read the committed files and compare them with the formulas below,
which the C++ tests restate independently.

Formulas (node (i, j, k), x fastest):
  regular grid dims (4, 3, 2), origin (0.5, -1, 2), spacing (0.5, 0.25, 2)
  f(i,j,k) = i + 10 j + 100 k + 0.25           float arrays 'f32', 'f64'
  g(i,j,k) = i + 4 j + 12 k  (0..23)            integer arrays 'u8' 'u16' 'u32' 'u64'
  g - 10                                        signed arrays 'i8' 'i16' 'i32' 'i64'
  'vec' (3 components) = (f, 2 f, -f); cell array 'cid' = cell index; FieldData TimeValue 2.5
  curvilinear dims (3, 3, 2): point (i + 0.1 j, j + 0.05 k k, 1.5 k + 0.01 i), array 'f'
  tetrahedra: unit cube corners (x fastest), 5 tets; point array f = x + 2 y + 3 z,
  cell array 'cid' = tet index
  wedge + pyramid: vtu_wedge_pyramid.vtu, the wedge over the unit right triangle (height 1) and a
  pyramid on its face x + y = 1 with apex (1, 1, 0.5); volumes 1/2 and 1/3
"""
import os
import subprocess
import sys
import tempfile

import numpy as np
import vtk
from vtk.util import numpy_support as ns

HERE = os.path.dirname(os.path.abspath(__file__))
DIMS = (4, 3, 2)
ORIGIN = (0.5, -1.0, 2.0)
SPACING = (0.5, 0.25, 2.0)


def out(name):
    return os.path.join(HERE, name)


def node_grid(dims):
    nx, ny, nz = dims
    k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    return i.ravel(), j.ravel(), k.ravel()  # x fastest


def f_values(dims):
    i, j, k = node_grid(dims)
    return i + 10.0 * j + 100.0 * k + 0.25


def g_values(dims):
    i, j, k = node_grid(dims)
    return i + 4 * j + 12 * k


def add(data, name, values, components=1):
    arr = ns.numpy_to_vtk(np.ascontiguousarray(values), deep=True)
    arr.SetName(name)
    if components > 1:
        arr.SetNumberOfComponents(components)
    data.AddArray(arr)


def time_value(dataset, t):
    arr = vtk.vtkDoubleArray()
    arr.SetName("TimeValue")
    arr.InsertNextValue(t)
    dataset.GetFieldData().AddArray(arr)


def image():
    img = vtk.vtkImageData()
    img.SetDimensions(*DIMS)
    img.SetOrigin(*ORIGIN)
    img.SetSpacing(*SPACING)
    f = f_values(DIMS)
    g = g_values(DIMS)
    pd = img.GetPointData()
    add(pd, "f64", f.astype(np.float64))
    add(pd, "f32", f.astype(np.float32))
    for name, dtype, offset in [("i8", np.int8, -10), ("u8", np.uint8, 0), ("i16", np.int16, -10),
                                ("u16", np.uint16, 0), ("i32", np.int32, -10),
                                ("u32", np.uint32, 0), ("i64", np.int64, -10),
                                ("u64", np.uint64, 0)]:
        add(pd, name, (g + offset).astype(dtype))
    add(pd, "vec", np.stack([f, 2 * f, -f], axis=1).astype(np.float64), 3)
    ncells = (DIMS[0] - 1) * (DIMS[1] - 1) * (DIMS[2] - 1)
    add(img.GetCellData(), "cid", np.arange(ncells, dtype=np.float64))
    time_value(img, 2.5)
    return img


def curvilinear():
    dims = (3, 3, 2)
    i, j, k = node_grid(dims)
    pts = np.stack([i + 0.1 * j, j + 0.05 * k * k, 1.5 * k + 0.01 * i], axis=1).astype(np.float64)
    sg = vtk.vtkStructuredGrid()
    sg.SetDimensions(*dims)
    p = vtk.vtkPoints()
    p.SetData(ns.numpy_to_vtk(pts, deep=True))
    sg.SetPoints(p)
    add(sg.GetPointData(), "f", f_values(dims).astype(np.float32))
    time_value(sg, 1.0)
    return sg


CUBE_TETS = [(0, 1, 2, 4), (3, 1, 2, 7), (5, 1, 4, 7), (6, 2, 4, 7), (1, 2, 4, 7)]


def tets(extra_cells=()):
    i, j, k = node_grid((2, 2, 2))
    pts = np.stack([i, j, k], axis=1).astype(np.float64)
    ug = vtk.vtkUnstructuredGrid()
    p = vtk.vtkPoints()
    p.SetData(ns.numpy_to_vtk(pts, deep=True))
    ug.SetPoints(p)
    for t in CUBE_TETS:
        ids = vtk.vtkIdList()
        for v in t:
            ids.InsertNextId(v)
        ug.InsertNextCell(vtk.VTK_TETRA, ids)
    for cell_type, verts in extra_cells:
        ids = vtk.vtkIdList()
        for v in verts:
            ids.InsertNextId(v)
        ug.InsertNextCell(cell_type, ids)
    add(ug.GetPointData(), "f", (pts[:, 0] + 2 * pts[:, 1] + 3 * pts[:, 2]).astype(np.float64))
    add(ug.GetCellData(), "cid", np.arange(ug.GetNumberOfCells(), dtype=np.int32))
    return ug


def write_xml(writer_class, data, name, mode, compress=False, encode=False, header64=True,
              big_endian=False):
    w = writer_class()
    w.SetInputData(data)
    w.SetFileName(out(name))
    {"ascii": w.SetDataModeToAscii, "binary": w.SetDataModeToBinary,
     "appended": w.SetDataModeToAppended}[mode]()
    w.SetEncodeAppendedData(1 if encode else 0)
    if compress:
        w.SetCompressorTypeToZLib()
    else:
        w.SetCompressorTypeToNone()
    if header64:
        w.SetHeaderTypeToUInt64()
    else:
        w.SetHeaderTypeToUInt32()
    if big_endian:
        w.SetByteOrderToBigEndian()
    else:
        w.SetByteOrderToLittleEndian()
    assert w.Write() == 1, name


def write_legacy(writer_class, data, name, binary, version42=False):
    w = writer_class()
    w.SetInputData(data)
    w.SetFileName(out(name))
    if binary:
        w.SetFileTypeToBinary()
    else:
        w.SetFileTypeToASCII()
    if version42:
        w.SetFileVersion(42)
    assert w.Write() == 1, name


def vtk_files():
    img = image()
    variants = [
        ("vti_ascii.vti", dict(mode="ascii")),
        ("vti_base64.vti", dict(mode="binary")),
        ("vti_base64_zlib.vti", dict(mode="binary", compress=True)),
        ("vti_appended_raw.vti", dict(mode="appended")),
        ("vti_appended_raw_zlib_u32.vti", dict(mode="appended", compress=True, header64=False)),
        ("vti_appended_raw_zlib_u64.vti", dict(mode="appended", compress=True)),
        ("vti_appended_base64.vti", dict(mode="appended", encode=True, header64=False)),
        ("vti_appended_base64_zlib.vti", dict(mode="appended", encode=True, compress=True)),
        ("vti_bigendian_zlib_u32.vti", dict(mode="appended", compress=True, header64=False,
                                            big_endian=True)),
        ("vti_bigendian_base64.vti", dict(mode="binary", big_endian=True)),
    ]
    for name, kw in variants:
        write_xml(vtk.vtkXMLImageDataWriter, img, name, **kw)
    sg = curvilinear()
    write_xml(vtk.vtkXMLStructuredGridWriter, sg, "vts_ascii.vts", "ascii")
    write_xml(vtk.vtkXMLStructuredGridWriter, sg, "vts_appended_zlib.vts", "appended", compress=True)
    write_xml(vtk.vtkXMLStructuredGridWriter, sg, "vts_base64_u32.vts", "binary", header64=False)
    ug = tets()
    write_xml(vtk.vtkXMLUnstructuredGridWriter, ug, "vtu_ascii.vtu", "ascii")
    write_xml(vtk.vtkXMLUnstructuredGridWriter, ug, "vtu_base64_zlib.vtu", "binary", compress=True)
    write_xml(vtk.vtkXMLUnstructuredGridWriter, ug, "vtu_appended_raw_u32.vtu", "appended",
              header64=False)
    # Two boundary triangles added: skipped with a warning by the reader.
    write_xml(vtk.vtkXMLUnstructuredGridWriter, tets([(vtk.VTK_TRIANGLE, (0, 1, 3)),
                                                      (vtk.VTK_TRIANGLE, (4, 5, 7))]),
              "vtu_with_triangles.vtu", "ascii")
    # A hexahedron: not a tetrahedron, an error naming the type.
    write_xml(vtk.vtkXMLUnstructuredGridWriter, tets([(vtk.VTK_HEXAHEDRON, (0, 1, 3, 2, 4, 5, 7, 6))]),
              "vtu_hexahedron.vtu", "ascii")

    # A wedge and a pyramid sharing the quadrilateral x + y = 1: split into 3 + 2 tetrahedra.
    wp = vtk.vtkUnstructuredGrid()
    p = vtk.vtkPoints()
    for xyz in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (0, 1, 1), (1, 1, 0.5)]:
        p.InsertNextPoint(*xyz)
    wp.SetPoints(p)
    for cell_type, verts in [(vtk.VTK_WEDGE, (0, 1, 2, 3, 4, 5)), (vtk.VTK_PYRAMID, (1, 2, 5, 4, 6))]:
        ids = vtk.vtkIdList()
        for v in verts:
            ids.InsertNextId(v)
        wp.InsertNextCell(cell_type, ids)
    add(wp.GetPointData(), "f", np.arange(7, dtype=np.float64))
    write_xml(vtk.vtkXMLUnstructuredGridWriter, wp, "vtu_wedge_pyramid.vtu", "ascii")

    # Legacy: the image as STRUCTURED_POINTS with a subset of arrays (legacy writers keep one
    # active SCALARS and the rest as FIELD arrays).
    sp = vtk.vtkImageData()
    sp.DeepCopy(img)
    sp.GetPointData().SetActiveScalars("f32")
    sp.GetPointData().SetActiveVectors("vec")
    for binary in (False, True):
        tag = "binary" if binary else "ascii"
        write_legacy(vtk.vtkStructuredPointsWriter, sp, "legacy_points_%s.vtk" % tag, binary)
        write_legacy(vtk.vtkStructuredGridWriter, sg, "legacy_sgrid_%s.vtk" % tag, binary)
        write_legacy(vtk.vtkUnstructuredGridWriter, ug, "legacy_ugrid_%s.vtk" % tag, binary)
        write_legacy(vtk.vtkUnstructuredGridWriter, ug, "legacy_ugrid_%s_v42.vtk" % tag, binary,
                     version42=True)


FORTRAN = r"""
program p3d
  implicit none
  integer, parameter :: ni = 3, nj = 4, nk = 2
  integer :: i, j, k, n
  PREC :: x(ni,nj,nk), y(ni,nj,nk), z(ni,nj,nk), q(ni,nj,nk,5), fun(ni,nj,nk,2)
  integer :: ib(ni,nj,nk)
  PREC :: mach, alpha, re, time
  do k = 1, nk
    do j = 1, nj
      do i = 1, ni
        x(i,j,k) = (i-1) + 0.5*(j-1)
        y(i,j,k) = 2.0*(j-1) + 0.25*(k-1)
        z(i,j,k) = 3.0*(k-1) + 0.125*(i-1)
        do n = 1, 5
          q(i,j,k,n) = n*1000 + (i-1) + 10*(j-1) + 100*(k-1)
        end do
        fun(i,j,k,1) = (i-1) - (j-1)
        fun(i,j,k,2) = 0.5*(k-1)
        ib(i,j,k) = mod(i+j+k, 2)
      end do
    end do
  end do
  mach = 0.5; alpha = 1.0; re = 100.0; time = 3.25
  open(10, file='GRID', form='unformatted', ACCESS)
  MULTI
  write(10) ni, nj, nk
  IBLANK
  close(10)
  open(11, file='SOLN', form='unformatted', ACCESS)
  MULTI11
  write(11) ni, nj, nk
  write(11) mach, alpha, re, time
  write(11) ((((q(i,j,k,n), i=1,ni), j=1,nj), k=1,nk), n=1,5)
  close(11)
  open(12, file='FUNC', form='unformatted', ACCESS)
  write(12) ni, nj, nk, 2
  write(12) ((((fun(i,j,k,n), i=1,ni), j=1,nj), k=1,nk), n=1,2)
  close(12)
end program
"""


def plot3d_files():
    variants = [
        # name, precision, access, big endian, multi-block prefix, iblank
        ("p3d_le_markers", "real(4)", "access='sequential'", False, False, False),
        ("p3d_be_markers_f64_iblank", "real(8)", "access='sequential'", True, False, True),
        ("p3d_le_stream_multiblock", "real(4)", "access='stream'", False, True, False),
    ]
    with tempfile.TemporaryDirectory() as tmp:
        for name, prec, access, big, multi, iblank in variants:
            src = (FORTRAN.replace("PREC", prec).replace("ACCESS", access)
                   .replace("GRID", name + ".xyz").replace("SOLN", name + ".q")
                   .replace("FUNC", name + ".f")
                   .replace("MULTI11", "write(11) 1" if multi else "")
                   .replace("MULTI", "write(10) 1" if multi else "")
                   .replace("IBLANK", "write(10) x, y, z, ib" if iblank else "write(10) x, y, z"))
            path = os.path.join(tmp, name + ".f90")
            with open(path, "w") as fh:
                fh.write(src)
            exe = os.path.join(tmp, name)
            flags = ["-fconvert=big-endian"] if big else ["-fconvert=little-endian"]
            subprocess.check_call(["gfortran", *flags, "-o", exe, path])
            subprocess.check_call([exe], cwd=HERE)
            check_plot3d_with_vtk(name, big, multi, iblank, prec == "real(8)")


def check_plot3d_with_vtk(name, big, multi, iblank, f64):
    """VTK's own PLOT3D reader must read the fixture and see the formulas."""
    r = vtk.vtkMultiBlockPLOT3DReader()
    r.SetXYZFileName(out(name + ".xyz"))
    r.SetQFileName(out(name + ".q"))
    r.SetBinaryFile(1)
    r.SetMultiGrid(1 if multi else 0)
    r.SetHasByteCount(0 if "stream" in name else 1)
    r.SetIBlanking(1 if iblank else 0)
    r.SetTwoDimensionalGeometry(0)
    r.SetForceRead(1)
    if big:
        r.SetByteOrderToBigEndian()
    else:
        r.SetByteOrderToLittleEndian()
    r.SetDoublePrecision(1 if f64 else 0)
    r.Update()
    block = r.GetOutput().GetBlock(0)
    assert block is not None and block.GetDimensions() == (3, 4, 2), name
    pts = ns.vtk_to_numpy(block.GetPoints().GetData())
    i, j, k = node_grid((3, 4, 2))
    assert np.allclose(pts[:, 0], i + 0.5 * j), name
    assert np.allclose(pts[:, 2], 3.0 * k + 0.125 * i), name
    rho = ns.vtk_to_numpy(block.GetPointData().GetArray("Density"))
    assert np.allclose(rho, 1000 + i + 10 * j + 100 * k), name


def nrrd_files():
    f = f_values(DIMS).astype(np.float32)
    g = (g_values(DIMS) - 10).astype(np.int16)
    with tempfile.TemporaryDirectory() as tmp:
        raw_f = os.path.join(tmp, "f.raw")
        f.astype("<f4").tofile(raw_f)
        raw_g = os.path.join(tmp, "g.raw")
        g.astype(">i2").tofile(raw_g)
        sizes = [str(d) for d in DIMS]
        sp = [str(s) for s in SPACING]

        def make(raw, typ, endian, output, encoding, out_endian, extra=()):
            made = os.path.join(tmp, "made.nrrd")
            subprocess.check_call(["teem-unu", "make", "-i", raw, "-t", typ, "-s", *sizes,
                                   "-en", endian, *extra, "-o", made])
            # (unu save -en with the ascii encoding byte-swaps the values: give it only for
            # binary encodings.)
            endian = ["-en", out_endian] if encoding != "ascii" else []
            subprocess.check_call(["teem-unu", "save", "-i", made, "-f", "nrrd", "-e", encoding,
                                   *endian, "-o", out(output)])

        make(raw_f, "float", "little", "nrrd_raw_little.nrrd", "raw", "little",
             ["-sp", *sp])
        make(raw_f, "float", "little", "nrrd_gzip_big.nrrd", "gzip", "big", ["-sp", *sp])
        make(raw_g, "short", "big", "nrrd_ascii_short.nrrd", "ascii", "big", ["-sp", *sp])
        make(raw_f, "float", "little", "nrrd_space_gzip.nrrd", "gzip", "little",
             ["-spc", "RAS", "-orig", "(0.5,-1,2)",
              "-dirs", "(0.5,0,0) (0,0.25,0) (0,0,2)"])
        # Detached header beside its raw data.
        made = os.path.join(tmp, "made.nrrd")
        subprocess.check_call(["teem-unu", "make", "-i", raw_g, "-t", "short", "-s", *sizes,
                               "-en", "big", "-sp", *sp, "-o", made])
        subprocess.check_call(["teem-unu", "save", "-i", made, "-f", "nrrd", "-e", "raw",
                               "-en", "big", "-o", out("nrrd_detached.nhdr")])


def raw_files():
    f = f_values(DIMS)
    f.astype("<f4").tofile(out("raw_f32_le.raw"))
    g = (g_values(DIMS) - 10).astype(">i2")
    with open(out("raw_i16_be_header16.raw"), "wb") as fh:
        fh.write(b"HEADER0123456789")  # 16 bytes to skip
        fh.write(g.tobytes())


def main():
    vtk_files()
    plot3d_files()
    nrrd_files()
    raw_files()
    print("fixtures written to", HERE)


if __name__ == "__main__":
    sys.exit(main())

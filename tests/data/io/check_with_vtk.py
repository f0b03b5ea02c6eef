#!/usr/bin/python3
"""Reads files that tviv wrote with VTK's own readers (python3-vtk9) and prints what VTK sees,
failing if VTK cannot read one. Used by hand, not by the test suite:

  TVIV_IO_KEEP_DIR=/tmp/tviv-out build/tests/test_core_io_writers
  /usr/bin/python3 tests/data/io/check_with_vtk.py /tmp/tviv-out/*
"""
import sys

import vtk

READERS = {"vti": vtk.vtkXMLImageDataReader, "vts": vtk.vtkXMLStructuredGridReader,
           "vtu": vtk.vtkXMLUnstructuredGridReader}


def main(files):
    bad = 0
    for name in files:
        ext = name.rsplit(".", 1)[-1]
        if ext not in READERS:
            continue
        r = READERS[ext]()
        r.SetFileName(name)
        r.Update()
        out = r.GetOutput()
        pd = out.GetPointData()
        arrays = ["%s%s" % (pd.GetArrayName(i), pd.GetArray(i).GetRange(-1 if pd.GetArray(i).GetNumberOfComponents() > 1 else 0))
                  for i in range(pd.GetNumberOfArrays())]
        ok = r.GetErrorCode() == 0 and out.GetNumberOfPoints() > 0
        bad += not ok
        print("%s %s: %d points, %d cells, arrays %s" % ("ok " if ok else "BAD", name,
              out.GetNumberOfPoints(), out.GetNumberOfCells(), ", ".join(arrays)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

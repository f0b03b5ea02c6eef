// Writing legacy VTK (.vtk) and NRRD (.nrrd, .nhdr): the files are checked three ways.
//   1. tviv's reader gives back the same grid and bit-identical arrays;
//   2. the bytes follow the formats' specifications, checked here by hand: the header lines,
//      then the data as big-endian (VTK) or the declared byte order (NRRD) values, decoded by
//      this test (gzip by the system's `gzip -dc`, not by tviv);
//   3. VTK's own readers (vtkDataSetReader, vtkNrrdReader from the `vtk` Python module, which
//      Debian's python3-paraview ships) read the same points, cells and values; skipped with a
//      message where that module is absent.
// Before this writer, write_dataset refused .vtk and .nrrd ("cannot write '.vtk' files").
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv::test {
namespace {

namespace fs = std::filesystem;

// Values with no short decimal form (ascii must be shortest round-trip exact), not floats.
double awkward(std::int64_t n) { return std::sin(0.37 * double(n)) * 1e3 + 1.0 / 3.0; }

Dataset regular_dataset() {
  Dataset d;
  d.grid = RegularGrid{{4, 3, 2}, {0.1, -2.0 / 3.0, 7}, {0.3, 1.0 / 7.0, 2}};
  DataArray f{"f", 1, {}}, half{"half steps", 1, {}}, v{"v", 3, {}}, c{"cells", 1, {}};
  for (std::int64_t n = 0; n < 24; ++n) {
    f.values.push_back(awkward(n));
    half.values.push_back(0.5 * double(n));  // exactly floats: written as float
    v.values.insert(v.values.end(), {awkward(n + 1), -awkward(n), 1e-300 * double(n)});
  }
  for (std::int64_t n = 0; n < cell_count(d.grid); ++n) c.values.push_back(awkward(7 * n));
  d.point_arrays = {f, half, v};
  d.cell_arrays = {c};
  d.time = 1.0 / 3.0;
  d.has_time = true;
  return d;
}

Dataset curvilinear_dataset() {
  Dataset d = regular_dataset();
  CurvilinearGrid g{{4, 3, 2}, {}};
  for (std::int64_t n = 0; n < 24; ++n) {
    const Vec3 p = node_position(d.grid, n);
    g.points.push_back({p[0] + 0.01 * std::sin(p[1]), p[1], p[2] * (1 + 0.1 * p[0])});
  }
  d.grid = g;
  return d;
}

Dataset tet_dataset() {
  Dataset d;
  TetrahedralGrid t;
  for (int n = 0; n < 8; ++n)
    t.points.push_back({double(n & 1) / 3, double((n >> 1) & 1) * 0.7, double(n >> 2) + 0.1});
  t.tets = {{0, 1, 2, 4}, {3, 1, 2, 7}, {5, 1, 4, 7}, {6, 2, 4, 7}, {1, 2, 4, 7}};
  d.grid = t;
  DataArray f{"f", 1, {}}, c{"cid", 1, {0, 1, 2, 3, 4}};
  for (int n = 0; n < 8; ++n) f.values.push_back(awkward(n));
  d.point_arrays = {f};
  d.cell_arrays = {c};
  return d;
}

Dataset one_array(Dataset d, std::size_t which) {
  d.point_arrays = {d.point_arrays.at(which)};
  d.cell_arrays.clear();
  return d;
}

void expect_same(const Dataset& got, const Dataset& want, bool names_kept = true) {
  EXPECT_EQ(got.grid, want.grid);
  ASSERT_EQ(got.point_arrays.size(), want.point_arrays.size());
  for (std::size_t i = 0; i < want.point_arrays.size(); ++i) {
    const DataArray& a = got.point_arrays[i];
    const DataArray& b = want.point_arrays[i];
    if (names_kept) EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.components, b.components);
    ASSERT_EQ(a.values.size(), b.values.size());
    for (std::size_t k = 0; k < a.values.size(); ++k)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.values[k]), std::bit_cast<std::uint64_t>(b.values[k]))
          << b.name << "[" << k << "]";
  }
  EXPECT_EQ(got.has_time, want.has_time);
  if (want.has_time) EXPECT_EQ(got.time, want.time);
}

TEST(WriteLegacyVtk, EveryGridKindAndEncodingReadsBackBitIdentical) {
  TempDir dir;
  for (const char* encoding : {"binary", "ascii"}) {
    for (const auto& [name, data] : {std::pair{"regular", regular_dataset()},
                                     std::pair{"curvilinear", curvilinear_dataset()},
                                     std::pair{"tetrahedral", tet_dataset()}}) {
      SCOPED_TRACE(std::string(name) + " " + encoding);
      const fs::path file = dir / (std::string(name) + "_" + encoding + ".vtk");
      write_dataset(file, data, WriteOptions{encoding});
      const Dataset back = read_dataset(file.string());
      expect_same(back, data);
      ASSERT_EQ(back.cell_arrays.size(), data.cell_arrays.size());
      for (std::size_t i = 0; i < data.cell_arrays.size(); ++i)
        EXPECT_EQ(back.cell_arrays[i].values, data.cell_arrays[i].values);
    }
  }
}

// The header lines and the data bytes of a binary STRUCTURED_POINTS file, per the VTK file
// format's specification: keyword lines, then count x 4-byte big-endian floats and a newline.
TEST(WriteLegacyVtk, BinaryLayoutFollowsTheSpecification) {
  TempDir dir;
  const Dataset data = one_array(regular_dataset(), 1);  // "half steps": exactly floats
  write_dataset(dir / "s.vtk", data);
  const std::string bytes = read_text(dir / "s.vtk");
  std::size_t pos = 0;
  auto next_line = [&] {
    const std::size_t eol = bytes.find('\n', pos);
    EXPECT_NE(eol, std::string::npos);
    std::string l = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    return l;
  };
  EXPECT_EQ(next_line(), "# vtk DataFile Version 3.0");
  next_line();  // title
  EXPECT_EQ(next_line(), "BINARY");
  EXPECT_EQ(next_line(), "DATASET STRUCTURED_POINTS");
  EXPECT_EQ(next_line(), "FIELD FieldData 1");
  EXPECT_EQ(next_line(), "TimeValue 1 1 double");
  std::uint64_t t_bits = 0;
  for (int i = 0; i < 8; ++i) t_bits = (t_bits << 8) | static_cast<unsigned char>(bytes[pos + i]);
  EXPECT_EQ(std::bit_cast<double>(t_bits), 1.0 / 3.0);
  pos += 8;
  EXPECT_EQ(next_line(), "");  // the newline after the binary block
  EXPECT_EQ(next_line(), "DIMENSIONS 4 3 2");
  EXPECT_EQ(next_line(), "ORIGIN 0.1 -0.6666666666666666 7");
  EXPECT_EQ(next_line(), "SPACING 0.3 0.14285714285714285 2");
  EXPECT_EQ(next_line(), "POINT_DATA 24");
  EXPECT_EQ(next_line(), "SCALARS half%20steps float 1");
  EXPECT_EQ(next_line(), "LOOKUP_TABLE default");
  ASSERT_EQ(bytes.size(), pos + 24 * 4 + 1);
  for (std::size_t n = 0; n < 24; ++n) {
    std::uint32_t b = 0;
    for (int i = 0; i < 4; ++i) b = (b << 8) | static_cast<unsigned char>(bytes[pos + 4 * n + i]);
    EXPECT_EQ(std::bit_cast<float>(b), 0.5f * float(n)) << n;
  }
  EXPECT_EQ(bytes.back(), '\n');
}

TEST(WriteNrrd, AttachedAndDetachedRawAndGzipReadBackBitIdentical) {
  TempDir dir;
  for (const char* ext : {".nrrd", ".nhdr"})
    for (const char* encoding : {"raw", "gzip"})
      for (std::size_t which : {0, 1, 2}) {  // double, float, 3 components
        SCOPED_TRACE(std::string(ext) + " " + encoding + " array " + std::to_string(which));
        const Dataset data = one_array(regular_dataset(), which);
        const fs::path file = dir / ("a" + std::to_string(which) + encoding + ext);
        write_dataset(file, data, WriteOptions{encoding});
        Dataset back = read_dataset(file.string());
        back.has_time = data.has_time;  // NRRD stores the time as a comment-like key/value
        back.time = data.time;
        expect_same(back, data, false);  // NRRD has no array name: the reader says "values"
        if (std::string(ext) == ".nhdr") {
          const std::string data_file = std::string("a") + std::to_string(which) + encoding +
                                        (std::string(encoding) == "gzip" ? ".raw.gz" : ".raw");
          EXPECT_TRUE(fs::exists(dir / data_file));
          EXPECT_NE(read_text(file).find("data file: " + data_file + "\n"), std::string::npos);
        }
      }
}

// The header fields the NRRD specification requires, the blank line, then the values in the
// declared byte order; the gzip stream is decoded by the system's gzip, not by tviv.
TEST(WriteNrrd, LayoutFollowsTheSpecification) {
  TempDir dir;
  const Dataset data = one_array(regular_dataset(), 0);  // doubles
  for (const char* encoding : {"raw", "gzip"}) {
    SCOPED_TRACE(encoding);
    const fs::path file = dir / (std::string(encoding) + ".nrrd");
    write_dataset(file, data, WriteOptions{encoding});
    const std::string bytes = read_text(file);
    const std::size_t end = bytes.find("\n\n");
    ASSERT_NE(end, std::string::npos);
    const std::string header = bytes.substr(0, end + 1);
    EXPECT_EQ(header.rfind("NRRD0004\n", 0), 0u);
    for (const std::string field : std::vector<std::string>{
             "type: double\n", "dimension: 3\n", "space dimension: 3\n", "sizes: 4 3 2\n",
          "space directions: (0.3,0,0) (0,0.14285714285714285,0) (0,0,2)\n",
          "space origin: (0.1,-0.6666666666666666,7)\n", "encoding: " + std::string(encoding) + "\n"})
      EXPECT_NE(header.find(field), std::string::npos) << field;
    const bool little = header.find("endian: little\n") != std::string::npos;
    EXPECT_TRUE(little || header.find("endian: big\n") != std::string::npos);
    std::string payload = bytes.substr(end + 2);
    if (std::string(encoding) == "gzip") {
      write_text(dir / "payload.gz", payload);
      ASSERT_EQ(std::system(("gzip -dc '" + (dir / "payload.gz").string() + "' > '" +
                             (dir / "payload").string() + "'")
                                .c_str()),
                0);
      payload = read_text(dir / "payload");
    }
    ASSERT_EQ(payload.size(), 24u * 8);
    for (std::size_t n = 0; n < 24; ++n) {
      std::uint64_t b = 0;
      for (int i = 0; i < 8; ++i) {
        const auto byte = static_cast<unsigned char>(payload[8 * n + (little ? 7 - i : i)]);
        b = (b << 8) | byte;
      }
      EXPECT_EQ(std::bit_cast<double>(b), data.point_arrays[0].values[n]) << n;
    }
  }
}

TEST(WriteNrrd, RefusesWhatNrrdCannotHoldNamingTheFile) {
  TempDir dir;
  auto error_of = [&](const Dataset& d, const std::string& name) {
    try {
      write_dataset(dir / name, d);
    } catch (const InputError& e) {
      EXPECT_FALSE(fs::exists(dir / name));
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string many = error_of(regular_dataset(), "many.nrrd");
  EXPECT_NE(many.find("many.nrrd"), std::string::npos) << many;
  EXPECT_NE(many.find("one point array"), std::string::npos) << many;
  EXPECT_NE(many.find("--array"), std::string::npos) << many;
  const std::string curvy = error_of(one_array(curvilinear_dataset(), 0), "curvy.nrrd");
  EXPECT_NE(curvy.find("regular grid"), std::string::npos) << curvy;
  try {
    write_dataset(dir / "x.nrrd", one_array(regular_dataset(), 0), WriteOptions{"bzip2"});
    ADD_FAILURE() << "bzip2 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("raw or gzip"), std::string::npos) << e.what();
  }
}

// VTK's readers, where the vtk Python module is installed.
std::string vtk_python() {
  for (const char* py : {"/usr/bin/python3", "python3"})
    if (std::system((std::string(py) + " -c 'import vtkmodules.vtkIOLegacy, vtkmodules.vtkIOImage' "
                                       ">/dev/null 2>&1")
                        .c_str()) == 0)
      return py;
  return "";
}

// Prints, per file, what VTK read: point and cell counts, and every point array's values.
const char* kVtkReadScript = R"(
import json, sys
from vtkmodules.vtkIOLegacy import vtkDataSetReader
from vtkmodules.vtkIOImage import vtkNrrdReader
out = {}
for name in sys.argv[1:]:
    if name.endswith('.vtk'):
        r = vtkDataSetReader()
        r.ReadAllScalarsOn()
    else:
        r = vtkNrrdReader()
    r.SetFileName(name)
    r.Update()
    d = r.GetOutput()
    pd = d.GetPointData()
    arrays = {}
    for i in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(i)
        # NRRD has no array name (VTK calls it after its reader): the one array is 'values'.
        arrays[a.GetName() if name.endswith('.vtk') else 'values'] = [a.GetComponent(t, c) for t in range(a.GetNumberOfTuples())
                                         for c in range(a.GetNumberOfComponents())]
    fd = d.GetFieldData()
    time = fd.GetArray('TimeValue').GetValue(0) if fd and fd.GetArray('TimeValue') else None
    out[name] = {'points': d.GetNumberOfPoints(), 'cells': d.GetNumberOfCells(),
                 'arrays': arrays, 'time': time,
                 'first_point': list(d.GetPoint(0)), 'last_point': list(d.GetPoint(d.GetNumberOfPoints() - 1))}
print(json.dumps(out))
)";

// For VTK's NRRD reader, whose guess takes a fastest axis of 9 or fewer samples as the
// components of a vector (vtkNrrdReader::ReadHeader; it reads no "kinds"): 10 x 3 x 2 nodes.
Dataset wide_dataset(std::size_t which) {
  Dataset d = one_array(regular_dataset(), which);
  auto& g = std::get<RegularGrid>(d.grid);
  g.dims = {10, 3, 2};
  DataArray& a = d.point_arrays[0];
  a.values.clear();
  for (std::int64_t n = 0; n < 60 * a.components; ++n)
    a.values.push_back(which == 1 ? 0.25 * double(n) : awkward(n));
  return d;
}

TEST(WriteLegacyVtkAndNrrd, VtkReadsTheSameValues) {
  const std::string py = vtk_python();
  if (py.empty()) GTEST_SKIP() << "the vtk Python module (python3-paraview or python3-vtk9) is not installed";
  TempDir dir;
  struct Case {
    std::string file;
    Dataset data;
  };
  std::vector<Case> cases = {
      {(dir / "regular.vtk").string(), regular_dataset()},
      {(dir / "regular_ascii.vtk").string(), regular_dataset()},
      {(dir / "curvilinear.vtk").string(), curvilinear_dataset()},
      {(dir / "tets.vtk").string(), tet_dataset()},
      {(dir / "raw.nrrd").string(), wide_dataset(0)},
      {(dir / "gzip.nrrd").string(), wide_dataset(0)},
      {(dir / "gzip_floats.nrrd").string(), wide_dataset(1)},
      {(dir / "vector.nhdr").string(), wide_dataset(2)},
      {(dir / "raw.nhdr").string(), wide_dataset(0)},
  };
  // Not a detached gzip header: VTK 9.2's reader reads such data one value off when the gzip
  // file is larger than the data it holds (as for these incompressible doubles; a file of
  // compressible values reads right), whoever wrote it (Python's gzip module and gzip(1) give
  // the same); tviv's reader and `gzip -dc` check those files above.
  std::string args;
  for (const Case& c : cases) {
    const bool ascii = c.file.find("ascii") != std::string::npos;
    const bool gzip = c.file.find("gzip") != std::string::npos;
    write_dataset(c.file, c.data, WriteOptions{ascii ? "ascii" : gzip ? "gzip" : ""});
    args += " '" + c.file + "'";
  }
  write_text(dir / "read.py", kVtkReadScript);
  const std::string cmd = py + " '" + (dir / "read.py").string() + "'" + args + " > '" +
                          (dir / "out.json").string() + "' 2> '" + (dir / "err.txt").string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(dir / "err.txt");
  const nlohmann::json got = nlohmann::json::parse(read_text(dir / "out.json"));
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const nlohmann::json& g = got.at(c.file);
    EXPECT_EQ(g["points"].get<std::int64_t>(), node_count(c.data.grid));
    EXPECT_EQ(g["cells"].get<std::int64_t>(), cell_count(c.data.grid));
    const Vec3 first = node_position(c.data.grid, 0);
    const Vec3 last = node_position(c.data.grid, node_count(c.data.grid) - 1);
    for (int a = 0; a < 3; ++a) {
      // VTK computes an image's points as origin + index x spacing in double, as tviv does.
      EXPECT_EQ(g["first_point"][a].get<double>(), first[a]);
      EXPECT_EQ(g["last_point"][a].get<double>(), last[a]);
    }
    const bool nrrd = c.file.find(".n") != std::string::npos;
    for (const DataArray& a : c.data.point_arrays) {
      const std::string name = nrrd ? "values" : a.name;
      ASSERT_TRUE(g["arrays"].contains(name)) << name << " in " << g["arrays"].dump().substr(0, 200);
      // Python's json writes doubles in shortest round-trip form: exact equality.
      EXPECT_EQ(g["arrays"][name].get<std::vector<double>>(), a.values) << name;
    }
    if (!nrrd && c.data.has_time) EXPECT_EQ(g["time"].get<double>(), c.data.time);
  }
}

}  // namespace
}  // namespace tviv::test

// Writers: write -> read is bit-identical in every encoding; the same field written to two
// formats reads back identical; failures leave no file.
#include <gtest/gtest.h>

#include <cmath>

#include "io_fixtures.hpp"
#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/io_vtk.hpp"

namespace tviv::test {
namespace {

namespace fs = std::filesystem;

// Values with no short decimal form, so that ascii output must be shortest-round-trip exact.
double awkward(std::int64_t n) { return std::sin(0.37 * double(n)) * 1e3 + 1.0 / 3.0; }

Dataset regular_dataset() {
  Dataset d;
  d.grid = RegularGrid{{5, 4, 3}, {0.1, -2.0 / 3.0, 7}, {0.3, 1.0 / 7.0, 2}};
  DataArray f{"f", 1, {}}, v{"v", 3, {}}, c{"cells", 1, {}};
  for (std::int64_t n = 0; n < 60; ++n) {
    f.values.push_back(awkward(n));
    v.values.insert(v.values.end(), {awkward(n + 1), -awkward(n), 1e-300 * n});
  }
  for (std::int64_t n = 0; n < cell_count(d.grid); ++n) c.values.push_back(awkward(7 * n));
  d.point_arrays = {f, v};
  d.cell_arrays = {c};
  d.time = 1.0 / 3.0;
  d.has_time = true;
  return d;
}

Dataset curvilinear_dataset() {
  Dataset d = regular_dataset();
  CurvilinearGrid g{{5, 4, 3}, {}};
  for (std::int64_t n = 0; n < 60; ++n) {
    const Vec3 p = node_position(d.grid, n);
    g.points.push_back({p[0] + 0.01 * std::sin(p[1]), p[1], p[2] * (1 + 0.1 * p[0])});
  }
  d.grid = g;
  return d;
}

Dataset tet_dataset() {
  Dataset d;
  TetrahedralGrid t;
  for (int n = 0; n < 8; ++n) t.points.push_back({double(n & 1) / 3, double((n >> 1) & 1) * 0.7, double(n >> 2) + 0.1});
  t.tets = {{0, 1, 2, 4}, {3, 1, 2, 7}, {5, 1, 4, 7}, {6, 2, 4, 7}, {1, 2, 4, 7}};
  d.grid = t;
  DataArray f{"f", 1, {}}, c{"cid", 1, {0, 1, 2, 3, 4}};
  for (int n = 0; n < 8; ++n) f.values.push_back(awkward(n));
  d.point_arrays = {f};
  d.cell_arrays = {c};
  return d;
}

void expect_same(const Dataset& a, const Dataset& b) {
  EXPECT_TRUE(a.grid == b.grid);
  ASSERT_EQ(a.point_arrays.size(), b.point_arrays.size());
  for (std::size_t i = 0; i < a.point_arrays.size(); ++i) {
    EXPECT_EQ(a.point_arrays[i].name, b.point_arrays[i].name);
    EXPECT_EQ(a.point_arrays[i].components, b.point_arrays[i].components);
    EXPECT_EQ(a.point_arrays[i].values, b.point_arrays[i].values);
  }
  ASSERT_EQ(a.cell_arrays.size(), b.cell_arrays.size());
  for (std::size_t i = 0; i < a.cell_arrays.size(); ++i)
    EXPECT_EQ(a.cell_arrays[i].values, b.cell_arrays[i].values);
  EXPECT_EQ(a.has_time, b.has_time);
  EXPECT_EQ(a.time, b.time);
}

std::vector<VtkXmlWriteOptions> all_encodings() {
  std::vector<VtkXmlWriteOptions> out;
  for (VtkXmlEncoding e : {VtkXmlEncoding::Ascii, VtkXmlEncoding::Base64, VtkXmlEncoding::AppendedRaw,
                           VtkXmlEncoding::AppendedBase64})
    for (bool zlib : {false, true})
      for (bool u64 : {false, true}) {
        if (e == VtkXmlEncoding::Ascii && (zlib || !u64)) continue;
        VtkXmlWriteOptions o;
        o.encoding = e;
        o.zlib = zlib;
        o.header_uint64 = u64;
        o.block_size = 100;  // several blocks per array, and a partial last block
        out.push_back(o);
      }
  return out;
}

// With TVIV_IO_KEEP_DIR set, the files written are also kept there, so that VTK can be asked
// to read them (tests/data/io/check_with_vtk.py); the suite itself needs no VTK.
void keep_for_vtk(const fs::path& file, const VtkXmlWriteOptions& o) {
  const char* keep = std::getenv("TVIV_IO_KEEP_DIR");
  if (!keep) return;
  fs::create_directories(keep);
  const std::string tag = "_e" + std::to_string(int(o.encoding)) + (o.zlib ? "_zlib" : "") +
                          (o.header_uint64 ? "_u64" : "_u32");
  fs::copy_file(file, fs::path(keep) / (file.stem().string() + tag + file.extension().string()),
                fs::copy_options::overwrite_existing);
}

TEST(Writers, RoundTripIsIdenticalInEveryEncoding) {
  TempDir tmp;
  const std::pair<const char*, Dataset> cases[] = {
      {"r.vti", regular_dataset()}, {"c.vts", curvilinear_dataset()}, {"t.vtu", tet_dataset()}};
  for (const auto& [name, data] : cases) {
    for (const VtkXmlWriteOptions& o : all_encodings()) {
      SCOPED_TRACE(std::string(name) + " encoding " + std::to_string(int(o.encoding)) +
                   " zlib " + std::to_string(o.zlib) + " u64 " + std::to_string(o.header_uint64));
      write_vtk_xml(tmp / name, data, o);
      expect_same(data, read_dataset((tmp / name).string()));
      keep_for_vtk(tmp / name, o);
    }
    write_dataset(tmp / name, data);  // the default encoding
    expect_same(data, read_dataset((tmp / name).string()));
  }
}

TEST(Writers, ArraysOfExactFloatsAreWrittenAsFloat32) {
  Dataset d;
  d.grid = RegularGrid{{2, 1, 1}, {0, 0, 0}, {1, 1, 1}};
  d.point_arrays = {{"exact", 1, {0.5, -1.25}}, {"inexact", 1, {0.5, 0.1}}};
  VtkXmlWriteOptions o;
  o.encoding = VtkXmlEncoding::Ascii;
  const std::string xml = vtk_xml_text(d, ".vti", o);
  EXPECT_NE(xml.find("type=\"Float32\" Name=\"exact\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("type=\"Float64\" Name=\"inexact\""), std::string::npos) << xml;
}

TEST(Writers, VtkWrittenFixtureSurvivesReadWriteRead) {
  TempDir tmp;
  const Dataset d = read_dataset(fixture("vti_appended_raw_zlib_u32.vti").string());
  write_dataset(tmp / "copy.vti", d);
  expect_same(d, read_dataset((tmp / "copy.vti").string()));
  const Dataset u = read_dataset(fixture("vtu_base64_zlib.vtu").string());
  write_dataset(tmp / "copy.vtu", u);
  expect_same(u, read_dataset((tmp / "copy.vtu").string()));
}

// The same regular field as .vti, as .vts (points) and as .vtu (tetrahedra) reads back with
// identical node values and positions.
TEST(Writers, SameFieldInThreeFormatsReadsBackIdentical) {
  TempDir tmp;
  const Dataset d = regular_dataset();
  write_dataset(tmp / "a.vti", d);
  write_dataset(tmp / "a.vts", d);
  write_dataset(tmp / "a.vtu", d);
  const Dataset vti = read_dataset((tmp / "a.vti").string());
  const Dataset vts = read_dataset((tmp / "a.vts").string());
  const Dataset vtu = read_dataset((tmp / "a.vtu").string());
  ASSERT_TRUE(std::holds_alternative<CurvilinearGrid>(vts.grid));
  ASSERT_TRUE(std::holds_alternative<TetrahedralGrid>(vtu.grid));
  for (std::int64_t n = 0; n < 60; ++n) {
    EXPECT_EQ(node_position(vti.grid, n), node_position(vts.grid, n));
    EXPECT_EQ(node_position(vti.grid, n), node_position(vtu.grid, n));
  }
  EXPECT_EQ(vti.point_arrays[0].values, vts.point_arrays[0].values);
  EXPECT_EQ(vti.point_arrays[0].values, vtu.point_arrays[0].values);
  // 6 tetrahedra per hexahedron, all positively oriented, filling the box exactly (volumes
  // summed in double: 1e-12 relative covers rounding of 144 terms).
  const auto& t = std::get<TetrahedralGrid>(vtu.grid);
  ASSERT_EQ(t.tets.size(), 6u * 24u);
  double sum = 0;
  for (const auto& tet : t.tets) {
    const Vec3 &a = t.points[tet[0]], &b = t.points[tet[1]], &c = t.points[tet[2]], &e = t.points[tet[3]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double w[3] = {e[0] - a[0], e[1] - a[1], e[2] - a[2]};
    const double vol = (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                        u[2] * (v[0] * w[1] - v[1] * w[0])) / 6;
    EXPECT_GT(vol, 0);
    sum += vol;
  }
  const double box = (4 * 0.3) * (3.0 / 7.0) * (2 * 2);
  EXPECT_NEAR(sum, box, 1e-12 * box);
  // Cell arrays follow each tetrahedron's hexahedron.
  for (std::size_t i = 0; i < t.tets.size(); ++i)
    EXPECT_EQ(vtu.cell_arrays[0].values[i], d.cell_arrays[0].values[i / 6]);
}

TEST(Writers, RealViscousFingersThroughVtiAndVts) {
  TVIV_REQUIRE_DATA("viscous-fingers/001_density_001_064_2.0.vti");
  TempDir tmp;
  const Dataset d = read_dataset(data_file("viscous-fingers/001_density_001_064_2.0.vti").string());
  write_dataset(tmp / "vf.vti", d);
  write_dataset(tmp / "vf.vts", d);
  const Dataset a = read_dataset((tmp / "vf.vti").string());
  const Dataset b = read_dataset((tmp / "vf.vts").string());
  expect_same(d, a);
  EXPECT_EQ(a.point_arrays[0].values, b.point_arrays[0].values);
}

TEST(Writers, FailureLeavesNoFile) {
  TempDir tmp;
  EXPECT_THROW(write_dataset(tmp / "t.vti", tet_dataset()), InputError);  // not regular
  EXPECT_FALSE(std::filesystem::exists(tmp / "t.vti"));
  EXPECT_THROW(write_dataset(tmp / "t.vts", tet_dataset()), InputError);
  EXPECT_THROW(write_dataset(tmp / "no" / "such" / "folder.vti", regular_dataset()), InputError);
  EXPECT_THROW(write_dataset(tmp / "x.png", regular_dataset()), InputError);
  Dataset bad = regular_dataset();
  bad.point_arrays[0].values.pop_back();  // length mismatch
  EXPECT_THROW(write_dataset(tmp / "bad.vti", bad), InputError);
  EXPECT_FALSE(std::filesystem::exists(tmp / "bad.vti"));
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(tmp.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 0u);  // no temporaries left either
}

TEST(Writers, ExistingFileUntouchedOnFailure) {
  TempDir tmp;
  write_dataset(tmp / "keep.vti", regular_dataset());
  const std::string before = read_text(tmp / "keep.vti");
  Dataset bad = regular_dataset();
  bad.point_arrays[0].values.pop_back();
  EXPECT_THROW(write_dataset(tmp / "keep.vti", bad), InputError);
  EXPECT_EQ(read_text(tmp / "keep.vti"), before);
}

}  // namespace
}  // namespace tviv::test

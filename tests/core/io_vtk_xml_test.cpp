// VTK XML readers against files VTK itself wrote: the fixtures (every encoding VTK has) and the
// real viscous-fingers and tetra data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

#include "io_fixtures.hpp"
#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv::test {
namespace {

// (Loops rather than TEST_P: ctest's discovered names of parameterised tests lose their
// ENVIRONMENT property.)
void expect_vti_fixture(const std::string& name) {
  SCOPED_TRACE(name);
  const Dataset d = read_dataset(fixture(name).string());
  expect_fixture_grid(d.grid);
  expect_array(d, "f64", f_formula);
  expect_array(d, "f32", f_formula);  // multiples of 0.25 below 2^20: exact in float32
  for (const char* name : {"u8", "u16", "u32", "u64"}) expect_array(d, name, g_formula);
  for (const char* name : {"i8", "i16", "i32", "i64"}) expect_array(d, name, g_formula, -10.0);
  const DataArray* vec = d.find_point_array("vec");
  ASSERT_NE(vec, nullptr);
  ASSERT_EQ(vec->components, 3);
  for (std::int64_t n = 0; n < 24; ++n) {
    EXPECT_EQ(vec->values[3 * n], f_formula(n));
    EXPECT_EQ(vec->values[3 * n + 1], 2 * f_formula(n));
    EXPECT_EQ(vec->values[3 * n + 2], -f_formula(n));
  }
  ASSERT_EQ(d.cell_arrays.size(), 1u);
  EXPECT_EQ(d.cell_arrays[0].name, "cid");
  ASSERT_EQ(d.cell_arrays[0].values.size(), 6u);
  for (std::size_t c = 0; c < 6; ++c) EXPECT_EQ(d.cell_arrays[0].values[c], double(c));
  EXPECT_TRUE(d.has_time);
  EXPECT_EQ(d.time, 2.5);
}

TEST(VtiFixture, EveryEncodingVtkWritesReadsEveryArrayExactly) {
  for (const char* name :
       {"vti_ascii.vti", "vti_base64.vti", "vti_base64_zlib.vti", "vti_appended_raw.vti",
        "vti_appended_raw_zlib_u32.vti", "vti_appended_raw_zlib_u64.vti",
        "vti_appended_base64.vti", "vti_appended_base64_zlib.vti", "vti_bigendian_zlib_u32.vti",
        "vti_bigendian_base64.vti"})
    expect_vti_fixture(name);
}

TEST(VtiRead, ChoosesOneArrayByName) {
  ReadOptions o;
  o.array = "i16";
  const Dataset d = read_dataset(fixture("vti_appended_raw_zlib_u64.vti").string(), o);
  ASSERT_EQ(d.point_arrays.size(), 1u);
  expect_array(d, "i16", g_formula, -10.0);
  EXPECT_EQ(select_scalar(d, "i16", "x"), d.point_arrays[0].values);
  o.array = "vec:1";
  const Dataset v = read_dataset(fixture("vti_ascii.vti").string(), o);
  const std::vector<double> y = select_scalar(v, "vec:1", "x");
  for (std::int64_t n = 0; n < 24; ++n) EXPECT_EQ(y[n], 2 * f_formula(n));
}

TEST(VtiRead, UnknownArrayNameListsTheArrays) {
  ReadOptions o;
  o.array = "pressure";
  try {
    read_dataset(fixture("vti_appended_raw.vti").string(), o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vti_appended_raw.vti"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'pressure'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'f32'"), std::string::npos) << e.what();
  }
}

TEST(VtiRead, GridOnlySkipsArrays) {
  ReadOptions o;
  o.grid_only = true;
  const Dataset d = read_dataset(fixture("vti_appended_raw_zlib_u64.vti").string(), o);
  expect_fixture_grid(d.grid);
  EXPECT_TRUE(d.point_arrays.empty());
}

void expect_vts_fixture(const std::string& name) {
  SCOPED_TRACE(name);
  const Dataset d = read_dataset(fixture(name).string());
  const auto* g = std::get_if<CurvilinearGrid>(&d.grid);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->dims, (Index3{3, 3, 2}));
  ASSERT_EQ(g->points.size(), 18u);
  // VTK's ascii writer prints a limited number of digits: 1e-12 covers that rounding of values
  // below 4; binary encodings must be exact.
  const double tol = name.find("ascii") != std::string::npos ? 1e-12 : 0.0;
  for (std::int64_t n = 0; n < 18; ++n) {
    const double i = double(n % 3), j = double((n / 3) % 3), k = double(n / 9);
    EXPECT_NEAR(g->points[n][0], i + 0.1 * j, tol);
    EXPECT_NEAR(g->points[n][1], j + 0.05 * k * k, tol);
    EXPECT_NEAR(g->points[n][2], 1.5 * k + 0.01 * i, tol);
    EXPECT_EQ(d.point_arrays.at(0).values[n], i + 10 * j + 100 * k + 0.25);
  }
  EXPECT_TRUE(d.has_time);
  EXPECT_EQ(d.time, 1.0);
}

TEST(VtsFixture, ReadsPointsAndFieldInEachEncoding) {
  for (const char* name : {"vts_ascii.vts", "vts_appended_zlib.vts", "vts_base64_u32.vts"})
    expect_vts_fixture(name);
}

const std::array<std::array<std::int64_t, 4>, 5> kCubeTets{
    {{0, 1, 2, 4}, {3, 1, 2, 7}, {5, 1, 4, 7}, {6, 2, 4, 7}, {1, 2, 4, 7}}};

void expect_cube_tets(const Dataset& d) {
  const auto* t = std::get_if<TetrahedralGrid>(&d.grid);
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->points.size(), 8u);
  ASSERT_EQ(t->tets.size(), 5u);
  for (std::size_t c = 0; c < 5; ++c) EXPECT_EQ(t->tets[c], kCubeTets[c]);
  for (std::size_t n = 0; n < 8; ++n) {
    EXPECT_EQ(t->points[n], (Vec3{double(n & 1), double((n >> 1) & 1), double(n >> 2)}));
    EXPECT_EQ(d.find_point_array("f")->values[n], double(n & 1) + 2.0 * ((n >> 1) & 1) + 3.0 * (n >> 2));
  }
  ASSERT_EQ(d.cell_arrays.size(), 1u);
  for (std::size_t c = 0; c < 5; ++c) EXPECT_EQ(d.cell_arrays[0].values[c], double(c));
}

TEST(VtuRead, AsciiBase64ZlibAndAppendedRaw) {
  for (const char* name : {"vtu_ascii.vtu", "vtu_base64_zlib.vtu", "vtu_appended_raw_u32.vtu"}) {
    SCOPED_TRACE(name);
    expect_cube_tets(read_dataset(fixture(name).string()));
  }
}

TEST(VtuRead, SkipsTrianglesWithAWarningAndKeepsCellArraysAligned) {
  const Dataset d = read_dataset(fixture("vtu_with_triangles.vtu").string());
  expect_cube_tets(d);
  ASSERT_FALSE(d.warnings.empty());
  EXPECT_NE(d.warnings[0].find("skipped 2 cells"), std::string::npos) << d.warnings[0];
}

TEST(VtuRead, HexahedronIsAnErrorNamingTheType) {
  try {
    read_dataset(fixture("vtu_hexahedron.vtu").string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("vtu_hexahedron.vtu"), std::string::npos);
    EXPECT_NE(msg.find("VTK_HEXAHEDRON"), std::string::npos) << msg;
    EXPECT_NE(msg.find("12"), std::string::npos) << msg;
  }
}

// Checks the wedge + pyramid mesh of vtu_wedge_pyramid.vtu (under any labelling): 5 positive
// tetrahedra with the cells' closed-form volumes, and the shared quadrilateral x + y = 1 split
// identically from both sides.
void expect_wedge_pyramid(const Dataset& d) {
  const auto* t = std::get_if<TetrahedralGrid>(&d.grid);
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->tets.size(), 5u);  // 3 from the wedge (cell 0), 2 from the pyramid (cell 1)
  double wedge = 0, pyramid = 0;
  std::vector<std::array<std::int64_t, 3>> shared[2];
  for (std::size_t c = 0; c < 5; ++c) {
    const auto& tet = t->tets[c];
    const Vec3 &a = t->points[tet[0]], &b = t->points[tet[1]], &e = t->points[tet[2]], &f = t->points[tet[3]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {e[0] - a[0], e[1] - a[1], e[2] - a[2]};
    const double w[3] = {f[0] - a[0], f[1] - a[1], f[2] - a[2]};
    const double vol = (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                        u[2] * (v[0] * w[1] - v[1] * w[0])) / 6;
    EXPECT_GT(vol, 0) << "tet " << c;
    (c < 3 ? wedge : pyramid) += vol;
    for (int skip = 0; skip < 4; ++skip) {
      std::array<std::int64_t, 3> face{};
      int k = 0;
      bool on_plane = true;
      for (int i = 0; i < 4; ++i) {
        if (i == skip) continue;
        face[k++] = tet[i];
        const Vec3& p = t->points[tet[i]];
        on_plane = on_plane && p[0] + p[1] == 1.0;  // exact: coordinates are 0, 1
      }
      std::sort(face.begin(), face.end());
      if (on_plane) shared[c < 3 ? 0 : 1].push_back(face);
    }
  }
  // Closed forms: right prism 1/2 x 1, pyramid sqrt(2) base x (1/sqrt(2) height) / 3. 1e-15
  // covers the rounding of a handful of products of small integers and halves.
  EXPECT_NEAR(wedge, 0.5, 1e-15);
  EXPECT_NEAR(pyramid, 1.0 / 3.0, 1e-15);
  std::sort(shared[0].begin(), shared[0].end());
  std::sort(shared[1].begin(), shared[1].end());
  ASSERT_EQ(shared[0].size(), 2u);
  EXPECT_EQ(shared[0], shared[1]);
}

TEST(VtuRead, WedgeAndPyramidSplitConformingly) {
  expect_wedge_pyramid(read_dataset(fixture("vtu_wedge_pyramid.vtu").string()));
}

// The same two cells under relabellings of the 7 points (the split depends on the ids): every
// 20th of the 5040 permutations (all 5040 passed when tried, in ~25 s).
TEST(VtuRead, WedgeAndPyramidSplitConformingUnderRelabelling) {
  TempDir tmp;
  const Vec3 pts[7] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 0.5}};
  const int wedge[6] = {0, 1, 2, 3, 4, 5}, pyramid[5] = {1, 2, 5, 4, 6};
  std::array<int, 7> label{0, 1, 2, 3, 4, 5, 6};  // label[old] = new id
  int cases = 0, permutation = 0;
  do {
    if (permutation++ % 20 != 0) continue;
    std::array<Vec3, 7> by_new{};
    for (int o = 0; o < 7; ++o) by_new[label[o]] = pts[o];
    std::ostringstream x;
    x << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\"><UnstructuredGrid>"
      << "<Piece NumberOfPoints=\"7\" NumberOfCells=\"2\"><Points>"
      << "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">";
    for (const Vec3& p : by_new) x << p[0] << " " << p[1] << " " << p[2] << " ";
    x << "</DataArray></Points><Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">";
    for (int o : wedge) x << label[o] << " ";
    for (int o : pyramid) x << label[o] << " ";
    x << "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">6 11</DataArray>"
      << "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">13 14</DataArray>"
      << "</Cells></Piece></UnstructuredGrid></VTKFile>";
    write_text(tmp / "wp.vtu", x.str());
    SCOPED_TRACE(::testing::PrintToString(label));
    expect_wedge_pyramid(read_dataset((tmp / "wp.vtu").string()));
    ++cases;
  } while (std::next_permutation(label.begin(), label.end()) && !HasFailure());
  EXPECT_EQ(cases, 252);
}

// Real data written by VTK (appended raw, zlib, UInt64 headers).
TEST(VtiRealData, ViscousFingersStep1) {
  TVIV_REQUIRE_DATA("viscous-fingers/001_density_001_064_2.0.vti");
  const Dataset d = read_dataset(data_file("viscous-fingers/001_density_001_064_2.0.vti").string());
  const auto* g = std::get_if<RegularGrid>(&d.grid);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->dims, (Index3{64, 64, 64}));
  const std::vector<double> v = select_scalar(d, "ImageFile", "vf");
  ASSERT_EQ(v.size(), 64u * 64u * 64u);
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  EXPECT_EQ(*lo, 0.0);
  // RangeMax="76.763237" is the Float32 maximum printed to 8 digits.
  EXPECT_EQ(static_cast<float>(*hi), 76.763237f);
}

TEST(VtiRealData, ViscousFingersStep8) {
  TVIV_REQUIRE_DATA("viscous-fingers/008_density_008_064_2.0.vti");
  const Dataset d = read_dataset(data_file("viscous-fingers/008_density_008_064_2.0.vti").string());
  const std::vector<double> v = select_scalar(d, "", "vf");
  EXPECT_EQ(static_cast<float>(*std::max_element(v.begin(), v.end())), 88.063179f);
}

TEST(VtuRealData, TetraVtuQuadraticTetIsSplitIntoEight) {
  TVIV_REQUIRE_DATA("tetra/tetra.vtu");
  const Dataset d = read_dataset(data_file("tetra/tetra.vtu").string());
  const auto* t = std::get_if<TetrahedralGrid>(&d.grid);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->points.size(), 22u);
  // One VTK_QUADRATIC_TETRA (24, nodes 0-9) -> 8 linear tetrahedra over exactly its 10 nodes;
  // the two quadratic triangles are skipped.
  ASSERT_EQ(t->tets.size(), 8u);
  EXPECT_EQ(d.warnings.size(), 2u);
  std::vector<int> used(22, 0);
  for (const auto& tet : t->tets)
    for (std::int64_t v : tet) used.at(v)++;
  for (int v = 0; v < 22; ++v) EXPECT_EQ(used[v] > 0, v < 10) << "node " << v;
  for (int corner = 0; corner < 4; ++corner) EXPECT_EQ(used[corner], 1) << "corner " << corner;
  EXPECT_EQ(d.point_arrays.at(0).name, "scalars");
}

// Issue 16: a WholeExtent larger than the file's one Piece (VTK reads the whole grid with the
// rest unset) is read as the Piece with a warning naming both extents (the command prefixes the
// file, as for every reader warning), not without a word. The files are VTK's fixtures with only the WholeExtent attribute changed: the grid read
// must equal the unchanged file's, and the unchanged file gives no such warning.
TEST(VtkXmlRead, WholeExtentBeyondThePieceIsReadAsThePieceWithAWarning) {
  const TempDir dir;
  for (const auto& [name, element, whole, larger] :
       {std::tuple{"vti_ascii.vti", "ImageData", "0 3 0 2 0 1", "0 3 0 2 0 3"},
        std::tuple{"vts_ascii.vts", "StructuredGrid", "0 2 0 2 0 1", "0 4 0 2 0 1"}}) {
    SCOPED_TRACE(name);
    std::string text = read_text(fixture(name));
    const std::string attribute = std::string("WholeExtent=\"") + whole + "\"";
    const auto at = text.find(attribute);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, attribute.size(), std::string("WholeExtent=\"") + larger + "\"");
    const auto file = dir / (std::string("larger-whole-") + name);
    write_text(file, text);
    const Dataset partial = read_dataset(file.string());
    const Dataset original = read_dataset(fixture(name).string());
    auto has_extent_warning = [](const Dataset& d) {
      for (const std::string& w : d.warnings)
        if (w.find("WholeExtent") != std::string::npos) return true;
      return false;
    };
    ASSERT_TRUE(has_extent_warning(partial));
    EXPECT_FALSE(has_extent_warning(original));
    std::string warning;
    for (const std::string& w : partial.warnings)
      if (w.find("WholeExtent") != std::string::npos) warning = w;
    EXPECT_NE(warning.find(std::string(element) + " WholeExtent " + larger), std::string::npos) << warning;
    EXPECT_NE(warning.find(std::string("Extent ") + whole), std::string::npos) << warning;
    ASSERT_EQ(partial.point_arrays.size(), original.point_arrays.size());
    EXPECT_EQ(partial.point_arrays.at(0).values, original.point_arrays.at(0).values);
  }
}

}  // namespace
}  // namespace tviv::test

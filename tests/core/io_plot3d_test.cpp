// PLOT3D reader against files gfortran wrote (sequential unformatted = record markers, stream =
// none; both byte orders; float32/float64; IBLANK; a one-block multi-block file), which VTK's
// PLOT3D reader also read when they were made, and against the real combustor from VTK's data.
#include <gtest/gtest.h>

#include <bit>

#include "io_fixtures.hpp"
#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv::test {
namespace {

// Fixture formulas (make_fixtures.py, 0-based i, j, k on a 3 x 4 x 2 grid).
void expect_plot3d_fixture(const Dataset& d, bool iblank) {
  const auto* g = std::get_if<CurvilinearGrid>(&d.grid);
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(g->dims, (Index3{3, 4, 2}));
  for (std::int64_t n = 0; n < 24; ++n) {
    const double i = double(n % 3), j = double((n / 3) % 4), k = double(n / 12);
    EXPECT_EQ(g->points[n], (Vec3{i + 0.5 * j, 2 * j + 0.25 * k, 3 * k + 0.125 * i}));
  }
  const char* names[5] = {"density", "momentum_x", "momentum_y", "momentum_z", "energy"};
  for (int v = 0; v < 5; ++v) {
    const DataArray* a = d.find_point_array(names[v]);
    ASSERT_NE(a, nullptr) << names[v];
    for (std::int64_t n = 0; n < 24; ++n) {
      const double i = double(n % 3), j = double((n / 3) % 4), k = double(n / 12);
      EXPECT_EQ(a->values[n], (v + 1) * 1000 + i + 10 * j + 100 * k);
    }
  }
  const DataArray* m = d.find_point_array("momentum");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->components, 3);
  EXPECT_EQ(m->values[3 * 5 + 2], d.find_point_array("momentum_z")->values[5]);
  EXPECT_TRUE(d.has_time);
  EXPECT_EQ(d.time, 3.25);
  const DataArray* ib = d.find_point_array("iblank");
  EXPECT_EQ(ib != nullptr, iblank);
  if (ib) {
    for (std::int64_t n = 0; n < 24; ++n)
      EXPECT_EQ(ib->values[n], double((n % 3 + (n / 3) % 4 + n / 12 + 1) % 2));
  }
}

TEST(Plot3dRead, DetectsEveryLayoutOfTheFixtures) {
  for (const auto& [stem, iblank] : {std::pair{"p3d_le_markers", false},
                                     std::pair{"p3d_be_markers_f64_iblank", true},
                                     std::pair{"p3d_le_stream_multiblock", false}}) {
    SCOPED_TRACE(stem);
    const std::string spec =
        fixture(std::string(stem) + ".xyz").string() + "+" + fixture(std::string(stem) + ".q").string();
    expect_plot3d_fixture(read_dataset(spec), iblank);
  }
}

TEST(Plot3dRead, FunctionFile) {
  for (const char* stem : {"p3d_le_markers", "p3d_be_markers_f64_iblank", "p3d_le_stream_multiblock"}) {
    SCOPED_TRACE(stem);
    const Dataset d = read_dataset(fixture(std::string(stem) + ".xyz").string() + "+" +
                                   fixture(std::string(stem) + ".f").string());
    const DataArray* f0 = d.find_point_array("function_0");
    const DataArray* f1 = d.find_point_array("function_1");
    ASSERT_TRUE(f0 && f1);
    for (std::int64_t n = 0; n < 24; ++n) {
      EXPECT_EQ(f0->values[n], double(n % 3) - double((n / 3) % 4));
      EXPECT_EQ(f1->values[n], 0.5 * double(n / 12));
    }
  }
}

TEST(Plot3dRead, GridAloneAndForcedLayout) {
  ReadOptions o;
  o.plot3d_big_endian = false;
  o.plot3d_record_markers = true;
  const Dataset d = read_dataset(fixture("p3d_le_markers.xyz").string(), o);
  EXPECT_TRUE(std::holds_alternative<CurvilinearGrid>(d.grid));
  EXPECT_TRUE(d.point_arrays.empty());
  o.plot3d_big_endian = true;  // the wrong byte order cannot account for the file
  EXPECT_THROW(read_dataset(fixture("p3d_le_markers.xyz").string(), o), InputError);
}

TEST(Plot3dRead, ChoosesAQVariable) {
  ReadOptions o;
  o.array = "energy";
  const Dataset d = read_dataset(
      fixture("p3d_le_markers.xyz").string() + "+" + fixture("p3d_le_markers.q").string(), o);
  ASSERT_EQ(d.point_arrays.size(), 1u);
  EXPECT_EQ(d.point_arrays[0].name, "energy");
  o.array = "pressure";
  EXPECT_THROW(read_dataset(fixture("p3d_le_markers.xyz").string() + "+" +
                                fixture("p3d_le_markers.q").string(),
                            o),
               InputError);
}

TEST(Plot3dRealData, CombustorIs57x33x25WithItsQVariables) {
  TVIV_REQUIRE_DATA("plot3d-combustor/combxyz.bin");
  TVIV_REQUIRE_DATA("plot3d-combustor/combq.bin");
  const Dataset d = read_dataset(data_file("plot3d-combustor/combxyz.bin").string() + "+" +
                                 data_file("plot3d-combustor/combq.bin").string());
  const auto* g = std::get_if<CurvilinearGrid>(&d.grid);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->dims, (Index3{57, 33, 25}));
  // First x coordinate and first density, read off the files' bytes with a hex dump
  // (big-endian float32 at byte 12 of combxyz.bin and byte 28 of combq.bin).
  EXPECT_EQ(g->points[0][0], double(std::bit_cast<float>(0x402ab021u)));
  EXPECT_EQ(d.find_point_array("density")->values[0], double(std::bit_cast<float>(0x3eff7aa8u)));
  for (const char* name : {"density", "momentum_x", "momentum_y", "momentum_z", "energy"})
    EXPECT_NE(d.find_point_array(name), nullptr) << name;
  EXPECT_EQ(d.time, 0.0);  // the header floats are zero in this file
}

// A copy of `file` in `dir` with `extra` zero bytes appended.
std::filesystem::path padded_copy(const std::filesystem::path& file, const TempDir& dir,
                                  std::size_t extra) {
  const auto copy = dir / ("padded-" + file.filename().string());
  write_text(copy, read_text(file) + std::string(extra, '\0'));
  return copy;
}

// Issue 16: trailing bytes after a Q or function file's last variable do not change what its
// header says; the file is read (with a warning), not refused as a multi-block file.
TEST(Plot3dRead, QAndFunctionFilesWithTrailingBytesAreDecidedByTheHeader) {
  const TempDir dir;
  for (const auto& [stem, iblank] : {std::pair{"p3d_le_markers", false},
                                     std::pair{"p3d_be_markers_f64_iblank", true},
                                     std::pair{"p3d_le_stream_multiblock", false}}) {
    SCOPED_TRACE(stem);
    const auto xyz = fixture(std::string(stem) + ".xyz").string();
    const Dataset d =
        read_dataset(xyz + "+" + padded_copy(fixture(std::string(stem) + ".q"), dir, 484).string());
    expect_plot3d_fixture(d, iblank);
    ASSERT_EQ(d.warnings.size(), 1u);
    EXPECT_NE(d.warnings[0].find("484 bytes after the last variable"), std::string::npos)
        << d.warnings[0];
    const Dataset f =
        read_dataset(xyz + "+" + padded_copy(fixture(std::string(stem) + ".f"), dir, 7).string());
    ASSERT_NE(f.find_point_array("function_1"), nullptr);
    EXPECT_EQ(f.find_point_array("function_1")->values[23], 0.5);
  }
}

TEST(Plot3dRealData, CombustorQWithTrailingBytesReadsAsTheOriginal) {
  TVIV_REQUIRE_DATA("plot3d-combustor/combxyz.bin");
  TVIV_REQUIRE_DATA("plot3d-combustor/combq.bin");
  const std::string xyz = data_file("plot3d-combustor/combxyz.bin").string();
  const auto q = data_file("plot3d-combustor/combq.bin");
  const TempDir dir;
  const Dataset original = read_dataset(xyz + "+" + q.string());
  const Dataset padded = read_dataset(xyz + "+" + padded_copy(q, dir, 484).string());
  ASSERT_EQ(padded.point_arrays.size(), original.point_arrays.size());
  for (std::size_t a = 0; a < original.point_arrays.size(); ++a) {
    EXPECT_EQ(padded.point_arrays[a].name, original.point_arrays[a].name);
    EXPECT_EQ(padded.point_arrays[a].values, original.point_arrays[a].values);
  }
  EXPECT_EQ(padded.warnings.size(), original.warnings.size() + 1);
}

}  // namespace
}  // namespace tviv::test

// NRRD reader against files teem's unu wrote (raw, gzip and ascii encodings, both byte
// orders, spacings or space directions + origin, a detached header), and the raw reader
// against numpy-written blocks.
#include <gtest/gtest.h>

#include "io_fixtures.hpp"
#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv::test {
namespace {

void expect_grid_at_origin(const Grid& grid) {
  const auto* g = std::get_if<RegularGrid>(&grid);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->dims, kDims);
  EXPECT_EQ(g->spacing, (Vec3{0.5, 0.25, 2}));
  EXPECT_EQ(g->origin, (Vec3{0, 0, 0}));
}

TEST(NrrdRead, RawLittleAndGzipBigFloat) {
  for (const char* name : {"nrrd_raw_little.nrrd", "nrrd_gzip_big.nrrd"}) {
    SCOPED_TRACE(name);
    const Dataset d = read_dataset(fixture(name).string());
    expect_grid_at_origin(d.grid);
    expect_array(d, "values", f_formula);
  }
}

TEST(NrrdRead, AsciiShortAndDetachedHeader) {
  for (const char* name : {"nrrd_ascii_short.nrrd", "nrrd_detached.nhdr"}) {
    SCOPED_TRACE(name);
    const Dataset d = read_dataset(fixture(name).string());
    expect_grid_at_origin(d.grid);
    expect_array(d, "values", g_formula, -10.0);
  }
}

TEST(NrrdRead, SpaceDirectionsAndOrigin) {
  const Dataset d = read_dataset(fixture("nrrd_space_gzip.nrrd").string());
  expect_fixture_grid(d.grid);
  expect_array(d, "values", f_formula);
}

TEST(RawRead, DimsTypeEndianAndHeaderFromOptions) {
  ReadOptions o;
  o.raw_dims = kDims;
  o.raw_type = "float32";
  const Dataset f = read_dataset(fixture("raw_f32_le.raw").string(), o);
  expect_array(f, "values", f_formula);
  o.raw_type = "int16";
  o.raw_big_endian = true;
  o.raw_header_bytes = 16;
  const Dataset g = read_dataset(fixture("raw_i16_be_header16.raw").string(), o);
  expect_array(g, "values", g_formula, -10.0);
}

TEST(RawRead, WrongDimsOrTypeIsAnErrorNotAShiftedField) {
  ReadOptions o;
  o.raw_dims = {4, 3, 3};
  EXPECT_THROW(read_dataset(fixture("raw_f32_le.raw").string(), o), InputError);
  o.raw_dims = kDims;
  o.raw_type = "float64";
  EXPECT_THROW(read_dataset(fixture("raw_f32_le.raw").string(), o), InputError);
  o.raw_type = "complex";
  EXPECT_THROW(read_dataset(fixture("raw_f32_le.raw").string(), o), InputError);
  EXPECT_THROW(read_dataset(fixture("raw_f32_le.raw").string()), InputError);  // no dims
}

}  // namespace
}  // namespace tviv::test

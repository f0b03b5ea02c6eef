// Bad input: every reader failure is one tviv::InputError naming the file, with a location and
// what was expected; nothing crashes and no lying header makes a huge allocation. Corrupt
// copies of the fixtures are made in a temporary folder.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "io_fixtures.hpp"
#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv::test {
namespace {

namespace fs = std::filesystem;

// Expects read_dataset(spec) to throw one InputError whose one-line message names `file_part`
// and contains every string of `expected`.
void expect_input_error(const std::string& spec, const std::string& file_part,
                        const std::vector<std::string>& expected, const ReadOptions& o = {}) {
  try {
    read_dataset(spec, o);
    ADD_FAILURE() << spec << ": expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_NE(msg.find(file_part), std::string::npos) << msg;
    EXPECT_FALSE(e.where().empty() && e.detail().empty()) << msg;
    for (const std::string& s : expected) EXPECT_NE(msg.find(s), std::string::npos) << msg;
  }
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "fixture lacks '" << from << "'";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

std::string le32(std::uint32_t v) {
  return {char(v & 0xff), char((v >> 8) & 0xff), char((v >> 16) & 0xff), char(v >> 24)};
}
std::string be32(std::uint32_t v) {
  return {char(v >> 24), char((v >> 16) & 0xff), char((v >> 8) & 0xff), char(v & 0xff)};
}

const char* const kFixtures[] = {
    "vti_ascii.vti", "vti_base64.vti", "vti_base64_zlib.vti", "vti_appended_raw.vti",
    "vti_appended_raw_zlib_u32.vti", "vti_appended_raw_zlib_u64.vti", "vti_appended_base64.vti",
    "vti_appended_base64_zlib.vti", "vti_bigendian_zlib_u32.vti", "vts_appended_zlib.vts",
    "vtu_base64_zlib.vtu", "vtu_appended_raw_u32.vtu", "legacy_points_ascii.vtk",
    "legacy_points_binary.vtk", "legacy_sgrid_binary.vtk", "legacy_ugrid_binary.vtk",
    "legacy_ugrid_ascii_v42.vtk", "nrrd_raw_little.nrrd", "nrrd_gzip_big.nrrd",
    "nrrd_ascii_short.nrrd", "p3d_le_markers.xyz", "p3d_be_markers_f64_iblank.xyz"};

TEST(BadInput, MissingFileForEveryFormat) {
  TempDir tmp;
  for (const char* name : {"a.vti", "a.vts", "a.vtu", "a.vtk", "a.nrrd", "a.nhdr", "a.xyz"})
    expect_input_error((tmp / name).string(), name, {"not found"});
  ReadOptions raw;
  raw.raw_dims = {2, 2, 2};
  expect_input_error((tmp / "a.raw").string(), "a.raw", {"not found"}, raw);
  expect_input_error((tmp / "g.xyz").string() + "+" + (tmp / "q.q").string(), "g.xyz",
                     {"not found"});
  expect_input_error((tmp / "a.unknownext").string(), "a.unknownext", {"not found"});
}

// Every fixture cut to a third of its size: an InputError (the exact place differs).
TEST(BadInput, TruncatedCopiesOfEveryFixture) {
  TempDir tmp;
  for (const char* name : kFixtures) {
    SCOPED_TRACE(name);
    const std::string bytes = read_text(fixture(name));
    write_text(tmp / name, bytes.substr(0, bytes.size() / 3));
    expect_input_error((tmp / name).string(), name, {});
  }
}

// Cutting anywhere, or flipping bytes, never crashes or throws anything but InputError (a cut
// in trailing whitespace or metadata may still read).
TEST(BadInput, EveryCutAndRandomByteFlipsGiveInputErrorOrAFile) {
  TempDir tmp;
  std::mt19937 rng(12345);
  for (const char* name : kFixtures) {
    SCOPED_TRACE(name);
    const std::string bytes = read_text(fixture(name));
    const fs::path copy = tmp / name;
    auto attempt = [&](const std::string& content, const std::string& what) {
      write_text(copy, content);
      try {
        read_dataset(copy.string());
      } catch (const InputError&) {
      } catch (const std::exception& e) {
        ADD_FAILURE() << what << ": not an InputError: " << e.what();
      }
    };
    const std::size_t step = std::max<std::size_t>(1, bytes.size() / 97);
    for (std::size_t cut = 0; cut < bytes.size(); cut += step)
      attempt(bytes.substr(0, cut), "cut at " + std::to_string(cut));
    for (int trial = 0; trial < 60; ++trial) {
      std::string flipped = bytes;
      for (int f = 0; f < 3; ++f)
        flipped[rng() % flipped.size()] = static_cast<char>(rng() & 0xff);
      attempt(flipped, "flip trial " + std::to_string(trial));
    }
  }
}

TEST(BadInput, LegacyCutInsideMetadata) {
  TempDir tmp;
  const std::string legacy = read_text(fixture("legacy_sgrid_ascii.vtk"));
  const std::size_t at = legacy.find("NAME L2_NORM_RANGE");
  ASSERT_NE(at, std::string::npos);
  write_text(tmp / "m.vtk", legacy.substr(0, at + 10));
  expect_input_error((tmp / "m.vtk").string(), "m.vtk", {"METADATA", "line"});
}

TEST(BadInput, Plot3dSolutionGivenAsAGrid) {
  TVIV_REQUIRE_DATA("plot3d-combustor/combq.bin");
  expect_input_error(data_file("plot3d-combustor/combq.bin").string(), "combq.bin",
                     {"57 x 33 x 25", "GRID+SOLUTION"});
}

TEST(BadInput, WrongMagicOrHeader) {
  TempDir tmp;
  write_text(tmp / "x.vti", "<NotVTK/>");
  expect_input_error((tmp / "x.vti").string(), "x.vti", {"VTKFile"});
  write_text(tmp / "y.vti", "this is not xml at all");
  expect_input_error((tmp / "y.vti").string(), "y.vti", {"XML"});
  const std::string vti = read_text(fixture("vti_appended_raw_zlib_u64.vti"));
  write_text(tmp / "z.vti", replaced(vti, "vtkZLibDataCompressor", "vtkLZ4DataCompressor"));
  expect_input_error((tmp / "z.vti").string(), "z.vti", {"compressor"});
  write_text(tmp / "h.vti", replaced(vti, "header_type=\"UInt64\"", "header_type=\"UInt16\""));
  expect_input_error((tmp / "h.vti").string(), "h.vti", {"header_type"});
  const std::string legacy = read_text(fixture("legacy_points_ascii.vtk"));
  write_text(tmp / "l.vtk", replaced(legacy, "# vtk DataFile", "# VTK datafile"));
  expect_input_error((tmp / "l.vtk").string(), "l.vtk", {"line 1", "vtk DataFile Version"});
  write_text(tmp / "m.vtk", replaced(legacy, "ASCII", "TEXT"));
  expect_input_error((tmp / "m.vtk").string(), "m.vtk", {"line 3", "ASCII or BINARY"});
  write_text(tmp / "p.vtk", replaced(legacy, "STRUCTURED_POINTS", "POLYDATA"));
  expect_input_error((tmp / "p.vtk").string(), "p.vtk", {"line 4", "POLYDATA"});
  const std::string nrrd = read_text(fixture("nrrd_raw_little.nrrd"));
  write_text(tmp / "n.nrrd", "NRRX" + nrrd.substr(4));
  expect_input_error((tmp / "n.nrrd").string(), "n.nrrd", {"line 1", "NRRD"});
  write_text(tmp / "t.nrrd", replaced(nrrd, "type: float", "type: complex"));
  expect_input_error((tmp / "t.nrrd").string(), "t.nrrd", {"complex"});
  write_text(tmp / "g.xyz", std::string(100, 'x'));
  expect_input_error((tmp / "g.xyz").string(), "g.xyz", {"PLOT3D"});
  // A Q file (stream, little-endian) for a 3 x 3 x 2 grid given with the 3 x 4 x 2 grid.
  std::string q = le32(3) + le32(3) + le32(2) + std::string(16, '\0') + std::string(5 * 18 * 4, '\0');
  write_text(tmp / "other.q", q);
  expect_input_error(fixture("p3d_le_stream_multiblock.xyz").string() + "+" + (tmp / "other.q").string(),
                     "other.q", {"3 x 3 x 2", "differ"});
}

TEST(BadInput, DimensionsWhoseProductOverflows) {
  TempDir tmp;
  const std::string vti = read_text(fixture("vti_ascii.vti"));
  const std::string huge = "0 2000000000 0 2000000000 0 2000000000";
  write_text(tmp / "o.vti", replaced(replaced(vti, "0 3 0 2 0 1", huge), "0 3 0 2 0 1", huge));
  expect_input_error((tmp / "o.vti").string(), "o.vti", {"overflows"});
  const std::string legacy = read_text(fixture("legacy_points_binary.vtk"));
  write_text(tmp / "o.vtk", replaced(legacy, "DIMENSIONS 4 3 2", "DIMENSIONS 4000000 3000000 2000000"));
  expect_input_error((tmp / "o.vtk").string(), "o.vtk", {"overflows"});
  const std::string nrrd = read_text(fixture("nrrd_gzip_big.nrrd"));
  write_text(tmp / "o.nrrd", replaced(nrrd, "sizes: 4 3 2", "sizes: 4000000 3000000 2000000"));
  expect_input_error((tmp / "o.nrrd").string(), "o.nrrd", {"overflows"});
  write_text(tmp / "o.xyz", be32(2000000000) + be32(2000000000) + be32(2000000000) + std::string(64, '\0'));
  expect_input_error((tmp / "o.xyz").string(), "o.xyz", {"overflows"});
  ReadOptions raw;
  raw.raw_dims = {std::int64_t{1} << 40, std::int64_t{1} << 40, 2};
  expect_input_error(fixture("raw_f32_le.raw").string(), "raw_f32_le.raw", {"overflows"}, raw);
}

TEST(BadInput, ArrayLengthMismatch) {
  TempDir tmp;
  // Extent of the piece shrunk: the appended blocks hold more than the element's size.
  for (const char* name : {"vti_appended_raw.vti", "vti_appended_raw_zlib_u64.vti",
                           "vti_base64_zlib.vti", "vti_appended_base64.vti"}) {
    const std::string vti = read_text(fixture(name));
    write_text(tmp / name, replaced(replaced(vti, "0 3 0 2 0 1", "0 3 0 2 0 0"), "0 3 0 2 0 1", "0 3 0 2 0 0"));
    expect_input_error((tmp / name).string(), name, {"length mismatch"});
  }
  const std::string ascii = read_text(fixture("vti_ascii.vti"));
  write_text(tmp / "a.vti", replaced(ascii, "0.25 1.25 2.25", "0.25 2.25"));
  expect_input_error((tmp / "a.vti").string(), "a.vti", {"expected 24 values, found 23"});
  const std::string legacy = read_text(fixture("legacy_points_ascii.vtk"));
  write_text(tmp / "p.vtk", replaced(legacy, "POINT_DATA 24", "POINT_DATA 25"));
  expect_input_error((tmp / "p.vtk").string(), "p.vtk", {"length mismatch", "line"});
  write_text(tmp / "f.vtk", replaced(legacy, "f64 1 24 double", "f64 1 23 double"));
  expect_input_error((tmp / "f.vtk").string(), "f.vtk", {"length mismatch"});
  const std::string vtu = read_text(fixture("vtu_ascii.vtu"));
  write_text(tmp / "i.vtu", replaced(vtu, "0 1 2 4", "0 1 2 40"));
  expect_input_error((tmp / "i.vtu").string(), "i.vtu", {"out of range"});
  // A legacy binary file missing its last bytes: the offset is reported.
  const std::string bin = read_text(fixture("legacy_ugrid_binary.vtk"));
  write_text(tmp / "t.vtk", bin.substr(0, bin.find("CELL_TYPES") + 20));
  expect_input_error((tmp / "t.vtk").string(), "t.vtk", {"byte", "truncated"});
}

TEST(BadInput, LyingCompressionHeaderIsRejectedBeforeAllocating) {
  TempDir tmp;
  std::string vti = read_text(fixture("vti_appended_raw_zlib_u64.vti"));
  const std::size_t blob = vti.find('_', vti.find("<AppendedData")) + 1;
  // nblocks = 2^40: far more header than the file holds.
  std::string a = vti;
  for (int b = 0; b < 8; ++b) a[blob + b] = b == 5 ? '\x01' : '\0';
  write_text(tmp / "a.vti", a);
  expect_input_error((tmp / "a.vti").string(), "a.vti", {"truncated"});
  // last block size 2^50: the uncompressed total does not match the element's size.
  std::string b = vti;
  for (int k = 0; k < 8; ++k) b[blob + 16 + k] = k == 6 ? '\x04' : '\0';
  write_text(tmp / "b.vti", b);
  expect_input_error((tmp / "b.vti").string(), "b.vti", {"length mismatch"});
  // A corrupt zlib stream in array 'f64' (one block: 4 header integers, then the stream).
  std::string c = vti;
  const std::size_t attr = c.find("offset=\"", c.find("Name=\"f64\"")) + 8;
  const std::size_t offset = std::stoul(c.substr(attr));
  for (std::size_t k = 0; k < 16; ++k) c[blob + offset + 4 * 8 + 2 + k] ^= 0x5a;
  write_text(tmp / "c.vti", c);
  expect_input_error((tmp / "c.vti").string(), "c.vti", {"'f64'", "compressed"});
}

// Counts far beyond the file's size: rejected by a size check, not by running out of memory
// (a std::bad_alloc would fail expect_input_error).
TEST(BadInput, LyingCountsInHeaders) {
  TempDir tmp;
  for (const char* name : {"vtu_ascii.vtu", "vtu_appended_raw_u32.vtu"}) {
    const std::string vtu = read_text(fixture(name));
    write_text(tmp / name, replaced(vtu, "NumberOfPoints=\"8\"", "NumberOfPoints=\"8000000000\""));
    expect_input_error((tmp / name).string(), name, {});
  }
  for (const char* name : {"legacy_ugrid_ascii.vtk", "legacy_ugrid_binary.vtk"}) {
    SCOPED_TRACE(name);
    const std::string legacy = read_text(fixture(name));
    write_text(tmp / name, replaced(legacy, "POINTS 8 double", "POINTS 17000000000 double"));
    expect_input_error((tmp / name).string(), name, {"truncated"});
  }
  const std::string nrrd = read_text(fixture("nrrd_gzip_big.nrrd"));
  write_text(tmp / "g.nrrd", replaced(nrrd, "sizes: 4 3 2", "sizes: 4000 3000 1000"));
  expect_input_error((tmp / "g.nrrd").string(), "g.nrrd", {"gzip"});
}

TEST(BadInput, NanAndInfRejectedByDefault) {
  TempDir tmp;
  const std::string ascii = read_text(fixture("vti_ascii.vti"));
  write_text(tmp / "n.vti", replaced(ascii, "0.25 1.25 2.25", "0.25 nan 2.25"));
  expect_input_error((tmp / "n.vti").string(), "n.vti", {"NaN", "value 1"});
  ReadOptions allow;
  allow.allow_nonfinite = true;
  EXPECT_TRUE(std::isnan(read_dataset((tmp / "n.vti").string(), allow).point_arrays[0].values[1]));
  const std::string legacy = read_text(fixture("legacy_points_ascii.vtk"));
  write_text(tmp / "i.vtk", replaced(legacy, "0.25 1.25 2.25", "0.25 1.25 inf"));
  expect_input_error((tmp / "i.vtk").string(), "i.vtk", {"infinity"});
  const std::string nrrd = read_text(fixture("nrrd_ascii_short.nrrd"));
  write_text(tmp / "x.nrrd", replaced(replaced(nrrd, "type: short", "type: float"), "-10 -9", "-10 -inf"));
  expect_input_error((tmp / "x.nrrd").string(), "x.nrrd", {"infinity"});
}

TEST(BadInput, UnknownArrayName) {
  ReadOptions o;
  o.array = "nope";
  for (const char* name : {"vti_appended_base64_zlib.vti", "vts_ascii.vts", "vtu_ascii.vtu",
                           "legacy_points_binary.vtk", "nrrd_gzip_big.nrrd"})
    expect_input_error(fixture(name).string(), name, {"'nope'", "available"}, o);
  expect_input_error(fixture("p3d_le_markers.xyz").string() + "+" + fixture("p3d_le_markers.q").string(),
                     "p3d_le_markers", {"'nope'", "density"}, o);
}

}  // namespace
}  // namespace tviv::test

// The .tv4 format as extract_io.hpp documents it, checked against bytes built here from that
// documentation (not from extract_io.cpp): a reader written from the documentation must accept
// what tviv writes, and tviv must accept what such a writer writes (version 3, with the mesh's
// origin), and still read version 2 files (no origin: absolute points) and version 1 files,
// whose checksum started from FNV's offset basis with its last digit dropped.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/geometry/extract_io.hpp"

namespace tviv {
namespace {

// FNV-1a 64 from its specification (Fowler, Noll, Vo; draft-eastlake-fnv): offset basis
// 14695981039346656037, prime 1099511628211.
constexpr std::uint64_t kSpecBasis = 14695981039346656037ull;
constexpr std::uint64_t kVersion1Basis = 1469598103934665603ull;  // what version 1 used

std::uint64_t fnv1a(const std::string& bytes, std::uint64_t basis) {
  std::uint64_t h = basis;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

template <class T>
void put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof v);  // the test machine is little-endian, as the format
  s.append(b, sizeof v);
}

// One 4-simplex over the unit simplex of (x, y, z, t), following the documented layout
// (version 3 stores `origin` after the counts; earlier versions have none).
std::string documented_tv4(std::uint32_t version, std::uint64_t basis,
                           std::array<double, 3> origin = {0, 0, 0}) {
  std::string s = "TVIV4SX\n";
  put<std::uint32_t>(s, version);
  put<std::uint32_t>(s, 0);
  put<std::uint64_t>(s, 5);  // points
  put<std::uint64_t>(s, 1);  // simplices
  if (version >= 3)
    for (double c : origin) put<double>(s, c);
  const double pts[5][4] = {{0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  for (const auto& p : pts)
    for (double c : p) put<double>(s, c);
  for (int i = 0; i < 5; ++i) put<double>(s, 0.5 + i);
  for (int i = 0; i < 5; ++i) {
    put<std::uint64_t>(s, 10 + i);  // key a
    put<std::uint64_t>(s, 10 + i);  // key b (a node)
    put<std::uint64_t>(s, 0);       // level
  }
  for (std::uint32_t v = 0; v < 5; ++v) put<std::uint32_t>(s, v);
  put<std::uint64_t>(s, 7);  // space-time cell
  put<std::uint64_t>(s, fnv1a(s, basis));
  return s;
}

void expect_documented_mesh(const SimplexMesh4& m) {
  ASSERT_EQ(m.points.size(), 5u);
  ASSERT_EQ(m.simplices.size(), 1u);
  EXPECT_EQ(m.points[4][3], 1.0);
  EXPECT_EQ(m.values[2], 2.5);
  EXPECT_EQ(m.keys[3].a, 13u);
  EXPECT_TRUE(m.keys[3].is_node());
  EXPECT_EQ(m.simplex_cell[0], 7u);
}

TEST(Tv4Format, ReadsAVersion3FileWrittenFromTheDocumentation) {
  test::TempDir dir;
  test::write_text(dir / "doc.tv4", documented_tv4(3, kSpecBasis, {0x1p30, -2.5, 0}));
  SimplexMeshFileInfo info;
  const SimplexMesh4 m = read_simplex_mesh(dir / "doc.tv4", &info);
  expect_documented_mesh(m);
  EXPECT_EQ(m.origin, (MeshOrigin{0x1p30, -2.5, 0}));
  EXPECT_EQ(info.version, 3u);
}

TEST(Tv4Format, RefusesANonFiniteOrigin) {
  test::TempDir dir;
  test::write_text(dir / "nan.tv4", documented_tv4(3, kSpecBasis, {0, NAN, 0}));
  try {
    read_simplex_mesh(dir / "nan.tv4");
    FAIL() << "a NaN origin was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("origin"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nan.tv4"), std::string::npos) << e.what();
  }
}

TEST(Tv4Format, ReadsAVersion2FileWrittenFromTheDocumentation) {
  test::TempDir dir;
  test::write_text(dir / "doc.tv4", documented_tv4(2, kSpecBasis));
  SimplexMeshFileInfo info;
  const SimplexMesh4 m = read_simplex_mesh(dir / "doc.tv4", &info);
  expect_documented_mesh(m);
  EXPECT_EQ(m.origin, (MeshOrigin{0, 0, 0}));  // absolute points
  EXPECT_EQ(info.version, 2u);
}

TEST(Tv4Format, ReadsAVersion1FileWithItsOldBasis) {
  test::TempDir dir;
  test::write_text(dir / "v1.tv4", documented_tv4(1, kVersion1Basis));
  SimplexMeshFileInfo info;
  expect_documented_mesh(read_simplex_mesh(dir / "v1.tv4", &info));
  EXPECT_EQ(info.version, 1u);
}

TEST(Tv4Format, RefusesAChecksumFromTheWrongBasisOrCorrupted) {
  test::TempDir dir;
  test::write_text(dir / "a.tv4", documented_tv4(2, kVersion1Basis));
  EXPECT_THROW(read_simplex_mesh(dir / "a.tv4"), InputError);
  test::write_text(dir / "b.tv4", documented_tv4(1, kSpecBasis));
  EXPECT_THROW(read_simplex_mesh(dir / "b.tv4"), InputError);
  std::string bytes = documented_tv4(2, kSpecBasis);
  bytes[bytes.size() - 3] ^= 0x10;
  test::write_text(dir / "c.tv4", bytes);
  try {
    read_simplex_mesh(dir / "c.tv4");
    FAIL() << "a corrupted checksum was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
}

TEST(Tv4Format, WhatTvivWritesCarriesTheDocumentedChecksum) {
  test::TempDir dir;
  SimplexMesh4 m;
  m.points = {{0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  m.values = {0.5, 1.5, 2.5, 3.5, 4.5};
  for (std::uint64_t i = 0; i < 5; ++i) m.keys.push_back(VertexKey{10 + i, 10 + i, 0});
  m.simplices = {{0, 1, 2, 3, 4}};
  m.simplex_cell = {7};
  m.origin = {3.0, 0x1p30, -1.0};
  write_simplex_mesh(dir / "w.tv4", m);
  const std::string bytes = test::read_text(dir / "w.tv4");
  // Byte for byte what the documentation describes.
  EXPECT_EQ(bytes, documented_tv4(3, kSpecBasis, {3.0, 0x1p30, -1.0}));
}

// SimplexMeshFileReader (a .tv4 a range at a time): the documented file read in ranges is the
// same mesh; the same files are refused, with the same message as read_simplex_mesh's.
TEST(Tv4Format, TheRangeReaderReadsTheDocumentedFileAndRefusesWhatTheReaderRefuses) {
  test::TempDir dir;
  for (std::uint32_t version : {1u, 2u}) {
    test::write_text(dir / "ok.tv4", documented_tv4(version, version == 1 ? kVersion1Basis : kSpecBasis));
    SimplexMeshFileReader in(dir / "ok.tv4");
    EXPECT_EQ(in.info().version, version);
    SimplexMesh4 m, tail;
    in.read_points(0, in.points(), m);
    in.read_simplices(0, in.simplices(), m);
    expect_documented_mesh(m);
    in.read_points(3, 2, tail);  // a range in the middle of each section
    ASSERT_EQ(tail.points.size(), 2u);
    EXPECT_EQ(tail.keys[0].a, 13u);
    EXPECT_EQ(tail.values[1], 4.5);
  }
  const std::string good = documented_tv4(2, kSpecBasis);
  std::string corrupt = good;
  corrupt[corrupt.size() - 3] ^= 0x10;
  std::string bad_index = good;
  bad_index[good.size() - 8 - 8 - 4] = 9;  // simplex vertex 4 -> 9, checksum redone
  bad_index.resize(bad_index.size() - 8);
  put<std::uint64_t>(bad_index, fnv1a(bad_index, kSpecBasis));
  for (const auto& [name, bytes] : std::vector<std::pair<std::string, std::string>>{
           {"corrupt.tv4", corrupt}, {"short.tv4", good.substr(0, 100)},
           {"header.tv4", good.substr(0, 20)}, {"long.tv4", good + "x"}, {"index.tv4", bad_index}}) {
    test::write_text(dir / name, bytes);
    std::string whole, ranged;
    try {
      read_simplex_mesh(dir / name);
    } catch (const InputError& e) {
      whole = e.what();
    }
    try {
      SimplexMeshFileReader in(dir / name);
      SimplexMesh4 m;
      in.read_simplices(0, in.simplices(), m);
    } catch (const InputError& e) {
      ranged = e.what();
    }
    EXPECT_FALSE(whole.empty()) << name;
    EXPECT_EQ(ranged, whole) << name;
  }
}

}  // namespace
}  // namespace tviv

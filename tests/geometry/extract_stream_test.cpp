// Streaming extraction: the pieces handed to a sink, concatenated, are exactly the mesh that
// extract_interval_volume returns, and SimplexMeshStreamWriter writes the same bytes as
// write_simplex_mesh, leaving nothing behind when it is not finished.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "tviv/core/error.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/extract_io.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;

// A wavy field on 12^3 nodes (spacing 0.1), steps 0.25 apart: every pair crosses many cells.
TimeSeries wavy_series(int steps) {
  std::vector<double> times;
  for (int k = 0; k < steps; ++k) times.push_back(0.25 * k);
  return test::series_of(test::box(12, 1.1), times, [](const Vec3& p, double t) {
    return std::sin(6 * p[0] + 3 * t) + std::cos(5 * p[1]) * p[2];
  });
}

ExtractOptions options() {
  ExtractOptions o;
  o.alpha = -0.3;
  o.beta = 0.4;
  o.chunk_cells = 50;  // many chunks per pair
  return o;
}

struct Folder {
  fs::path path = fs::temp_directory_path() /
                  ("tviv-stream-test-" + std::to_string(std::random_device{}()));
  Folder() { fs::create_directories(path); }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

TEST(ExtractStream, PiecesConcatenateToTheWholeMesh) {
  const TimeSeries s = wavy_series(5);
  const SimplexMesh4 whole = extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, options());
  SimplexMesh4 joined;
  std::vector<std::size_t> steps;
  std::uint64_t expected_first = 0;
  extract_interval_volume_streaming(s, ExtractTables{&test::cube4_table(), nullptr}, options(),
                                    [&](const ExtractedPiece& p) {
                                      steps.push_back(p.step);
                                      EXPECT_EQ(p.first_point, expected_first);
                                      expected_first += p.mesh.points.size();
                                      EXPECT_GT(p.mesh.simplices.size(), 0u);
                                      append_piece(joined, p);
                                    });
  EXPECT_EQ(steps, (std::vector<std::size_t>{0, 1, 2, 3}));
  ASSERT_GT(whole.simplices.size(), 1000u);
  EXPECT_TRUE(identical(whole, joined));
}

TEST(ExtractStream, PiecesReferOnlyToTheirOwnAndThePreviousPairsPoints) {
  // What makes flat memory possible for a consumer: a pair's simplices use its own points and
  // points of the previous pair on the shared step, never older ones.
  const TimeSeries s = wavy_series(5);
  std::uint64_t previous_first = 0;
  std::size_t older = 0;
  extract_interval_volume_streaming(s, ExtractTables{&test::cube4_table(), nullptr}, options(),
                                    [&](const ExtractedPiece& p) {
                                      for (const auto& simplex : p.mesh.simplices)
                                        for (std::uint32_t v : simplex) older += v < previous_first;
                                      previous_first = p.first_point;
                                    });
  EXPECT_EQ(older, 0u);
}

TEST(ExtractStream, StreamWriterWritesTheSameBytesAsWriteSimplexMesh) {
  const TimeSeries s = wavy_series(5);
  Folder dir;
  const SimplexMesh4 whole = extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, options());
  write_simplex_mesh(dir.path / "whole.tv4", whole);
  SimplexMeshStreamWriter writer(dir.path / "streamed.tv4");
  extract_interval_volume_streaming(s, ExtractTables{&test::cube4_table(), nullptr}, options(),
                                    [&](const ExtractedPiece& p) { writer.append(p.mesh); });
  EXPECT_FALSE(fs::exists(dir.path / "streamed.tv4")) << "visible before finish()";
  writer.finish();
  EXPECT_EQ(writer.points(), whole.points.size());
  EXPECT_EQ(writer.simplices(), whole.simplices.size());
  const std::string a = bytes_of(dir.path / "whole.tv4"), b = bytes_of(dir.path / "streamed.tv4");
  ASSERT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == b);
  EXPECT_TRUE(identical(read_simplex_mesh(dir.path / "streamed.tv4"), whole));
  // Only the two outputs: the section temporaries were unlinked.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()), 2);
}

TEST(ExtractStream, UnfinishedWriterLeavesNothing) {
  Folder dir;
  {
    SimplexMeshStreamWriter writer(dir.path / "x.tv4");
    writer.append(extract_interval_volume(wavy_series(2), ExtractTables{&test::cube4_table(), nullptr}, options()));
  }  // destroyed without finish(), as when extraction throws
  EXPECT_TRUE(fs::is_empty(dir.path));
}

TEST(ExtractStream, MissingFolderIsAnInputErrorNamingTheFile) {
  Folder dir;
  try {
    SimplexMeshStreamWriter writer(dir.path / "no" / "x.tv4");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.tv4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

TEST(ExtractStream, EmptyVolumeStreamsToAValidEmptyFile) {
  Folder dir;
  ExtractOptions o = options();
  o.alpha = 10;
  o.beta = 20;  // above every value
  SimplexMeshStreamWriter writer(dir.path / "empty.tv4");
  ExtractStats st;
  extract_interval_volume_streaming(wavy_series(3), ExtractTables{&test::cube4_table(), nullptr}, o,
                                    [&](const ExtractedPiece& p) { writer.append(p.mesh); }, &st);
  writer.finish();
  EXPECT_EQ(st.simplices, 0u);
  const SimplexMesh4 m = read_simplex_mesh(dir.path / "empty.tv4");
  EXPECT_TRUE(m.simplices.empty());
  EXPECT_TRUE(m.points.empty());
}

}  // namespace
}  // namespace tviv

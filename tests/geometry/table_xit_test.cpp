// .xit round trips, import of another numbering, bad files; the lazy cache's file.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <sstream>

#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/geometry/table_cache.hpp"
#include "tviv/geometry/table_xit.hpp"

namespace tviv {
namespace {

std::string to_xit(const LookupTable& t) {
  std::ostringstream os;
  write_xit(os, t);
  return os.str();
}

TEST(TableXit, RoundTripsWholeTables) {
  for (const auto& [cell, type] : {std::pair{make_cube(3), TableType::interval},
                                   std::pair{make_cube(3), TableType::isosurface},
                                   std::pair{make_prism(make_simplex(3)), TableType::interval},
                                   std::pair{make_simplex(4), TableType::isosurface}}) {
    const LookupTable t = generate_table(cell, type);
    const LookupTable r = read_xit_text(to_xit(t), "mem.xit");
    EXPECT_EQ(r.type, t.type);
    EXPECT_EQ(r.polytope.vertices, t.polytope.vertices);
    EXPECT_EQ(r.polytope.edges, t.polytope.edges);
    EXPECT_TRUE(r.complete());
    EXPECT_EQ(r.entries, t.entries) << cell.name << " " << to_string(type);
  }
}

TEST(TableXit, WritesIjkElements) {
  const std::string x = to_xit(generate_table(make_cube(3), TableType::interval));
  for (const char* s : {"<version> 2.0 </version>", "<tableType> IVOL </tableType>",
                        "<encoding> BASE3 </encoding>", "<numEntries> 6561 </numEntries>",
                        "<w> <inE> 0 </inE> <L> 1 </L> </w>", "<w> <inV> 7 </inV> </w>"})
    EXPECT_NE(x.find(s), std::string::npos) << s;
}

TEST(TableXit, SparseRoundTrip) {
  LazyIntervalTable lazy(make_cube(4), TableKernel::filtered_exact);
  for (std::uint64_t c : {5u, 77777u, 43046720u, 1234567u}) lazy.entry(c);
  const LookupTable snap = lazy.snapshot();
  ASSERT_EQ(snap.case_codes, (std::vector<std::uint64_t>{5, 77777, 1234567, 43046720}));
  const std::string x = to_xit(snap);
  EXPECT_NE(x.find("<sparse> 1 </sparse>"), std::string::npos);
  const LookupTable r = read_xit_text(x, "sparse.xit");
  EXPECT_EQ(r.case_codes, snap.case_codes);
  EXPECT_EQ(r.entries, snap.entries);
}

// Writes `t` as another generator would: vertices, edges and iso-vertices in other orders, and
// entry indices in that vertex order, coordinates 0/1.
std::string foreign_xit(const LookupTable& t, std::uint64_t seed) {
  const Polytope& p = t.polytope;
  const int V = p.vertex_count(), E = p.edge_count();
  std::mt19937_64 rng(seed);
  std::vector<int> vperm(V), eperm(E);  // their index -> ours
  std::iota(vperm.begin(), vperm.end(), 0);
  std::iota(eperm.begin(), eperm.end(), 0);
  std::shuffle(vperm.begin(), vperm.end(), rng);
  std::shuffle(eperm.begin(), eperm.end(), rng);
  std::vector<int> vinv(V);
  for (int i = 0; i < V; ++i) vinv[vperm[i]] = i;
  const int n = iso_vertex_count(p, t.type);
  std::vector<int> iperm(n);  // their iso index -> our code
  std::iota(iperm.begin(), iperm.end(), 0);
  std::shuffle(iperm.begin(), iperm.end(), rng);
  std::vector<int> iinv(n);
  for (int i = 0; i < n; ++i) iinv[iperm[i]] = i;
  std::vector<int> einv(E);
  for (int i = 0; i < E; ++i) einv[eperm[i]] = i;
  const bool ivol = t.type == TableType::interval;
  std::ostringstream os;
  os << "<?xml version=\"1.0\"?>\n<isotable>\n<version> 2.0 </version>\n<tableType> "
     << (ivol ? "IVOL" : "ISOSURFACE") << " </tableType>\n<dimension> " << p.dim << " "
     << (ivol ? p.dim : p.dim - 1) << " </dimension>\n<poly>\n<vertices>\n<numVertices> " << V
     << " </numVertices>\n";
  for (int i = 0; i < V; ++i) {
    os << "<c>";
    for (int x : p.vertices[vperm[i]]) os << ' ' << x / 2;
    os << " </c>\n";
  }
  os << "</vertices>\n<edges>\n<numEdges> " << E << " </numEdges>\n";
  for (int i = 0; i < E; ++i)  // endpoints in their numbering, reversed order for good measure
    os << "<v> " << vinv[p.edges[eperm[i]][1]] << ' ' << vinv[p.edges[eperm[i]][0]] << " </v>\n";
  os << "</edges>\n</poly>\n<isoVertices>\n<numVertices> " << n << " </numVertices>\n";
  for (int i = 0; i < n; ++i) {
    const int c = iperm[i];
    if (!ivol) os << "<w> <inE> " << einv[c] << " </inE> </w>\n";
    else if (c < 2 * E) os << "<w> <inE> " << einv[c / 2] << " </inE> <L> " << c % 2 << " </L> </w>\n";
    else os << "<w> <inV> " << vinv[c - 2 * E] << " </inV> </w>\n";
  }
  os << "</isoVertices>\n<table>\n<encoding> " << (ivol ? "BASE3" : "BINARY")
     << " </encoding>\n<numEntries> " << t.entries.size() << " </numEntries>\n";
  const int base = ivol ? 3 : 2;
  for (std::uint64_t their = 0; their < t.entries.size(); ++their) {
    std::vector<int> ours(V);
    std::uint64_t c = their;
    for (int v = 0; v < V; ++v) {
      ours[vperm[v]] = static_cast<int>(c % base);
      c /= base;
    }
    const TableEntry& e = t.entries[case_code_of(ours, t.type)];
    os << "<s> " << e.simplex_count();
    for (auto x : e.vertices) os << ' ' << iinv[x];
    os << " </s>\n";
  }
  os << "</table>\n</isotable>\n";
  return os.str();
}

TEST(TableXit, ImportMapsAnotherNumbering) {
  for (TableType type : {TableType::interval, TableType::isosurface}) {
    const LookupTable t = generate_table(make_cube(3), type);
    const LookupTable r = read_xit_text(foreign_xit(t, 99), "foreign.xit");
    EXPECT_EQ(r.entries, t.entries) << to_string(type);
  }
  const LookupTable prism = generate_table(make_prism(make_simplex(3)), TableType::interval);
  EXPECT_EQ(read_xit_text(foreign_xit(prism, 3), "foreign.xit").entries, prism.entries);
}

TEST(TableXit, BadFilesGiveOneClearError) {
  const std::string good = to_xit(generate_table(make_cube(2), TableType::interval));
  auto expect_error = [](const std::string& text, const std::string& needle) {
    try {
      read_xit_text(text, "bad.xit");
      ADD_FAILURE() << "no error for " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.xit"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error(good.substr(0, good.size() / 2), "truncated");
  expect_error("hello", "isotable");
  std::string wrong_count = good;
  wrong_count.replace(wrong_count.find("<numEntries> 81"), 15, "<numEntries> 80");
  expect_error(wrong_count, "numEntries");
  std::string bad_code = good;
  const auto at = bad_code.rfind("<s> ");
  bad_code.replace(at, 4, "<s> 1 0 1 2 250 ");
  expect_error(bad_code, "");
  std::string bad_enc = good;
  bad_enc.replace(bad_enc.find("BASE3"), 5, "BINARY");
  expect_error(bad_enc, "encoding");
  EXPECT_THROW(read_xit("/nonexistent/table.xit"), InputError);
}

TEST(TableCacheFile, LazyCachePersistsAndReloadsIdentically) {
  test::TempDir dir;
  const auto file = dir / "cube4.tvc";
  LazyIntervalTable lazy(make_cube(4), TableKernel::filtered_exact);
  std::mt19937_64 rng(5);
  std::vector<std::uint64_t> codes;
  for (int i = 0; i < 50; ++i) codes.push_back(rng() % 43046721);
  for (auto c : codes) lazy.entry(c);
  EXPECT_EQ(lazy.save(file), lazy.stats().entries);
  // A second table starts warm: every lookup is a hit with the same entry.
  TableOptions opts;
  opts.cache_file = file.string();
  auto warm = make_interval_table(make_cube(4), opts);
  EXPECT_EQ(warm->stats().entries, lazy.stats().entries);
  for (auto c : codes) EXPECT_EQ(*warm->entry(c), *lazy.entry(c));
  EXPECT_EQ(warm->stats().misses, 0u);
  EXPECT_EQ(warm->stats().hits, codes.size());
  // Corruption, truncation, another kernel: one clear error each.
  std::string bytes = test::read_text(file);
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x40;
  test::write_text(dir / "flipped.tvc", flipped);
  LazyIntervalTable other(make_cube(4), TableKernel::filtered_exact);
  EXPECT_THROW(other.load(dir / "flipped.tvc"), InputError);
  test::write_text(dir / "short.tvc", bytes.substr(0, bytes.size() - 20));
  EXPECT_THROW(other.load(dir / "short.tvc"), InputError);
  LazyIntervalTable exact(make_cube(4), TableKernel::exact);
  try {
    exact.load(file);
    ADD_FAILURE() << "kernel mismatch not detected";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("kernel"), std::string::npos) << e.what();
  }
  LazyIntervalTable prism(make_prism(make_prism(make_simplex(2))), TableKernel::filtered_exact);
  EXPECT_THROW(prism.load(file), InputError);
  EXPECT_EQ(other.stats().entries, 0u);
}

}  // namespace
}  // namespace tviv

// .xit round trips, import of another numbering, bad files, files IJK's reader takes; the lazy
// cache's file.
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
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

// What a reader like IJK's takes from a .xit file.
struct IjkView {
  std::string version, table_type, shape, encoding;
  int dimension = 0, simplex_dimension = 0;
  std::vector<std::vector<long>> vertices, facets, entries;  // facets, entries: count first dropped
  std::vector<std::array<long, 2>> edges;
  std::vector<std::array<long, 3>> iso;  // kind ('E' or 'V'), edge or vertex, L (-1: none)
  std::map<std::string, std::string> properties;  // the ones IJK knows
};

// Reads a .xit as IJK's reader does (read_xit_V2_data in rafewenger/ijkPublic,
// src/ijkMCtable/ijkMCtable_xitIO.cpp; modelled on it, not copied): each element it needs is
// found by scanning forward past anything else (comments, elements it does not know), and its
// numbers are read right after its start tag. An element missing, or placed after where IJK
// looks for it, stops it with IJK's message "Missing start tag: <name>". Comments must be valid
// XML (no "--" inside), as IJK's parser (expat) requires.
class IjkStyleReader {
 public:
  explicit IjkStyleReader(std::string text) : s_(std::move(text)) {}

  IjkView read() {
    IjkView t;
    start("isotable");
    start("version");
    t.version = word();
    start("creationDate");
    if (t.version != "2.0") throw std::runtime_error("not a version 2.0 file: " + t.version);
    start("tableType");
    t.table_type = word();
    start("dimension");
    t.dimension = static_cast<int>(number("dimension"));
    t.simplex_dimension = static_cast<int>(number("dimension"));
    start("poly");
    start("polyShape");
    t.shape = word();
    start("vertices");
    start("numVertices");
    const long nv = number("number of vertices");
    for (long i = 0; i < nv; ++i) {
      start("c");
      std::vector<long> c;
      for (int d = 0; d < t.dimension; ++d) c.push_back(number("vertex coordinate"));
      t.vertices.push_back(c);
    }
    start("edges");
    start("numEdges");
    const long ne = number("number of edges");
    for (long i = 0; i < ne; ++i) {
      start("v");
      const long a = number("edge"), b = number("edge");
      t.edges.push_back({a, b});
    }
    start("facets");
    start("numFacets");
    const long nf = number("number of facets");
    for (long i = 0; i < nf; ++i) {
      start("f");
      std::vector<long> f(number("facet"));
      for (auto& v : f) v = number("facet vertex");
      t.facets.push_back(f);
    }
    start("isoVertices");
    start("numVertices");
    const long ni = number("number of iso-vertices");
    for (long i = 0; i < ni; ++i) {
      start("w");
      Tag tag = next_tag();
      while (tag.end || (tag.name != "inE" && tag.name != "inV")) tag = next_tag();
      const long kind = tag.name == "inE" ? 'E' : 'V';
      const long face = number("iso-vertex");
      long label = -1;
      for (tag = next_tag(); !(tag.end && tag.name == "w"); tag = next_tag())
        if (!tag.end && tag.name == "L") label = std::stol(word());
      t.iso.push_back({kind, face, label});
    }
    start("table");
    start("encoding");
    t.encoding = word();
    start("tableProperties");
    for (Tag tag = next_tag(); !(tag.end && tag.name == "tableProperties"); tag = next_tag())
      if (!tag.end && (tag.name == "polyVertexLabelType" || tag.name == "triangulationType" ||
                       tag.name == "separationType" || tag.name == "separateOpposite" ||
                       tag.name == "isoPolyOrientation"))
        t.properties[tag.name] = word();
    start("numEntries");
    const long n = number("number of lookup table entries");
    for (long i = 0; i < n; ++i) {
      start("s");
      std::vector<long> e(number("table entry") * (t.simplex_dimension + 1));
      for (auto& x : e) x = number("table entry vertex");
      t.entries.push_back(e);
    }
    return t;
  }

 private:
  struct Tag {
    std::string name;
    bool end = false;
  };
  Tag next_tag() {
    for (;;) {
      const std::size_t lt = s_.find('<', pos_);
      if (lt == std::string::npos) throw std::runtime_error("end of file");
      if (s_.compare(lt, 4, "<!--") == 0) {
        const std::size_t close = s_.find("-->", lt + 4);
        if (close == std::string::npos || s_.substr(lt + 4, close - lt - 4).find("--") != std::string::npos)
          throw std::runtime_error("Parse error: comment");
        pos_ = close + 3;
        continue;
      }
      const std::size_t gt = s_.find('>', lt);
      if (gt == std::string::npos) throw std::runtime_error("end of file");
      pos_ = gt + 1;
      if (s_[lt + 1] == '?') continue;
      Tag t;
      std::size_t i = lt + 1;
      if (s_[i] == '/') {
        t.end = true;
        ++i;
      }
      while (i < gt && !std::isspace(static_cast<unsigned char>(s_[i])) && s_[i] != '/') t.name += s_[i++];
      return t;
    }
  }
  void start(const std::string& name) {
    try {
      for (Tag t = next_tag();; t = next_tag())
        if (!t.end && t.name == name) return;
    } catch (const std::runtime_error&) {
      throw std::runtime_error("Missing start tag: <" + name + ">");
    }
  }
  long number(const char* what) {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    char* end = nullptr;
    const long x = std::strtol(s_.c_str() + pos_, &end, 10);
    if (end == s_.c_str() + pos_) throw std::runtime_error(std::string("Error reading ") + what + ".");
    pos_ = static_cast<std::size_t>(end - s_.c_str());
    return x;
  }
  std::string word() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    std::string w;
    while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_])) && s_[pos_] != '<')
      w += s_[pos_++];
    return w;
  }
  std::string s_;
  std::size_t pos_ = 0;
};

// The entries of an IJK view in tviv's codes, by geometry alone: an iso-vertex on the edge with
// endpoints (a, b) at level L is 2e + L (interval) or e (isosurface) for tviv's edge e of those
// endpoints; one at vertex v is 2E + v.
std::vector<TableEntry> entries_in_tviv_codes(const IjkView& v, const LookupTable& like) {
  const Polytope& p = like.polytope;
  const bool ivol = like.type == TableType::interval;
  std::map<std::pair<long, long>, int> edge;
  for (int e = 0; e < p.edge_count(); ++e) edge[{p.edges[e][0], p.edges[e][1]}] = e;
  std::vector<int> code;
  for (const auto& w : v.iso) {
    if (w[0] == 'V') {
      code.push_back(2 * p.edge_count() + static_cast<int>(w[1]));
      continue;
    }
    const auto& ends = v.edges.at(w[1]);
    const int e = edge.at({std::min(ends[0], ends[1]), std::max(ends[0], ends[1])});
    code.push_back(ivol ? 2 * e + static_cast<int>(w[2]) : e);
  }
  std::vector<TableEntry> out;
  for (const auto& s : v.entries) {
    TableEntry e;
    e.simplex_dim = v.simplex_dimension;
    for (long x : s) e.vertices.push_back(static_cast<IsoVertexCode>(code.at(x)));
    out.push_back(e);
  }
  return out;
}

TEST(TableXit, IjksReaderSequenceTakesWrittenTables) {
  for (const auto& [cell, type, shape] :
       {std::tuple{make_cube(3), TableType::interval, "Cube"},
        std::tuple{make_cube(3), TableType::isosurface, "Cube"},
        std::tuple{make_simplex(3), TableType::interval, "Simplex"},
        std::tuple{make_prism(make_simplex(2)), TableType::interval, "SimplexPrism"}}) {
    const LookupTable t = generate_table(cell, type);
    const bool ivol = type == TableType::interval;
    IjkView v;
    try {
      v = IjkStyleReader(to_xit(t)).read();
    } catch (const std::runtime_error& e) {
      ADD_FAILURE() << cell.name << " " << to_string(type) << ": " << e.what();
      continue;
    }
    EXPECT_EQ(v.table_type, ivol ? "IVOL" : "ISOSURFACE");
    EXPECT_EQ(v.shape, shape);
    EXPECT_EQ(v.dimension, cell.dim);
    EXPECT_EQ(v.simplex_dimension, ivol ? cell.dim : cell.dim - 1);
    EXPECT_EQ(v.encoding, ivol ? "BASE3" : "BINARY");
    EXPECT_EQ(v.properties["isoPolyOrientation"], "PositiveOrient");
    EXPECT_EQ(v.properties["polyVertexLabelType"], ivol ? "NegStarPos" : "NegPos");
    ASSERT_EQ(v.entries.size(), t.entries.size());
    EXPECT_EQ(entries_in_tviv_codes(v, t), t.entries) << cell.name << " " << to_string(type);
  }
}

TEST(TableXit, CubeEdgesAndFacetsInIjksOrder) {
  // IJK's 3-cube, as its generator builds it (and ijkdiffMCtable compares edge by edge).
  const IjkView v = IjkStyleReader(to_xit(generate_table(make_cube(3), TableType::isosurface))).read();
  const std::vector<std::array<long, 2>> ijk_edges = {{0, 1}, {0, 2}, {1, 3}, {2, 3}, {0, 4}, {1, 5},
                                                      {2, 6}, {3, 7}, {4, 5}, {4, 6}, {5, 7}, {6, 7}};
  EXPECT_EQ(v.edges, ijk_edges);
  const std::vector<std::vector<long>> ijk_facets = {{0, 2, 4, 6}, {1, 3, 5, 7}, {0, 1, 4, 5},
                                                     {2, 3, 6, 7}, {0, 1, 2, 3}, {4, 5, 6, 7}};
  EXPECT_EQ(v.facets, ijk_facets);
  // 4-cube: the 3-cube's edges, the 8 edges along the last axis, the 3-cube's shifted by 8.
  LookupTable cube4;  // no entries: only its polytope section matters here
  cube4.type = TableType::isosurface;
  cube4.polytope = make_cube(4);
  const IjkView w = IjkStyleReader(to_xit(cube4)).read();
  ASSERT_EQ(w.edges.size(), 32u);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(w.edges[i], ijk_edges[i]);
    EXPECT_EQ(w.edges[20 + i], (std::array<long, 2>{ijk_edges[i][0] + 8, ijk_edges[i][1] + 8}));
  }
  for (int i = 0; i < 8; ++i) EXPECT_EQ(w.edges[12 + i], (std::array<long, 2>{i, i + 8}));
  // A 7D prism over the 6-cube (beyond make_cube's dimensions) is written as IJK's 7-cube.
  LookupTable prism7;
  prism7.type = TableType::isosurface;
  prism7.polytope = make_prism(make_cube(6));
  EXPECT_EQ(IjkStyleReader(to_xit(prism7)).read().shape, "Cube");
}

TEST(TableXit, PolytopeSectionEqualsIjksPublishedTable) {
  TVIV_REQUIRE_DATA("ijk/ivol.cube.3D.xit");
  IjkView theirs = IjkStyleReader(test::read_text(test::data_file("ijk/ivol.cube.3D.xit"))).read();
  IjkView ours = IjkStyleReader(to_xit(generate_table(make_cube(3), TableType::interval))).read();
  EXPECT_EQ(ours.table_type, theirs.table_type);
  EXPECT_EQ(ours.dimension, theirs.dimension);
  EXPECT_EQ(ours.simplex_dimension, theirs.simplex_dimension);
  EXPECT_EQ(ours.shape, theirs.shape);
  EXPECT_EQ(ours.vertices, theirs.vertices);
  EXPECT_EQ(ours.edges, theirs.edges);
  EXPECT_EQ(ours.facets, theirs.facets);
  EXPECT_EQ(ours.iso, theirs.iso);
  EXPECT_EQ(ours.encoding, theirs.encoding);
  EXPECT_EQ(ours.entries.size(), theirs.entries.size());
  // The same kind of table, oriented the other way.
  for (const char* k : {"polyVertexLabelType", "triangulationType", "separationType"})
    EXPECT_EQ(ours.properties[k], theirs.properties[k]) << k;
  EXPECT_EQ(theirs.properties["isoPolyOrientation"], "NegativeOrient");
  EXPECT_EQ(ours.properties["isoPolyOrientation"], "PositiveOrient");
}

TEST(TableXit, ReadsIjksDeclaredOrientation) {
  TVIV_REQUIRE_DATA("ijk/ivol.cube.3D.xit");
  const LookupTable t = read_xit(test::data_file("ijk/ivol.cube.3D.xit"));
  EXPECT_EQ(t.orientation, TableOrientation::negative);
  EXPECT_EQ(t.entries.size(), 6561u);
  EXPECT_EQ(t.polytope.name, "cube");
}

TEST(TableXit, OrientationRoundTripsAndOldLayoutFilesStillRead) {
  LookupTable t = generate_table(make_cube(2), TableType::interval);
  EXPECT_EQ(read_xit_text(to_xit(t), "mem.xit").orientation, TableOrientation::positive);
  reverse_orientation(t);
  const LookupTable r = read_xit_text(to_xit(t), "mem.xit");
  EXPECT_EQ(r.orientation, TableOrientation::negative);
  EXPECT_EQ(r.entries, t.entries);
  t.orientation = TableOrientation::undeclared;
  EXPECT_EQ(read_xit_text(to_xit(t), "mem.xit").orientation, TableOrientation::undeclared);
  // Files written by tviv before the IJK layout (tests/data/xit/old-layout-*.xit, kept as written):
  // <dimension> D plus <simplexDimension>, tviv's numbering, properties at the top.
  const std::filesystem::path dir = std::filesystem::path(TVIV_TEST_SOURCE_DIR) / "tests/data/xit";
  for (const auto& [name, cell, type] :
       {std::tuple{"old-layout-cube2-interval.xit", make_cube(2), TableType::interval},
        std::tuple{"old-layout-simplex3-isosurface.xit", make_simplex(3), TableType::isosurface}}) {
    const LookupTable old = read_xit(dir / name);
    EXPECT_EQ(old.orientation, TableOrientation::positive) << name;
    EXPECT_EQ(old.type, type) << name;
    EXPECT_EQ(old.entries, generate_table(cell, type).entries) << name;
  }
}

TEST(TableXit, GeneratorTextSurvivesXmlCharacters) {
  LookupTable t = generate_table(make_cube(1), TableType::interval);
  t.generator = "a <b> & c";
  EXPECT_EQ(read_xit_text(to_xit(t), "mem.xit").generator, "a <b> & c");
  EXPECT_NO_THROW(IjkStyleReader(to_xit(t)).read());
}

TEST(TableXit, CreationDateFollowsSourceDateEpoch) {
  const char* before = std::getenv("SOURCE_DATE_EPOCH");
  const std::string saved = before ? before : "";
  ::setenv("SOURCE_DATE_EPOCH", "86400", 1);  // 1970-01-02
  const std::string x = to_xit(generate_table(make_cube(1), TableType::interval));
  if (before) ::setenv("SOURCE_DATE_EPOCH", saved.c_str(), 1);
  else ::unsetenv("SOURCE_DATE_EPOCH");
  EXPECT_NE(x.find("<creationDate> 1970-01-02 </creationDate>"), std::string::npos);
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

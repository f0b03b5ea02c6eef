// .xit read/write (see table_xit.hpp). A small XML reader suffices: the format is flat elements
// holding whitespace-separated numbers.
#include "tviv/geometry/table_xit.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <numeric>
#include <ostream>
#include <sstream>

#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"
#include "tviv/geometry/table_cache.hpp"

namespace tviv {

// ---------------------------------------------------------------- IJK's numbering

namespace {

// The polytope as IJK numbers it (same vertices; IJK's edge and facet orders), with IJK's
// polyShape name and, for each of tviv's edges, its IJK index. IJK's orders, as its generators
// build them (rafewenger/ijkPublic, src/ijkMCtable/ijkMCtable_poly.cpp):
//   cube of dim d: the edges of the lower (d-1)-cube, then the edges along axis d-1, (i, i + 2^(d-1))
//     by i, then the upper (d-1)-cube's: (0,1), (0,2), (1,3), (2,3), (0,4), ... in 3D; facets by
//     axis, side 0 first (as tviv's);
//   simplex: edges in lexicographic order (as tviv's); facet j holds vertices j, j+1, ..., j+d-1
//     (mod d+1), i.e. it omits vertex j-1 (tviv's facet k omits vertex k);
//   simplex prism: base edges, top edges, vertical edges (as tviv's); facets bottom, top, then
//     each base facet x [0, 1] (tviv's: base facets first).
// A prism over a cube has the vertices of the cube of one more dimension in the same order, and
// is written as that cube. A polytope IJK does not generate keeps tviv's numbering.
struct IjkNumbering {
  std::string shape = "UndefinedShape";
  std::vector<std::array<int, 2>> edges;
  std::vector<std::vector<int>> facets;  // vertex lists, increasing
  std::vector<int> edge_of;              // tviv edge -> IJK edge
};

std::vector<std::array<int, 2>> ijk_cube_edges(int dim) {
  if (dim == 0) return {};
  const int half = 1 << (dim - 1);
  std::vector<std::array<int, 2>> lower = ijk_cube_edges(dim - 1), out = lower;
  for (int i = 0; i < half; ++i) out.push_back({i, i + half});
  for (const auto& e : lower) out.push_back({e[0] + half, e[1] + half});
  return out;
}

std::vector<std::vector<int>> ijk_cube_facets(int dim) {
  std::vector<std::vector<int>> out;
  for (int axis = 0; axis < dim; ++axis)
    for (int side = 0; side < 2; ++side) {
      std::vector<int> f;
      for (int v = 0; v < (1 << dim); ++v)
        if (((v >> axis) & 1) == side) f.push_back(v);
      out.push_back(std::move(f));
    }
  return out;
}

std::vector<std::vector<int>> ijk_simplex_facets(int dim) {
  std::vector<std::vector<int>> out;
  for (int j = 0; j <= dim; ++j) {
    std::vector<int> f;
    for (int i = 0; i < dim; ++i) f.push_back((j + i) % (dim + 1));
    std::sort(f.begin(), f.end());
    out.push_back(std::move(f));
  }
  return out;
}

std::vector<std::array<int, 2>> lexicographic_edges(int vertex_count) {
  std::vector<std::array<int, 2>> out;
  for (int a = 0; a < vertex_count; ++a)
    for (int b = a + 1; b < vertex_count; ++b) out.push_back({a, b});
  return out;
}

IjkNumbering ijk_numbering(const Polytope& p) {
  const int D = p.dim, V = p.vertex_count();
  IjkNumbering n;
  bool cube_vertices = V == (1 << D);  // vertex i at 2 * bit j of i on axis j, as make_cube's
  for (int i = 0; i < V && cube_vertices; ++i)
    for (int j = 0; j < D && cube_vertices; ++j)
      cube_vertices = static_cast<int>(p.vertices[i].size()) == D && p.vertices[i][j] == 2 * ((i >> j) & 1);
  if ((p.name == "cube" || (p.name == "prism" && V != 2 * D)) && cube_vertices) {
    n.shape = "Cube";
    n.edges = ijk_cube_edges(D);
    n.facets = ijk_cube_facets(D);
  } else if (p.name == "simplex") {
    n.shape = "Simplex";
    n.edges = lexicographic_edges(V);
    n.facets = ijk_simplex_facets(D);
  } else if (p.name == "prism" && V == 2 * D && D >= 2) {  // (D-1)-simplex x [0, 1]
    n.shape = "SimplexPrism";
    const int base = D;  // base vertex count
    const auto base_edges = lexicographic_edges(base);
    n.edges = base_edges;
    for (const auto& e : base_edges) n.edges.push_back({e[0] + base, e[1] + base});
    for (int v = 0; v < base; ++v) n.edges.push_back({v, v + base});
    std::vector<int> bottom(base), top(base);
    std::iota(bottom.begin(), bottom.end(), 0);
    std::iota(top.begin(), top.end(), base);
    n.facets = {bottom, top};
    for (const auto& f : ijk_simplex_facets(D - 1)) {
      std::vector<int> g = f;
      for (int v : f) g.push_back(v + base);
      n.facets.push_back(std::move(g));
    }
  }
  // Same edges and facets as tviv's, as sets; otherwise (an unknown polytope) tviv's numbering.
  std::map<std::pair<int, int>, int> index;
  for (int e = 0; e < static_cast<int>(n.edges.size()); ++e)
    index[{n.edges[e][0], n.edges[e][1]}] = e;
  bool same = n.edges.size() == p.edges.size() && n.facets.size() == p.facets.size();
  for (const auto& e : p.edges) {
    auto it = index.find({std::min(e[0], e[1]), std::max(e[0], e[1])});
    if (it == index.end()) same = false;
    else n.edge_of.push_back(it->second);
  }
  auto sorted_sets = [](std::vector<std::vector<int>> fs) {
    for (auto& f : fs) std::sort(f.begin(), f.end());
    std::sort(fs.begin(), fs.end());
    return fs;
  };
  if (same && sorted_sets(n.facets) != sorted_sets(p.facets)) same = false;
  if (!same) {
    n.shape = "UndefinedShape";
    n.edges = p.edges;
    n.facets = p.facets;
    for (auto& f : n.facets) std::sort(f.begin(), f.end());
    n.edge_of.resize(p.edges.size());
    std::iota(n.edge_of.begin(), n.edge_of.end(), 0);
  }
  return n;
}

// IJK's isoPolyOrientation value of a declared orientation ("" = write none).
const char* ijk_orientation_name(TableOrientation o) {
  switch (o) {
    case TableOrientation::positive: return "PositiveOrient";
    case TableOrientation::negative: return "NegativeOrient";
    case TableOrientation::unoriented: return "NoOrient";
    case TableOrientation::undeclared: return "";
  }
  return "";
}

// Character data with XML's three reserved characters escaped.
std::string xml_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else out += c;
  }
  return out;
}

std::string xml_unescaped(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '&') {
      bool done = false;
      for (const auto& [entity, c] : {std::pair{"&amp;", '&'}, std::pair{"&lt;", '<'},
                                      std::pair{"&gt;", '>'}, std::pair{"&quot;", '"'},
                                      std::pair{"&apos;", '\''}})
        if (text.compare(i, std::strlen(entity), entity) == 0) {
          out += c;
          i += std::strlen(entity) - 1;
          done = true;
          break;
        }
      if (done) continue;
    }
    out += text[i];
  }
  return out;
}

// The file's creation date, YYYY-MM-DD in UTC: SOURCE_DATE_EPOCH when set (reproducible
// output, the reproducible-builds convention), else today.
std::string creation_date() {
  std::time_t when = std::time(nullptr);
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH")) {
    char* end = nullptr;
    const long long x = std::strtoll(epoch, &end, 10);
    if (end != epoch && *end == '\0' && x >= 0) when = static_cast<std::time_t>(x);
  }
  std::tm utc{};
  gmtime_r(&when, &utc);
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &utc);
  return buf;
}

}  // namespace

// ---------------------------------------------------------------- writing

void write_xit(std::ostream& out, const LookupTable& t) {
  const Polytope& p = t.polytope;
  const bool ivol = t.type == TableType::interval;
  const int S = ivol ? p.dim : p.dim - 1;
  const IjkNumbering ijk = ijk_numbering(p);
  const int E = p.edge_count();
  // tviv's iso-vertex code -> IJK's iso-vertex index (edges renumbered, vertices as they are).
  const int n = iso_vertex_count(p, t.type);
  std::vector<int> iso_index(n);
  for (int c = 0; c < n; ++c) {
    if (!ivol) iso_index[c] = ijk.edge_of[c];
    else if (c < 2 * E) iso_index[c] = 2 * ijk.edge_of[c / 2] + c % 2;
    else iso_index[c] = c;
  }
  // IJK's reader (read_xit_V2_data) takes these elements in this order and skips any other
  // element, and any element inside <tableProperties> it does not know: tviv's own properties go
  // there.
  out << "<?xml version=\"1.0\"?>\n<isotable>\n";
  out << "<!-- " << (ivol ? "Interval volume" : "Isosurface") << " lookup table of the " << p.dim
      << "D " << p.name << ", written by tviv; IJK's edge and iso-vertex numbering -->\n";
  out << "<version> 2.0 </version>\n";
  out << "<creationDate> " << creation_date() << " </creationDate>\n";
  out << "<tableType> " << (ivol ? "IVOL" : "ISOSURFACE") << " </tableType>\n";
  out << "<dimension> " << p.dim << ' ' << S << " </dimension>\n";
  out << "<poly>\n<polyShape> " << ijk.shape << " </polyShape>\n";
  out << "<vertices>\n<numVertices> " << p.vertex_count() << " </numVertices>\n";
  for (const auto& v : p.vertices) {
    out << "<c>";
    for (int x : v) out << ' ' << x;
    out << " </c>\n";
  }
  out << "</vertices>\n<edges>\n<numEdges> " << ijk.edges.size() << " </numEdges>\n";
  for (const auto& e : ijk.edges) out << "<v> " << e[0] << ' ' << e[1] << " </v>\n";
  out << "</edges>\n<facets>\n<numFacets> " << ijk.facets.size() << " </numFacets>\n";
  for (const auto& f : ijk.facets) {
    out << "<f> " << f.size();
    for (int v : f) out << ' ' << v;
    out << " </f>\n";
  }
  out << "</facets>\n</poly>\n";
  out << "<isoVertices>\n<numVertices> " << n << " </numVertices>\n";
  for (int i = 0; i < n; ++i) {
    if (!ivol) out << "<w> <inE> " << i << " </inE> </w>\n";
    else if (i < 2 * E) out << "<w> <inE> " << i / 2 << " </inE> <L> " << i % 2 << " </L> </w>\n";
    else out << "<w> <inV> " << i - 2 * E << " </inV> </w>\n";
  }
  out << "</isoVertices>\n";
  out << "<table>\n<encoding> " << (ivol ? "BASE3" : "BINARY") << " </encoding>\n";
  out << "<tableProperties>\n<polyVertexLabelType> " << (ivol ? "NegStarPos" : "NegPos")
      << " </polyVertexLabelType>\n<triangulationType> ConvexHull </triangulationType>\n"
      << "<separationType> SeparateNeg </separationType>\n";
  if (const std::string o = ijk_orientation_name(t.orientation); !o.empty())
    out << "<isoPolyOrientation> " << o << " </isoPolyOrientation>\n";
  out << "<generator> " << xml_escaped(t.generator.empty() ? "tviv" : t.generator) << " </generator>\n";
  if (t.orientation == TableOrientation::positive || t.orientation == TableOrientation::negative)
    out << "<orientation> " << to_string(t.orientation) << " ("
        << (ivol ? "det(p1-p0,...,pD-p0) " : "det(p1-p0,...,x-p0) for x on the + side ")
        << (t.orientation == TableOrientation::positive ? "&gt;= 0" : "&lt;= 0")
        << " at edge midpoints) </orientation>\n";
  out << "<isovalueTies> at-or-above </isovalueTies>\n</tableProperties>\n";
  if (!t.complete()) out << "<sparse> 1 </sparse>\n";
  out << "<numEntries> " << t.entries.size() << " </numEntries>\n";
  for (std::size_t i = 0; i < t.entries.size(); ++i) {
    const TableEntry& e = t.entries[i];
    if (t.complete()) out << "<s> ";
    else out << "<s case=\"" << t.case_codes[i] << "\"> ";
    out << e.simplex_count();
    for (auto c : e.vertices) out << ' ' << (c < n ? iso_index[c] : int(c));
    out << " </s>\n";
  }
  out << "</table>\n</isotable>\n";
}

void write_xit(const std::filesystem::path& file, const LookupTable& table) {
  write_file_atomically(file, [&](std::ostream& os) { write_xit(os, table); });
}

// ---------------------------------------------------------------- a minimal XML reader

namespace {

struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  // character data directly inside
  int line = 0;
  std::vector<std::unique_ptr<Element>> children;
  const Element* child(const std::string& n) const {
    for (const auto& c : children)
      if (c->name == n) return c.get();
    return nullptr;
  }
  std::vector<const Element*> all(const std::string& n) const {
    std::vector<const Element*> out;
    for (const auto& c : children)
      if (c->name == n) out.push_back(c.get());
    return out;
  }
};

class XmlReader {
 public:
  XmlReader(const std::string& text, std::string source) : s_(text), src_(std::move(source)) {}

  std::unique_ptr<Element> parse() {
    auto root = std::make_unique<Element>();
    root->name = "#document";
    std::vector<Element*> stack{root.get()};
    while (pos_ < s_.size()) {
      if (s_[pos_] != '<') {
        const std::size_t next = s_.find('<', pos_);
        const std::size_t end = next == std::string::npos ? s_.size() : next;
        stack.back()->text.append(s_, pos_, end - pos_);
        advance(end);
        continue;
      }
      if (s_.compare(pos_, 4, "<!--") == 0) {
        const std::size_t end = s_.find("-->", pos_);
        if (end == std::string::npos) fail("unterminated comment (file truncated?)");
        advance(end + 3);
        continue;
      }
      if (s_.compare(pos_, 2, "<?") == 0 || s_.compare(pos_, 2, "<!") == 0) {
        const std::size_t end = s_.find('>', pos_);
        if (end == std::string::npos) fail("unterminated declaration");
        advance(end + 1);
        continue;
      }
      const std::size_t end = s_.find('>', pos_);
      if (end == std::string::npos) fail("unterminated tag (file truncated?)");
      std::string tag = s_.substr(pos_ + 1, end - pos_ - 1);
      const int tag_line = line_;
      advance(end + 1);
      if (!tag.empty() && tag[0] == '/') {
        const std::string name = trim(tag.substr(1));
        if (stack.size() < 2 || stack.back()->name != name)
          fail("closing tag </" + name + "> does not match <" + stack.back()->name + ">", tag_line);
        stack.pop_back();
        continue;
      }
      bool self_closing = !tag.empty() && tag.back() == '/';
      if (self_closing) tag.pop_back();
      auto el = std::make_unique<Element>();
      el->line = tag_line;
      std::size_t i = 0;
      while (i < tag.size() && !std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
      el->name = tag.substr(0, i);
      if (el->name.empty()) fail("empty tag name", tag_line);
      // attributes name="value"
      while (i < tag.size()) {
        while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
        if (i >= tag.size()) break;
        const std::size_t eq = tag.find('=', i);
        if (eq == std::string::npos) fail("malformed attribute in <" + el->name + ">", tag_line);
        const std::string key = trim(tag.substr(i, eq - i));
        std::size_t q = eq + 1;
        while (q < tag.size() && std::isspace(static_cast<unsigned char>(tag[q]))) ++q;
        if (q >= tag.size() || (tag[q] != '"' && tag[q] != '\''))
          fail("attribute value must be quoted in <" + el->name + ">", tag_line);
        const std::size_t qe = tag.find(tag[q], q + 1);
        if (qe == std::string::npos) fail("unterminated attribute value", tag_line);
        el->attributes[key] = tag.substr(q + 1, qe - q - 1);
        i = qe + 1;
      }
      Element* raw = el.get();
      stack.back()->children.push_back(std::move(el));
      if (!self_closing) stack.push_back(raw);
    }
    if (stack.size() != 1) fail("file ends inside <" + stack.back()->name + "> (truncated?)");
    return root;
  }

  [[noreturn]] void fail(const std::string& what, int line = -1) const {
    throw InputError(src_, at_line(line < 0 ? line_ : line), what);
  }

 private:
  static std::string trim(const std::string& x) {
    std::size_t a = 0, b = x.size();
    while (a < b && std::isspace(static_cast<unsigned char>(x[a]))) ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(x[b - 1]))) --b;
    return x.substr(a, b - a);
  }
  void advance(std::size_t to) {
    line_ += static_cast<int>(std::count(s_.begin() + pos_, s_.begin() + to, '\n'));
    pos_ = to;
  }
  const std::string& s_;
  std::string src_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

struct Ctx {
  std::string src;
  [[noreturn]] void fail(const Element* e, const std::string& what) const {
    throw InputError(src, e ? at_line(e->line) : "", what);
  }
  const Element& need(const Element& parent, const std::string& name) const {
    const Element* c = parent.child(name);
    if (!c) fail(&parent, "missing <" + name + "> in <" + parent.name + ">");
    return *c;
  }
  std::vector<long long> numbers(const Element& e) const {
    std::istringstream is(e.text);
    std::vector<long long> out;
    std::string tok;
    while (is >> tok) {
      char* end = nullptr;
      const long long x = std::strtoll(tok.c_str(), &end, 10);
      if (end == tok.c_str() || *end != '\0') fail(&e, "expected integers in <" + e.name + ">, got '" + tok + "'");
      out.push_back(x);
    }
    return out;
  }
  long long number(const Element& e) const {
    auto v = numbers(e);
    if (v.size() != 1) fail(&e, "expected one integer in <" + e.name + ">");
    return v[0];
  }
  std::string word(const Element& e) const {
    std::istringstream is(e.text);
    std::string w;
    is >> w;
    return w;
  }
};

}  // namespace

// ---------------------------------------------------------------- reading

LookupTable read_xit_text(const std::string& text, const std::string& src) {
  XmlReader reader(text, src);
  const auto doc = reader.parse();
  Ctx ctx{src};
  const Element* root = doc->child("isotable");
  if (!root) throw InputError(src, "", "no <isotable> element (not a .xit file)");
  // Type and dimension.
  TableType type = TableType::isosurface;
  if (const Element* tt = root->child("tableType")) {
    const std::string w = ctx.word(*tt);
    if (w == "IVOL") type = TableType::interval;
    else if (w != "ISOSURFACE") ctx.fail(tt, "unsupported tableType '" + w + "' (ISOSURFACE or IVOL)");
  }
  const auto dims = ctx.numbers(ctx.need(*root, "dimension"));
  if (dims.empty() || dims.size() > 2) ctx.fail(root->child("dimension"), "<dimension> needs 1 or 2 integers");
  const int D = static_cast<int>(dims[0]);
  if (D < 1 || D > 6) ctx.fail(root->child("dimension"), "dimension " + std::to_string(D) + " not supported (1..6)");
  int S = dims.size() == 2 ? static_cast<int>(dims[1]) : -1;
  if (const Element* sd = root->child("simplexDimension")) S = static_cast<int>(ctx.number(*sd));
  if (S < 0) S = type == TableType::interval ? D : D - 1;
  if (S == D && !root->child("tableType")) type = TableType::interval;
  if (S != (type == TableType::interval ? D : D - 1))
    ctx.fail(root, "simplex dimension " + std::to_string(S) + " does not fit a " + to_string(type) + " table of dimension " + std::to_string(D));
  // Their polytope.
  const Element& poly = ctx.need(*root, "poly");
  const Element& vs = ctx.need(poly, "vertices");
  std::vector<std::vector<long long>> coords;
  for (const Element* c : vs.all("c")) {
    auto x = ctx.numbers(*c);
    if (static_cast<int>(x.size()) != D) ctx.fail(c, "vertex needs " + std::to_string(D) + " coordinates");
    coords.push_back(x);
  }
  if (const Element* nv = vs.child("numVertices"))
    if (ctx.number(*nv) != static_cast<long long>(coords.size())) ctx.fail(nv, "numVertices does not match the <c> elements");
  const int V = static_cast<int>(coords.size());
  std::vector<std::array<int, 2>> their_edges;
  for (const Element* v : ctx.need(poly, "edges").all("v")) {
    auto x = ctx.numbers(*v);
    if (x.size() != 2 || x[0] < 0 || x[1] < 0 || x[0] >= V || x[1] >= V || x[0] == x[1])
      ctx.fail(v, "edge needs two distinct vertex indices in range");
    their_edges.push_back({static_cast<int>(x[0]), static_cast<int>(x[1])});
  }
  // Our polytope of the same family.
  bool all01 = true;
  for (const auto& c : coords)
    for (auto x : c) all01 = all01 && (x == 0 || x == 1);
  std::vector<std::vector<int>> scaled;
  for (const auto& c : coords) {
    std::vector<int> s;
    for (auto x : c) s.push_back(static_cast<int>(all01 ? 2 * x : x));
    scaled.push_back(s);
  }
  std::vector<Polytope> candidates;
  if (V == (1 << D)) candidates.push_back(make_cube(D));
  if (V == D + 1) candidates.push_back(make_simplex(D));
  if (D >= 2 && V == 2 * D) candidates.push_back(make_prism(make_simplex(D - 1)));
  if (D >= 2 && V == (1 << D)) candidates.push_back(make_prism(make_cube(D - 1)));
  // IJK's polyShape, where given, decides between polytopes of the same vertices (a square is a
  // 2-cube and a segment prism).
  if (const Element* shape = poly.child("polyShape"); shape && ctx.word(*shape) == "SimplexPrism")
    std::stable_partition(candidates.begin(), candidates.end(),
                          [](const Polytope& c) { return c.name == "prism"; });
  Polytope ours;
  std::vector<int> vmap;  // their vertex -> ours
  for (const Polytope& cand : candidates) {
    std::vector<int> m(V, -1);
    bool ok = true;
    for (int i = 0; i < V && ok; ++i) {
      auto it = std::find(cand.vertices.begin(), cand.vertices.end(), scaled[i]);
      if (it == cand.vertices.end()) ok = false;
      else m[i] = static_cast<int>(it - cand.vertices.begin());
    }
    std::vector<int> sorted = m;
    std::sort(sorted.begin(), sorted.end());
    if (ok && std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end()) {
      ours = cand;
      vmap = m;
      break;
    }
  }
  if (vmap.empty() && V == D + 1) {  // a simplex with other coordinates: match by index order
    ours = make_simplex(D);
    for (int i = 0; i < V; ++i) vmap.push_back(i);
  }
  if (vmap.empty())
    throw InputError(src, at_line(vs.line), "polytope with " + std::to_string(V) +
                                              " vertices in " + std::to_string(D) +
                                              "D matches no tviv cube, simplex or prism");
  if (static_cast<int>(their_edges.size()) != ours.edge_count())
    ctx.fail(&poly, "polytope has " + std::to_string(their_edges.size()) + " edges, expected " + std::to_string(ours.edge_count()));
  std::map<std::pair<int, int>, int> our_edge;
  for (int e = 0; e < ours.edge_count(); ++e) our_edge[{ours.edges[e][0], ours.edges[e][1]}] = e;
  std::vector<int> emap;
  for (const auto& e : their_edges) {
    const int a = vmap[e[0]], b = vmap[e[1]];
    auto it = our_edge.find({std::min(a, b), std::max(a, b)});
    if (it == our_edge.end()) ctx.fail(&poly, "edge (" + std::to_string(e[0]) + ", " + std::to_string(e[1]) + ") is not an edge of the " + ours.name);
    emap.push_back(it->second);
  }
  // Iso-vertices.
  const int E = ours.edge_count();
  std::vector<int> isomap;
  for (const Element* w : ctx.need(*root, "isoVertices").all("w")) {
    const Element* inE = w->child("inE");
    const Element* inV = w->child("inV");
    const Element* L = w->child("L");
    if (inE) {
      const long long e = ctx.number(*inE);
      if (e < 0 || e >= E) ctx.fail(w, "iso-vertex edge out of range");
      if (type == TableType::isosurface) {
        isomap.push_back(emap[e]);
      } else {
        if (!L) ctx.fail(w, "IVOL iso-vertex on an edge needs <L>");
        const long long l = ctx.number(*L);
        if (l != 0 && l != 1) ctx.fail(L, "<L> must be 0 or 1");
        isomap.push_back(2 * emap[e] + static_cast<int>(l));
      }
    } else if (inV && type == TableType::interval) {
      const long long v = ctx.number(*inV);
      if (v < 0 || v >= V) ctx.fail(w, "iso-vertex vertex out of range");
      isomap.push_back(2 * E + vmap[v]);
    } else {
      ctx.fail(w, "unsupported iso-vertex (tviv reads <inE> and, for IVOL, <inV>)");
    }
  }
  // Entries.
  const Element& table = ctx.need(*root, "table");
  const int base = type == TableType::interval ? 3 : 2;
  if (const Element* enc = table.child("encoding")) {
    const std::string w = ctx.word(*enc);
    if ((w == "BINARY" && base != 2) || (w == "BASE3" && base != 3) || (w != "BINARY" && w != "BASE3"))
      ctx.fail(enc, "encoding '" + w + "' does not fit a " + to_string(type) + " table");
  }
  bool sparse = false;
  if (const Element* sp = table.child("sparse")) sparse = ctx.number(*sp) != 0;
  const auto ss = table.all("s");
  if (const Element* ne = table.child("numEntries"))
    if (ctx.number(*ne) != static_cast<long long>(ss.size())) ctx.fail(ne, "numEntries does not match the <s> elements");
  LookupTable out;
  out.type = type;
  out.polytope = ours;
  out.generator = "read from " + src;
  // Properties: IJK's v2 place (inside <table>), then where tviv wrote them before (at the top).
  std::vector<const Element*> props;
  for (const Element* parent : {&table, root})
    if (const Element* tp = parent->child("tableProperties")) props.push_back(tp);
  auto property = [&](const std::string& name) -> const Element* {
    for (const Element* tp : props)
      if (const Element* e = tp->child(name)) return e;
    return nullptr;
  };
  if (const Element* g = property("generator")) {
    std::string w = xml_unescaped(g->text);
    w.erase(0, w.find_first_not_of(" \t\r\n"));
    w.erase(w.find_last_not_of(" \t\r\n") + 1);
    if (!w.empty()) out.generator = w;
  }
  out.orientation = TableOrientation::undeclared;
  if (const Element* o = property("isoPolyOrientation")) {
    const std::string w = ctx.word(*o);
    if (w == "PositiveOrient") out.orientation = TableOrientation::positive;
    else if (w == "NegativeOrient") out.orientation = TableOrientation::negative;
    else if (w == "NoOrient") out.orientation = TableOrientation::unoriented;
    else if (w != "Undefined")
      ctx.fail(o, "isoPolyOrientation '" + w + "' (expected PositiveOrient, NegativeOrient or NoOrient)");
  } else if (const Element* old_tviv = property("orientation"); old_tviv && ctx.word(*old_tviv) == "positive") {
    out.orientation = TableOrientation::positive;  // written by tviv before it wrote IJK's element
  }
  const std::uint64_t cases = case_count(ours, type);
  if (!sparse && ss.size() != cases)
    ctx.fail(&table, "table has " + std::to_string(ss.size()) + " entries, expected " + std::to_string(cases));
  std::vector<std::pair<std::uint64_t, TableEntry>> entries;
  for (std::size_t i = 0; i < ss.size(); ++i) {
    const Element* s = ss[i];
    std::uint64_t their_code = i;
    if (sparse) {
      auto it = s->attributes.find("case");
      if (it == s->attributes.end()) ctx.fail(s, "sparse table entry without case=\"N\"");
      char* end = nullptr;
      their_code = std::strtoull(it->second.c_str(), &end, 10);
      if (*end != '\0' || their_code >= cases) ctx.fail(s, "bad case index '" + it->second + "'");
    }
    const auto x = ctx.numbers(*s);
    if (x.empty()) ctx.fail(s, "empty <s>");
    const long long ns = x[0];
    // ns bounded by the count first, so that ns * (S + 1) cannot overflow (found by fuzz_xit).
    if (ns < 0 || ns > static_cast<long long>(x.size()) ||
        static_cast<long long>(x.size()) != 1 + ns * (S + 1))
      ctx.fail(s, "entry " + std::to_string(their_code) + " announces " + std::to_string(ns) + " simplices but lists " + std::to_string(x.size() - 1) + " indices");
    TableEntry e;
    e.simplex_dim = S;
    for (std::size_t j = 1; j < x.size(); ++j) {
      if (x[j] < 0 || x[j] >= static_cast<long long>(isomap.size())) ctx.fail(s, "iso-vertex index " + std::to_string(x[j]) + " out of range");
      e.vertices.push_back(static_cast<IsoVertexCode>(isomap[x[j]]));
    }
    // Their entry index -> ours.
    std::vector<int> digits(V);
    std::uint64_t c = their_code;
    std::vector<int> our_digits(V);
    for (int v = 0; v < V; ++v) {
      digits[v] = static_cast<int>(c % base);
      c /= base;
      our_digits[vmap[v]] = digits[v];
    }
    entries.emplace_back(case_code_of(our_digits, type), std::move(e));
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 1; i < entries.size(); ++i)
    if (entries[i].first == entries[i - 1].first)
      throw InputError(src, at_line(table.line), "case " + std::to_string(entries[i].first) + " listed twice");
  for (auto& [code, e] : entries) {
    out.case_codes.push_back(code);
    out.entries.push_back(std::move(e));
  }
  if (out.entries.size() == cases) out.case_codes.clear();
  return out;
}

LookupTable read_xit(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open .xit file");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return read_xit_text(text, file.string());
}

LookupTable read_table_file(const std::filesystem::path& file) {
  // A folder opens as a stream on Linux and fails only on the first read, with a library
  // exception instead of an InputError: say what it is first (as the data readers do).
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw InputError(file.string(), "", "file not found");
  if (std::filesystem::is_directory(file, ec))
    throw InputError(file.string(), "", "is a folder, expected a file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open table file");
  char magic[8] = {};
  in.read(magic, 8);
  if (in.gcount() == 8 && std::memcmp(magic, "TVIVLUTC", 8) == 0) return read_table_cache(file);
  return read_xit(file);
}

}  // namespace tviv

// The alpha and beta surfaces at t1 and t2 against the slices there (consistency.hpp,
// check_boundary_surfaces).
#include <algorithm>
#include <bit>
#include <climits>
#include <sstream>
#include <tuple>
#include <variant>

#include "tviv/validate/consistency.hpp"

namespace tviv {

namespace {

// A triangle by its points' coordinate bits (-0 taken as +0), points sorted: the pieces copy
// the volume's points, so the same triangle has the same bits wherever it appears (and a bit
// order is a total order, NaN included).
using PointBits = std::array<std::uint64_t, 3>;
using TriBits = std::array<PointBits, 3>;

PointBits bits(const std::array<double, 3>& p) {
  return {std::bit_cast<std::uint64_t>(p[0] + 0.0), std::bit_cast<std::uint64_t>(p[1] + 0.0),
          std::bit_cast<std::uint64_t>(p[2] + 0.0)};
}

// One oriented triangle of a chain: sorted points, +1 or -1 for the parity of the sort times
// the chain's sign, and where it came from.
enum Source : std::uint8_t { kSlice = 0, kAlpha = 1, kBeta = 2 };
struct Term {
  TriBits tri;
  std::int8_t coefficient;
  Source source;
  std::uint32_t index;  // the surface triangle (or the slice's tet)
  bool operator<(const Term& o) const { return tri < o.tri; }
};

// Appends the triangle (a, b, c) with coefficient `sign`, or nothing if two of its points
// coincide (a zero chain: the flat tets at coincident points, a crossing at a node, cancel so).
template <class Points>
bool add_term(std::vector<Term>& out, const Points& points, std::uint32_t a, std::uint32_t b,
              std::uint32_t c, int sign, Source source, std::uint32_t index) {
  TriBits t{bits(points[a]), bits(points[b]), bits(points[c])};
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return false;
  int parity = 1;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j + 1 < 3 - i; ++j)
      if (t[j + 1] < t[j]) {
        std::swap(t[j], t[j + 1]);
        parity = -parity;
      }
  out.push_back({t, static_cast<std::int8_t>(sign * parity), source, index});
  return true;
}

}  // namespace

ConsistencyCheck check_boundary_surfaces(const BoundaryPieces& start, const BoundaryPieces& end,
                                         const Grid& grid, double alpha, double beta) {
  ConsistencyCheck c;
  c.name = "surfaces";
  c.worst_kind = "triangle";
  std::uint64_t not_boundary = 0, wrong_value = 0, on_two = 0, uncovered = 0, on_grid_count = 0,
                degenerate = 0;
  // The grid's boundary is decidable from coordinates on a regular grid only (its box).
  const bool regular = std::holds_alternative<RegularGrid>(grid);
  const auto box = relative_grid_bounds(grid, start.volume_start.origin);  // as the pieces' points
  auto on_grid = [&](const TriBits& t) {
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) {
        bool all = true;
        for (const auto& q : t) all = all && std::bit_cast<double>(q[a]) == box[side][a];
        if (all) return true;
      }
    return false;
  };
  // The worst offender: the first in (time, surface, triangle) order; uncovered ones last.
  std::tuple<int, int, std::int64_t> worst_rank{3, 3, 0};
  auto offend = [&](std::uint64_t& count, int time, int source, std::int64_t index, const auto& what) {
    ++count;
    ++c.failures;
    const std::tuple<int, int, std::int64_t> rank{time, source, index < 0 ? INT64_MAX : index};
    if (rank < worst_rank) {
      worst_rank = rank;
      c.worst = what();
      c.worst_index = index;
    }
  };
  std::ostringstream d;
  auto one_time = [&](int time, const TetMesh3& vol, const TriMesh3& on_alpha, const TriMesh3& on_beta) {
    const std::string when = time == 0 ? "t1" : "t2";
    // The slice's boundary as a chain (interior faces cancel, by coordinates) minus the two
    // surfaces: what is left must lie on the grid's boundary. The surfaces and the slice come
    // from the same once-used 4D facets, so on a correct volume the identity holds exactly.
    std::vector<Term> terms;
    for (std::size_t k = 0; k < vol.tets.size(); ++k) {
      const auto& t = vol.tets[k];
      const std::uint32_t i = static_cast<std::uint32_t>(k);
      add_term(terms, vol.points, t[1], t[2], t[3], 1, kSlice, i);   // face opposite 0
      add_term(terms, vol.points, t[0], t[3], t[2], 1, kSlice, i);   // opposite 1, (-1)^1
      add_term(terms, vol.points, t[0], t[1], t[3], 1, kSlice, i);   // opposite 2
      add_term(terms, vol.points, t[0], t[2], t[1], 1, kSlice, i);   // opposite 3, (-1)^3
    }
    auto surface = [&](const TriMesh3& s, double level, Source source, const char* name) {
      for (std::size_t k = 0; k < s.triangles.size(); ++k) {
        const auto& tri = s.triangles[k];
        const std::int64_t index = static_cast<std::int64_t>(k);
        if (!add_term(terms, s.points, tri[0], tri[1], tri[2], -1, source, static_cast<std::uint32_t>(k)))
          ++degenerate;
        if (!s.f.empty())
          for (const std::uint32_t v : tri)
            if (!(s.f[v] == level)) {
              offend(wrong_value, time, source, index, [&] {
                std::ostringstream os;
                os.precision(17);
                os << name << " triangle " << k << " at " << when << " has a point with f = " << s.f[v]
                   << ", not " << name << " = " << level;
                return os.str();
              });
              break;
            }
      }
      c.checked += s.triangles.size();
    };
    surface(on_alpha, alpha, kAlpha, "alpha");
    surface(on_beta, beta, kBeta, "beta");
    std::sort(terms.begin(), terms.end());
    std::uint64_t grid_here = 0, boundary_here = 0;
    for (std::size_t i = 0; i < terms.size();) {
      std::size_t j = i + 1;
      while (j < terms.size() && terms[j].tri == terms[i].tri) ++j;
      int sum = 0, slice = 0;
      const Term* first_alpha = nullptr;
      const Term* first_beta = nullptr;
      for (std::size_t q = i; q < j; ++q) {
        sum += terms[q].coefficient;
        if (terms[q].source == kSlice) slice += terms[q].coefficient;
        const Term*& first = terms[q].source == kAlpha ? first_alpha : first_beta;
        if (terms[q].source != kSlice && (!first || terms[q].index < first->index)) first = &terms[q];
      }
      boundary_here += slice != 0;
      const bool grid_face = regular && on_grid(terms[i].tri);
      if (sum == 0) {
        // covered exactly (or an interior face)
      } else if (first_alpha && first_beta) {
        offend(on_two, time, kBeta, first_beta->index, [&] {
          return "beta triangle " + std::to_string(first_beta->index) + " at " + when +
                 " is also alpha triangle " + std::to_string(first_alpha->index);
        });
      } else if ((first_alpha || first_beta) && !(grid_face && sum > 0)) {
        const Term* t = first_alpha ? first_alpha : first_beta;
        const char* name = first_alpha ? "alpha" : "beta";
        offend(not_boundary, time, t->source, t->index, [&] {
          return std::string(name) + " triangle " + std::to_string(t->index) + " at " + when +
                 " is not a boundary triangle of the interval volume there (with its orientation, once)";
        });
      } else if (grid_face) {
        ++grid_here;
      } else if (!regular) {
        ++c.skipped_items;
      } else {
        offend(uncovered, time, 3, -1, [&] {
          return "a boundary triangle of the interval volume at " + when +
                 " (of its tet " + std::to_string(terms[i].index) + ") is on no surface and not on the grid's boundary";
        });
      }
      i = j;
    }
    c.checked += boundary_here;
    on_grid_count += grid_here;
    d << (time == 0 ? "" : "; ") << when << ": " << on_alpha.triangles.size() << " alpha and "
      << on_beta.triangles.size() << " beta triangles, " << boundary_here
      << " boundary triangles of the slice";
    if (regular) d << " (" << grid_here << " on the grid's boundary only)";
  };
  one_time(0, start.volume_start, start.surface_alpha_start, start.surface_beta_start);
  one_time(1, end.volume_end, end.surface_alpha_end, end.surface_beta_end);
  if (!regular)
    d << "; boundary triangles on no surface not judged (the grid's boundary is decided on "
         "regular grids only)";
  c.counts = {{"not_boundary", not_boundary},
              {"on_two_surfaces", on_two},
              {"wrong_value", wrong_value},
              {"uncovered", uncovered},
              {"on_grid", on_grid_count},
              {"degenerate", degenerate}};
  c.passed = c.failures == 0;
  c.detail = d.str();
  return c;
}

}  // namespace tviv

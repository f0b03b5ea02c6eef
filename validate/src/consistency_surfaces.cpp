// The alpha and beta surfaces at t1 and t2 against the slices there (consistency.hpp,
// check_boundary_surfaces).
#include <algorithm>
#include <bit>
#include <sstream>
#include <variant>

#include "tviv/validate/consistency.hpp"

namespace tviv {

namespace {

// A triangle by its points' coordinate bits, points sorted: the pieces copy the volume's
// points, so the same triangle has the same bits wherever it appears (and a bit order is a
// total order, NaN included).
using PointBits = std::array<std::uint64_t, 3>;
using TriBits = std::array<PointBits, 3>;

PointBits bits(const std::array<double, 3>& p) {
  return {std::bit_cast<std::uint64_t>(p[0]), std::bit_cast<std::uint64_t>(p[1]),
          std::bit_cast<std::uint64_t>(p[2])};
}

template <class Points>
TriBits tri_bits(const Points& points, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  TriBits t{bits(points[a]), bits(points[b]), bits(points[c])};
  std::sort(t.begin(), t.end());
  return t;
}

// One slice's boundary triangles (faces used by one of its tetrahedra), sorted.
std::vector<TriBits> boundary_triangles(const TetMesh3& vol) {
  std::vector<TriBits> faces;
  faces.reserve(4 * vol.tets.size());
  for (const auto& t : vol.tets) {
    faces.push_back(tri_bits(vol.points, t[1], t[2], t[3]));
    faces.push_back(tri_bits(vol.points, t[0], t[2], t[3]));
    faces.push_back(tri_bits(vol.points, t[0], t[1], t[3]));
    faces.push_back(tri_bits(vol.points, t[0], t[1], t[2]));
  }
  std::sort(faces.begin(), faces.end());
  std::vector<TriBits> once;
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j] == faces[i]) ++j;
    if (j - i == 1) once.push_back(faces[i]);
    i = j;
  }
  return once;
}

}  // namespace

ConsistencyCheck check_boundary_surfaces(const BoundaryPieces& start, const BoundaryPieces& end,
                                         const Grid& grid, double alpha, double beta) {
  ConsistencyCheck c;
  c.name = "surfaces";
  c.worst_kind = "triangle";
  std::uint64_t not_boundary = 0, wrong_value = 0, on_two = 0, uncovered = 0, on_grid_count = 0;
  // The grid's boundary is decidable from coordinates on a regular grid only (its box).
  const bool regular = std::holds_alternative<RegularGrid>(grid);
  const auto box = grid_bounds(grid);
  auto on_grid = [&](const TriBits& t) {
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) {
        bool all = true;
        for (const auto& q : t) all = all && std::bit_cast<double>(q[a]) == box[side][a];
        if (all) return true;
      }
    return false;
  };
  auto offend = [&](std::uint64_t& count, std::int64_t index, const std::string& what) {
    ++count;
    ++c.failures;
    if (c.worst.empty()) {
      c.worst = what;
      c.worst_index = index;
    }
  };
  std::ostringstream d;
  auto one_time = [&](const TetMesh3& vol, const TriMesh3& on_alpha, const TriMesh3& on_beta,
                      const char* when) {
    const std::vector<TriBits> faces = boundary_triangles(vol);
    std::vector<std::uint8_t> covered(faces.size(), 0);  // surface triangles naming each face
    auto surface = [&](const TriMesh3& s, double level, const std::string& name) {
      for (std::size_t k = 0; k < s.triangles.size(); ++k) {
        const auto& tri = s.triangles[k];
        const std::string which = name + " triangle " + std::to_string(k) + " at " + when;
        const std::int64_t index = static_cast<std::int64_t>(k);
        const TriBits f = tri_bits(s.points, tri[0], tri[1], tri[2]);
        const auto it = std::lower_bound(faces.begin(), faces.end(), f);
        if (it == faces.end() || *it != f) {
          offend(not_boundary, index, which + " is not a boundary triangle of the interval volume there");
        } else if (covered[static_cast<std::size_t>(it - faces.begin())]++) {
          offend(on_two, index, which + " is a boundary triangle another surface triangle already names");
        }
        if (!s.f.empty())
          for (const std::uint32_t v : tri)
            if (!(s.f[v] == level)) {
              std::ostringstream os;
              os.precision(17);
              os << which << " has a point with f = " << s.f[v] << ", not " << name << " = " << level;
              offend(wrong_value, index, os.str());
              break;
            }
      }
      c.checked += s.triangles.size();
    };
    surface(on_alpha, alpha, "alpha");
    surface(on_beta, beta, "beta");
    std::uint64_t grid_here = 0;
    for (std::size_t i = 0; i < faces.size(); ++i) {
      if (covered[i]) continue;
      if (!regular) {
        ++c.skipped_items;
      } else if (on_grid(faces[i])) {
        ++grid_here;
      } else {
        offend(uncovered, -1, std::string("a boundary triangle of the interval volume at ") + when +
                                  " is on no surface and not on the grid's boundary");
      }
    }
    c.checked += faces.size();
    on_grid_count += grid_here;
    d << (std::string(when) == "t1" ? "" : "; ") << when << ": " << on_alpha.triangles.size()
      << " alpha and " << on_beta.triangles.size() << " beta triangles, " << faces.size()
      << " boundary triangles of the slice";
    if (regular) d << " (" << grid_here << " on the grid's boundary)";
  };
  one_time(start.volume_start, start.surface_alpha_start, start.surface_beta_start, "t1");
  one_time(end.volume_end, end.surface_alpha_end, end.surface_beta_end, "t2");
  if (!regular)
    d << "; boundary triangles on no surface not judged (the grid's boundary is decided on "
         "regular grids only)";
  c.counts = {{"not_boundary", not_boundary},
              {"on_two_surfaces", on_two},
              {"wrong_value", wrong_value},
              {"uncovered", uncovered},
              {"on_grid", on_grid_count}};
  c.passed = c.failures == 0;
  c.detail = d.str();
  return c;
}

}  // namespace tviv

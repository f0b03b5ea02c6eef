#pragma once
// The tetrahedra of one classified 4-simplex and the projected input points, written at offsets
// the caller computed (prefix sums, so the output order is fixed at any thread count). Shared by
// decompose_simplices (project_decompose.cpp) and the fused projection into reused buffers
// (project_simplices with a ProjectionScratch, project_classify.cpp), so both emit the same bits.
#include <array>
#include <cstdint>
#include <utility>

#include "tviv/geometry/project.hpp"

namespace tviv::project_detail {

struct Parts {
  int pos[5]{}, neg[5]{};  // initialised: clang requires every subobject of a constant
  int npos = 0, nneg = 0;
};

constexpr Parts parts_of(const std::array<std::int8_t, 5>& sign) {
  Parts p;
  for (int k = 0; k < 5; ++k) {
    if (sign[k] > 0) p.pos[p.npos++] = k;
    if (sign[k] < 0) p.neg[p.nneg++] = k;
  }
  return p;
}

// Sign of orient3d of the four points other than q (increasing order), from lambda_q.
constexpr int orientation_without(const std::array<std::int8_t, 5>& sign, int q) {
  return (q % 2) ? -sign[q] : sign[q];
}

// Writes the Table 2 tetrahedra of one simplex (local indices 0..4 for its points, 5 for R).
constexpr int table2_local(const std::array<std::int8_t, 5>& sign,
                        std::array<std::array<int, 4>, 6>& tets) {
  const Parts pr = parts_of(sign);
  int n = 0;
  for (int a = 0; a < pr.npos; ++a)
    for (int b = 0; b < pr.nneg; ++b) {
      const int p = pr.pos[a], q = pr.neg[b];
      std::array<int, 4> tet{5, 0, 0, 0};
      int f = 1, below_p = 0;  // (constexpr: std::swap below is constexpr since C++20)
      for (int k = 0; k < 5; ++k) {
        if (k == p || k == q) continue;
        tet[static_cast<std::size_t>(f++)] = k;
        below_p += k < p;
      }
      // [R, F] has the orientation of [P_p, F] (R is a positive combination of p's side, whose
      // other points lie in F): the parity of moving p into place times orient(all but q).
      const int orientation = ((below_p % 2) ? -1 : 1) * orientation_without(sign, q);
      if (orientation < 0) std::swap(tet[2], tet[3]);
      tets[static_cast<std::size_t>(n++)] = tet;
    }
  return n;
}

// Table 1: the shadow triangulated without R: all points but one of the smaller side.
constexpr int table1_local(const std::array<std::int8_t, 5>& sign,
                        std::array<std::array<int, 4>, 6>& tets) {
  const Parts pr = parts_of(sign);
  const int* small = pr.npos <= pr.nneg ? pr.pos : pr.neg;
  const int nsmall = pr.npos <= pr.nneg ? pr.npos : pr.nneg;
  for (int a = 0; a < nsmall; ++a) {
    const int p = small[a];
    std::array<int, 4> tet{};
    int f = 0;
    for (int k = 0; k < 5; ++k)
      if (k != p) tet[static_cast<std::size_t>(f++)] = k;
    if (orientation_without(sign, p) < 0) std::swap(tet[2], tet[3]);
    tets[static_cast<std::size_t>(a)] = tet;
  }
  return nsmall;
}

// Tetrahedra and R points per class, for the prefix sums.
inline constexpr std::array<int, kProjectionClassCount> kTable2Tets{0, 6, 4, 4, 3, 2, 1};
inline constexpr std::array<int, kProjectionClassCount> kTable1Tets{0, 2, 1, 2, 1, 1, 1};

// The local tetrahedra of every sign pattern (index sum (sign_k + 1) 3^k), made at compile time
// by table2_local / table1_local, so the fused projection looks a simplex's tetrahedra up
// instead of partitioning its signs again (decompose_simplices still partitions: the tests
// compare the two).
struct LocalTets {
  std::uint8_t count = 0;
  std::array<std::array<std::uint8_t, 4>, 6> tet{};
};
constexpr std::size_t sign_pattern(const std::array<std::int8_t, 5>& sign) {
  std::size_t index = 0;
  for (int k = 4; k >= 0; --k) index = index * 3 + static_cast<std::size_t>(sign[k] + 1);
  return index;
}
template <bool Table1>
constexpr std::array<LocalTets, 243> make_local_tets() {
  std::array<LocalTets, 243> table{};
  for (std::size_t index = 0; index < 243; ++index) {
    std::array<std::int8_t, 5> sign{};
    std::size_t rest = index;
    for (int k = 0; k < 5; ++k) {
      sign[k] = static_cast<std::int8_t>(static_cast<int>(rest % 3) - 1);
      rest /= 3;
    }
    std::array<std::array<int, 4>, 6> local{};
    const int n = Table1 ? table1_local(sign, local) : table2_local(sign, local);
    table[index].count = static_cast<std::uint8_t>(n);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < 4; ++j)
        table[index].tet[k][j] = static_cast<std::uint8_t>(local[k][j]);
  }
  return table;
}
inline constexpr std::array<LocalTets, 243> kTable2Local = make_local_tets<false>();
inline constexpr std::array<LocalTets, 243> kTable1Local = make_local_tets<true>();

// Where one projection writes: the output mesh (already sized) and what it carries.
struct EmitTarget {
  ThickTetMesh& out;
  const SimplexMesh4& mesh;
  const ProjectionFrame& frame;
  bool table1 = false;
  bool with_values = false;  // f (mesh.values has one value per point)
  bool provenance = true;    // tet_class and tet_source
};

// Input point i: its projection, own t and f, dt = 0 (Table 1: 1).
inline void emit_point(const EmitTarget& e, std::size_t i) {
  e.out.points[i] = e.frame.project(e.mesh.points[i]);
  e.out.t[i] = e.mesh.points[i][3];
  e.out.dt[i] = e.table1 ? 1.0 : 0.0;
  if (e.with_values) e.out.f[i] = e.mesh.values[i];
}

// Simplex s's tetrahedra from tet index `tet_offset`, its R (Table 2) at point index `r`.
inline void emit_simplex(const EmitTarget& e, std::size_t s, const SimplexProjection& pr,
                         std::size_t tet_offset, std::uint32_t r) {
  if (pr.cls == ProjectionClass::flat) return;
  std::array<std::array<int, 4>, 6> local;
  const int n = e.table1 ? table1_local(pr.sign, local) : table2_local(pr.sign, local);
  if (!e.table1) {
    e.out.points[r] = pr.radon_point;
    e.out.t[r] = pr.t_mid;
    e.out.dt[r] = pr.dt;
    if (e.with_values) e.out.f[r] = pr.f_mid;
  }
  const auto& simplex = e.mesh.simplices[s];
  for (int k = 0; k < n; ++k) {
    const std::size_t o = tet_offset + static_cast<std::size_t>(k);
    for (int j = 0; j < 4; ++j) {
      const int l = local[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
      e.out.tets[o][static_cast<std::size_t>(j)] = l == 5 ? r : simplex[static_cast<std::size_t>(l)];
    }
    if (e.provenance) {
      e.out.tet_class[o] = static_cast<std::uint8_t>(pr.cls);
      e.out.tet_source[o] = static_cast<std::uint32_t>(s);
    }
  }
}

// emit_simplex with the tetrahedra looked up by sign pattern (the same tetrahedra, in the same
// order); returns how many it wrote.
inline int emit_simplex_by_pattern(const EmitTarget& e, std::size_t s, const SimplexProjection& pr,
                                   std::size_t tet_offset, std::uint32_t r) {
  if (pr.cls == ProjectionClass::flat) return 0;
  const LocalTets& local = (e.table1 ? kTable1Local : kTable2Local)[sign_pattern(pr.sign)];
  if (!e.table1) {
    e.out.points[r] = pr.radon_point;
    e.out.t[r] = pr.t_mid;
    e.out.dt[r] = pr.dt;
    if (e.with_values) e.out.f[r] = pr.f_mid;
  }
  const auto& simplex = e.mesh.simplices[s];
  const std::array<std::uint32_t, 6> vertex{simplex[0], simplex[1], simplex[2],
                                            simplex[3], simplex[4], r};
  for (int k = 0; k < local.count; ++k) {
    const std::size_t o = tet_offset + static_cast<std::size_t>(k);
    const auto& l = local.tet[static_cast<std::size_t>(k)];
    e.out.tets[o] = {vertex[l[0]], vertex[l[1]], vertex[l[2]], vertex[l[3]]};
    if (e.provenance) {
      e.out.tet_class[o] = static_cast<std::uint8_t>(pr.cls);
      e.out.tet_source[o] = static_cast<std::uint32_t>(s);
    }
  }
  return local.count;
}

}  // namespace tviv::project_detail

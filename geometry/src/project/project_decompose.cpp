// Decomposition of classified 4-simplices into tetrahedra (Table 2 with dt, or Table 1).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>

#include "tviv/geometry/project.hpp"

namespace tviv {
namespace {

struct Parts {
  int pos[5], neg[5];
  int npos = 0, nneg = 0;
};

Parts parts_of(const std::array<std::int8_t, 5>& sign) {
  Parts p;
  for (int k = 0; k < 5; ++k) {
    if (sign[k] > 0) p.pos[p.npos++] = k;
    if (sign[k] < 0) p.neg[p.nneg++] = k;
  }
  return p;
}

// Sign of orient3d of the four points other than q (increasing order), from lambda_q.
inline int orientation_without(const std::array<std::int8_t, 5>& sign, int q) {
  return (q % 2) ? -sign[q] : sign[q];
}

// Writes the Table 2 tetrahedra of one simplex (local indices 0..4 for its points, 5 for R).
int table2_local(const std::array<std::int8_t, 5>& sign, std::array<std::array<int, 4>, 6>& tets) {
  const Parts pr = parts_of(sign);
  int n = 0;
  for (int a = 0; a < pr.npos; ++a)
    for (int b = 0; b < pr.nneg; ++b) {
      const int p = pr.pos[a], q = pr.neg[b];
      std::array<int, 4> tet{5, 0, 0, 0};
      int f = 1, below_p = 0;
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
int table1_local(const std::array<std::int8_t, 5>& sign, std::array<std::array<int, 4>, 6>& tets) {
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

}  // namespace

ThickTetMesh decompose_simplices(const SimplexMesh4& mesh, const ProjectionFrame& frame,
                                 const std::vector<SimplexProjection>& projection,
                                 Decomposition decomposition, bool parallel) {
  const bool table1 = decomposition == Decomposition::table1;
  const std::size_t np = mesh.points.size(), ns = projection.size();
  // Offsets of each simplex's tets and R point (prefix sums keep the output order fixed).
  std::vector<std::uint64_t> tet_offset(ns + 1, 0), r_offset(ns + 1, 0);
  for (std::size_t s = 0; s < ns; ++s) {
    const ProjectionClass c = projection[s].cls;
    tet_offset[s + 1] = tet_offset[s] + static_cast<std::uint64_t>(
                                            table1 ? table1_tet_count(c) : table2_tet_count(c));
    r_offset[s + 1] = r_offset[s] + (!table1 && c != ProjectionClass::flat ? 1 : 0);
  }
  ThickTetMesh out;
  // The projection is linear: relative positions project to positions relative to the
  // projected origin (the same origin for the projections along t).
  out.origin = frame.project({mesh.origin[0], mesh.origin[1], mesh.origin[2], 0.0});
  const std::size_t total_points = np + r_offset[ns];
  out.points.resize(total_points);
  out.t.resize(total_points);
  out.dt.resize(total_points);
  const bool with_values = mesh.values.size() == np;
  if (with_values) out.f.resize(total_points);
  out.tets.resize(tet_offset[ns]);
  out.tet_class.resize(tet_offset[ns]);
  out.tet_source.resize(tet_offset[ns]);

  auto points = [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      out.points[i] = frame.project(mesh.points[i]);
      out.t[i] = mesh.points[i][3];
      out.dt[i] = table1 ? 1.0 : 0.0;
      if (with_values) out.f[i] = mesh.values[i];
    }
  };
  auto tets = [&](const tbb::blocked_range<std::size_t>& range) {
    std::array<std::array<int, 4>, 6> local;
    for (std::size_t s = range.begin(); s != range.end(); ++s) {
      const SimplexProjection& pr = projection[s];
      if (pr.cls == ProjectionClass::flat) continue;
      const int n = table1 ? table1_local(pr.sign, local) : table2_local(pr.sign, local);
      const std::uint32_t r = static_cast<std::uint32_t>(np + r_offset[s]);
      if (!table1) {
        out.points[r] = pr.radon_point;
        out.t[r] = pr.t_mid;
        out.dt[r] = pr.dt;
        if (with_values) out.f[r] = pr.f_mid;
      }
      const auto& simplex = mesh.simplices[s];
      for (int k = 0; k < n; ++k) {
        const std::size_t o = tet_offset[s] + static_cast<std::size_t>(k);
        for (int j = 0; j < 4; ++j) {
          const int l = local[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
          out.tets[o][static_cast<std::size_t>(j)] = l == 5 ? r : simplex[static_cast<std::size_t>(l)];
        }
        out.tet_class[o] = static_cast<std::uint8_t>(pr.cls);
        out.tet_source[o] = static_cast<std::uint32_t>(s);
      }
    }
  };
  if (parallel) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, np, 8192), points);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ns, 4096), tets);
  } else {
    points(tbb::blocked_range<std::size_t>(0, np));
    tets(tbb::blocked_range<std::size_t>(0, ns));
  }
  return out;
}

template <class Kernel>
ThickTetMesh project_simplices(const SimplexMesh4& mesh, const ProjectOptions& options,
                               ProjectStats* stats) {
  const auto projection = classify_simplices<Kernel>(mesh, options, stats);
  const auto start = std::chrono::steady_clock::now();
  ThickTetMesh out = decompose_simplices(mesh, make_projection_frame(options.direction), projection,
                                         options.decomposition, options.parallel);
  if (stats) {
    stats->tets = out.tets.size();
    stats->emit_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return out;
}

template ThickTetMesh project_simplices<NaiveDoubleKernel>(const SimplexMesh4&,
                                                           const ProjectOptions&, ProjectStats*);
template ThickTetMesh project_simplices<FilteredExactKernel>(const SimplexMesh4&,
                                                             const ProjectOptions&, ProjectStats*);
template ThickTetMesh project_simplices<CgalFilteredKernel>(const SimplexMesh4&,
                                                            const ProjectOptions&, ProjectStats*);
template ThickTetMesh project_simplices<ExactConstructionsKernel>(const SimplexMesh4&,
                                                                  const ProjectOptions&,
                                                                  ProjectStats*);

}  // namespace tviv

// Decomposition of classified 4-simplices into tetrahedra (Table 2 with dt, or Table 1).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>

#include "project_emit.hpp"
#include "tviv/geometry/project.hpp"

namespace tviv {

using project_detail::EmitTarget;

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

  const EmitTarget target{out, mesh, frame, table1, with_values, true};
  auto points = [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) project_detail::emit_point(target, i);
  };
  auto tets = [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t s = range.begin(); s != range.end(); ++s)
      project_detail::emit_simplex(target, s, projection[s], tet_offset[s],
                                   static_cast<std::uint32_t>(np + r_offset[s]));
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

}  // namespace tviv

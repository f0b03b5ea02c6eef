// tviv.boundaries and tviv.slice: the boundary pieces and time slices of an extracted volume, as
// `tviv extract --boundaries` and `--slice` write them, returned as dicts of NumPy arrays. Each
// array takes over the C++ vector it was built in (no copy).
#include <pybind11/stl.h>

#include <string>

#include "module_common.hpp"
#include "tviv/core/error.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/slice.hpp"

namespace tviv::python {

namespace {

// An (n, N) array taking over `rows` (a capsule owns the vector).
template <class T, std::size_t N>
py::array adopt_rows(std::vector<std::array<T, N>>&& rows) {
  static_assert(sizeof(std::array<T, N>) == N * sizeof(T), "rows must be packed");
  auto* held = new std::vector<std::array<T, N>>(std::move(rows));
  py::capsule owner(held, [](void* p) { delete static_cast<std::vector<std::array<T, N>>*>(p); });
  const T* data = held->empty() ? nullptr : held->front().data();
  return py::array_t<T>({static_cast<py::ssize_t>(held->size()), static_cast<py::ssize_t>(N)},
                        data, owner);
}

template <class T>
py::array adopt(std::vector<T>&& values) {
  const auto n = static_cast<py::ssize_t>(values.size());
  return adopt_vector(std::move(values), {n});
}

py::tuple origin_of(const MeshOrigin& o) { return py::make_tuple(o[0], o[1], o[2]); }

// A piece: points relative to origin, per-point t and f, and its cells ("tets" or "triangles").
py::dict piece(TetMesh4&& m) {  // 3-simplices in (x, y, z, t)
  py::dict d;
  d["origin"] = origin_of(m.origin);
  std::vector<double> t;
  t.reserve(m.points.size());
  for (const auto& p : m.points) t.push_back(p[3]);
  d["points"] = adopt_rows(std::move(m.points));
  d["t"] = adopt(std::move(t));
  d["f"] = adopt(std::move(m.f));
  d["tets"] = adopt_rows(std::move(m.tets));
  return d;
}

py::dict piece(TetMesh3&& m) {
  py::dict d;
  d["origin"] = origin_of(m.origin);
  d["points"] = adopt_rows(std::move(m.points));
  d["t"] = adopt(std::move(m.t));
  d["f"] = adopt(std::move(m.f));
  d["tets"] = adopt_rows(std::move(m.tets));
  return d;
}

py::dict piece(TriMesh3&& m) {
  py::dict d;
  d["origin"] = origin_of(m.origin);
  d["points"] = adopt_rows(std::move(m.points));
  d["t"] = adopt(std::move(m.t));
  d["f"] = adopt(std::move(m.f));
  d["triangles"] = adopt_rows(std::move(m.triangles));
  return d;
}

// The pieces of the whole volume, read off its 3-faces used by one simplex (boundary.hpp).
py::dict boundaries(const Volume& volume) {
  BoundaryPieces p;
  {
    py::gil_scoped_release release;
    const BoundaryClassifier classifier(volume.series->grid_ptr(), 0,
                                        volume.series->step_count() - 1, volume.alpha,
                                        volume.beta);
    p = extract_boundary_pieces(volume.mesh, classifier);
  }
  py::dict d;
  d["iso_alpha"] = piece(std::move(p.iso_alpha));
  d["iso_beta"] = piece(std::move(p.iso_beta));
  d["volume_start"] = piece(std::move(p.volume_start));
  d["volume_end"] = piece(std::move(p.volume_end));
  d["surface_alpha_start"] = piece(std::move(p.surface_alpha_start));
  d["surface_beta_start"] = piece(std::move(p.surface_beta_start));
  d["surface_alpha_end"] = piece(std::move(p.surface_alpha_end));
  d["surface_beta_end"] = piece(std::move(p.surface_beta_end));
  d["boundary_facets"] = p.boundary_facets;
  d["grid_facets"] = p.grid_facets;
  d["unclassified_facets"] = p.unclassified_facets;
  return d;
}

// The 3D interval volume at time c (slice_at_time over the volume's time range).
py::dict slice(const Volume& volume, double c) {
  const TimeSeries& series = *volume.series;
  TetMesh3 m;
  SliceStats stats;
  {
    py::gil_scoped_release release;
    m = slice_at_time(volume.mesh, c, series.time(0), series.time(series.step_count() - 1),
                      &stats);
  }
  py::dict d = piece(std::move(m));
  d["time"] = c;
  d["degenerate_dropped"] = stats.degenerate_dropped;
  return d;
}

}  // namespace

void register_boundaries(py::module_& m) {
  m.def("boundaries", &boundaries, py::arg("volume"),
        "The boundary pieces of the volume (`tviv extract --boundaries`): the isosurfaces in time "
        "iso_alpha, iso_beta ((N, 4) x, y, z, t points and (M, 4) tets), the interval volumes "
        "volume_start/volume_end at the first and last time, the surfaces surface_{alpha,beta}_"
        "{start,end} (triangles); each with origin, points, t and f; and the facet counts "
        "(boundary_facets, grid_facets, unclassified_facets: a crack, 0 on a sound volume).");
  m.def("slice", &slice, py::arg("volume"), py::arg("t"),
        "The 3D interval volume at time t (`tviv extract --slice t`): origin, (N, 3) points, t, f, "
        "(M, 4) tets, degenerate_dropped; tviv.InputError if t is outside the volume's times.");
}

}  // namespace tviv::python

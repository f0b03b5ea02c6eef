// The Python module `tviv`: series in, NumPy arrays out. Every stage is the library's
// (tviv/geometry/pipeline.hpp for extraction and projection, tviv_validate for the checks,
// tviv_render for images); series are opened by the command line's own --data / --steps rules
// (apps/tviv/series_arg.cpp), so a name, a path and an error line mean what they mean there.
//
// Copies: the arrays of a Volume and of Tets are views of the C++ meshes (their base is the
// Python object, which keeps the mesh alive). Series.values(k) loads the step (a file read or a
// synthetic field's computation makes a new vector: that load is the only copy) and hands the
// vector to NumPy without copying it. Series.times is a small copy.
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <string>
#include <variant>

#include "module_common.hpp"
#include "series_arg.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/polytope.hpp"
#include "tviv/geometry/table_generation.hpp"
#include "tviv/geometry/table_xit.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv::python {

namespace {

using SeriesPtr = std::shared_ptr<TimeSeries>;

std::string steps_arg(const py::object& steps) {
  if (steps.is_none()) return "";
  if (py::isinstance<py::str>(steps)) return steps.cast<std::string>();
  if (py::isinstance<py::int_>(steps)) return std::to_string(steps.cast<long>());
  const auto pair = steps.cast<std::pair<long, long>>();  // (first, last), 1-based, inclusive
  return std::to_string(pair.first) + ":" + std::to_string(pair.second);
}

std::vector<std::string> data_arg(const py::object& data) {
  py::module_ os = py::module_::import("os");
  if (py::isinstance<py::str>(data) || py::hasattr(data, "__fspath__"))
    return {os.attr("fspath")(data).cast<std::string>()};
  std::vector<std::string> out;
  for (const auto& item : data) out.push_back(os.attr("fspath")(item).cast<std::string>());
  return out;
}

SeriesPtr open(cli::SeriesArgs args) {
  TimeSeries series;
  {
    py::gil_scoped_release release;
    series = cli::open_series_arg(args);
  }
  return std::make_shared<TimeSeries>(std::move(series));
}

SeriesPtr read_series(const py::object& data, const std::optional<std::string>& array,
                      const py::object& steps, const std::optional<std::vector<double>>& times,
                      bool allow_nonfinite) {
  cli::SeriesArgs args;
  args.data = data_arg(data);
  if (array) args.array = *array;
  args.steps = steps_arg(steps);
  if (times) args.times = *times;
  args.allow_nonfinite = allow_nonfinite;
  return open(std::move(args));
}

SeriesPtr synthetic(const std::string& name, const std::optional<std::array<std::int64_t, 3>>& dims,
                    std::optional<int> steps, const py::object& step_range) {
  std::string bare = name.rfind("synthetic:", 0) == 0 ? name.substr(10) : name;
  if (!is_synthetic_name(bare)) make_synthetic_series(bare);  // throws the InputError listing the names
  cli::SeriesArgs args;
  args.data = {bare};
  if (dims) args.synthetic.dims = {(*dims)[0], (*dims)[1], (*dims)[2]};
  if (steps) args.synthetic.steps = *steps;
  args.steps = steps_arg(step_range);
  return open(std::move(args));
}

// A series on a regular grid from an (S, nz, ny, nx) array: each step's values are copied once
// into the series (NumPy's buffer may change or go away; a step then loads as a copy of its
// vector, as every in-memory series does). Times default to 0, 1, ...
SeriesPtr from_numpy(const py::array_t<double, py::array::c_style | py::array::forcecast>& values,
                     const std::optional<std::vector<double>>& times_arg, const Vec3& origin,
                     const Vec3& spacing, const std::string& name, bool allow_nonfinite) {
  const std::string source = "numpy array '" + name + "'";
  if (values.ndim() != 4)
    throw InputError(source, "shape", "expected (steps, nz, ny, nx), got " +
                                          std::to_string(values.ndim()) + " dimensions");
  const auto steps = static_cast<std::size_t>(values.shape(0));
  RegularGrid grid;
  grid.dims = {values.shape(3), values.shape(2), values.shape(1)};
  grid.origin = origin;
  grid.spacing = spacing;
  check_grid(Grid{grid}, source);
  std::vector<double> times;
  if (times_arg) times = *times_arg;
  else for (std::size_t k = 0; k < steps; ++k) times.push_back(static_cast<double>(k));
  if (times.size() != steps)
    throw InputError(source, "times", std::to_string(times.size()) + " times for " +
                                          std::to_string(steps) + " steps");
  check_increasing_times(times, source);
  const std::size_t nodes = static_cast<std::size_t>(values.size()) / std::max<std::size_t>(steps, 1);
  std::vector<std::vector<double>> fields;
  for (std::size_t k = 0; k < steps; ++k)
    fields.emplace_back(values.data() + k * nodes, values.data() + (k + 1) * nodes);
  auto series = std::make_shared<TimeSeries>(
      make_in_memory_series(Grid{grid}, std::move(times), std::move(fields), name));
  series->set_allow_nonfinite(allow_nonfinite);
  return series;
}

// A series on a curvilinear grid (dims given: points x fastest, then y, then z) or a
// tetrahedral one (tets given) from (N, 3) points and (S, N) node values, each copied once into
// the series as from_numpy does. For inputs that are not regular grids (a VTK structured or
// unstructured grid, the ParaView filter's inputs).
SeriesPtr from_mesh(const py::array_t<double, py::array::c_style | py::array::forcecast>& points,
                    const py::array_t<double, py::array::c_style | py::array::forcecast>& values,
                    const std::optional<std::array<std::int64_t, 3>>& dims,
                    const std::optional<py::array_t<std::int64_t, py::array::c_style |
                                                                       py::array::forcecast>>& tets,
                    const std::optional<std::vector<double>>& times_arg, const std::string& name,
                    bool allow_nonfinite) {
  const std::string source = "numpy array '" + name + "'";
  if (points.ndim() != 2 || points.shape(1) != 3)
    throw InputError(source, "points", "expected an (N, 3) array");
  if (values.ndim() != 2 || values.shape(1) != points.shape(0))
    throw InputError(source, "values", "expected (steps, " + std::to_string(points.shape(0)) +
                                           ") values, one per point and step");
  if (dims.has_value() == tets.has_value())
    throw InputError(source, "", "give dims (a curvilinear grid) or tets (a tetrahedral grid)");
  const auto n = static_cast<std::size_t>(points.shape(0));
  std::vector<Vec3> pts(n);
  for (std::size_t i = 0; i < n; ++i) pts[i] = {points.at(i, 0), points.at(i, 1), points.at(i, 2)};
  Grid grid;
  if (dims) {
    grid = CurvilinearGrid{{(*dims)[0], (*dims)[1], (*dims)[2]}, std::move(pts)};
  } else {
    if (tets->ndim() != 2 || tets->shape(1) != 4)
      throw InputError(source, "tets", "expected an (M, 4) array of point indices");
    TetrahedralGrid tg;
    tg.points = std::move(pts);
    tg.tets.resize(static_cast<std::size_t>(tets->shape(0)));
    for (std::size_t c = 0; c < tg.tets.size(); ++c)
      for (std::size_t v = 0; v < 4; ++v) tg.tets[c][v] = tets->at(c, v);
    grid = std::move(tg);
  }
  check_grid(grid, source);
  const auto steps = static_cast<std::size_t>(values.shape(0));
  std::vector<double> times;
  if (times_arg) times = *times_arg;
  else for (std::size_t k = 0; k < steps; ++k) times.push_back(static_cast<double>(k));
  if (times.size() != steps)
    throw InputError(source, "times", std::to_string(times.size()) + " times for " +
                                          std::to_string(steps) + " steps");
  check_increasing_times(times, source);
  std::vector<std::vector<double>> fields;
  for (std::size_t k = 0; k < steps; ++k)
    fields.emplace_back(values.data() + k * n, values.data() + (k + 1) * n);
  auto series = std::make_shared<TimeSeries>(
      make_in_memory_series(std::move(grid), std::move(times), std::move(fields), name));
  series->set_allow_nonfinite(allow_nonfinite);
  return series;
}

// The extraction's own precondition, as `tviv extract` states it.
void check_extractable(const TimeSeries& series) {
  if (series.step_count() < 2)
    throw InputError(series.step_count() ? series.step(0).source : "", "--steps",
                     "extraction needs at least two time steps, the series has " +
                         std::to_string(series.step_count()));
}

std::shared_ptr<Volume> extract(SeriesPtr series, double alpha, double beta,
                                const py::object& progress) {
  cli::check_interval(alpha, beta);
  check_extractable(*series);
  auto volume = std::make_shared<Volume>();
  volume->series = series;
  volume->alpha = alpha;
  volume->beta = beta;
  ProgressRelay relay(progress, series->step_count() - 1);
  relay.run([&] {
    volume->tables = make_grid_tables(series->grid());
    // Streamed with append_piece: what extract_interval_volume does, with a progress step per pair.
    extract_interval_volume_streaming(
        *series, volume->tables.view(), interval_options(alpha, beta),
        [&](const ExtractedPiece& piece) {
          append_piece(volume->mesh, piece);
          relay.advance();
        },
        &volume->stats);
  });
  return volume;
}

py::dict json_to_dict(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump()).cast<py::dict>();
}

// Every check of `tviv validate` on this volume: facets (certificate against the volume's own
// table), orientations, slices at t1 and t2 against the 3D table, TetGen and the surfaces. The
// closed-form volume check of synthetic linear fields is the command's (it knows their options)
// and does not run here.
py::dict validate(const Volume& volume, SeriesPtr series_arg, std::optional<double> alpha_arg,
                  std::optional<double> beta_arg) {
  const std::shared_ptr<const TimeSeries> series = series_arg ? series_arg : volume.series;
  const double alpha = alpha_arg.value_or(volume.alpha), beta = beta_arg.value_or(volume.beta);
  cli::check_interval(alpha, beta);
  check_extractable(*series);
  ConsistencyReport report;
  double seconds = 0;
  {
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    GridTables own;
    const IntervalTable* table = volume.tables.interval.get();
    if (series != volume.series || !table) {
      own = make_grid_tables(series->grid());
      table = own.interval.get();
    }
    const auto table3 = make_slice_table(series->grid());
    ValidateOptions options;
    options.tetgen = true;
    options.table3 = table3.get();
    options.series = series.get();
    const VolumeContext context = volume_context(*series, 0, series->step_count() - 1, alpha, beta);
    report = validate_interval_volume(volume.mesh, context, options,
                                      FacetCheckForm{table, false, series.get()});
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const nlohmann::json j = {
      {"command", "validate"},
      {"alpha", alpha},
      {"beta", beta},
      {"stats",
       {{"grid", grid_kind_name(grid_kind(series->grid()))},
        {"steps", series->step_count()},
        {"simplices", volume.mesh.simplices.size()},
        {"vertices", volume.mesh.points.size()}}},
      {"validation", report_json(report)},
      {"seconds", seconds}};
  return json_to_dict(j);
}

std::shared_ptr<Tets> project(const Volume& volume, SeriesPtr series_arg, const std::string& kernel,
                              const std::array<double, 4>& direction) {
  const std::shared_ptr<const TimeSeries> series = series_arg ? series_arg : volume.series;
  const ProjectionKernel k = parse_projection_kernel(kernel);
  auto tets = std::make_shared<Tets>();
  {
    py::gil_scoped_release release;
    tets->mesh =
        project_simplices(volume.mesh, projection_options(series->grid(), direction), k, &tets->stats);
  }
  for (std::size_t s = 0; s < series->step_count(); ++s) tets->step_times.push_back(series->time(s));
  tets->grid_box = grid_bounds(series->grid());
  return tets;
}

// `tviv project -o one.vtu` in one call: the pairs extracted and projected as a stream
// (stream_projection, as the command does), each pair's tetrahedra appended in pair order with
// point indices shifted and source simplices counted over the whole volume. So the points, the
// tetrahedra and their arrays come in the order of the command's file; project() of a whole
// Volume numbers the points of all pairs first, then the Radon points, and shares the points
// two pairs have in common.
std::shared_ptr<Tets> project_series(SeriesPtr series, double alpha, double beta,
                                     const std::string& kernel,
                                     const std::array<double, 4>& direction,
                                     const py::object& progress) {
  cli::check_interval(alpha, beta);
  check_extractable(*series);
  const ProjectionKernel k = parse_projection_kernel(kernel);
  make_projection_frame(direction);  // InputError on a zero or non-finite direction
  auto tets = std::make_shared<Tets>();
  ThickTetMesh& all = tets->mesh;
  ProgressRelay relay(progress, series->step_count() - 1);
  relay.run([&] {
    const GridTables tables = make_grid_tables(series->grid());
    std::uint32_t simplex_base = 0;
    stream_projection(
        *series, tables, interval_options(alpha, beta), projection_options(series->grid(), direction),
        k,
        [&](const ProjectedPair& pair) {
          append_projected(all, pair.tets, simplex_base);
          simplex_base += static_cast<std::uint32_t>(pair.volume->mesh.simplices.size());
          relay.advance();
        },
        nullptr, &tets->stats);
  });
  for (std::size_t s = 0; s < series->step_count(); ++s) tets->step_times.push_back(series->time(s));
  tets->grid_box = grid_bounds(series->grid());
  return tets;
}

py::array values(const TimeSeries& series, std::size_t k) {
  if (k >= series.step_count())
    throw py::index_error("step " + std::to_string(k) + " of a series of " +
                          std::to_string(series.step_count()) + " steps (0-based)");
  std::vector<double> v;
  {
    py::gil_scoped_release release;
    v = series.values(k);
  }
  const auto n = static_cast<py::ssize_t>(v.size());
  return adopt_vector(std::move(v), {n});
}

// `tviv table generate`: a whole lookup table of a cube, simplex or prism (the prism of
// dimension D is the (D-1)-simplex x [0, 1], as --cell prism), optionally written as .xit.
py::dict table(const std::string& cell, int dim, bool interval, const std::string& kernel_name,
               const std::optional<std::string>& output) {
  if (dim < 1 || dim > 6) throw InputError("", "--dim", "must be 1 to 6");
  Polytope polytope;
  if (cell == "cube") polytope = make_cube(dim);
  else if (cell == "simplex") polytope = make_simplex(dim);
  else if (cell == "prism" && dim >= 2) polytope = make_prism(make_simplex(dim - 1));
  else if (cell == "prism")
    throw InputError("", "", "a prism needs --dim >= 2 (the base simplex has dimension D - 1)");
  else throw InputError("", "", "unknown --cell '" + cell + "' (cube, simplex or prism)");
  const TableType type = interval ? TableType::interval : TableType::isosurface;
  const TableKernel kernel = table_kernel_from_string(kernel_name);
  const std::uint64_t cases = case_count(polytope, type);
  if (cases > (std::uint64_t{1} << 24))
    throw InputError("", "", "the " + std::to_string(dim) + "D " + cell + " " + to_string(type) +
                                 " table has " + std::to_string(cases) +
                                 " cases, too many to generate whole");
  LookupTable t;
  {
    py::gil_scoped_release release;
    t = generate_table(polytope, type, kernel);
    if (output) write_xit(*output, t);
  }
  std::vector<std::uint32_t> counts;
  std::uint64_t simplices = 0;
  for (const auto& e : t.entries) {
    counts.push_back(static_cast<std::uint32_t>(e.simplex_count()));
    simplices += e.simplex_count();
  }
  char sum[17];
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(table_checksum(t)));
  py::dict d;
  d["type"] = to_string(t.type);
  d["cell"] = t.polytope.name;
  d["dim"] = t.polytope.dim;
  d["cases"] = cases;
  d["entries"] = t.entries.size();
  d["simplices"] = simplices;
  d["checksum"] = std::string(sum);
  d["kernel"] = to_string(kernel);
  const auto n = static_cast<py::ssize_t>(counts.size());
  d["simplex_counts"] = adopt_vector(std::move(counts), {n});
  return d;
}

}  // namespace

}  // namespace tviv::python

PYBIND11_MODULE(tviv, m) {
  using namespace tviv;
  using namespace tviv::python;
  m.doc() = "tviv: time-varying interval volumes (read, extract, validate, project, render)";

  // Bad input: ValueError, with the line `tviv` prints after "tviv: ".
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  py::class_<TimeSeries, std::shared_ptr<TimeSeries>>(m, "Series",
                                                      "A time series on one grid (tviv.read_series)")
      .def_property_readonly("step_count", &TimeSeries::step_count)
      .def("__len__", &TimeSeries::step_count)
      .def_property_readonly("times",
                             [](const TimeSeries& s) {
                               std::vector<double> t;
                               for (std::size_t k = 0; k < s.step_count(); ++k) t.push_back(s.time(k));
                               const auto n = static_cast<py::ssize_t>(t.size());
                               return adopt_vector(std::move(t), {n});
                             })
      .def_property_readonly("grid_kind",
                             [](const TimeSeries& s) { return grid_kind_name(grid_kind(s.grid())); })
      .def_property_readonly("cell_kind",
                             [](const TimeSeries& s) {
                               return cell_kind(s.grid()) == CellKind::Hexahedron ? "hexahedron"
                                                                                  : "tetrahedron";
                             })
      .def_property_readonly("dims",
                             [](const TimeSeries& s) {
                               const Index3 d = grid_dims(s.grid());
                               return py::make_tuple(d[0], d[1], d[2]);
                             })
      .def_property_readonly("node_count", [](const TimeSeries& s) { return node_count(s.grid()); })
      .def_property_readonly("bounds", [](const TimeSeries& s) { return grid_bounds(s.grid()); })
      .def_property_readonly("array_name", &TimeSeries::array_name)
      .def("values", &values, py::arg("k"),
           "Node values of step k (0-based; node i fastest, then j, then k on structured grids: "
           "reshape to dims[::-1]). The loaded vector itself, not a copy of it.")
      .def("__repr__", [](const TimeSeries& s) {
        const Index3 d = grid_dims(s.grid());
        return "<tviv.Series " + grid_kind_name(grid_kind(s.grid())) + " " + std::to_string(d[0]) +
               "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]) + ", " +
               std::to_string(s.step_count()) + " steps>";
      });

  py::class_<Volume, std::shared_ptr<Volume>>(m, "Volume", "A 4D interval volume (tviv.extract)")
      .def_property_readonly("alpha", [](const Volume& v) { return v.alpha; })
      .def_property_readonly("beta", [](const Volume& v) { return v.beta; })
      .def_property_readonly("origin", [](const Volume& v) { return v.mesh.origin; },
                             "spatial origin: a point's world position is origin + points[i, :3]")
      .def_property_readonly("points", [](py::object self) {
        return view_rows(self.cast<const Volume&>().mesh.points, self);
      }, "(N, 4) float64 x, y, z (relative to origin), t: a view of the C++ mesh")
      .def_property_readonly("simplices", [](py::object self) {
        return view_rows(self.cast<const Volume&>().mesh.simplices, self);
      }, "(M, 5) uint32 point indices: a view")
      .def_property_readonly("values", [](py::object self) {
        return view_vector(self.cast<const Volume&>().mesh.values, self);
      }, "(N,) float64 f at each point: a view")
      .def_property_readonly("simplex_cell", [](py::object self) {
        return view_vector(self.cast<const Volume&>().mesh.simplex_cell, self);
      }, "(M,) uint64 space-time cell of each simplex: a view")
      .def_property_readonly("simplex_count", [](const Volume& v) { return v.mesh.simplices.size(); })
      .def_property_readonly("vertex_count", [](const Volume& v) { return v.mesh.points.size(); })
      .def_property_readonly("stats", [](const Volume& v) {
        const ExtractStats& s = v.stats;
        py::dict d;
        d["cells_visited"] = s.cells_visited;
        d["cells_crossed"] = s.cells_crossed;
        d["simplices"] = s.simplices;
        d["vertices"] = s.vertices;
        d["seconds"] = s.total_seconds;
        return d;
      })
      .def("__repr__", [](const Volume& v) {
        return "<tviv.Volume [" + std::to_string(v.alpha) + ", " + std::to_string(v.beta) + "]: " +
               std::to_string(v.mesh.simplices.size()) + " 4-simplices, " +
               std::to_string(v.mesh.points.size()) + " points>";
      });

  py::class_<Tets, std::shared_ptr<Tets>>(m, "Tets",
                                          "Projected tetrahedra with t and dt (tviv.project)")
      .def_property_readonly("origin", [](const Tets& t) { return t.mesh.origin; })
      .def_property_readonly("points", [](py::object self) {
        return view_rows(self.cast<const Tets&>().mesh.points, self);
      }, "(P, 3) float64 (relative to origin): a view")
      .def_property_readonly("tets", [](py::object self) {
        return view_rows(self.cast<const Tets&>().mesh.tets, self);
      }, "(T, 4) uint32: a view")
      .def_property_readonly("t", [](py::object self) {
        return view_vector(self.cast<const Tets&>().mesh.t, self);
      })
      .def_property_readonly("dt", [](py::object self) {
        return view_vector(self.cast<const Tets&>().mesh.dt, self);
      })
      .def_property_readonly("tet_class", [](py::object self) {
        return view_vector(self.cast<const Tets&>().mesh.tet_class, self);
      }, "(T,) uint8 projection class code of the source 4-simplex (the enum value: class 5 is 6; "
         "paper_class and subclass give the paper's numbering)")
      .def_property_readonly("f", [](py::object self) {
        return view_vector(self.cast<const Tets&>().mesh.f, self);
      }, "(P,) float64 f at each point (at a Radon point: midway along its fibre, as t)")
      .def_property_readonly("paper_class", [](const Tets& t) {
        py::array_t<std::int32_t> out(static_cast<py::ssize_t>(t.mesh.tet_class.size()));
        auto* p = out.mutable_data();
        for (std::size_t i = 0; i < t.mesh.tet_class.size(); ++i)
          p[i] = paper_class_number(static_cast<ProjectionClass>(t.mesh.tet_class[i]));
        return out;
      }, "(T,) int32 the paper's class number (0 flat, 1, 2, 3, 4, 5; 3 for 3(a) and 3(b)), as "
         "the .vtu's class array")
      .def_property_readonly("subclass", [](const Tets& t) {
        py::array_t<std::int32_t> out(static_cast<py::ssize_t>(t.mesh.tet_class.size()));
        auto* p = out.mutable_data();
        for (std::size_t i = 0; i < t.mesh.tet_class.size(); ++i)
          p[i] = paper_subclass(static_cast<ProjectionClass>(t.mesh.tet_class[i]));
        return out;
      }, "(T,) int32 1 for class 3(a), 2 for 3(b), 0 otherwise, as the .vtu's subclass array")
      .def_property_readonly("tet_source", [](py::object self) {
        return view_vector(self.cast<const Tets&>().mesh.tet_source, self);
      }, "(T,) uint32 index of the source 4-simplex")
      .def_property_readonly("simplex_count", [](const Tets& t) { return t.stats.simplices; },
                             "4-simplices projected")
      .def_property_readonly("class_histogram", [](const Tets& t) {
        py::dict d;
        for (int c = 0; c < kProjectionClassCount; ++c)
          d[py::str(std::string(projection_class_name(static_cast<ProjectionClass>(c))))] =
              t.stats.class_count[c];
        return d;
      }, "4-simplices per projection class, by the class's name (flat, 1, 2, 3a, 3b, 4, 5): "
         "`tviv project --json`'s class_histogram")
      .def("__len__", [](const Tets& t) { return t.mesh.tets.size(); })
      .def("__repr__", [](const Tets& t) {
        return "<tviv.Tets " + std::to_string(t.mesh.tets.size()) + " tetrahedra>";
      });

  m.def("read_series", &read_series, py::arg("data"), py::arg("array") = py::none(),
        py::arg("steps") = py::none(), py::arg("times") = py::none(),
        py::arg("allow_nonfinite") = false,
        "Opens a series as `tviv ... --data` does: a path (.pvd, .csv, .vti, ...), a list of "
        "files in time order, 'GRID+Q' (PLOT3D) or a synthetic name; steps 'i:j' or (i, j), "
        "1-based and inclusive as on the command line.");
  m.def("synthetic", &synthetic, py::arg("name"), py::arg("dims") = py::none(),
        py::arg("steps") = py::none(), py::arg("step_range") = py::none(),
        "A synthetic series (tviv.synthetic_names()); dims = nodes per axis, steps = number of "
        "steps (the field's defaults when None).");
  m.def("from_numpy", &from_numpy, py::arg("values"), py::arg("times") = py::none(),
        py::arg("origin") = Vec3{0, 0, 0}, py::arg("spacing") = Vec3{1, 1, 1},
        py::arg("name") = "python", py::arg("allow_nonfinite") = false,
        "A series on a regular grid from an (S, nz, ny, nx) float array (copied once into the "
        "series), with step times (default 0, 1, ...), the grid's origin and spacing.");
  m.def("from_mesh", &from_mesh, py::arg("points"), py::arg("values"), py::arg("dims") = py::none(),
        py::arg("tets") = py::none(), py::arg("times") = py::none(), py::arg("name") = "python",
        py::arg("allow_nonfinite") = false,
        "A series on a curvilinear grid (dims = nodes per axis, points x fastest) or a "
        "tetrahedral grid ((M, 4) tets) from (N, 3) points and (S, N) values (copied once).");
  m.def("synthetic_names", [] {
    std::vector<std::string> names;
    for (const auto& f : synthetic_fields()) names.push_back(f.name);
    return names;
  });
  m.def("extract", &extract, py::arg("series"), py::arg("alpha"), py::arg("beta"),
        py::arg("progress") = py::none(),
        "The 4D interval volume alpha <= f <= beta of the series (GIL released); "
        "progress(done, total) is called after each step pair.");
  m.def("validate", &validate, py::arg("volume"), py::arg("series") = py::none(),
        py::arg("alpha") = py::none(), py::arg("beta") = py::none(),
        "Every consistency check of `tviv validate` on the volume: the report as a dict "
        "(report['validation']['passed']).");
  m.def("project", &project, py::arg("volume"), py::arg("series") = py::none(),
        py::arg("kernel") = "filtered", py::arg("direction") = std::array<double, 4>{0, 0, 0, 1},
        "The volume projected along direction (default +t) to tetrahedra with t and dt.");
  m.def("project_series", &project_series, py::arg("series"), py::arg("alpha"), py::arg("beta"),
        py::arg("kernel") = "filtered", py::arg("direction") = std::array<double, 4>{0, 0, 0, 1},
        py::arg("progress") = py::none(),
        "`tviv project` in one call: the series' interval volume extracted and projected step "
        "pair by step pair, the tetrahedra in the order of the command's .vtu (GIL released; "
        "progress(done, total) after each pair).");
  m.def("table", &table, py::arg("cell") = "cube", py::arg("dim") = 3, py::arg("interval") = true,
        py::arg("kernel") = "filtered", py::arg("output") = py::none(),
        "Generates a whole lookup table (`tviv table generate`): its counts, checksum and "
        "simplices per entry; written as .xit to output when given.");
  register_render(m);
  register_boundaries(m);
}

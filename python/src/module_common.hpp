#pragma once
// Shared by the module's sources: the objects Python holds, the zero-copy array views, and the
// progress relay that calls a Python callback from GIL-released C++ work.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cstdint>
#include <exception>
#include <memory>
#include <vector>

#include "tviv/core/grid.hpp"
#include "tviv/core/meshes.hpp"
#include "tviv/core/time_series.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/render/image.hpp"

namespace tviv::python {

namespace py = pybind11;

// tviv.extract's result: the 4D interval volume with the series and table it came from (the
// facet certificate of validate() checks against that table).
struct Volume {
  std::shared_ptr<const TimeSeries> series;
  double alpha = 0, beta = 0;
  SimplexMesh4 mesh;
  ExtractStats stats;
  GridTables tables;
};

// tviv.project's result: the projected tetrahedra with t and dt, and what a renderer needs to
// frame and colour them as `tviv render` does (the grid's box, the step times).
struct Tets {
  ThickTetMesh mesh;
  std::vector<double> step_times;
  std::array<Vec3, 2> grid_box{};
  ProjectStats stats;  // simplices in, tets out, simplices per projection class
};

// A read-only NumPy view of rows of N values, sharing `rows`' storage; `owner` (the Python object
// that holds the storage) becomes the array's base and so lives as long as the array.
template <class T, std::size_t N>
py::array view_rows(const std::vector<std::array<T, N>>& rows, py::handle owner) {
  static_assert(sizeof(std::array<T, N>) == N * sizeof(T), "rows must be packed");
  py::array_t<T> a({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(N)},
                   {static_cast<py::ssize_t>(sizeof(std::array<T, N>)),
                    static_cast<py::ssize_t>(sizeof(T))},
                   rows.empty() ? nullptr : rows.front().data(), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

template <class T>
py::array view_vector(const std::vector<T>& values, py::handle owner) {
  py::array_t<T> a(static_cast<py::ssize_t>(values.size()), values.data(), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

// A NumPy array that takes over `values` (moved, not copied): a capsule owns the vector.
template <class T>
py::array_t<T> adopt_vector(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* held = new std::vector<T>(std::move(values));
  py::capsule owner(held, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, held->data(), owner);
}

// Thrown through the C++ pipeline when the Python progress callback raised: stops the run; the
// caller, holding the GIL again, re-raises the callback's own exception.
struct CallbackRaised : std::exception {
  const char* what() const noexcept override { return "progress callback raised"; }
};

// After each step pair: checks for Ctrl-C (and other signals with a Python handler) and calls
// progress(done, total), taking the GIL only for that. Signals are delivered to Python's main
// thread, which is inside the GIL-released call: without this check a KeyboardInterrupt would
// wait for the whole run to finish. Constructed and destroyed with the GIL held (it owns a
// Python reference).
class ProgressRelay {
 public:
  ProgressRelay(py::object callback, std::uint64_t total)
      : callback_(std::move(callback)), total_(total) {}
  // Without the GIL (inside gil_scoped_release). Throws CallbackRaised if a signal handler or the
  // callback raised.
  void advance() {
    ++done_;
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!callback_.is_none()) callback_(done_, total_);
    } catch (py::error_already_set&) {
      raised_ = std::current_exception();
      throw CallbackRaised{};
    }
  }
  // With the GIL: re-raises the callback's exception.
  [[noreturn]] void reraise() const { std::rethrow_exception(raised_); }

  // Runs `work` with the GIL released; a raising callback's exception comes out of it.
  template <class Work>
  void run(Work&& work) {
    try {
      py::gil_scoped_release release;
      work();
    } catch (const CallbackRaised&) {
      reraise();
    }
  }

 private:
  py::object callback_;
  std::uint64_t total_;
  std::uint64_t done_ = 0;
  std::exception_ptr raised_;
};

void register_render(py::module_& m);
void register_boundaries(py::module_& m);

}  // namespace tviv::python

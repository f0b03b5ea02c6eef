#pragma once
// The extraction step every notebook runs: the library's pipeline (geometry/pipeline.hpp) with
// the grid's table, a cold cache and default options.
#include "tviv/core/time_series.hpp"
#include "tviv/geometry/pipeline.hpp"

namespace tviv::notebook {

inline SimplexMesh4 extract(const TimeSeries& series, double alpha, double beta,
                            ExtractStats* stats = nullptr) {
  return extract_series(series, alpha, beta, stats);
}

}  // namespace tviv::notebook

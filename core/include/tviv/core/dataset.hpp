#pragma once
// What one file holds: a grid and its named point (and cell) arrays. Readers return this;
// a TimeSeries then picks one scalar array per step.
#include <map>
#include <string>
#include <vector>

#include "tviv/core/grid.hpp"

namespace tviv {

struct DataArray {
  std::string name;
  int components = 1;
  std::vector<double> values;  // components values per tuple, tuple-major
  // Whole numbers, written as an integer array (Int32 when every value fits, else Int64), so
  // that codes and indices read as integers in ParaView.
  bool integer = false;
};

struct Dataset {
  Grid grid;
  std::vector<DataArray> point_arrays;
  std::vector<DataArray> cell_arrays;
  double time = 0.0;       // a time stored in the file (PLOT3D Q header, FieldData TimeValue)
  bool has_time = false;
  std::vector<std::string> warnings;  // what a reader changed or skipped (cells dropped, split)

  const DataArray* find_point_array(const std::string& name) const;
};

// Picks a scalar point array: by name if `name` is non-empty, else the first scalar point array.
// A multi-component array may be named "NAME:c" to take component c. Throws InputError (naming
// `source` and listing the arrays available) when nothing matches.
std::vector<double> select_scalar(const Dataset& data, const std::string& name,
                                  const std::string& source);

// Rejects NaN and infinite values unless allowed: InputError naming the first offending index.
void check_finite(const std::vector<double>& values, const std::string& source,
                  const std::string& array_name);

}  // namespace tviv

#pragma once
// A time-varying scalar field: one grid and a sequence of scalar fields at strictly increasing
// times t_k (not necessarily uniform). Steps are loaded on demand so that a long series costs
// the memory of the steps in use, not of all of them.
//
// Steps and times, one rule everywhere (reader, commands, messages, Python):
//   - A step's time is the time its source gives: the .pvd timestep, the CSV Time column, the
//     .series time, --times, a single file's own time (FieldData TimeValue, PLOT3D Q header), a
//     synthetic field's t0 + k * time_step. Where none is given (a list of files, arrays taken as
//     steps) the time is the step's 0-based index, 0, 1, 2, ..., as ParaView numbers a file
//     series.
//   - Steps are numbered from 1 wherever a person reads or types them (--steps i:j, messages,
//     check names such as slice@step3); an index k here is that number minus one.
//   - A message about a step says both: "step 3 (t = 2)".
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tviv/core/grid.hpp"

namespace tviv {

struct TimeStep {
  double time = 0.0;
  std::string source;  // the file it comes from, or "synthetic:NAME[k]"
  // Returns the step's values (node_count(grid) of them); throws InputError on bad input.
  std::function<std::vector<double>()> load;
};

class TimeSeries {
 public:
  TimeSeries() = default;
  TimeSeries(std::shared_ptr<const Grid> grid, std::vector<TimeStep> steps,
             std::string array_name = {});

  const Grid& grid() const { return *grid_; }
  std::shared_ptr<const Grid> grid_ptr() const { return grid_; }
  const std::string& array_name() const { return array_name_; }
  std::size_t step_count() const { return steps_.size(); }
  const TimeStep& step(std::size_t k) const { return steps_.at(k); }
  double time(std::size_t k) const { return steps_.at(k).time; }
  // The number people know step k by: its 1-based place in the series as opened, which a slice
  // keeps (step 0 of --steps 3:5 is step 3).
  std::size_t step_number(std::size_t k) const { return first_step_number_ + k; }

  // Loads step k and checks its length against the grid and its values for NaN/Inf (unless
  // allow_nonfinite()).
  std::vector<double> values(std::size_t k) const;

  // Lets NaN/Inf values through values() (SeriesOptions::allow_nonfinite); off by default.
  void set_allow_nonfinite(bool allow) { allow_nonfinite_ = allow; }
  bool allow_nonfinite() const { return allow_nonfinite_; }

  // Steps first..last inclusive (0-based), as a new series sharing the grid (and the warnings).
  TimeSeries slice(std::size_t first, std::size_t last) const;

  // What the reader changed or guessed while opening the series (cells skipped or split, a
  // WholeExtent larger than the piece, PLOT3D trailing bytes, CSV paths found by file name),
  // one line each, said once per series rather than per step. Commands print them on standard
  // error and list them in --json as "warnings".
  const std::vector<std::string>& warnings() const { return warnings_; }
  void add_warning(std::string warning) { warnings_.push_back(std::move(warning)); }

 private:
  std::shared_ptr<const Grid> grid_;
  std::vector<TimeStep> steps_;
  std::string array_name_;
  bool allow_nonfinite_ = false;
  std::vector<std::string> warnings_;
  std::size_t first_step_number_ = 1;
};

// A series held entirely in memory (synthetic fields, tests).
TimeSeries make_in_memory_series(Grid grid, std::vector<double> times,
                                 std::vector<std::vector<double>> fields, std::string name);

// Checks strictly increasing times; throws InputError naming `source` and the first bad step.
void check_increasing_times(const std::vector<double>& times, const std::string& source);

}  // namespace tviv

// Notebook 2: table cache hit rates. Distinct cases per data set and interval, hit rate against
// cache capacity (CLOCK second-chance eviction), the cost of a miss, cold / warm / reloaded
// caches, one versus two threads.
#include <tbb/global_control.h>

#include <memory>

#include "notebook.hpp"
#include "tviv/core/derived_series.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/polytope.hpp"
#include "tviv/geometry/table_cache.hpp"

using namespace tviv;
using namespace tviv::notebook;

namespace {

struct Case {
  std::string name;
  TimeSeries series;
  double alpha, beta;
};

ExtractStats run_extraction(const Case& c, const IntervalTable& table, bool distinct = false) {
  ExtractOptions o;
  o.alpha = c.alpha;
  o.beta = c.beta;
  o.count_distinct_cases = distinct;
  ExtractStats stats;
  const ExtractTables tables{&table, nullptr};
  extract_interval_volume(c.series, tables, o, &stats);
  return stats;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse_options(argc, argv);
  Report report(options, "02_table_cache", "Table cache hit rates");
  const Polytope cube4 = make_cube(4);

  std::vector<Case> cases;
  {
    SyntheticOptions o;
    if (options.quick) o.dims = {16, 16, 16};
    cases.push_back({"blobs (synthetic)", make_synthetic_series("blobs", o).slice(0, 1), 20, 40});
    cases.push_back({"ramp (paper's test function)", make_synthetic_series("ramp"), 8, 12});
  }
  if (report.has_data("viscous-fingers/data.csv") && !options.quick)
    cases.push_back({"viscous fingers steps 1-2",
                     open_series({report.data("viscous-fingers/data.csv").string()}).slice(0, 1), 20,
                     40});
  else
    report.skipped("viscous fingers (real data absent, or --quick)");
  if (report.has_data("plot3d-combustor/combq.bin") && !options.quick) {
    const std::string spec = report.data("plot3d-combustor/combxyz.bin").string() + "+" +
                             report.data("plot3d-combustor/combq.bin").string();
    SeriesOptions so;
    so.array = "density";
    cases.push_back({"combustor density x (1 + 0.05 t), 2 steps",
                     scaled_in_time(open_series({spec}, so), 2, 0.05), 1.0, 2.0});
  }

  report.heading("Distinct cases, and the cost of a miss");
  report.text("Each data set is extracted once with an unbounded cold cache. A *miss* generates "
              "the entry by the convex-hull construction (filtered exact kernel).");
  std::vector<std::vector<std::string>> rows;
  for (const Case& c : cases) {
    LazyIntervalTable table(cube4, TableKernel::filtered_exact);
    const ExtractStats s = run_extraction(c, table, true);
    rows.push_back({c.name, "[" + fmt(c.alpha, 2) + ", " + fmt(c.beta, 2) + "]",
                    fmt_int(s.cells_visited), fmt_int(s.cells_crossed), fmt_int(s.distinct_cases),
                    fmt_int(s.lookups),
                    fmt(100.0 * double(s.hits) / double(std::max<std::uint64_t>(1, s.lookups)), 2),
                    fmt(1e6 * s.miss_seconds / double(std::max<std::uint64_t>(1, s.misses)), 0)});
  }
  report.table({"data set", "interval", "cells", "cells crossed", "distinct cases", "lookups",
                "hit rate %", "us per miss"},
               rows);

  report.heading("Hit rate against capacity");
  report.text("The same extraction with a bounded cache (CLOCK second-chance eviction per shard; "
              "the only policy implemented). Capacity 0 means unbounded.");
  const std::vector<std::uint64_t> capacities = {16, 64, 256, 1024, 4096, 16384};
  std::vector<std::vector<double>> plot_rows;
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> cap_rows;
  for (const Case& c : cases) names.push_back(c.name);
  for (std::uint64_t cap : capacities) {
    std::vector<double> prow{double(cap)};
    std::vector<std::string> trow{fmt_int(static_cast<long long>(cap))};
    for (const Case& c : cases) {
      LazyIntervalTable table(cube4, TableKernel::filtered_exact, cap);
      const ExtractStats s = run_extraction(c, table);
      const double rate = 100.0 * double(s.hits) / double(std::max<std::uint64_t>(1, s.lookups));
      prow.push_back(rate);
      trow.push_back(fmt(rate, 2) + " (" + fmt_int(table.stats().evictions) + " evictions)");
    }
    plot_rows.push_back(prow);
    cap_rows.push_back(trow);
  }
  std::vector<std::string> header{"capacity"};
  header.insert(header.end(), names.begin(), names.end());
  report.table(header, cap_rows);
  report.plot("hit_rate_vs_capacity", "Table cache hit rate against capacity", "capacity (entries)",
              "hit rate (%)", names, plot_rows, true);

  report.heading("Cold, warm and reloaded caches; one and two threads");
  report.text("Cold: a new empty cache. Warm: the same cache, second run. Reloaded: a new cache "
              "loaded from the file the cold run saved. Times are wall-clock seconds of the whole "
              "extraction.");
  std::vector<std::vector<std::string>> warm_rows;
  for (const Case& c : cases) {
    for (int threads : {1, 2}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      LazyIntervalTable table(cube4, TableKernel::filtered_exact);
      const ExtractStats cold = run_extraction(c, table);
      const ExtractStats warm = run_extraction(c, table);
      const fs::path file = report.dir() / "cache.tvlut";
      table.save(file);
      LazyIntervalTable reloaded(cube4, TableKernel::filtered_exact);
      reloaded.load(file);
      const ExtractStats again = run_extraction(c, reloaded);
      fs::remove(file);
      warm_rows.push_back({c.name, std::to_string(threads), fmt(cold.total_seconds, 3),
                           fmt_int(cold.misses), fmt(warm.total_seconds, 3), fmt_int(warm.misses),
                           fmt(again.total_seconds, 3), fmt_int(again.misses)});
    }
  }
  report.table({"data set", "threads", "cold s", "cold misses", "warm s", "warm misses",
                "reloaded s", "reloaded misses"},
               warm_rows);
  report.write();
  return 0;
}

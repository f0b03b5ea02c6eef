// Notebook 2: table cache hit rates. Distinct cases per data set and interval, hit rate against
// cache capacity for each eviction policy (CLOCK, LRU, FIFO, seeded random), the cost of a miss,
// cold / warm / reloaded caches, one versus two threads.
#include <tbb/global_control.h>

#include <memory>
#include <set>
#include <unordered_map>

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

ExtractStats run_extraction(const Case& c, const IntervalTable& table, bool distinct = false,
                            bool parallel = true) {
  ExtractOptions o;
  o.alpha = c.alpha;
  o.beta = c.beta;
  o.count_distinct_cases = distinct;
  o.parallel = parallel;
  ExtractStats stats;
  const ExtractTables tables{&table, nullptr};
  extract_interval_volume(c.series, tables, o, &stats);
  return stats;
}

// Forwards to another table and records the case codes looked up, in order (one thread).
class RecordingTable final : public IntervalTable {
 public:
  explicit RecordingTable(const IntervalTable& inner) : inner_(inner) {}
  const Polytope& polytope() const override { return inner_.polytope(); }
  std::shared_ptr<const TableEntry> entry(std::uint64_t code) const override {
    trace_.push_back(code);
    return inner_.entry(code);
  }
  TableStats stats() const override { return inner_.stats(); }
  const std::vector<std::uint64_t>& trace() const { return trace_; }

 private:
  const IntervalTable& inner_;
  mutable std::vector<std::uint64_t> trace_;
};

// Hits of Belady's optimal offline policy (evict the entry used furthest in the future) on
// `trace` with one cache of `capacity` entries: no policy, sharded or not, with that many
// entries can hit more often on this lookup sequence.
std::uint64_t optimal_hits(const std::vector<std::uint64_t>& trace, std::uint64_t capacity) {
  const std::size_t n = trace.size();
  std::vector<std::size_t> next(n, SIZE_MAX);  // index of the next lookup of the same code
  std::unordered_map<std::uint64_t, std::size_t> later;
  for (std::size_t i = n; i-- > 0;) {
    if (auto it = later.find(trace[i]); it != later.end()) next[i] = it->second;
    later[trace[i]] = i;
  }
  std::unordered_map<std::uint64_t, std::size_t> held;  // code -> its next use
  std::set<std::pair<std::size_t, std::uint64_t>> by_next;
  std::uint64_t hits = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t c = trace[i];
    if (auto it = held.find(c); it != held.end()) {
      ++hits;
      by_next.erase({it->second, c});
    } else if (held.size() >= capacity) {
      const auto victim = std::prev(by_next.end());  // used furthest ahead (or never)
      held.erase(victim->second);
      by_next.erase(victim);
    }
    held[c] = next[i];
    by_next.insert({next[i], c});
  }
  return hits;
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
    report.skipped(options.quick ? "viscous fingers (--quick)" : "viscous fingers (real data absent)");
  if (report.has_data("plot3d-combustor/combq.bin") && !options.quick) {
    const std::string spec = report.data("plot3d-combustor/combxyz.bin").string() + "+" +
                             report.data("plot3d-combustor/combq.bin").string();
    SeriesOptions so;
    so.array = "density";
    // Inside the density range (0.198 to 0.710), as in notebook 1.
    cases.push_back({"combustor density x (1 + 0.05 t), 2 steps",
                     scaled_in_time(open_series({spec}, so), 2, 0.05), 0.4, 0.5});
  } else {
    report.skipped(options.quick ? "the combustor (--quick)" : "the combustor (real data absent)");
  }

  report.heading("Distinct cases, and the cost of a miss");
  report.text("Each data set is extracted once with an unbounded cold cache (both threads), then "
              "again with the same, now warm, cache. A *miss* generates the entry by the "
              "convex-hull construction (filtered exact kernel); a *hit* is a lookup in the "
              "sharded hash map. Lookups are fewer than crossed cells because a cell whose case "
              "equals its neighbour's reuses the entry without a lookup. Times per miss and per "
              "lookup are thread-seconds.");
  std::vector<std::vector<std::string>> rows;
  std::vector<std::uint64_t> distinct_per_case;
  for (const Case& c : cases) {
    LazyIntervalTable table(cube4, TableKernel::filtered_exact);
    const ExtractStats s = run_extraction(c, table, true);
    const ExtractStats warm = run_extraction(c, table);
    distinct_per_case.push_back(s.distinct_cases);
    const double per_miss = s.miss_seconds / double(std::max<std::uint64_t>(1, s.misses));
    const double per_hit = warm.lookup_seconds / double(std::max<std::uint64_t>(1, warm.lookups));
    rows.push_back({c.name, "[" + fmt(c.alpha, 2) + ", " + fmt(c.beta, 2) + "]",
                    fmt_int(s.cells_visited), fmt_int(s.cells_crossed), fmt_int(s.distinct_cases),
                    fmt_int(s.lookups),
                    fmt(100.0 * double(s.hits) / double(std::max<std::uint64_t>(1, s.lookups)), 2),
                    fmt(1e6 * per_miss, 0), fmt(1e9 * per_hit, 0),
                    per_hit > 0 ? fmt_int(static_cast<long long>(per_miss / per_hit)) : "-"});
  }
  report.table({"data set", "interval", "cells", "cells crossed", "distinct cases", "lookups",
                "cold hit rate %", "us per miss", "ns per warm lookup", "miss / warm lookup"},
               rows);

  report.heading("Hit rate against capacity and eviction policy");
  const std::vector<CachePolicy> policies = {CachePolicy::clock, CachePolicy::lru,
                                             CachePolicy::fifo, CachePolicy::random};
  const std::vector<std::uint64_t> capacities =
      options.quick ? std::vector<std::uint64_t>{8, 32, 128}
                    : std::vector<std::uint64_t>{8, 16, 32, 64, 128, 256, 512, 1024};
  report.text("The same extraction, cold, with a bounded cache, for each eviction policy "
              "(`TableOptions::policy`, `LazyIntervalTable(cell, kernel, capacity, policy)`): "
              "**clock** (CLOCK second chance), **lru** (least recently used), **fifo** (first in, "
              "first out) and **random** (a uniformly random held entry, fixed seed). Policies act "
              "per shard; a cache of capacity C has min(64, 2^floor(log2(C/16))) shards (one shard "
              "below 32 entries), and never holds more than C entries. Extraction runs on one "
              "thread here, so the lookup order, and hence every hit rate below, is the same on "
              "every run. The output is identical for every policy and capacity "
              "(tests/geometry/table_cache_test.cpp); only the time spent on misses changes. "
              "The unbounded cache's hit rate is the ceiling: only the first use of each distinct "
              "case misses. The *optimal* column is Belady's offline policy (evict the entry "
              "needed furthest ahead) replayed on the recorded lookup sequence with one cache of "
              "the same capacity: the most any policy could hit there.");
  const auto t_sweep = std::chrono::steady_clock::now();
  bool checks_failed = false;
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const Case& c = cases[ci];
    LazyIntervalTable unbounded(cube4, TableKernel::filtered_exact);
    const RecordingTable recording(unbounded);
    const ExtractStats u = run_extraction(c, recording, false, false);
    const double ceiling = 100.0 * double(u.hits) / double(std::max<std::uint64_t>(1, u.lookups));
    const std::vector<std::uint64_t>& trace = recording.trace();
    std::vector<std::vector<double>> plot_rows;
    std::vector<std::vector<std::string>> cap_rows;
    for (std::uint64_t cap : capacities) {
      std::vector<double> prow{double(cap)};
      std::vector<std::string> trow{fmt_int(static_cast<long long>(cap))};
      const std::uint64_t best_hits = optimal_hits(trace, cap);
      for (CachePolicy p : policies) {
        LazyIntervalTable table(cube4, TableKernel::filtered_exact, cap, p);
        const ExtractStats s = run_extraction(c, table, false, false);
        const double rate = 100.0 * double(s.hits) / double(std::max<std::uint64_t>(1, s.lookups));
        prow.push_back(rate);
        trow.push_back(fmt(rate, 2) + " (" + fmt(s.miss_seconds, 2) + " s)");
        // Self-check: the same lookup sequence, and no policy beats the offline optimum.
        if (s.lookups != trace.size() || s.hits > best_hits) {
          report.text(std::string("**Check failed**: ") + to_string(p) + " at capacity " +
                      std::to_string(cap) + " made " + std::to_string(s.lookups) + " lookups (" +
                      std::to_string(trace.size()) + " recorded) and " + std::to_string(s.hits) +
                      " hits (optimal " + std::to_string(best_hits) + ")");
          checks_failed = true;
        }
      }
      const double best =
          100.0 * double(best_hits) / double(std::max<std::size_t>(1, trace.size()));
      prow.push_back(best);
      trow.push_back(fmt(best, 2));
      prow.push_back(ceiling);
      plot_rows.push_back(prow);
      cap_rows.push_back(trow);
    }
    report.text("**" + c.name + "**: " + fmt_int(u.lookups) + " lookups, " +
                fmt_int(distinct_per_case[ci]) + " distinct cases; unbounded hit rate " +
                fmt(ceiling, 2) + " %. Cells: hit rate % (seconds spent generating missed "
                "entries).");
    std::vector<std::string> header{"capacity"};
    for (CachePolicy p : policies) header.push_back(to_string(p));
    header.push_back("optimal (Belady, offline)");
    report.table(header, cap_rows);
    std::vector<std::string> series;
    for (CachePolicy p : policies) series.push_back(to_string(p));
    series.push_back("optimal (Belady)");
    series.push_back("unbounded");
    report.plot("hit_rate_vs_capacity_" + std::to_string(ci), "Hit rate against capacity: " + c.name,
                "capacity (entries)", "hit rate (%)", series, plot_rows, true);
  }
  report.text("The sweep took " + fmt(seconds_since(t_sweep), 1) + " s.");

  report.heading("Cold, warm and reloaded caches; one and two threads");
  report.text("Cold: a new empty cache. Warm: the same cache again (best of 3 runs). Reloaded: a "
              "new cache loaded from the file the cold run saved (`LazyIntervalTable::save`, "
              "`load`; first run after the load). Times are wall-clock seconds of the whole "
              "extraction; the machine is shared, so compare rows measured close together.");
  std::vector<std::vector<std::string>> warm_rows;
  for (const Case& c : cases) {
    for (int threads : {1, 2}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      LazyIntervalTable table(cube4, TableKernel::filtered_exact);
      const ExtractStats cold = run_extraction(c, table);
      double warm_s = 1e300;
      std::uint64_t warm_misses = 0;
      for (int r = 0; r < 3; ++r) {
        const ExtractStats warm = run_extraction(c, table);
        warm_s = std::min(warm_s, warm.total_seconds);
        warm_misses += warm.misses;
      }
      const fs::path file = report.dir() / "cache.tvlut";
      table.save(file);
      const double file_kb = double(fs::file_size(file)) / 1024.0;
      LazyIntervalTable reloaded(cube4, TableKernel::filtered_exact);
      const auto t0 = std::chrono::steady_clock::now();
      reloaded.load(file);
      const double load_s = seconds_since(t0);
      const ExtractStats again = run_extraction(c, reloaded);
      fs::remove(file);
      warm_rows.push_back({c.name, std::to_string(threads), fmt(cold.total_seconds, 3),
                           fmt_int(cold.misses), fmt(warm_s, 3), fmt_int(warm_misses),
                           fmt(file_kb, 0), fmt(1000 * load_s, 1), fmt(again.total_seconds, 3),
                           fmt_int(again.misses),
                           fmt(cold.total_seconds / std::max(1e-9, warm_s), 1)});
    }
  }
  report.table({"data set", "threads", "cold s", "cold misses", "warm s", "warm misses",
                "cache file KB", "load ms", "reloaded s", "reloaded misses", "cold / warm"},
               warm_rows);
  report.write();
  return checks_failed ? 1 : 0;
}

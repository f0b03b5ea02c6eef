// Spatial blocks (geometry/spatial_blocks.hpp, validate/block_seams.hpp): every block of a split
// extracted one after the other against the whole extraction in the same iteration (the ratio
// is what counts on a shared machine), and what each block would send its neighbours for the
// facet check (the seam facets, validate/block_seams.hpp's wire form), on the synthetic moving
// blobs, one step pair, the interval [20, 40] of bench/RESULTS.md's other runs.
//
//   bench_blocks --benchmark_counters_tabular=true
//
// Arguments: nodes per axis, block count (the split rule of split_into_blocks), field (0: the
// blobs in [20, 40]; 1: "linear" with an interval holding every value, the most seam facets a
// step pair can have: every seam face is inside the volume).
// Counters: whole_cells/s and block_cells/s (cells visited per wall second; blocks: all blocks'
// cells over the sum of their times), blocks_over_whole (that time ratio), per block the
// largest and the mean seam facets and bytes (kSeamFacetWireBytes each; one step pair), and
// seam_check_over_whole: the per-block facet checks plus the pooled seam check over the whole
// volume's check_facets (CPU of the process, measured once outside the loop).
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <set>

#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/geometry/spatial_blocks.hpp"
#include "tviv/validate/block_seams.hpp"

namespace {

using namespace tviv;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

const GridTables& hex_tables() {
  static const GridTables t = make_grid_tables(Grid{RegularGrid{{2, 2, 2}, {0, 0, 0}, {1, 1, 1}}});
  return t;
}

void BM_BlocksAgainstWhole(benchmark::State& state) {
  const auto n = state.range(0);
  const int block_count = static_cast<int>(state.range(1));
  const bool full = state.range(2) == 1;
  SyntheticOptions so;
  so.dims = {n, n, n};
  so.steps = 2;
  const TimeSeries series = make_synthetic_series(full ? "linear" : "blobs", so);
  // linear: f = x + y / 2 + z / 4 + 2 t on [0, 1]^3, t in [0, 1], so [-1, 10] holds it all.
  const ExtractOptions eo = full ? interval_options(-1, 10) : interval_options(20, 40);
  const BlockDecomposition d = split_into_blocks(series.grid(), block_count);
  const GridTables& tables = hex_tables();
  static std::set<std::pair<std::int64_t, bool>> warmed;  // misses are not extraction time
  if (warmed.insert({n, full}).second) extract_interval_volume(series, tables.view(), eo);

  // Seam figures and the checks' cost, once (deterministic).
  const BoundaryClassifier classifier(series.grid_ptr(), 0, 1, eo.alpha, eo.beta);
  const SimplexMesh4 whole = extract_interval_volume(series, tables.view(), eo);
  std::vector<SimplexMesh4> meshes;
  for (const SpatialBlock& b : d.blocks) meshes.push_back(extract_block(series, tables, eo, b));
  double c0 = cpu_seconds();
  const bool whole_passed = check_facets(whole, classifier).passed;
  const double whole_check_cpu = cpu_seconds() - c0;
  c0 = cpu_seconds();
  std::vector<BlockFacetCheck> parts;
  std::vector<std::vector<SeamFacet>> seams;
  for (std::size_t b = 0; b < meshes.size(); ++b) {
    parts.push_back(check_block_facets(meshes[b], d, static_cast<int>(b), classifier));
    seams.push_back(parts.back().seam);
  }
  FacetCounts seam_counts;
  const ConsistencyCheck seam = check_seam_facets(seams, classifier, &seam_counts);
  const bool blocks_passed = merge_block_facet_checks(parts, seam, seam_counts).passed;
  const double blocks_check_cpu = cpu_seconds() - c0;
  std::uint64_t max_facets = 0, sum_facets = 0;
  for (const auto& p : parts) {
    const SeamTraffic t = seam_traffic(p);
    max_facets = std::max(max_facets, t.facets);
    sum_facets += t.facets;
  }

  double whole_s = 0, blocks_s = 0;
  std::uint64_t whole_cells = 0, block_cells = 0;
  for (auto _ : state) {
    ExtractStats st;
    auto t0 = Clock::now();
    benchmark::DoNotOptimize(extract_interval_volume(series, tables.view(), eo, &st));
    whole_s += seconds_since(t0);
    whole_cells += st.cells_visited;
    for (const SpatialBlock& b : d.blocks) {
      t0 = Clock::now();
      benchmark::DoNotOptimize(extract_block(series, tables, eo, b, &st));
      blocks_s += seconds_since(t0);
      block_cells += st.cells_visited;
    }
  }
  const double blocks = static_cast<double>(d.blocks.size());
  state.counters["whole_cells/s"] = static_cast<double>(whole_cells) / whole_s;
  state.counters["block_cells/s"] = static_cast<double>(block_cells) / blocks_s;
  state.counters["blocks_over_whole"] = blocks_s / whole_s;
  state.counters["seam_facets_max"] = static_cast<double>(max_facets);
  state.counters["seam_facets_mean"] = static_cast<double>(sum_facets) / blocks;
  state.counters["seam_bytes_max"] = static_cast<double>(max_facets * kSeamFacetWireBytes);
  state.counters["seam_bytes_mean"] =
      static_cast<double>(sum_facets * kSeamFacetWireBytes) / blocks;
  state.counters["seam_check_over_whole"] = blocks_check_cpu / whole_check_cpu;
  state.counters["passed"] = whole_passed && blocks_passed ? 1 : 0;
  state.counters["simplices"] = static_cast<double>(whole.simplices.size());
}

BENCHMARK(BM_BlocksAgainstWhole)
    ->ArgsProduct({{64}, {1, 2, 4, 8}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

#pragma once
// The extraction set-up `tviv extract` and `tviv validate` share (defined in cmd_extract.cpp):
// the options both take, the opened series with its table, and the runs (whole, streamed to a
// .tv4, streamed through every check). The pipeline itself is the library's
// (tviv/geometry/pipeline.hpp); this is the command layer around it.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "series_arg.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv::cli {

struct Context;        // cli.hpp
class DistributedRun;  // distributed.hpp
class BlockRun;        // distributed.hpp

// Options shared by extract and validate.
struct ExtractArgs {
  SeriesArgs series;
  double alpha = std::nan("");
  double beta = std::nan("");
  std::vector<double> interval;  // --interval A,B (resolve_interval puts it into alpha, beta)
  std::string table_cache;       // lazy 4-cube table cache file (load if present, save after)
  std::uint64_t table_capacity = 0;  // lazy 4-cube cache: most entries held (0 = unbounded)
  std::string table_policy = "clock";
  std::int64_t chunk_cells = 2048;
  bool exhaustive_checks = false;  // the per-facet facet check instead of the certificate
  bool progress = false;  // a progress line per step pair on a terminal (set from !--quiet)
  // Under mpirun: the ranks' extraction stream (distributed.hpp); null for one process.
  std::shared_ptr<DistributedRun> distributed;
  // --blocks B|k,l,m: each step pair extracted in spatial blocks and joined, in one process or
  // over the ranks (distributed.hpp, "Spatial blocks"); the facet check then runs in blocks.
  std::string blocks;
  bool test_seam_crack = false;  // hidden test hook (BlockFault)
  std::shared_ptr<BlockRun> block_run;
};

struct Extraction {
  TimeSeries series;
  SimplexMesh4 mesh;
  ExtractStats stats;
  VolumeContext context;
  GridTables tables;  // the grid's interval table
  double table_seconds = 0;  // making the table (whole tables are generated up front)
  std::uint64_t cache_loaded = 0, cache_saved = 0;
  // Streamed with validation: the report of the checks run pair by pair, and their time.
  std::optional<ConsistencyReport> streamed_report;
  double streamed_validate_seconds = 0;
};

// --alpha, --beta, the series options, the table cache options, --chunk-cells,
// --exhaustive-checks, --blocks.
std::shared_ptr<ExtractArgs> add_extract_options(CLI::App* sub);
void add_extract_options(CLI::App* sub, ExtractArgs& a);

// The whole volume in memory.
Extraction run_extraction(const ExtractArgs& a);
std::shared_ptr<Extraction> run_extraction_shared(const ExtractArgs& a);
// `tviv validate`: streamed through every check; the report in `report`.
std::shared_ptr<Extraction> run_validation_streaming(const ExtractArgs& a, ConsistencyReport& report);

// The closed-form 4-volume where the field has one, with what it is.
std::optional<std::pair<double, std::string>> extraction_expected_volume(const ExtractArgs& a,
                                                                         const Extraction& x);
nlohmann::json stats_json(const Extraction& x);
void print_stats(std::ostream& os, const Extraction& x);

// Sets up a.distributed or, with --blocks, a.block_run (the one or the other) for `ctx`.
void set_up_runs(ExtractArgs& a, const Context& ctx);
// The "distributed" and "blocks" sections of a --json report, where the run has them.
void add_run_json(nlohmann::json& report, const ExtractArgs& a);

// Long streamed runs: keeps large blocks out of the main heap so freed per-pair buffers go back
// to the system (cmd_extract.cpp says why).
void keep_large_blocks_out_of_the_heap();

// Accessors kept for cmd_validate_volume.cpp.
const TimeSeries& extraction_series(const Extraction& x);
const SimplexMesh4& extraction_mesh(const Extraction& x);
const VolumeContext& extraction_context(const Extraction& x);
double extraction_alpha(const ExtractArgs& a);
const SeriesArgs& extraction_series_args(const ExtractArgs& a);
double extraction_beta(const ExtractArgs& a);

}  // namespace tviv::cli

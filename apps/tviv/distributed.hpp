#pragma once
// Runs over MPI ranks: `mpirun -np N tviv extract|validate|project|render ...` takes the same
// options and writes the same bytes as one process. The MPI calls are all in distributed.cpp.
//
// When MPI is used (the contract):
//  - MPI is initialised only when the process was started by an MPI launcher, as its
//    environment says: OMPI_COMM_WORLD_SIZE (Open MPI's mpirun / mpiexec) or PMI_SIZE (MPICH's
//    Hydra, Slurm's srun). A plain start never calls MPI_Init: it needs no launcher and costs
//    nothing. Under a launcher the distributed path runs at any rank count, also -np 1.
//  - A tviv built without MPI (TVIV_MPI=OFF) and launched with more than one rank refuses to
//    run (exit 2): N independent copies would each write the same outputs.
//
// How the work is split (DistributedRun; with --blocks see "Spatial blocks" below, BlockRun,
// which splits (step pair, spatial block) items instead): by step pairs, in contiguous blocks, rank r of R
// taking pairs [r P / R, (r + 1) P / R) of the P pairs (floor division; with R > P some ranks
// have none). Each rank extracts its block with its own lazy table cache (seeded from
// --table-cache when given; only rank 0 saves it) into an unlinked spool file, in its own point
// numbering. After an agreement that every rank succeeded, the ranks exchange what joins their
// blocks: rank r sends the next rank the vertex keys of its last pair on the step they share,
// so the next rank drops the points it made again there and names them by rank r's global
// indices (the one-process run makes them once, in the earlier pair); an exclusive prefix sum
// of the new-point counts gives each rank its first global index. Rank 0 then takes the pieces
// in pair order, renumbered to the one-process numbering, and hands them to the pipeline
// (pipeline.hpp PieceSource) exactly as one process would: every stage after extraction (the
// .tv4 writer, the streamed checks with their facet pairing across every step, including the
// steps where two ranks' blocks meet, the boundary pieces, projection, drawing) sees the
// one-process stream, so every output is byte-identical. Extraction (the table lookups and
// cache misses) runs in parallel; what follows it runs on rank 0, which also reads each pair's
// two steps again (the pieces do not carry node values). So the checks' worst cases are the
// one-process ones (global simplex indices; no per-rank merge is needed), and the speed-up is
// bounded by rank 0's serial share (bench/RESULTS.md, Session 7: MPI, measures and models it;
// drawing and checking on each rank, with per-pair images summed in pair order on rank 0, is
// the next step it describes).
//
// Faults: an error on any rank during its block (a step it cannot read, a table it cannot
// load) is agreed on before any piece moves: the lowest failing rank prints its one line,
// every rank exits with its code (2 bad input), nothing is written. A failure on rank 0 while
// it consumes the stream (a failed check: 1; a write error: 2) stops the other ranks; every
// rank exits with rank 0's code. Spools are unlinked temporaries and rank 0 writes through
// the one-process writers (temporaries renamed at the end), so an interrupted run leaves
// nothing behind.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tviv/geometry/pipeline.hpp"

namespace tviv::cli {

struct Context;

// Thrown on a rank other than 0 once its share of a distributed command is handed over: what
// remains (writing the outputs, the report) is rank 0's. main turns it into the agreed exit code.
struct RankDone {};

// A failure already reported (its line printed once, by one rank); main exits with `code`,
// printing nothing. `agreed` when the final agreement has already been made.
struct ReportedFailure {
  int code = 2;
  bool agreed = false;
};

// The processes of this run: MPI_COMM_WORLD under a launcher (see the contract above), else one.
class World {
 public:
  World(int* argc, char*** argv);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  // Started by an MPI launcher and MPI initialised: the distributed paths run.
  bool launched() const { return launched_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  // Non-empty when this run cannot go on (launched with several ranks, built without MPI).
  const std::string& startup_error() const { return startup_error_; }

  // Collective: every rank gives its exit code and its error line (empty if none or already
  // printed); returns the largest code. The lowest rank with that code and a line prints it
  // (once). `final` marks main's last agreement; `final_seen` is set when some rank gave it.
  struct Agreement {
    int code = 0;
    bool final_seen = false;
  };
  Agreement agree(int code, const std::string& error_line, bool final) const;

  // Point-to-point bytes (blocking; the receiver learns the size).
  void send(int to, int tag, const std::vector<std::uint8_t>& bytes) const;
  std::vector<std::uint8_t> receive(int from, int tag) const;
  // Every rank's value, in rank order.
  std::vector<std::uint64_t> all_gather(std::uint64_t value) const;

 private:
  bool launched_ = false;
  int rank_ = 0, size_ = 1;
  std::string startup_error_;
};

}  // namespace tviv::cli

namespace tviv {
struct ConsistencyReport;
struct VolumeContext;
}  // namespace tviv

namespace tviv::cli {

// --- Spatial blocks: `tviv extract|validate --blocks B|k,l,m` (distributed_blocks.cpp) ---
//
// The grid's cells split into blocks that share one layer of nodes (geometry/spatial_blocks.hpp:
// --blocks B by its rule, --blocks k,l,m as parts per axis on a structured grid), each step pair
// extracted block by block on the whole grid's ids and the blocks joined (BlockJoiner) into the
// piece the whole extraction gives, so every output is byte-identical to the run without
// --blocks. With the checks on (validate; extract without --no-validate) the facet check runs
// in blocks (validate/block_seams.hpp): each block pair's own faces judged where it is
// extracted, the faces a block may share with another (on a seam plane: "seam facets"; on the
// step between two pairs: "step facets") pooled and judged by their keys, counts summed: the
// same verdict and counts as the check of the whole (per-facet form; on a failing volume the
// worst offender is named "block b: ..." or "seam: ..."). The other checks read the joined stream.
//
// Under mpirun (the contract for --blocks): the work items are the (step pair, block) pairs,
// numbered pair-major, i = (pair - first pair) B + block; rank r of R takes the contiguous items
// [r N / R, (r + 1) N / R) of the N = P B (floor division). So B = 1 is the split by step pairs,
// R <= P keeps a rank's pairs whole but at its ends, and R > P splits pairs over ranks by
// blocks. A rank reads each of its pairs' two steps once (whole steps: spatial_blocks.hpp,
// Memory), extracts its items and checks their faces into an unlinked spool; after the
// agreement that every rank succeeded, rank 0 takes the items in order (its own from its
// spool, the others' on request, as DistributedRun), joins each pair and hands it to the
// one-process consumers. Seam facets: the faces of a pair's seams (group S(k)) are pooled on
// the rank that extracted every block of pair k, the step facets on step k (group T(k), pairs
// k - 1 and k) on the rank that extracted both pairs; a group split over ranks has its facets
// sent to rank 0 (encode_seam_facets), which pools it. Each group is judged once, and the groups'
// results are merged in (step, group) order, so the report does not depend on the rank count.
// Faults as DistributedRun's: agreed before anything moves, stopped by rank 0 after.
struct BlockSpec {
  int count = 0;                       // --blocks B
  std::array<int, 3> parts{0, 0, 0};   // --blocks k,l,m (count 0)
};
// "B" or "k,l,m" (positive integers). InputError (parameter "--blocks") otherwise.
BlockSpec parse_block_spec(const std::string& text);

// A test hook, set only by the hidden option --test-seam-crack: in the first pair, the last
// block renames one of its seam crossings (alpha <-> beta level, to a key it does not have), a
// crack at a seam that only the pooled seam check can see in the facet check.
struct BlockFault {
  bool rename_seam_crossing = false;
};

class BlockRun {
 public:
  // `world` null or not launched: one process.
  BlockRun(const World* world, BlockSpec spec, BlockFault fault);
  ~BlockRun();
  // The pieces, joined, for the pipeline (as DistributedRun::source; on ranks other than 0 it
  // throws RankDone when done).
  PieceSource source();
  // Before the stream: run the facet check in blocks for the volume `context` describes.
  void check_facets(const VolumeContext& context);
  // After the stream (rank 0): puts the facet check in blocks first in `report` (where the
  // streamed check's would be; the caller ran those with ValidateOptions::facets off).
  void put_facet_check(ConsistencyReport& report) const;
  // The "blocks" section of the --json report: the split, the seam and step facets.
  nlohmann::json blocks_json() const;
  // Under a launcher: the "distributed" section, per rank (items, cache, seam bytes sent).
  bool distributed() const;
  nlohmann::json ranks_json() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

// The run for --blocks `spec` (null when `spec` is empty). InputError for a malformed spec.
std::shared_ptr<BlockRun> block_run(const Context& ctx, const std::string& spec, BlockFault fault);

// The contiguous block of step pairs rank `rank` of `size` extracts: [first, last).
struct PairBlock {
  std::size_t first = 0, last = 0;
  bool empty() const { return first == last; }
};
PairBlock rank_pairs(std::size_t pairs, int rank, int size);

// One distributed extraction stream (the split, exchange and hand-over described above).
class DistributedRun {
 public:
  explicit DistributedRun(const World& world);
  ~DistributedRun();
  // The pipeline's piece source: on rank 0 it calls the sink with the one-process pieces and
  // fills `stats` with the counters summed over the ranks (cache figures per rank in
  // ranks_json()); on the other ranks it calls no sink and throws RankDone when done.
  PieceSource source();
  // Per rank (rank 0, after the stream): pairs, time, cache lookups and hit rate, points,
  // bytes spooled and sent; plus the summed hit rate.
  nlohmann::json ranks_json() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

// The run for a command: null when not launched (one process, the plain pipeline).
std::shared_ptr<DistributedRun> distributed_run(const Context& ctx);
// The piece source of `run` (empty when null: the one-process extraction).
PieceSource piece_source(const std::shared_ptr<DistributedRun>& run);
// Called where a distributed command's remaining work is rank 0's alone (writing outputs, or a
// path that is not distributed): throws RankDone on the other ranks.
void only_root_from_here(const Context& ctx);

}  // namespace tviv::cli

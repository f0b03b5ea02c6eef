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
// bounded by rank 0's serial share (bench/RESULTS.md, Session 7: MPI, measures and models it).
//
// Drawing and projecting on every rank (distributed_render.cpp; bench/RESULTS.md, Session 8:
// drawing and projecting on every rank): for these each rank consumes its OWN block through
// the same pipeline (DistributedRun::local_source: the pieces renumbered as above, the block's
// first piece carrying a StreamStart with the previous block's seam points by their global
// indices, the pairs before it and the global simplex base, an exclusive prefix sum of the
// ranks' simplex counts), so every pair a rank sees is the one-process pair.
//  - tviv render, a scene of the volume alone (draws_on_every_rank): each rank opens its own
//    OpenGL context and draws its pairs at the tau one process draws them with (1 under auto);
//    rank 0 adds its own pairs' depth images as it draws them and then, rank by rank, every
//    other pair's image (sent cropped to its nonzero box and zlib-compressed; held so by its
//    rank until the stream ends), into the same DepthAccumulator in pair order. The sums (or
//    maxima) are the one-process float operations in the one-process order, so the frame, the
//    image rule's auto tau taken from it, and the PNG are bit-identical at any rank count;
//    also with the CPU reference canvas (--compare). What stays on rank 0 (the stream of the
//    paragraph above): boundary surfaces and volumetric boundaries (their pair pieces carry
//    the faces on the step two pairs share from one pair to the next), the auto-reference tau
//    (the estimate is a chain of per-pair sums) and the preview (no stream).
//  - tviv project -o X.pvd: rank 0 checks the output and makes the piece collection's
//    temporary folder, every rank projects, checks and writes its own pairs' pieces into it
//    (numbered by pair, source_simplex offset by the global simplex base), rank 0 merges the
//    per-pair check reports in pair order (the one-process merge) and writes the .pvd. A one-file
//    .vtu stays on rank 0 (the stream above). A rank that cannot write a piece: every rank
//    exits 2 with that one line, and rank 0's writer removes the folder with every piece.
//
// Checks on every rank (`tviv validate`; distributed_checks.cpp, bench/RESULTS.md Session 8):
// a rank-local stream of its own (local_source(LocalStream): the seam pair below comes first,
// where the drawing stream above starts from a StreamStart) replaces the hand-over. Each rank renumbers its own
// pieces and runs the streamed checks (StreamingConsistency, set up for the whole volume) on
// its block; nothing but findings goes to rank 0. The seam: each active rank sends the next its
// last pair (renumbered, with the points of the pair before it that it refers to: one pair's
// bytes), which the next rank's checks take first and count nothing of (start_after), so the
// facets on the step two blocks share are paired as one process pairs them (held facet uses, or
// the certificate's cell entries and signs across the time face) and a crack there is found and
// named as one process names it. Rank 0 merges the blocks' findings in rank order (counts
// summed; worst offenders by the stream's own order-independent rules, global simplex indices
// and cells; finish_blocks) and the total 4-volume is summed in global simplex order (each later
// rank spools its volumes and folds them onto the sum handed along the ranks), so the text and
// --json reports equal one process's, apart from "distributed", whose "checks" section gives
// per rank the check time, the seam bytes received and the rank of each worst offender.
//
// Faults: an error on any rank during its block (a step it cannot read, a table it cannot
// load) is agreed on before any piece moves: the lowest failing rank prints its one line,
// every rank exits with its code (2 bad input), nothing is written. A failure on rank 0 while
// it consumes the stream (a failed check: 1; a write error: 2) stops the other ranks; every
// rank exits with rank 0's code. Checks on every rank: an error on any rank while it checks
// its block (a step it cannot read again) is agreed on at the end of the block (lowest failing
// rank prints its line, exit 2); a failed check anywhere shows in the merged report, which
// rank 0 prints once, and every rank exits 1 (main's final agreement takes rank 0's code). Spools are unlinked temporaries and rank 0 writes through
// the one-process writers (temporaries renamed at the end), so an interrupted run leaves
// nothing behind.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tviv/core/io_vtk.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/validate/check_report.hpp"

namespace tviv {
class StreamingConsistency;
struct ConsistencyReport;
}  // namespace tviv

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

// --- Checks on every rank (h-mpicheck; distributed_checks.cpp) ---
// The rank-local stream: each rank's sink gets its own block's pieces, in the one-process
// numbering, with their steps' values; nothing is handed to rank 0. Before them, `previous`
// gets the previous active rank's last pair (the seam: its points on the step the two blocks
// share, and what a check pairs with the block's first pair there), with the points of the
// pair before it that it refers to and its first simplex's global index; not called on the
// first active rank. `block` is told where this rank's block lies before any piece.
struct RankBlock {
  bool active = false;
  int previous = -1, next = -1;      // the neighbouring active ranks (-1: none)
  std::vector<int> active_ranks;     // in order
  std::uint64_t first_simplex = 0;   // global index of the block's first simplex
  std::uint64_t simplices = 0;       // the block's
};
struct LocalStream {
  std::function<void(const RankBlock&)> block;
  std::function<void(const ExtractedPiece& previous, std::uint64_t first_simplex,
                     const SimplexMesh4& carried, const std::vector<std::uint64_t>& carried_ids,
                     std::uint64_t message_bytes)>
      previous;
};

// A mesh as bytes and back (messages between ranks of one run: same binary, same machine kind).
std::vector<std::uint8_t> pack_mesh(const SimplexMesh4& mesh);
SimplexMesh4 unpack_mesh(const std::vector<std::uint8_t>& bytes);

// One distributed extraction stream (the split, exchange and hand-over described above).
class DistributedRun {
 public:
  explicit DistributedRun(const World& world);
  ~DistributedRun();
  // The pipeline's piece source: on rank 0 it calls the sink with the one-process pieces and
  // fills `stats` with the counters summed over the ranks (cache figures per rank in
  // ranks_json()); on the other ranks it calls no sink and throws RankDone when done.
  PieceSource source();
  // The rank-local stream (above): on every rank the sink gets its own pieces; `stats` is
  // summed over the ranks on rank 0 (the other ranks' own); every rank returns.
  PieceSource local_source(LocalStream hooks);
  // Figures of the checks on every rank, shown under "checks" in ranks_json().
  void set_checks_json(nlohmann::json checks);
  // The rank-local stream (drawing and projecting on every rank, distributed_render.cpp): on
  // EVERY rank the sink gets that rank's own block of pairs, in the one-process numbering (the
  // global point indices above), its first piece with a StreamStart (pipeline.hpp) so that the
  // pairs are the one-process pairs; `stats` gets this rank's counters; no RankDone. Followed by
  // gather_figures() on every rank.
  PieceSource local_source();
  // Collective, after a local_source() stream: rank 0 gets every rank's figures (ranks_json).
  void gather_figures();
  // Rank 0: per-rank figures of a stage after extraction, shown under `key` in each per_rank
  // entry of ranks_json (and summed under "<key>_summed" where `summed` is given).
  void add_stage_figures(const std::string& key, std::vector<nlohmann::json> per_rank,
                         nlohmann::json summed = nullptr);
  const World& world() const;
  // Per rank (rank 0, after the stream): pairs, time, cache lookups and hit rate, points,
  // bytes spooled and sent; plus the summed hit rate.
  nlohmann::json ranks_json() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

// `tviv validate` under a launcher (distributed_checks.cpp): `checks` (set up for the whole
// volume, as one process sets it up) runs on this rank's block of pairs; rank 0 returns the
// merged report, the other ranks throw RankDone once their findings are sent.
ConsistencyReport check_on_every_rank(DistributedRun& run, StreamingConsistency& checks,
                                      const TimeSeries& series, const ExtractTables& tables,
                                      const ExtractOptions& options, ExtractStats* stats,
                                      const std::function<void()>& progress,
                                      std::optional<std::uint64_t> drop_simplex = std::nullopt);

// The run for a command: null when not launched (one process, the plain pipeline).
std::shared_ptr<DistributedRun> distributed_run(const Context& ctx);
// The piece source of `run` (empty when null: the one-process extraction).
PieceSource piece_source(const std::shared_ptr<DistributedRun>& run);
// Called where a distributed command's remaining work is rank 0's alone (writing outputs, or a
// path that is not distributed): throws RankDone on the other ranks.
void only_root_from_here(const Context& ctx);

// --- Drawing and projecting on every rank (distributed_render.cpp) ---

}  // namespace tviv::cli
namespace tviv::render {
struct Scene;
}
namespace tviv::cli {
struct SceneRunOptions;

// Whether every rank draws its own pairs of `scene` (else rank 0 draws them all, as above): a
// scene of the volume alone (additive or maximum intensity, PT and/or the CPU reference), at an
// explicit tau or the image rule's auto tau. Boundary effects (their pieces carry faces from
// pair to pair), the auto-reference tau (a chain of per-pair sums) and the preview stay on rank 0.
bool draws_on_every_rank(const render::Scene& scene);
// Sets `options` up for that: the rank-local stream, and hooks by which each rank records its
// pairs' depth images (cropped to their nonzero box, zlib-compressed) and, after the stream,
// sends them to rank 0, which adds them to its canvases in pair order after its own.
void share_scene_drawing(DistributedRun& run, SceneRunOptions& options);

// tviv project to a .pvd on every rank: the collection's writer of this rank. Rank 0 owns it
// (checks the output, makes the temporary folder; an error there stops every rank with its
// line); the others join that folder at their block's first pair (a piece per pair, numbered
// by pair). Collective.
std::unique_ptr<PieceCollectionWriter> shared_piece_writer(const DistributedRun& run,
                                                           const std::string& pvd,
                                                           std::size_t pair_count);
// One per-pair check report of a rank other than 0, kept for rank 0 to merge: which check, the
// report, its index offset (merge_part).
struct RecordedCheck {
  std::size_t check = 0;
  CheckReport report;
  std::int64_t offset = 0;
};
// What a rank's projection adds to the report besides its checks.
struct ProjectCounts {
  ProjectStats stats;
  std::uint64_t shortcut_differences = 0;
  std::uint64_t constant_cells = 0;
  std::uint64_t pieces = 0;  // pieces this rank wrote
};
// Collective, after a rank-local projection stream: every rank agrees that its pieces are
// written (else every rank stops: rank 0's writer then removes every piece); the others send
// rank 0 their recorded checks and counts and end (RankDone); rank 0 merges the checks with
// `merge` in pair order after its own and adds the counts to `mine` (its own, in rank order).
void gather_projection(DistributedRun& run, std::vector<RecordedCheck>& recorded,
                       const std::function<void(std::size_t, const CheckReport&, std::int64_t)>& merge,
                       ProjectCounts& mine);

}  // namespace tviv::cli

#include "distributed.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <unordered_map>

#ifdef TVIV_HAVE_MPI
#include <mpi.h>
#endif

#include "cli.hpp"
#include "distributed_wire.hpp"
#include "tviv/core/error.hpp"

namespace tviv::cli {

namespace {

// The world size the launcher's environment names (0 when not launched).
long launcher_world_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(name); v && *v) return std::max(1L, std::strtol(v, nullptr, 10));
  return 0;
}

using Clock = std::chrono::steady_clock;

#ifdef TVIV_HAVE_MPI
// Waits for `request` without spinning: Open MPI's blocking calls poll at full speed, so a rank
// waiting for rank 0 (which consumes the whole stream, or draws) would take a core from it. A
// wait of up to 1 ms per check adds at most that to a hand-over that moves a pair's worth of data.
void wait_idle(MPI_Request& request) {
  int done = 0;
  auto pause = std::chrono::microseconds(20);
  while (true) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(pause);
    pause = std::min<std::chrono::microseconds>(pause * 2, std::chrono::microseconds(1000));
  }
}
#endif
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Tags of the point-to-point messages (one stream at a time, so fixed tags suffice).
constexpr int kTagCarryKeys = 11, kTagCarryIndices = 12, kTagControl = 13, kTagPiece = 14;
constexpr int kTagSeamPair = 21, kTagLocalFigures = 22;  // checks on every rank (h-mpicheck)
constexpr std::uint8_t kGo = 1, kStop = 2;
constexpr std::uint64_t kPieceOk = 1, kPieceFailed = 2;

// Byte packing, piece records and the spool: distributed_wire.hpp (shared with distributed_blocks.cpp).

// The points of a block's first piece that the previous block made (`duplicates`: local index,
// position in its carried list), as a StreamStart gives them: by increasing global index.
void collect_start(const SimplexMesh4& m,
                   const std::vector<std::pair<std::uint64_t, std::uint64_t>>& duplicates,
                   const std::vector<std::uint64_t>& first_global, StreamStart& start) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> by_global;  // (global, local)
  for (const auto& [local, position] : duplicates) by_global.emplace_back(first_global[local], local);
  std::sort(by_global.begin(), by_global.end());
  const bool keys = m.keys.size() == m.points.size(), values = m.values.size() == m.points.size();
  for (const auto& [global, local] : by_global) {
    start.global.push_back(global);
    start.points.push_back(m.points[local]);
    if (keys) start.keys.push_back(m.keys[local]);
    if (values) start.values.push_back(m.values[local]);
  }
}

struct KeyHash {
  std::size_t operator()(const VertexKey& k) const noexcept { return VertexKeyHash{}(k); }
};

// What one rank reports to rank 0 at the end (fixed size, copied as bytes).
struct RankFigures {
  ExtractStats stats;
  std::uint64_t first_pair = 0, last_pair = 0;
  std::uint64_t local_points = 0, new_points = 0, carry_keys = 0, duplicates = 0;
  std::uint64_t spool_bytes = 0, bytes_sent = 0, bytes_received = 0;
  double extract_seconds = 0, hand_over_seconds = 0;
};

}  // namespace

// --- World ---

World::World(int* argc, char*** argv) {
  const long launched_size = launcher_world_size();
  if (launched_size == 0) return;
#ifdef TVIV_HAVE_MPI
  int provided = 0;
  // Only the main thread calls MPI (TBB workers never do).
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  launched_ = true;
#else
  (void)argc;
  (void)argv;
  if (launched_size > 1)
    startup_error_ = "this tviv was built without MPI (TVIV_MPI=OFF): it cannot run on " +
                     std::to_string(launched_size) + " ranks (rebuild with libopenmpi-dev)";
#endif
}

World::~World() {
#ifdef TVIV_HAVE_MPI
  if (launched_) MPI_Finalize();
#endif
}

World::Agreement World::agree(int code, const std::string& error_line, bool final) const {
  Agreement a{code, final};
  if (!launched_) {
    if (!error_line.empty()) std::cerr << error_line << "\n";
    return a;
  }
#ifdef TVIV_HAVE_MPI
  int mine[2] = {code, final ? 1 : 0}, all[2] = {0, 0};
  MPI_Request request;
  MPI_Iallreduce(mine, all, 2, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &request);
  wait_idle(request);
  a.code = all[0];
  a.final_seen = all[1] != 0;
  const int candidate = (code == a.code && !error_line.empty()) ? rank_ : size_;
  int printer = size_;
  MPI_Iallreduce(&candidate, &printer, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &request);
  wait_idle(request);
  if (printer == rank_) std::cerr << error_line << std::endl;
#endif
  return a;
}

void World::send(int to, int tag, const std::vector<std::uint8_t>& bytes) const {
#ifdef TVIV_HAVE_MPI
  // Counts above 2^31 bytes go as several messages' worth of MPI_BYTE blocks of 1 MiB.
  const std::uint64_t n = bytes.size();
  MPI_Send(&n, 1, MPI_UINT64_T, to, tag, MPI_COMM_WORLD);
  constexpr std::uint64_t block = std::uint64_t{1} << 30;
  for (std::uint64_t at = 0; at < n; at += block)
    MPI_Send(bytes.data() + at, static_cast<int>(std::min(block, n - at)), MPI_BYTE, to, tag,
             MPI_COMM_WORLD);
#else
  (void)to, (void)tag, (void)bytes;
#endif
}

std::vector<std::uint8_t> World::receive(int from, int tag) const {
  std::vector<std::uint8_t> bytes;
#ifdef TVIV_HAVE_MPI
  std::uint64_t n = 0;
  MPI_Request request;
  MPI_Irecv(&n, 1, MPI_UINT64_T, from, tag, MPI_COMM_WORLD, &request);
  wait_idle(request);
  bytes.resize(n);
  constexpr std::uint64_t block = std::uint64_t{1} << 30;
  for (std::uint64_t at = 0; at < n; at += block)
    MPI_Recv(bytes.data() + at, static_cast<int>(std::min(block, n - at)), MPI_BYTE, from, tag,
             MPI_COMM_WORLD, MPI_STATUS_IGNORE);
#else
  (void)from, (void)tag;
#endif
  return bytes;
}

std::vector<std::uint64_t> World::all_gather(std::uint64_t value) const {
  std::vector<std::uint64_t> all(static_cast<std::size_t>(size_), value);
#ifdef TVIV_HAVE_MPI
  if (launched_) {
    MPI_Request request;
    MPI_Iallgather(&value, 1, MPI_UINT64_T, all.data(), 1, MPI_UINT64_T, MPI_COMM_WORLD, &request);
    wait_idle(request);
  }
#endif
  return all;
}

PairBlock rank_pairs(std::size_t pairs, int rank, int size) {
  const auto r = static_cast<std::size_t>(rank), n = static_cast<std::size_t>(size);
  return {r * pairs / n, (r + 1) * pairs / n};
}

// --- DistributedRun ---

namespace {
ExtractStats summed_stats(const std::vector<RankFigures>& figures, Clock::time_point wall);
}  // namespace

struct DistributedRun::Impl {
  const World& world;
  std::vector<RankFigures> figures;  // rank 0, after a run
  std::optional<LocalStream> local;  // set: the rank-local stream (checks on every rank)
  nlohmann::json checks;             // the checks' figures (distributed_checks.cpp)
  std::vector<std::tuple<std::string, std::vector<nlohmann::json>, nlohmann::json>> stages;

  explicit Impl(const World& w) : world(w) {}
  void run(const TimeSeries& series, const ExtractTables& tables, const ExtractOptions& options,
           const ExtractSink& sink, ExtractStats* stats, bool every_rank);
};

DistributedRun::DistributedRun(const World& world) : impl_(std::make_shared<Impl>(world)) {}
DistributedRun::~DistributedRun() = default;

PieceSource DistributedRun::local_source(LocalStream hooks) {
  impl_->local = std::move(hooks);
  return source();
}

void DistributedRun::set_checks_json(nlohmann::json checks) { impl_->checks = std::move(checks); }

std::vector<std::uint8_t> pack_mesh(const SimplexMesh4& mesh) {
  Packer p;
  pack_piece(p, 0, 0, mesh);
  return p.bytes;
}

SimplexMesh4 unpack_mesh(const std::vector<std::uint8_t>& bytes) {
  Unpacker u{bytes};
  std::size_t step = 0;
  std::uint64_t first_point = 0;
  SimplexMesh4 m;
  unpack_piece(u, step, first_point, m);
  return m;
}

PieceSource DistributedRun::source() {
  auto impl = impl_;
  return [impl](const TimeSeries& series, const ExtractTables& tables, const ExtractOptions& options,
                const ExtractSink& sink, ExtractStats* stats) {
    impl->run(series, tables, options, sink, stats, false);
  };
}

PieceSource DistributedRun::local_source() {
  auto impl = impl_;
  return [impl](const TimeSeries& series, const ExtractTables& tables, const ExtractOptions& options,
                const ExtractSink& sink, ExtractStats* stats) {
    impl->run(series, tables, options, sink, stats, true);
  };
}

void DistributedRun::Impl::run(const TimeSeries& series, const ExtractTables& tables,
                               const ExtractOptions& options, const ExtractSink& sink,
                               ExtractStats* stats_out, bool every_rank) {
  const auto wall = Clock::now();
  const int rank = world.rank(), ranks = world.size();
  RankFigures mine;
  Spool spool;
  const std::size_t first_step = options.first_step;
  std::size_t last_step = 0;
  std::int64_t nodes = 0;
  PairBlock block;
  // Of this rank's first pair: its point count and its points on its first step (the ones the
  // previous rank's last pair may have made); of its last pair: its points on its later step.
  std::uint64_t first_piece_points = 0, pieces = 0;
  std::vector<std::pair<VertexKey, std::uint64_t>> first_plane, carry_out;
  // The rank-local stream: the last piece's record, and the points on its earlier step of the
  // piece before it (local indices), for the next rank's checks (the seam).
  std::vector<std::uint8_t> last_record;
  SimplexMesh4 latest_carry, before_last_carry;
  std::vector<std::uint64_t> latest_carry_ids, before_last_carry_ids;

  // Phase 1: every rank extracts its block into its spool; failures are agreed on below.
  int code = kExitOk;
  std::string error_line;
  try {
    check_extract_options(series, options);
    last_step = std::min(options.last_step, series.step_count() - 1);
    nodes = node_count(series.grid());
    block = rank_pairs(last_step - first_step, rank, ranks);
    mine.first_pair = block.first;
    mine.last_pair = block.last;
    if (!block.empty()) {
      ExtractOptions mine_options = options;
      mine_options.first_step = first_step + block.first;
      mine_options.last_step = first_step + block.last;
      const auto t = Clock::now();
      extract_interval_volume_streaming(
          series, tables, mine_options,
          [&](const ExtractedPiece& piece) {
            const SimplexMesh4& m = piece.mesh;
            if (pieces == 0) {
              first_piece_points = m.points.size();
              const SpaceTimeNode later = space_time_node(0, piece.step + 1, nodes);
              for (std::size_t i = 0; i < m.keys.size(); ++i)
                if (m.keys[i].b < later) first_plane.emplace_back(m.keys[i], piece.first_point + i);
            }
            // The rule extraction shares keys by (extract_interval_volume.cpp): on the later step.
            carry_out.clear();
            const SpaceTimeNode later_first = space_time_node(0, piece.step + 1, nodes);
            for (std::size_t i = 0; i < m.keys.size(); ++i)
              if (m.keys[i].a >= later_first) carry_out.emplace_back(m.keys[i], piece.first_point + i);
            Packer p;
            pack_piece(p, piece.step, piece.first_point, m);
            spool.write(p.bytes);
            if (local) {
              last_record = std::move(p.bytes);  // written to the spool above
              before_last_carry = std::move(latest_carry);
              before_last_carry_ids = std::move(latest_carry_ids);
              latest_carry = SimplexMesh4{};
              latest_carry_ids.clear();
              for (const auto& [k, i] : carry_out) {
                const std::size_t l = static_cast<std::size_t>(i - piece.first_point);
                latest_carry.points.push_back(m.points[l]);
                latest_carry.keys.push_back(k);
                latest_carry.values.push_back(m.values[l]);
                latest_carry_ids.push_back(i);
              }
            }
            ++pieces;
          },
          &mine.stats);
      mine.extract_seconds = since(t);
      mine.local_points = mine.stats.vertices;
    }
  } catch (const std::exception&) {
    Failure f = failure_of(std::current_exception());
    code = f.code;
    error_line = std::move(f.line);
  }
  const World::Agreement agreed = world.agree(code, error_line, false);
  if (agreed.code != kExitOk || agreed.final_seen) throw ReportedFailure{agreed.code, agreed.final_seen};

  // Phase 2: the joins between blocks. Active ranks (a block of their own) in order; each
  // sends the next its carried keys, learns which of its first-step points are duplicates,
  // and, once every rank's new-point count is known, sends the next their global indices.
  const auto t_join = Clock::now();
  std::vector<int> active;
  for (int r = 0; r < ranks; ++r)
    if (!rank_pairs(last_step - first_step, r, ranks).empty()) active.push_back(r);
  const auto at = std::find(active.begin(), active.end(), rank);
  const int prev = (at != active.end() && at != active.begin()) ? *(at - 1) : -1;
  const int next = (at != active.end() && at + 1 != active.end()) ? *(at + 1) : -1;
  auto pack_keys = [](const std::vector<std::pair<VertexKey, std::uint64_t>>& v) {
    Packer p;
    p.put<std::uint64_t>(v.size());
    for (const auto& [k, i] : v) {
      p.put(k.a);
      p.put(k.b);
      p.put<std::uint64_t>(k.level);
    }
    return p.bytes;
  };
  // Even ranks of the chain send first, odd ones receive first: no two wait on each other.
  const bool sends_first = (at - active.begin()) % 2 == 0;
  std::vector<std::uint8_t> prev_keys_bytes;
  auto exchange = [&](int tag, const std::vector<std::uint8_t>& out) {
    std::vector<std::uint8_t> in;
    if (sends_first) {
      if (next >= 0) world.send(next, tag, out);
      if (prev >= 0) in = world.receive(prev, tag);
    } else {
      if (prev >= 0) in = world.receive(prev, tag);
      if (next >= 0) world.send(next, tag, out);
    }
    if (next >= 0) mine.bytes_sent += out.size();
    mine.bytes_received += in.size();
    return in;
  };
  std::vector<std::uint8_t> keys_in = exchange(kTagCarryKeys, at != active.end() ? pack_keys(carry_out) : std::vector<std::uint8_t>{});
  // Duplicates: this rank's first-step points the previous block made (local index -> position
  // in the previous rank's carried list).
  std::vector<std::pair<std::uint64_t, std::uint64_t>> duplicates;
  if (prev >= 0) {
    Unpacker u{keys_in};
    const auto n = u.get<std::uint64_t>();
    std::unordered_map<VertexKey, std::uint64_t, KeyHash> carried;
    carried.reserve(n);
    for (std::uint64_t i = 0; i < n; ++i) {
      VertexKey k;
      k.a = u.get<std::uint64_t>();
      k.b = u.get<std::uint64_t>();
      k.level = static_cast<std::uint8_t>(u.get<std::uint64_t>());
      carried.emplace(k, i);
    }
    for (const auto& [k, local] : first_plane)
      if (auto it = carried.find(k); it != carried.end()) duplicates.emplace_back(local, it->second);
    std::sort(duplicates.begin(), duplicates.end());
  }
  mine.carry_keys = carry_out.size();
  mine.duplicates = duplicates.size();
  mine.new_points = mine.local_points - duplicates.size();
  const std::vector<std::uint64_t> new_points = world.all_gather(mine.new_points);
  std::uint64_t offset = 0;
  for (int r = 0; r < rank; ++r) offset += new_points[static_cast<std::size_t>(r)];
  // Global index of each point of the first piece (duplicates filled once their indices come).
  std::vector<std::uint64_t> first_global(first_piece_points);
  {
    std::size_t d = 0;
    for (std::uint64_t i = 0; i < first_piece_points; ++i) {
      while (d < duplicates.size() && duplicates[d].first < i) ++d;
      first_global[i] = offset + i - d;  // overwritten below for the duplicates themselves
    }
  }
  auto global_of = [&](std::uint64_t local) {
    return local < first_piece_points ? first_global[local] : offset + local - duplicates.size();
  };
  // Carried points lie on this block's last step, never on its first: not duplicates.
  Packer carried_indices;
  for (const auto& [k, local] : carry_out) carried_indices.put<std::uint64_t>(global_of(local));
  std::vector<std::uint8_t> indices_in = exchange(kTagCarryIndices, carried_indices.bytes);
  if (prev >= 0) {
    Unpacker u{indices_in};
    std::vector<std::uint64_t> prev_global;
    u.get_all(prev_global, indices_in.size() / sizeof(std::uint64_t));
    for (const auto& [local, position] : duplicates) first_global[local] = prev_global.at(position);
  }
  std::vector<char> is_duplicate(first_piece_points, 0);
  for (const auto& [local, position] : duplicates) is_duplicate[local] = 1;

  // A spooled piece in the one-process numbering: duplicates dropped, indices global. With
  // `start_out`, the dropped points of the first piece (the previous block's, by their global
  // indices) go there: the rank-local stream starts from them (StreamStart).
  StreamStart* start_out = nullptr;
  auto renumber_record = [&](const std::vector<std::uint8_t>& record, std::size_t index,
                             std::size_t& step, std::uint64_t& first_point, SimplexMesh4& m) {
    Unpacker u{record};
    std::uint64_t local_first = 0;
    unpack_piece(u, step, local_first, m);
    if (index == 0 && !duplicates.empty()) {
      if (start_out) collect_start(m, duplicates, first_global, *start_out);
      std::size_t keep = 0;
      for (std::size_t i = 0; i < m.points.size(); ++i) {
        if (is_duplicate[i]) continue;
        m.points[keep] = m.points[i];
        m.values[keep] = m.values[i];
        m.keys[keep] = m.keys[i];
        ++keep;
      }
      m.points.resize(keep);
      m.values.resize(keep);
      m.keys.resize(keep);
    }
    first_point = index == 0 ? offset : offset + local_first - duplicates.size();
    for (auto& s : m.simplices)
      for (auto& v : s) {
        const std::uint64_t g = global_of(v);
        if (g > std::numeric_limits<std::uint32_t>::max())
          throw InputError("", "output", "more than 2^32 output vertices");
        v = static_cast<std::uint32_t>(g);
      }
  };
  auto renumbered = [&](std::size_t index, std::size_t& step, std::uint64_t& first_point,
                        SimplexMesh4& m) { renumber_record(spool.read(), index, step, first_point, m); };
  spool.rewind();
  mine.spool_bytes = spool.bytes();

  // --- h-mpicheck: the rank-local stream (distributed.hpp LocalStream) ---
  // Every rank consumes its own pieces: first the seam (its last pair to the next active rank,
  // with the points of the pair before it that it refers to), then its block. Failures are
  // agreed on at the end; the figures go to rank 0 for the summed stats.
  if (local) {
    const std::vector<std::uint64_t> simplex_counts = world.all_gather(mine.stats.simplices);
    RankBlock rb;
    rb.active = at != active.end();
    rb.previous = prev;
    rb.next = next;
    rb.active_ranks = active;
    for (int r = 0; r < rank; ++r) rb.first_simplex += simplex_counts[static_cast<std::size_t>(r)];
    rb.simplices = mine.stats.simplices;
    if (local->block) local->block(rb);
    int local_code = kExitOk;
    std::string local_line;
    try {
      std::vector<std::uint8_t> seam_out;
      if (rb.active && next >= 0) {
        std::size_t step = 0;
        std::uint64_t first_point = 0;
        SimplexMesh4 m, carried;
        std::vector<std::uint64_t> ids;
        renumber_record(last_record, pieces - 1, step, first_point, m);
        if (pieces == 1) {
          // The pair's earlier step is the previous block's: its points there are the duplicates.
          Unpacker u{last_record};
          std::size_t raw_step = 0;
          std::uint64_t raw_first = 0;
          SimplexMesh4 raw;
          unpack_piece(u, raw_step, raw_first, raw);
          for (const auto& [l, position] : duplicates) {
            carried.points.push_back(raw.points[l]);
            carried.keys.push_back(raw.keys[l]);
            carried.values.push_back(raw.values[l]);
            ids.push_back(first_global[l]);
          }
        } else {
          carried = std::move(before_last_carry);
          for (const std::uint64_t l : before_last_carry_ids) ids.push_back(global_of(l));
        }
        Packer p;
        p.put<std::uint64_t>(rb.first_simplex + rb.simplices - m.simplices.size());
        pack_piece(p, step, first_point, m);
        pack_piece(p, 0, 0, carried);
        p.put<std::uint64_t>(ids.size());
        p.put_all(ids);
        seam_out = std::move(p.bytes);
      }
      const std::vector<std::uint8_t> seam_in = exchange(kTagSeamPair, seam_out);
      std::vector<double> values0, values1;
      std::size_t values1_step = std::size_t(-1);
      if (rb.active && prev >= 0) {
        Unpacker u{seam_in};
        const auto first_simplex = u.get<std::uint64_t>();
        ExtractedPiece previous;
        unpack_piece(u, previous.step, previous.first_point, previous.mesh);
        SimplexMesh4 carried;
        std::size_t carried_step = 0;
        std::uint64_t carried_first = 0;
        unpack_piece(u, carried_step, carried_first, carried);
        std::vector<std::uint64_t> ids;
        u.get_all(ids, u.get<std::uint64_t>());
        values0 = series.values(previous.step);
        values1 = series.values(previous.step + 1);
        previous.values0 = values0;
        previous.values1 = values1;
        values1_step = previous.step + 1;
        if (local->previous) local->previous(previous, first_simplex, carried, ids, seam_in.size());
      }
      ExtractedPiece piece;
      for (std::size_t i = 0; i < pieces; ++i) {
        renumbered(i, piece.step, piece.first_point, piece.mesh);
        if (values1_step == piece.step) values0 = std::move(values1);
        else values0 = series.values(piece.step);
        values1 = series.values(piece.step + 1);
        values1_step = piece.step + 1;
        piece.values0 = values0;
        piece.values1 = values1;
        sink(piece);
      }
    } catch (const std::exception&) {
      Failure f = failure_of(std::current_exception());
      local_code = f.code;
      local_line = std::move(f.line);
    }
    const World::Agreement done = world.agree(local_code, local_line, false);
    if (done.code != kExitOk || done.final_seen) throw ReportedFailure{done.code, done.final_seen};
    mine.hand_over_seconds = since(t_join);
    if (!world.root()) {
      Packer p;
      p.put(mine);
      world.send(0, kTagLocalFigures, p.bytes);
      if (stats_out) *stats_out = mine.stats;
      return;
    }
    figures.assign(static_cast<std::size_t>(ranks), RankFigures{});
    figures[0] = mine;
    for (int r = 1; r < ranks; ++r) {
      const std::vector<std::uint8_t> bytes = world.receive(r, kTagLocalFigures);
      Unpacker u{bytes};
      figures[static_cast<std::size_t>(r)] = u.get<RankFigures>();
    }
    if (stats_out) *stats_out = summed_stats(figures, wall);
    return;
  }
  // --- end h-mpicheck ---

  // The rank-local stream (h-mpidraw): every rank hands its own block to the sink, in the
  // one-process numbering, its first piece carrying where the block starts.
  if (every_rank) {
    StreamStart start;
    start.pairs_before = block.first;
    // The global simplex base: an exclusive prefix sum of the ranks' simplex counts.
    const std::vector<std::uint64_t> simplices = world.all_gather(mine.stats.simplices);
    for (int r = 0; r < rank; ++r) start.simplices_before += simplices[static_cast<std::size_t>(r)];
    start_out = &start;
    ExtractedPiece piece;
    std::vector<double> values0, values1;
    for (std::size_t j = 0; j < pieces; ++j) {
      std::size_t step = 0;
      std::uint64_t first_point = 0;
      renumbered(j, step, first_point, piece.mesh);
      values0 = j == 0 ? series.values(step) : std::move(values1);
      values1 = series.values(step + 1);
      piece.step = step;
      piece.first_point = first_point;
      piece.values0 = values0;
      piece.values1 = values1;
      piece.start = (j == 0 && block.first > 0) ? &start : nullptr;
      sink(piece);
    }
    mine.hand_over_seconds = since(t_join);
    figures.assign(static_cast<std::size_t>(ranks), RankFigures{});
    figures[static_cast<std::size_t>(rank)] = mine;
    if (stats_out) {
      *stats_out = mine.stats;
      stats_out->vertices = mine.new_points;
      stats_out->total_seconds = since(wall);
    }
    return;
  }

  // Phase 3: rank 0 takes the pieces in pair order and runs the sink; the others hand theirs
  // over one at a time, each on rank 0's request, so that rank 0 can stop them at any point (a
  // failed write or check) and no rank is left waiting. A rank's figures ride on its last piece.
  figures.assign(static_cast<std::size_t>(ranks), RankFigures{});
  if (world.root()) {
    ExtractedPiece piece;
    std::vector<double> values0, values1;
    std::size_t values1_step = std::size_t(-1);
    auto give = [&](std::size_t step, std::uint64_t first_point) {
      // The pair's two steps' node values, read here (the ranks' pieces do not carry them).
      if (values1_step == step) values0 = std::move(values1);
      else values0 = series.values(step);
      values1 = series.values(step + 1);
      values1_step = step + 1;
      piece.step = step;
      piece.first_point = first_point;
      piece.values0 = values0;
      piece.values1 = values1;
      sink(piece);
    };
    // Whether each active rank still waits for a request from rank 0.
    std::vector<char> awaiting(active.size(), 1);
    awaiting[0] = 0;
    try {
      for (std::size_t i = 0; i < active.size(); ++i) {
        const int owner = active[i];
        const PairBlock b = rank_pairs(last_step - first_step, owner, ranks);
        figures[static_cast<std::size_t>(owner)].first_pair = b.first;
        figures[static_cast<std::size_t>(owner)].last_pair = b.last;
        for (std::size_t j = 0; j < b.last - b.first; ++j) {
          std::size_t step = 0;
          std::uint64_t first_point = 0;
          if (owner == 0) {
            renumbered(j, step, first_point, piece.mesh);
          } else {
            world.send(owner, kTagControl, {kGo});
            const std::vector<std::uint8_t> record = world.receive(owner, kTagPiece);
            mine.bytes_received += record.size();
            Unpacker u{record};
            if (u.get<std::uint64_t>() != kPieceOk) {
              awaiting[i] = 0;
              throw ReportedFailure{kExitBadInput, false};  // the owner printed its line
            }
            unpack_piece(u, step, first_point, piece.mesh);
            if (j + 1 == b.last - b.first) {
              awaiting[i] = 0;
              figures[static_cast<std::size_t>(owner)] = u.get<RankFigures>();
            }
          }
          give(step, first_point);
        }
      }
    } catch (...) {
      for (std::size_t i = 0; i < active.size(); ++i)
        if (awaiting[i]) world.send(active[i], kTagControl, {kStop});
      throw;
    }
  } else if (!block.empty()) {
    for (std::size_t i = 0; i < pieces; ++i) {
      if (world.receive(0, kTagControl).at(0) != kGo) throw RankDone{};
      Packer p;
      try {
        std::size_t step = 0;
        std::uint64_t first_point = 0;
        SimplexMesh4 m;
        renumbered(i, step, first_point, m);
        p.put(kPieceOk);
        pack_piece(p, step, first_point, m);
      } catch (const InputError& e) {
        std::cerr << "tviv: " << e.what() << std::endl;
        Packer failed;
        failed.put(kPieceFailed);
        world.send(0, kTagPiece, failed.bytes);
        throw ReportedFailure{kExitBadInput, false};
      }
      mine.bytes_sent += p.bytes.size();
      if (i + 1 == pieces) {
        mine.hand_over_seconds = since(t_join);
        p.put(mine);
      }
      world.send(0, kTagPiece, p.bytes);
    }
  }
  if (!world.root()) throw RankDone{};
  mine.hand_over_seconds = since(t_join);
  figures[0] = mine;
  if (stats_out) *stats_out = summed_stats(figures, wall);
}

namespace {
ExtractStats summed_stats(const std::vector<RankFigures>& figures, Clock::time_point wall) {
  ExtractStats summed;
  for (const RankFigures& r : figures) {
    summed.step_pairs += r.stats.step_pairs;
    summed.vertices += r.new_points;
    add_extraction_work(summed, r.stats);
  }
  summed.total_seconds = since(wall);
  return summed;
}
}  // namespace

const World& DistributedRun::world() const { return impl_->world; }

void DistributedRun::gather_figures() {
  constexpr int kTagFigures = 15;
  const World& world = impl_->world;
  if (!world.root()) {
    Packer p;
    p.put(impl_->figures.at(static_cast<std::size_t>(world.rank())));
    world.send(0, kTagFigures, p.bytes);
    return;
  }
  for (int r = 1; r < world.size(); ++r) {
    const std::vector<std::uint8_t> bytes = world.receive(r, kTagFigures);
    Unpacker u{bytes};
    impl_->figures.at(static_cast<std::size_t>(r)) = u.get<RankFigures>();
  }
}

void DistributedRun::add_stage_figures(const std::string& key, std::vector<nlohmann::json> per_rank,
                                       nlohmann::json summed) {
  impl_->stages.emplace_back(key, std::move(per_rank), std::move(summed));
}

nlohmann::json DistributedRun::ranks_json() const {
  nlohmann::json per_rank = nlohmann::json::array();
  std::uint64_t lookups = 0, hits = 0, sent = 0;
  for (std::size_t r = 0; r < impl_->figures.size(); ++r) {
    const RankFigures& f = impl_->figures[r];
    lookups += f.stats.lookups;
    hits += f.stats.hits;
    sent += f.bytes_sent;
    per_rank.push_back(
        {{"rank", r},
         {"pairs", {f.first_pair, f.last_pair}},
         {"simplices", f.stats.simplices},
         {"points_made", f.local_points},
         {"points_new", f.new_points},
         {"points_shared_with_previous_rank", f.duplicates},
         {"cache", {{"lookups", f.stats.lookups},
                    {"hits", f.stats.hits},
                    {"misses", f.stats.misses},
                    {"hit_rate", f.stats.lookups ? double(f.stats.hits) / double(f.stats.lookups) : 0.0},
                    {"distinct_cases", f.stats.distinct_cases}}},
         {"bytes", {{"spooled", f.spool_bytes}, {"sent", f.bytes_sent}, {"received", f.bytes_received}}},
         {"seconds", {{"extract", f.extract_seconds}, {"join_and_hand_over", f.hand_over_seconds}}}});
  }
  nlohmann::json j = {
      {"ranks", impl_->figures.size()},
      {"split", "contiguous blocks of step pairs: rank r of R takes [r P / R, (r + 1) P / R)"},
      {"cache_hit_rate_summed", lookups ? double(hits) / double(lookups) : 0.0},
      {"bytes_sent_summed", sent},
      {"per_rank", per_rank}};
  for (const auto& [key, stage, summed] : impl_->stages) {
    for (std::size_t r = 0; r < stage.size() && r < j["per_rank"].size(); ++r) j["per_rank"][r][key] = stage[r];
    if (!summed.is_null()) j[key + "_summed"] = summed;
  }
  if (!impl_->checks.is_null()) j["checks"] = impl_->checks;  // checks on every rank (h-mpicheck)
  return j;
}

std::shared_ptr<DistributedRun> distributed_run(const Context& ctx) {
  if (!ctx.world || !ctx.world->launched()) return nullptr;
  return std::make_shared<DistributedRun>(*ctx.world);
}

PieceSource piece_source(const std::shared_ptr<DistributedRun>& run) {
  return run ? run->source() : PieceSource{};
}

void only_root_from_here(const Context& ctx) {
  if (ctx.world && ctx.world->launched() && !ctx.world->root()) throw RankDone{};
}

}  // namespace tviv::cli

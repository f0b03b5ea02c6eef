// Checks on every rank: `mpirun -np N tviv validate` runs the streamed whole-series checks of
// each rank's block of step pairs on that rank, and rank 0 merges the blocks' findings into the
// one-process report (distributed.hpp, "Checks on every rank", states the contract).
//
// The seam: rank r's first pair shares its earlier step with rank r - 1's last pair. That pair
// (renumbered, with the points of the pair before it that it refers to) reaches rank r before
// its checks start (DistributedRun::local_source), and StreamingConsistency::start_after takes
// it for what the next pair needs from it: its points on the shared step, and the facets there
// (held facet uses in the exhaustive form, the cells' table entries and signs in the
// certificate), so the facets on the seam step are paired exactly as one process pairs them and
// a crack there is counted and named as it is there. It counts nothing itself (rank r - 1 counts
// it).
//
// The merge (StreamingConsistency::finish_blocks): counts summed; worst offenders by the rules
// the stream applies pair by pair (facets: a total order on offence rank, cell, simplex and
// text; orientations: the first failing block's, else the most inverted, the earlier on a tie);
// indices are global throughout. The total 4-volume is summed in global simplex order, as one
// process sums it: the first active rank sums its own volumes, each later rank spools its
// simplices' volumes and folds them onto the sum the previous rank hands on, so the total (and
// the volume check's detail line) is bit-identical. The first and last pair (for the slices,
// TetGen and the surface checks at the end steps) travel to rank 0 with their ranks' findings.
#include <chrono>
#include <cstdio>
#include <cstring>

#include "distributed.hpp"
#include "extraction.hpp"
#include "tviv/core/error.hpp"
#include "tviv/validate/consistency_stream.hpp"

namespace tviv::cli {

namespace {

constexpr int kTagPartial = 17, kTagVolumeSum = 18, kTagVolumeTotal = 19;

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Writer {
  std::vector<std::uint8_t> bytes;
  template <class T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  void put_bytes(const std::vector<std::uint8_t>& b) {
    put<std::uint64_t>(b.size());
    bytes.insert(bytes.end(), b.begin(), b.end());
  }
  void put_string(const std::string& s) { put_bytes(std::vector<std::uint8_t>(s.begin(), s.end())); }
};

struct Reader {
  const std::vector<std::uint8_t>& bytes;
  std::size_t at = 0;
  template <class T>
  T get() {
    T v;
    if (at + sizeof(T) > bytes.size()) throw std::runtime_error("distributed checks: truncated message");
    std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  std::vector<std::uint8_t> get_bytes() {
    const auto n = get<std::uint64_t>();
    if (at + n > bytes.size()) throw std::runtime_error("distributed checks: truncated message");
    std::vector<std::uint8_t> b(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                                bytes.begin() + static_cast<std::ptrdiff_t>(at + n));
    at += n;
    return b;
  }
  std::string get_string() {
    const auto b = get_bytes();
    return std::string(b.begin(), b.end());
  }
};

// What a rank reports with its findings (for the "checks" figures).
struct RankCheckFigures {
  double check_seconds = 0;          // in StreamingConsistency::add, this rank's pairs
  std::uint64_t seam_bytes = 0;      // the previous rank's last pair, received
  std::uint64_t volume_bytes = 0;    // simplex volumes spooled for the ordered sum
  std::uint64_t partial_bytes = 0;   // this message
};

std::vector<std::uint8_t> encode_partial(const StreamingPartial& p, const RankCheckFigures& f) {
  Writer w;
  w.put(p.simplices);
  w.put(p.points);
  w.put(p.facet_counts);
  w.put(p.facet_failures);
  w.put(p.facet_worst_rank);
  w.put(p.facet_worst_cell);
  w.put(p.facet_worst_simplex);
  w.put_string(p.facet_worst);
  w.put(p.volume_counts);
  w.put(p.orientation_failures);
  w.put_string(p.orientation_worst);
  w.put(p.orientation_worst_simplex);
  w.put(p.orientation_worst_cell);
  w.put(p.orientation_worst_value);
  for (const auto* m : {&p.first_pair, &p.last_pair}) {
    w.put<std::uint8_t>(m->has_value());
    if (*m) w.put_bytes(pack_mesh(**m));
  }
  w.put(f);
  return std::move(w.bytes);
}

StreamingPartial decode_partial(const std::vector<std::uint8_t>& bytes, RankCheckFigures& f) {
  Reader r{bytes};
  StreamingPartial p;
  p.simplices = r.get<std::uint64_t>();
  p.points = r.get<std::uint64_t>();
  p.facet_counts = r.get<FacetCounts>();
  p.facet_failures = r.get<std::uint64_t>();
  p.facet_worst_rank = r.get<int>();
  p.facet_worst_cell = r.get<std::int64_t>();
  p.facet_worst_simplex = r.get<std::int64_t>();
  p.facet_worst = r.get_string();
  p.volume_counts = r.get<VolumeCounts>();
  p.orientation_failures = r.get<std::uint64_t>();
  p.orientation_worst = r.get_string();
  p.orientation_worst_simplex = r.get<std::int64_t>();
  p.orientation_worst_cell = r.get<std::int64_t>();
  p.orientation_worst_value = r.get<double>();
  for (auto* m : {&p.first_pair, &p.last_pair})
    if (r.get<std::uint8_t>()) *m = unpack_mesh(r.get_bytes());
  f = r.get<RankCheckFigures>();
  return p;
}

// A later block's simplex volumes, in order, until the sum of the blocks before it is known
// (an unlinked temporary: nothing is left behind, even on SIGKILL).
class VolumeSpool {
 public:
  VolumeSpool() : file_(std::tmpfile()) {
    if (!file_) throw InputError("", "distributed", "cannot create a spool file in the temporary folder");
  }
  ~VolumeSpool() { std::fclose(file_); }
  VolumeSpool(const VolumeSpool&) = delete;
  VolumeSpool& operator=(const VolumeSpool&) = delete;
  void write(std::span<const double> v) {
    if (!v.empty() && std::fwrite(v.data(), sizeof(double), v.size(), file_) != v.size())
      throw InputError("", "distributed", "cannot write the spool file (temporary folder full?)");
    count_ += v.size();
  }
  // `sum` with every spooled volume added, in order (as one process adds them).
  double fold(double sum) {
    std::rewind(file_);
    std::vector<double> chunk(1 << 16);
    for (std::uint64_t left = count_; left > 0;) {
      const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(left, chunk.size()));
      if (std::fread(chunk.data(), sizeof(double), n, file_) != n)
        throw InputError("", "distributed", "cannot read back the spool file");
      for (std::size_t i = 0; i < n; ++i) sum += chunk[i];
      left -= n;
    }
    return sum;
  }
  std::uint64_t bytes() const { return count_ * sizeof(double); }

 private:
  std::FILE* file_;
  std::uint64_t count_ = 0;
};

std::vector<std::uint8_t> double_bytes(double v) {
  std::vector<std::uint8_t> b(sizeof v);
  std::memcpy(b.data(), &v, sizeof v);
  return b;
}
double bytes_double(const std::vector<std::uint8_t>& b) {
  double v = 0;
  if (b.size() != sizeof v) throw std::runtime_error("distributed checks: bad volume sum message");
  std::memcpy(&v, b.data(), sizeof v);
  return v;
}

}  // namespace

ConsistencyReport check_on_every_rank(DistributedRun& run, StreamingConsistency& checks,
                                      const TimeSeries& series, const ExtractTables& tables,
                                      const ExtractOptions& options, ExtractStats* stats,
                                      const std::function<void()>& progress,
                                      std::optional<std::uint64_t> drop) {
  const World& world = run.world();
  RankBlock block;
  std::optional<VolumeSpool> volumes;
  RankCheckFigures mine;
  LocalStream hooks;
  std::uint64_t next_simplex = 0;  // the extraction's global index of the next piece's first
  hooks.block = [&](const RankBlock& b) {
    block = b;
    next_simplex = b.first_simplex;
    if (b.active && b.previous >= 0) {
      volumes.emplace();
      checks.send_volumes_to([&](std::span<const double> v) { volumes->write(v); });
    }
  };
  hooks.previous = [&](const ExtractedPiece& previous, std::uint64_t first_simplex,
                       const SimplexMesh4& carried, const std::vector<std::uint64_t>& ids,
                       std::uint64_t bytes) {
    mine.seam_bytes = bytes;
    // --drop-simplex: the checks see the volume without it, here as in one process (its index
    // is the extraction's; the stream's indices after it are one less).
    const auto without = piece_without(previous, first_simplex, drop);
    const std::uint64_t before = drop && *drop < first_simplex ? 1 : 0;
    checks.start_after(without ? *without : previous, first_simplex - before, carried, ids);
  };
  run.local_source(hooks)(series, tables, options,
                          [&](const ExtractedPiece& piece) {
                            const auto t = Clock::now();
                            const auto without = piece_without(piece, next_simplex, drop);
                            next_simplex += piece.mesh.simplices.size();
                            checks.add(without ? *without : piece);
                            mine.check_seconds += since(t);
                            if (progress) progress();
                          },
                          stats);

  StreamingPartial partial = checks.partial();
  // The total 4-volume in global simplex order: the first active rank's sum, handed along.
  double total = 0;
  const std::vector<int>& active = block.active_ranks;
  if (block.active) {
    if (block.previous < 0) total = partial.volume_counts.total;
    else total = volumes->fold(bytes_double(world.receive(block.previous, kTagVolumeSum)));
    if (volumes) mine.volume_bytes = volumes->bytes();
    if (block.next >= 0) world.send(block.next, kTagVolumeSum, double_bytes(total));
  }
  if (!world.root()) {
    if (block.active) {
      std::vector<std::uint8_t> message = encode_partial(partial, mine);
      // The figures ride last: patch in the message's own size.
      mine.partial_bytes = message.size();
      std::memcpy(message.data() + message.size() - sizeof mine, &mine, sizeof mine);
      world.send(0, kTagPartial, message);
      if (block.next < 0) world.send(0, kTagVolumeTotal, double_bytes(total));
    }
    throw RankDone{};
  }

  // Rank 0: every active rank's findings, in order.
  std::vector<StreamingPartial> parts;
  std::vector<RankCheckFigures> figures(static_cast<std::size_t>(world.size()));
  figures[0] = mine;
  for (const int r : active) {
    if (r == 0) {
      parts.push_back(std::move(partial));
      continue;
    }
    parts.push_back(decode_partial(world.receive(r, kTagPartial), figures[static_cast<std::size_t>(r)]));
  }
  if (active.back() != 0) total = bytes_double(world.receive(active.back(), kTagVolumeTotal));
  // Which rank's block holds each part's simplices, for the worst offenders' ranks.
  std::vector<std::uint64_t> first_simplex;
  std::uint64_t at = 0;
  for (const StreamingPartial& p : parts) {
    first_simplex.push_back(at);
    at += p.simplices;
  }
  ConsistencyReport report = checks.finish_blocks(parts, total);

  const std::size_t last_step = std::min(options.last_step, series.step_count() - 1);
  const std::size_t pairs = last_step - options.first_step;
  const auto cells = static_cast<std::int64_t>(cell_count(series.grid()));
  auto owner = [&](const ConsistencyCheck& c) -> int {
    if (c.worst_cell >= 0 && cells > 0) {
      const auto pair = static_cast<std::size_t>(c.worst_cell / cells) - options.first_step;
      for (const int r : active) {
        const PairBlock b = rank_pairs(pairs, r, world.size());
        if (pair >= b.first && pair < b.last) return r;
      }
    }
    if (c.worst_kind == "simplex" && c.worst_index >= 0)
      for (std::size_t i = parts.size(); i-- > 0;)
        if (static_cast<std::uint64_t>(c.worst_index) >= first_simplex[i]) return active[i];
    return -1;
  };
  nlohmann::json worst = nlohmann::json::array();
  for (const ConsistencyCheck& c : report.checks)
    if (!c.worst.empty()) worst.push_back({{"check", c.name}, {"rank", owner(c)}});
  nlohmann::json per_rank = nlohmann::json::array();
  std::uint64_t seam = 0;
  for (std::size_t r = 0; r < figures.size(); ++r) {
    const RankCheckFigures& f = figures[r];
    seam += f.seam_bytes;
    per_rank.push_back({{"rank", r},
                        {"check_seconds", f.check_seconds},
                        {"seam_bytes_received", f.seam_bytes},
                        {"volumes_spooled_bytes", f.volume_bytes},
                        {"findings_bytes_sent", f.partial_bytes}});
  }
  run.set_checks_json(
      {{"where", "each rank checks its own pairs; the seam pair goes to the next rank; rank 0 merges"},
       {"seam_bytes_summed", seam},
       {"worst_from_rank", worst},
       {"per_rank", per_rank}});
  return report;
}

}  // namespace tviv::cli

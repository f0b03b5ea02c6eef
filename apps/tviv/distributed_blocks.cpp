// tviv extract|validate --blocks: step pairs extracted block by block and joined, in one process
// and under mpirun (the contract is in distributed.hpp, "Spatial blocks").
#include <algorithm>
#include <charconv>
#include <chrono>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "cli.hpp"
#include "distributed.hpp"
#include "distributed_wire.hpp"
#include "tviv/core/error.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/spatial_blocks.hpp"
#include "tviv/validate/block_seams.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv::cli {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Tags of the block run's messages (distinct from DistributedRun's).
constexpr int kTagItemControl = 21, kTagItem = 22;
constexpr std::uint8_t kGo = 1, kStop = 2;

// A facet check's result as the merge needs it (check and counts).
struct PartCheck {
  ConsistencyCheck check;
  FacetCounts counts;
};

// A pooled group of seam or step facets: T(k) (kind 0, the step facets on step k) or S(k)
// (kind 1, the seam facets of pair k).
struct GroupResult {
  std::uint64_t step = 0, kind = 0;
  PartCheck result;
};

// What one (pair, block) item hands to rank 0.
struct ItemRecord {
  std::uint64_t step = 0, block = 0;
  SimplexMesh4 mesh;
  bool checked = false;
  PartCheck block_check;            // the block's own faces
  std::vector<SeamFacet> to_root;   // facets of groups split over ranks (rank 0 pools them)
  std::vector<GroupResult> groups;  // groups this item's rank completed with it
};

// Figures of one rank (fixed size, copied as bytes).
struct BlockRankFigures {
  ExtractStats stats;
  std::uint64_t first_item = 0, last_item = 0, pairs = 0;
  std::uint64_t seam_pooled_here = 0, seam_sent = 0, seam_bytes_sent = 0;
  std::uint64_t step_facets = 0, seam_facets = 0;
  std::uint64_t spool_bytes = 0, bytes_sent = 0, bytes_received = 0;
  double extract_seconds = 0, check_seconds = 0, hand_over_seconds = 0;
};

void put_string(Packer& p, const std::string& s) {
  p.put<std::uint64_t>(s.size());
  p.bytes.insert(p.bytes.end(), s.begin(), s.end());
}
std::string get_string(Unpacker& u) {
  std::string s(u.get<std::uint64_t>(), '\0');
  u.take(s.data(), s.size());
  return s;
}
void put_part(Packer& p, const PartCheck& c) {
  p.put<std::uint8_t>(c.check.passed ? 1 : 0);
  p.put(c.check.checked);
  p.put(c.check.failures);
  p.put(c.check.worst_index);
  p.put(c.check.worst_cell);
  put_string(p, c.check.worst);
  put_string(p, c.check.worst_kind);
  p.put(c.counts);
}
PartCheck get_part(Unpacker& u) {
  PartCheck c;
  c.check.name = "facets";
  c.check.passed = u.get<std::uint8_t>() != 0;
  c.check.checked = u.get<std::uint64_t>();
  c.check.failures = u.get<std::uint64_t>();
  c.check.worst_index = u.get<std::int64_t>();
  c.check.worst_cell = u.get<std::int64_t>();
  c.check.worst = get_string(u);
  c.check.worst_kind = get_string(u);
  c.counts = u.get<FacetCounts>();
  return c;
}

std::vector<std::uint8_t> pack_item(const ItemRecord& r) {
  Packer p;
  p.put(r.block);
  pack_piece(p, r.step, 0, r.mesh);
  p.put<std::uint8_t>(r.checked ? 1 : 0);
  put_part(p, r.block_check);
  const std::vector<std::uint8_t> seam = encode_seam_facets(r.to_root);
  p.put<std::uint64_t>(seam.size());
  p.put_all(seam);
  p.put<std::uint64_t>(r.groups.size());
  for (const GroupResult& g : r.groups) {
    p.put(g.step);
    p.put(g.kind);
    put_part(p, g.result);
  }
  return p.bytes;
}

ItemRecord unpack_item(Unpacker& u) {
  ItemRecord r;
  r.block = u.get<std::uint64_t>();
  std::size_t step = 0;
  std::uint64_t unused = 0;
  unpack_piece(u, step, unused, r.mesh);
  r.step = step;
  r.checked = u.get<std::uint8_t>() != 0;
  r.block_check = get_part(u);
  std::vector<std::uint8_t> seam;
  u.get_all(seam, u.get<std::uint64_t>());
  r.to_root = decode_seam_facets(seam);
  r.groups.resize(u.get<std::uint64_t>());
  for (GroupResult& g : r.groups) {
    g.step = u.get<std::uint64_t>();
    g.kind = u.get<std::uint64_t>();
    g.result = get_part(u);
  }
  return r;
}

// `total` += `part` for a check in parts: counts summed, the first failing part's worst kept.
void add_part(PartCheck& total, const PartCheck& part) {
  total.counts += part.counts;
  total.check.failures += part.check.failures;
  if (!part.check.passed && total.check.passed) {
    total.check.passed = false;
    total.check.worst = part.check.worst;
    total.check.worst_kind = part.check.worst_kind;
    total.check.worst_index = part.check.worst_index;
    total.check.worst_cell = part.check.worst_cell;
  }
}

PartCheck pool(std::span<const std::vector<SeamFacet>> lists, const BoundaryClassifier& classifier) {
  PartCheck c;
  c.check = check_seam_facets(lists, classifier, &c.counts);
  return c;
}

// The test hook (BlockFault): one crossing of `block`'s seam renamed to the other level.
void rename_seam_crossing(SimplexMesh4& mesh, const SpatialBlock& block, std::int64_t grid_nodes) {
  std::vector<char> on_seam(static_cast<std::size_t>(grid_nodes), 0);
  for (std::int64_t n : block.seam_nodes) on_seam[static_cast<std::size_t>(n)] = 1;
  std::vector<VertexKey> keys = mesh.keys;
  std::sort(keys.begin(), keys.end());
  const auto nodes = static_cast<SpaceTimeNode>(grid_nodes);
  for (VertexKey& k : mesh.keys) {
    if (k.is_node() || !on_seam[k.a % nodes] || !on_seam[k.b % nodes]) continue;
    VertexKey renamed = k;
    renamed.level = static_cast<std::uint8_t>(1 - k.level);
    if (std::binary_search(keys.begin(), keys.end(), renamed)) continue;
    k = renamed;
    return;
  }
  throw std::logic_error("--test-seam-crack: block " + std::to_string(block.index) +
                         " has no seam crossing in the first pair");
}

}  // namespace

BlockSpec parse_block_spec(const std::string& text) {
  BlockSpec spec;
  std::vector<int> numbers;
  const auto bad = [&] {
    return InputError("", "--blocks",
                      "expected a block count B or parts per axis k,l,m (positive integers), not '" +
                          text + "'");
  };
  std::size_t at = 0;
  while (true) {
    const std::size_t end = std::min(text.find(',', at), text.size());
    int v = 0;
    const char* first = text.data() + at;
    const char* last = text.data() + end;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (first == last || ec != std::errc{} || ptr != last) throw bad();
    numbers.push_back(v);
    if (end == text.size()) break;
    at = end + 1;
  }
  if (numbers.size() == 1) {
    if (numbers[0] < 1)
      throw InputError("", "--blocks",
                       "the block count must be 1 or more, not " + std::to_string(numbers[0]));
    spec.count = numbers[0];
  } else if (numbers.size() == 3) {
    for (int v : numbers)
      if (v < 1) throw InputError("", "--blocks", "every part count must be 1 or more, not '" + text + "'");
    spec.parts = {numbers[0], numbers[1], numbers[2]};
  } else {
    throw bad();
  }
  return spec;
}

struct BlockRun::Impl {
  const World* world = nullptr;  // null: one process
  BlockSpec spec;
  BlockFault fault;
  std::optional<BoundaryClassifier> classifier;  // set by check_facets
  // After a run (rank 0):
  BlockDecomposition decomposition;
  std::vector<BlockRankFigures> figures;
  std::optional<PartCheck> facets;
  PartCheck seams;  // the pooled seam and step facet groups alone
  std::uint64_t seam_facets = 0, step_facets = 0, groups = 0, groups_on_root = 0;

  bool launched() const { return world && world->launched(); }
  void run(const TimeSeries& series, const ExtractTables& tables, const ExtractOptions& options,
           const ExtractSink& sink, ExtractStats* stats_out);
};

BlockRun::BlockRun(const World* world, BlockSpec spec, BlockFault fault)
    : impl_(std::make_shared<Impl>()) {
  impl_->world = world;
  impl_->spec = spec;
  impl_->fault = fault;
}
BlockRun::~BlockRun() = default;

PieceSource BlockRun::source() {
  auto impl = impl_;
  return [impl](const TimeSeries& series, const ExtractTables& tables, const ExtractOptions& options,
                const ExtractSink& sink, ExtractStats* stats) {
    impl->run(series, tables, options, sink, stats);
  };
}

void BlockRun::check_facets(const VolumeContext& context) {
  impl_->classifier.emplace(context.grid, context.first_step, context.last_step, context.alpha,
                            context.beta);
}

bool BlockRun::distributed() const { return impl_->launched(); }

void BlockRun::Impl::run(const TimeSeries& series, const ExtractTables& tables,
                         const ExtractOptions& options, const ExtractSink& sink,
                         ExtractStats* stats_out) {
  const auto wall = Clock::now();
  const int rank = launched() ? world->rank() : 0, ranks = launched() ? world->size() : 1;
  const bool checking = classifier.has_value();
  BlockRankFigures mine;
  std::size_t first = 0, pairs = 0, block_count = 1;
  std::int64_t grid_nodes = 0;
  // Item i = (pair - first) B + block; rank r's items are [lo(r), lo(r + 1)).
  std::uint64_t items = 0;
  auto lo = [&](int r) { return static_cast<std::uint64_t>(r) * items / static_cast<std::uint64_t>(ranks); };
  auto owner = [&](std::uint64_t item) {
    int r = static_cast<int>(item * static_cast<std::uint64_t>(ranks) / std::max<std::uint64_t>(items, 1));
    while (r + 1 < ranks && lo(r + 1) <= item) ++r;
    while (r > 0 && lo(r) > item) --r;
    return r;
  };
  auto item_of = [&](std::size_t step, std::size_t block) {
    return static_cast<std::uint64_t>((step - first) * block_count + block);
  };
  // Whether a group is pooled where its items were extracted (one rank holds all of them).
  auto local_s = [&](std::size_t k) { return owner(item_of(k, 0)) == owner(item_of(k, block_count - 1)); };
  auto local_t = [&](std::size_t k) { return owner(item_of(k - 1, 0)) == owner(item_of(k, block_count - 1)); };

  // The rank's side: each pair's two steps read once and handed to its blocks through a series
  // whose loaders return them (the block extractions read whole steps, spatial_blocks.hpp).
  std::size_t loaded_step = std::size_t(-1);
  std::shared_ptr<const std::vector<double>> values0, values1;
  auto load_pair = [&](std::size_t k) {
    if (loaded_step == k) return;
    const auto t = Clock::now();
    if (values1 && loaded_step + 1 == k) values0 = values1;
    else values0 = std::make_shared<const std::vector<double>>(series.values(k));
    values1 = std::make_shared<const std::vector<double>>(series.values(k + 1));
    loaded_step = k;
    mine.stats.load_seconds += since(t);
  };
  std::vector<std::vector<SeamFacet>> local_seam;                    // S(k) of the current pair
  std::map<std::size_t, std::vector<std::vector<SeamFacet>>> local_step;  // T(k), by k
  auto process = [&](std::size_t k, std::size_t b) {
    load_pair(k);
    std::vector<TimeStep> steps;
    steps.reserve(series.step_count());
    for (std::size_t i = 0; i < series.step_count(); ++i) steps.push_back(series.step(i));
    steps[k].load = [v = values0] { return *v; };
    steps[k + 1].load = [v = values1] { return *v; };
    TimeSeries pair_series(series.grid_ptr(), std::move(steps), series.array_name());
    pair_series.set_allow_nonfinite(true);  // checked when read above
    ExtractOptions o = options;
    o.first_step = k;
    o.last_step = k + 1;
    const SpatialBlock& block = decomposition.blocks[b];
    o.cells = block.cells;
    ItemRecord r;
    r.step = k;
    r.block = b;
    ExtractStats st;
    const auto t = Clock::now();
    r.mesh = extract_interval_volume(pair_series, tables, o, &st);
    mine.extract_seconds += since(t);
    mine.stats.cells_visited += st.cells_visited;
    mine.stats.cells_trivial += st.cells_trivial;
    mine.stats.cells_crossed += st.cells_crossed;
    mine.stats.cells_flipped += st.cells_flipped;
    mine.stats.cells_folded += st.cells_folded;
    mine.stats.cells_degenerate += st.cells_degenerate;
    mine.stats.simplices += st.simplices;
    mine.stats.vertices += st.vertices;
    mine.stats.distinct_cases = std::max(mine.stats.distinct_cases, st.distinct_cases);
    mine.stats.lookups += st.lookups;
    mine.stats.hits += st.hits;
    mine.stats.misses += st.misses;
    mine.stats.miss_seconds += st.miss_seconds;
    mine.stats.load_seconds += st.load_seconds;
    mine.stats.scan_seconds += st.scan_seconds;
    mine.stats.lookup_seconds += st.lookup_seconds;
    mine.stats.emit_seconds += st.emit_seconds;
    mine.stats.merge_seconds += st.merge_seconds;
    if (fault.rename_seam_crossing && k == first && b + 1 == block_count)
      rename_seam_crossing(r.mesh, block, grid_nodes);
    if (!checking) return r;
    const auto t_check = Clock::now();
    r.checked = true;
    BlockFacetCheck c = check_block_facets(r.mesh, decomposition, static_cast<int>(b), *classifier,
                                           /*defer_step_faces=*/true);
    r.block_check = {std::move(c.check), c.counts};
    std::vector<SeamFacet> seam, step_at_k, step_after;
    for (const SeamFacet& f : c.seam)
      (f.plane == 6 ? step_at_k : f.plane == 7 ? step_after : seam).push_back(f);
    mine.seam_facets += seam.size();
    mine.step_facets += step_at_k.size() + step_after.size();
    auto route = [&](std::vector<SeamFacet>& list, bool local, std::vector<std::vector<SeamFacet>>& pool_of) {
      if (list.empty()) return;
      if (local) {
        mine.seam_pooled_here += list.size();
        pool_of.push_back(std::move(list));
      } else {
        mine.seam_sent += list.size();
        r.to_root.insert(r.to_root.end(), list.begin(), list.end());
      }
    };
    route(seam, local_s(k), local_seam);
    if (!step_at_k.empty()) route(step_at_k, local_t(k), local_step[k]);
    if (!step_after.empty()) route(step_after, local_t(k + 1), local_step[k + 1]);
    mine.seam_bytes_sent += r.to_root.size() * kSeamFacetWireBytes;
    if (b + 1 == block_count) {  // this rank ends pair k: its complete groups are judged here
      if (k > first && local_t(k)) {
        r.groups.push_back({k, 0, pool(local_step[k], *classifier)});
      }
      local_step.erase(k);
      if (local_s(k)) r.groups.push_back({k, 1, pool(local_seam, *classifier)});
      local_seam.clear();
    }
    mine.check_seconds += since(t_check);
    return r;
  };

  // Phase 1 (under a launcher): every rank extracts its items into its spool; failures agreed.
  std::optional<Spool> spool;
  std::uint64_t my_first = 0, my_last = 0;
  auto set_up = [&] {
    check_extract_options(series, options);
    first = options.first_step;
    const std::size_t last = std::min(options.last_step, series.step_count() - 1);
    pairs = last - first;
    if (spec.count > cell_count(series.grid()))
      throw InputError("", "--blocks",
                       "the grid has " + std::to_string(cell_count(series.grid())) +
                           " cells, fewer than " + std::to_string(spec.count) + " blocks");
    try {
      decomposition = spec.count ? split_into_blocks(series.grid(), spec.count)
                                 : split_into_blocks(series.grid(), spec.parts);
    } catch (const InputError& e) {
      if (!spec.count) throw;
      const std::array<int, 3> p = block_parts(series.grid(), spec.count);
      throw InputError("", "--blocks",
                       std::to_string(spec.count) + " blocks are split " + std::to_string(p[0]) +
                           "," + std::to_string(p[1]) + "," + std::to_string(p[2]) +
                           " per axis, and " + e.detail() + "; give the parts per axis as k,l,m");
    }
    block_count = decomposition.blocks.size();
    grid_nodes = decomposition.grid_nodes;
    items = static_cast<std::uint64_t>(pairs * block_count);
    my_first = lo(rank);
    my_last = lo(rank + 1);
    mine.first_item = my_first;
    mine.last_item = my_last;
  };
  if (launched()) {
    int code = kExitOk;
    std::string error_line;
    try {
      set_up();
      spool.emplace();
      for (std::uint64_t i = my_first; i < my_last; ++i) {
        const std::size_t k = first + static_cast<std::size_t>(i / block_count);
        spool->write(pack_item(process(k, static_cast<std::size_t>(i % block_count))));
      }
      mine.spool_bytes = spool->bytes();
      spool->rewind();
    } catch (const std::exception&) {
      Failure f = failure_of(std::current_exception());
      code = f.code;
      error_line = std::move(f.line);
    }
    const World::Agreement agreed = world->agree(code, error_line, false);
    if (agreed.code != kExitOk || agreed.final_seen) throw ReportedFailure{agreed.code, agreed.final_seen};
  } else {
    set_up();
  }
  const auto t_hand_over = Clock::now();
  if (my_last > my_first) {
    const std::size_t k0 = first + static_cast<std::size_t>(my_first / block_count);
    const std::size_t k1 = first + static_cast<std::size_t>((my_last - 1) / block_count);
    mine.pairs = k1 - k0 + 1;
  }

  // The other ranks: hand the items over on rank 0's request.
  if (rank != 0) {
    for (std::uint64_t i = my_first; i < my_last; ++i) {
      if (world->receive(0, kTagItemControl).at(0) != kGo) throw RankDone{};
      std::vector<std::uint8_t> record = spool->read();
      mine.bytes_sent += record.size();
      Packer p;
      p.bytes = std::move(record);
      if (i + 1 == my_last) {
        mine.hand_over_seconds = since(t_hand_over);
        p.put(mine);
      }
      world->send(0, kTagItem, p.bytes);
    }
    throw RankDone{};
  }

  // Rank 0: the items in order, joined pair by pair; the groups split over ranks pooled here.
  figures.assign(static_cast<std::size_t>(ranks), BlockRankFigures{});
  std::vector<std::uint64_t> remaining(static_cast<std::size_t>(ranks), 0);
  for (int r = 1; r < ranks; ++r) remaining[static_cast<std::size_t>(r)] = lo(r + 1) - lo(r);
  BlockJoiner joiner(grid_nodes);
  std::vector<PartCheck> block_checks(block_count);
  for (PartCheck& c : block_checks) c.check.name = "facets";
  std::vector<GroupResult> group_results;
  std::map<std::size_t, std::vector<std::vector<SeamFacet>>> root_step;
  std::uint64_t vertices = 0;
  std::vector<double> piece_values0, piece_values1;
  std::size_t piece_values1_step = std::size_t(-1);
  try {
    std::vector<ItemRecord> pair_items(block_count);
    for (std::size_t p = 0; p < pairs; ++p) {
      const std::size_t k = first + p;
      std::vector<std::vector<SeamFacet>> root_seam;
      for (std::size_t b = 0; b < block_count; ++b) {
        const std::uint64_t item = item_of(k, b);
        const int from = owner(item);
        ItemRecord& r = pair_items[b];
        if (!launched()) {
          r = process(k, b);
        } else if (from == 0) {
          const std::vector<std::uint8_t> record = spool->read();
          Unpacker u{record};
          r = unpack_item(u);
        } else {
          world->send(from, kTagItemControl, {kGo});
          const std::vector<std::uint8_t> record = world->receive(from, kTagItem);
          mine.bytes_received += record.size();
          Unpacker u{record};
          r = unpack_item(u);
          if (--remaining[static_cast<std::size_t>(from)] == 0)
            figures[static_cast<std::size_t>(from)] = u.get<BlockRankFigures>();
        }
        if (r.checked) {
          add_part(block_checks[b], r.block_check);
          for (GroupResult& g : r.groups) group_results.push_back(std::move(g));
          std::vector<SeamFacet> seam, step_at_k, step_after;
          for (const SeamFacet& f : r.to_root)
            (f.plane == 6 ? step_at_k : f.plane == 7 ? step_after : seam).push_back(f);
          if (!seam.empty()) root_seam.push_back(std::move(seam));
          if (!step_at_k.empty()) root_step[k].push_back(std::move(step_at_k));
          if (!step_after.empty()) root_step[k + 1].push_back(std::move(step_after));
        }
      }
      if (checking) {
        if (k > first && !local_t(k)) {
          group_results.push_back({k, 0, pool(root_step[k], *classifier)});
          ++groups_on_root;
        }
        root_step.erase(k);
        if (!local_s(k)) {
          group_results.push_back({k, 1, pool(root_seam, *classifier)});
          ++groups_on_root;
        }
      }
      std::vector<const SimplexMesh4*> meshes;
      for (const ItemRecord& r : pair_items) meshes.push_back(&r.mesh);
      ExtractedPiece& piece = joiner.add(k, meshes);
      vertices += piece.mesh.points.size();
      if (!launched()) {  // the values the blocks were extracted from
        piece.values0 = *values0;
        piece.values1 = *values1;
      } else {  // rank 0 reads the pair's steps (the items do not carry node values)
        if (piece_values1_step == k) piece_values0 = std::move(piece_values1);
        else piece_values0 = series.values(k);
        piece_values1 = series.values(k + 1);
        piece_values1_step = k + 1;
        piece.values0 = piece_values0;
        piece.values1 = piece_values1;
      }
      sink(piece);
    }
  } catch (...) {
    for (int r = 1; r < ranks; ++r)
      if (remaining[static_cast<std::size_t>(r)] > 0) world->send(r, kTagItemControl, {kStop});
    throw;
  }
  mine.hand_over_seconds = since(t_hand_over);
  figures[0] = mine;

  if (checking) {
    std::sort(group_results.begin(), group_results.end(),
              [](const GroupResult& a, const GroupResult& b) {
                return std::pair(a.step, a.kind) < std::pair(b.step, b.kind);
              });
    seams = PartCheck{};
    seams.check.name = "facets";
    for (const GroupResult& g : group_results) add_part(seams, g.result);
    std::vector<BlockFacetCheck> parts(block_count);
    for (std::size_t b = 0; b < block_count; ++b) {
      parts[b].check = block_checks[b].check;
      parts[b].counts = block_checks[b].counts;
    }
    PartCheck merged;
    merged.check = merge_block_facet_checks(parts, seams.check, seams.counts, &merged.counts);
    facets = std::move(merged);
    groups = group_results.size();
  }
  ExtractStats summed;
  seam_facets = step_facets = 0;
  for (const BlockRankFigures& f : figures) {
    add_extraction_work(summed, f.stats);
    seam_facets += f.seam_facets;
    step_facets += f.step_facets;
  }
  summed.step_pairs = pairs;
  summed.vertices = vertices;  // the joined points (each block counts the seam points again)
  summed.total_seconds = since(wall);
  if (stats_out) *stats_out = summed;
}

void BlockRun::put_facet_check(ConsistencyReport& report) const {
  if (!impl_->facets) throw std::logic_error("BlockRun: no facet check was run");
  report.checks.insert(report.checks.begin(), impl_->facets->check);
  report.facets = impl_->facets->counts;
}

nlohmann::json BlockRun::blocks_json() const {
  const Impl& m = *impl_;
  const BlockDecomposition& d = m.decomposition;
  nlohmann::json j = {
      {"blocks", d.blocks.size()},
      {"parts", d.parts},
      {"split", d.grid_kind == GridKind::Tetrahedral
                    ? "tetrahedra in runs along the longest axis (spatial_blocks.hpp)"
                    : "product split of the cell box, neighbours sharing one layer of nodes"},
      {"facet_check", m.facets.has_value()}};
  if (m.facets) {
    j["seam_facets"] = m.seam_facets;
    j["seam_bytes"] = m.seam_facets * kSeamFacetWireBytes;
    j["step_facets"] = m.step_facets;
    j["facet_groups"] = m.groups;
    j["facet_groups_pooled_on_rank_0"] = m.groups_on_root;
    // The pooled groups' own verdict (a crack at a seam shows here whatever the blocks found).
    j["seam_check"] = {{"passed", m.seams.check.passed},
                       {"failures", m.seams.check.failures},
                       {"facets", m.seams.counts.facets},
                       {"interior", m.seams.counts.interior},
                       {"cracks", m.seams.counts.unmatched},
                       {"worst", m.seams.check.worst}};
  }
  return j;
}

nlohmann::json BlockRun::ranks_json() const {
  nlohmann::json per_rank = nlohmann::json::array();
  std::uint64_t lookups = 0, hits = 0, sent = 0, seam_sent = 0;
  for (std::size_t r = 0; r < impl_->figures.size(); ++r) {
    const BlockRankFigures& f = impl_->figures[r];
    lookups += f.stats.lookups;
    hits += f.stats.hits;
    sent += f.bytes_sent;
    seam_sent += f.seam_bytes_sent;
    per_rank.push_back(
        {{"rank", r},
         {"items", {f.first_item, f.last_item}},
         {"pairs", f.pairs},
         {"simplices", f.stats.simplices},
         {"cache", {{"lookups", f.stats.lookups},
                    {"hits", f.stats.hits},
                    {"misses", f.stats.misses},
                    {"hit_rate", f.stats.lookups ? double(f.stats.hits) / double(f.stats.lookups) : 0.0},
                    {"distinct_cases", f.stats.distinct_cases}}},
         {"facets", {{"seam", f.seam_facets},
                     {"step", f.step_facets},
                     {"pooled_here", f.seam_pooled_here},
                     {"sent_to_rank_0", f.seam_sent}}},
         {"bytes", {{"spooled", f.spool_bytes},
                    {"sent", f.bytes_sent},
                    {"received", f.bytes_received},
                    {"seam_facets_sent", f.seam_bytes_sent}}},
         {"seconds", {{"extract", f.extract_seconds},
                      {"facet_check", f.check_seconds},
                      {"hand_over", f.hand_over_seconds}}}});
  }
  return {{"ranks", impl_->figures.size()},
          {"split",
           "(step pair, block) items, pair-major: rank r of R takes items [r N / R, (r + 1) N / R)"},
          {"cache_hit_rate_summed", lookups ? double(hits) / double(lookups) : 0.0},
          {"bytes_sent_summed", sent},
          {"seam_bytes_sent_summed", seam_sent},
          {"per_rank", per_rank}};
}

std::shared_ptr<BlockRun> block_run(const Context& ctx, const std::string& spec, BlockFault fault) {
  if (spec.empty()) return nullptr;
  return std::make_shared<BlockRun>(ctx.world, parse_block_spec(spec), fault);
}

}  // namespace tviv::cli

// The whole-volume checks, one step pair at a time (consistency_stream.hpp). The counting rules
// are those of check_facets, check_simplex_orientations and check_total_volume; what is new is
// only where each facet is counted.
#include "tviv/validate/consistency_stream.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "tviv/core/error.hpp"
#include "facet_certificate.hpp"
#include "orientation_certified.hpp"
#include "tviv/geometry/boundary.hpp"

namespace tviv {

namespace {

// A facet occurrence held across pairs: global point indices (its vertices' keys and values are
// looked up in the pair that counts it, where all its vertices are present).
struct Occurrence {
  std::array<std::uint64_t, 4> v;  // global point indices, ascending
  std::uint64_t simplex;           // global simplex index
  std::int64_t cell;
  std::int8_t sign;
  friend bool operator<(const Occurrence& a, const Occurrence& b) {
    return a.v != b.v ? a.v < b.v : a.simplex < b.simplex;
  }
};

std::string facet_text(const std::array<std::uint64_t, 4>& v, const std::array<VertexKey, 4>& keys,
                       std::uint64_t simplex) {
  std::ostringstream os;
  os << "facet (";
  for (int i = 0; i < 4; ++i) {
    const VertexKey& k = keys[i];
    os << (i ? ", " : "") << v[i] << ":";
    if (k.is_node()) os << "node " << k.a;
    else os << "edge " << k.a << "-" << k.b << (k.level ? " beta" : " alpha");
  }
  os << ") of simplex " << simplex;
  return os.str();
}

}  // namespace

struct StreamingConsistency::Impl {
  VolumeContext ctx;
  ValidateOptions options;
  BoundaryClassifier classifier;
  SpaceTimeNode nodes = 0;

  // The previous pair's points on its later step (the only ones the next pair refers to).
  std::vector<std::uint64_t> carry_ids;
  SimplexMesh4 carry;
  // The previous pair's facets in its later step, when that step is inside the volume.
  std::vector<Occurrence> pending;
  std::uint64_t simplices = 0, points = 0;
  // The first and the last pair as meshes of their own, for the slice and TetGen checks at the
  // volume's first and last step (no other pair reaches those steps).
  SimplexMesh4 first_pair, last_pair;
  bool keep_ends = false;
  bool has_first = false, has_last = false;

  // Blocks of pairs (start_after, partial, finish_blocks): whether a pair counts (the pair
  // before a block does not), where the block starts, and where its volumes go.
  bool counting = true;
  std::uint64_t block_first_simplex = 0, block_first_point = 0;
  std::function<void(std::span<const double>)> volume_sink;

  // facets
  ConsistencyCheck facets;
  FacetCounts facet_counts;
  int worst_rank = 0;
  // orientations
  VolumeCounts volume_counts;
  std::uint64_t orientation_failures = 0;
  std::string orientation_worst;
  std::int64_t orientation_worst_simplex = -1, orientation_worst_cell = -1;
  double orientation_worst_value = 0.0;
  double total = 0.0;  // summed in global simplex order, as total_volume4 does

  // Per-pair buffers, kept from pair to pair: made anew, each pair's vectors (above glibc's
  // mmap threshold) were mapped and faulted in again every pair, which cost the checks about
  // 0.04 of the extraction's CPU time on 64^3 x 99; kept, they add about one pair to the
  // streamed peak (test_apps_memory, 32^3: +2-3 MB of 75-86 MB; bench/RESULTS.md, session 6).
  SimplexMesh4 pair_buffer;
  std::vector<std::uint32_t> carry_buffer;
  std::vector<std::int8_t> sign_buffer;
  std::vector<double> volume_buffer;

  // The facet certificate, unless the check is exhaustive.
  std::unique_ptr<detail::FacetCertificate> certificate;
  const TimeSeries* series = nullptr;

  Impl(const VolumeContext& c, const ValidateOptions& o, const FacetCheckForm& form)
      : ctx(c),
        options(o),
        classifier(c.grid, c.first_step, c.last_step, c.alpha, c.beta),
        nodes(static_cast<SpaceTimeNode>(node_count(*c.grid))),
        keep_ends(o.tetgen || (o.table3 && o.series)),
        series(form.series) {
    facets.name = "facets";
    facets.worst_kind = "simplex";
    if (o.facets && form.table && !form.exhaustive)
      certificate = std::make_unique<detail::FacetCertificate>(ctx, classifier, *form.table);
  }

  bool on_step(const VertexKey& k, std::size_t s) const {
    const SpaceTimeNode lo = static_cast<SpaceTimeNode>(s) * nodes, hi = lo + nodes;
    return k.a >= lo && k.a < hi && k.b >= lo && k.b < hi;
  }

  // The first occurrence of an offending facet: its global vertices, their keys, its simplex.
  struct First {
    std::array<std::uint64_t, 4> v;
    std::uint64_t simplex;
    std::int64_t cell;
  };

  void offend(int rank, const First& f, const std::array<VertexKey, 4>& keys,
              const std::string& what) {
    ++facets.failures;
    if (rank > worst_rank ||
        (rank == worst_rank && static_cast<std::int64_t>(f.simplex) < facets.worst_index)) {
      worst_rank = rank;
      facets.worst = what + ": " + facet_text(f.v, keys, f.simplex);
      facets.worst_index = static_cast<std::int64_t>(f.simplex);
      facets.worst_cell = f.cell;
    }
  }

  // One facet used `uses` times (signs of its first two occurrences, keys and values of its
  // vertices), as check_facets counts it; `first()` describes the first occurrence.
  template <class FirstFn>
  void count_group(std::size_t uses, std::int8_t sign0, std::int8_t sign1,
                   const std::array<VertexKey, 4>& keys, const std::array<double, 4>& values,
                   const FirstFn& first) {
    FacetCounts& n = facet_counts;
    ++n.facets;
    if (uses > 2) {
      ++n.overshared;
      offend(3, first(), keys, "used by " + std::to_string(uses) + " simplices");
    } else if (uses == 2) {
      ++n.interior;
      if (sign0 == sign1) {
        ++n.same_orientation;
        offend(1, first(), keys, "shared with the same orientation");
      }
    } else {
      const std::uint32_t kinds = classifier.facet_kinds(keys, values);
      if (!count_boundary_facet(n, kinds)) {
        offend(2, first(), keys, "used once but on no boundary (a crack)");
      }
    }
  }

  // Held occurrences, counted in the pair `local` (which has all their vertices).
  template <class ToLocal>
  void count_held(std::vector<Occurrence>& occ, const SimplexMesh4& local, const ToLocal& to_local) {
    std::sort(occ.begin(), occ.end());
    std::array<VertexKey, 4> keys;
    std::array<double, 4> values;
    for (std::size_t i = 0; i < occ.size();) {
      std::size_t j = i + 1;
      while (j < occ.size() && occ[j].v == occ[i].v) ++j;
      for (int v = 0; v < 4; ++v) {
        const std::uint32_t l = to_local(static_cast<std::uint32_t>(occ[i].v[v]));
        keys[v] = local.keys[l];
        values[v] = local.values[l];
      }
      count_group(j - i, occ[i].sign, j - i > 1 ? occ[i + 1].sign : 0, keys, values,
                  [&] { return First{occ[i].v, occ[i].simplex, occ[i].cell}; });
      i = j;
    }
  }

  void add(const ExtractedPiece& piece) {
    const SimplexMesh4& m = piece.mesh;
    const std::size_t k = piece.step;
    if (piece.first_point != points)
      throw std::logic_error("StreamingConsistency: pieces out of order");
    // The pair as one mesh: the carried points first, then the pair's own. Both runs are in
    // ascending global order, so local order = global order: facets sort and orient as in the
    // whole volume.
    // Built in a buffer kept from pair to pair (see pair_buffer).
    SimplexMesh4& local = pair_buffer;
    local.origin = m.origin;
    auto join = [](auto& out, const auto& a, const auto& b) {
      out.reserve(a.size() + b.size());
      out.assign(a.begin(), a.end());
      out.insert(out.end(), b.begin(), b.end());
    };
    join(local.points, carry.points, m.points);
    join(local.keys, carry.keys, m.keys);
    join(local.values, carry.values, m.values);
    local.simplex_cell.assign(m.simplex_cell.begin(), m.simplex_cell.end());
    // Carried points by global index (they are all points of the previous pair: a dense map).
    const std::uint64_t carry_base = carry_ids.empty() ? piece.first_point : carry_ids.front();
    std::vector<std::uint32_t>& carry_local = carry_buffer;
    carry_local.assign(piece.first_point - carry_base, ~std::uint32_t{0});
    for (std::size_t i = 0; i < carry_ids.size(); ++i)
      carry_local[carry_ids[i] - carry_base] = static_cast<std::uint32_t>(i);
    auto to_local = [&](std::uint32_t g) -> std::uint32_t {
      if (g >= piece.first_point)
        return static_cast<std::uint32_t>(carry_ids.size() + (g - piece.first_point));
      if (g < carry_base || carry_local[g - carry_base] == ~std::uint32_t{0})
        throw std::logic_error("StreamingConsistency: a simplex refers to a point of an older pair");
      return carry_local[g - carry_base];
    };
    local.simplices.resize(m.simplices.size());
    for (std::size_t i = 0; i < m.simplices.size(); ++i) {
      const auto& s = m.simplices[i];
      local.simplices[i] = {to_local(s[0]), to_local(s[1]), to_local(s[2]), to_local(s[3]), to_local(s[4])};
    }

    // What the certificate proves about each simplex's orientation at the table's positions
    // (orientation_certified.hpp); left empty when nobody asks, or nobody proves it.
    std::vector<std::int8_t>& table_sign = sign_buffer;
    table_sign.clear();
    if (options.facets && certificate && options.orientations) table_sign.resize(local.simplices.size());
    if (options.facets && certificate) {
      std::vector<double> v0, v1;
      std::span<const double> s0 = piece.values0, s1 = piece.values1;
      if (s0.empty() || s1.empty()) {
        if (!series) throw std::logic_error("StreamingConsistency: the certificate needs the step values");
        v0 = series->values(k);
        v1 = series->values(k + 1);
        s0 = v0;
        s1 = v1;
      }
      certificate->add(k, local, simplices, s0, s1, table_sign);
    } else if (options.facets) {
      // Facets in a time step this pair shares with a neighbour are held (as occurrences with
      // global indices); all others are counted straight from the sorted local records.
      const bool start_inside = k > ctx.first_step, end_inside = k + 1 < ctx.last_step;
      std::vector<std::uint64_t> global(local.points.size());
      std::copy(carry_ids.begin(), carry_ids.end(), global.begin());
      for (std::size_t i = 0; i < m.points.size(); ++i) global[carry_ids.size() + i] = piece.first_point + i;
      std::vector<Occurrence> at_start, at_end;
      const std::vector<FacetRecord> records = sorted_facets(local);
      auto global_of = [&](const FacetRecord& f) {
        return std::array<std::uint64_t, 4>{global[f.v[0]], global[f.v[1]], global[f.v[2]],
                                            global[f.v[3]]};
      };
      auto cell_of = [&](const FacetRecord& f) {
        return f.simplex < local.simplex_cell.size()
                   ? static_cast<std::int64_t>(local.simplex_cell[f.simplex])
                   : std::int64_t{-1};
      };
      auto occurrence = [&](const FacetRecord& f) {
        return Occurrence{global_of(f), simplices + f.simplex, cell_of(f), f.sign};
      };
      std::array<VertexKey, 4> keys;
      std::array<double, 4> values;
      for (std::size_t i = 0; i < records.size();) {
        std::size_t j = i + 1;
        while (j < records.size() && records[j].v == records[i].v) ++j;
        for (int v = 0; v < 4; ++v) {
          keys[v] = local.keys[records[i].v[v]];
          values[v] = local.values[records[i].v[v]];
        }
        auto on = [&](std::size_t step) {
          return std::all_of(keys.begin(), keys.end(), [&](const VertexKey& key) { return on_step(key, step); });
        };
        if (start_inside && on(k)) {
          for (std::size_t r = i; r < j; ++r) at_start.push_back(occurrence(records[r]));
        } else if (end_inside && on(k + 1)) {
          for (std::size_t r = i; r < j; ++r) at_end.push_back(occurrence(records[r]));
        } else {
          count_group(j - i, records[i].sign, j - i > 1 ? records[i + 1].sign : 0, keys, values, [&] {
            return First{global_of(records[i]), simplices + records[i].simplex, cell_of(records[i])};
          });
        }
        i = j;
      }
      at_start.insert(at_start.end(), pending.begin(), pending.end());
      count_held(at_start, local, to_local);
      pending = std::move(at_end);
    }

    // Each simplex's 4-volume, computed once: by the orientation check when it runs.
    std::vector<double>& volumes = volume_buffer;
    volumes.resize(local.simplices.size());
    if (options.orientations) {
      // Per simplex, as the whole-volume check (its predicates filter first, in parallel), but
      // for what the certificate has proved.
      VolumeCounts n;
      ConsistencyCheck c = detail::check_simplex_orientations_certified(local, ctx, &n, table_sign, volumes);
      volume_counts.positive += n.positive;
      volume_counts.inverted += n.inverted;
      volume_counts.zero += n.zero;
      volume_counts.zero_forced += n.zero_forced;
      volume_counts.wrong += n.wrong;
      volume_counts.vertical += n.vertical;
      volume_counts.vertical_undecided += n.vertical_undecided;
      // The whole-volume worst: the first unforced zero-volume simplex if any, else the most
      // inverted one (the first of equals).
      if (c.worst_index >= 0) {
        const std::int64_t s = static_cast<std::int64_t>(simplices) + c.worst_index;
        if (c.failures > 0 && orientation_failures == 0) {
          orientation_worst = c.worst;
          orientation_worst_simplex = s;
          orientation_worst_cell = c.worst_cell;
          orientation_worst_value = 0;
        } else if (c.failures == 0 && orientation_failures == 0 &&
                   (orientation_worst_simplex < 0 || c.worst_value < orientation_worst_value)) {
          orientation_worst = "most inverted simplex " + std::to_string(s) + " (signed 4-volume " +
                              std::to_string(c.worst_value) + ")";
          orientation_worst_simplex = s;
          orientation_worst_cell = c.worst_cell;
          orientation_worst_value = c.worst_value;
        }
      }
      orientation_failures += c.failures;
    }
    if (keep_ends && counting && k == ctx.first_step) {
      first_pair = local;
      has_first = true;
    }
    if (keep_ends && counting && k + 1 == ctx.last_step) {
      last_pair = local;
      has_last = true;
    }
    // The volumes in parallel, their sum in global simplex order (bit-identical to the serial sum).
    if (!options.orientations) {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, volumes.size(), 4096), [&](const auto& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
          const auto& s = local.simplices[i];
          volumes[i] = simplex_volume4(local.points[s[0]], local.points[s[1]], local.points[s[2]],
                                       local.points[s[3]], local.points[s[4]]);
        }
      });
    }
    if (counting && volume_sink) volume_sink(volumes);
    else if (counting)
      for (const double v : volumes) total += v;

    // Carry this pair's points on its later step.
    carry.points.clear();
    carry.keys.clear();
    carry.values.clear();
    carry_ids.clear();
    const SpaceTimeNode later = static_cast<SpaceTimeNode>(k + 1) * nodes;
    for (std::size_t i = 0; i < m.points.size(); ++i)
      if (m.keys[i].a >= later) {
        carry_ids.push_back(piece.first_point + i);
        carry.points.push_back(m.points[i]);
        carry.keys.push_back(m.keys[i]);
        carry.values.push_back(m.values[i]);
      }
    simplices += m.simplices.size();
    points += m.points.size();
  }

  // The counts and worst offenders gathered so far, forgotten (what the next pair needs from
  // the previous one is kept).
  void forget_findings() {
    facet_counts = {};
    facets = ConsistencyCheck{};
    facets.name = "facets";
    facets.worst_kind = "simplex";
    worst_rank = 0;
    volume_counts = {};
    orientation_failures = 0;
    orientation_worst.clear();
    orientation_worst_simplex = orientation_worst_cell = -1;
    orientation_worst_value = 0;
    total = 0;
    if (certificate) certificate->forget_findings();
  }

  void start_after(const ExtractedPiece& previous, std::uint64_t first_simplex,
                   const SimplexMesh4& carried, std::span<const std::uint64_t> carried_ids) {
    if (simplices != 0 || points != 0)
      throw std::logic_error("StreamingConsistency: start_after after the first piece");
    if (carried_ids.size() != carried.points.size() || carried.keys.size() != carried.points.size() ||
        carried.values.size() != carried.points.size())
      throw std::logic_error("StreamingConsistency: start_after needs the carried points' keys and values");
    // The carried points in ascending global order (local order = global order, as add keeps it).
    std::vector<std::size_t> order(carried_ids.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return carried_ids[x] < carried_ids[y]; });
    carry = SimplexMesh4{};
    carry_ids.clear();
    for (const std::size_t i : order) {
      carry_ids.push_back(carried_ids[i]);
      carry.points.push_back(carried.points[i]);
      carry.keys.push_back(carried.keys[i]);
      carry.values.push_back(carried.values[i]);
    }
    simplices = first_simplex;
    points = previous.first_point;
    counting = false;
    add(previous);
    counting = true;
    forget_findings();
    block_first_simplex = simplices;
    block_first_point = points;
  }

  StreamingPartial partial() {
    StreamingPartial p;
    p.simplices = simplices - block_first_simplex;
    p.points = points - block_first_point;
    if (certificate) {
      const detail::CertificateFindings f = certificate->findings();
      p.facet_counts = f.n;
      p.facet_failures = f.failures;
      p.facet_worst_rank = f.rank;
      p.facet_worst_cell = f.cell;
      p.facet_worst_simplex = f.simplex;
      p.facet_worst = f.what;
    } else {
      p.facet_counts = facet_counts;
      p.facet_failures = facets.failures;
      p.facet_worst_rank = worst_rank;
      p.facet_worst_cell = facets.worst_cell;
      p.facet_worst_simplex = facets.worst_index;
      p.facet_worst = facets.worst;
    }
    p.volume_counts = volume_counts;
    p.volume_counts.total = total;
    p.orientation_failures = orientation_failures;
    p.orientation_worst = orientation_worst;
    p.orientation_worst_simplex = orientation_worst_simplex;
    p.orientation_worst_cell = orientation_worst_cell;
    p.orientation_worst_value = orientation_worst_value;
    if (has_first) p.first_pair = first_pair;
    if (has_last) p.last_pair = last_pair;
    return p;
  }

  // A later block's findings after this object's, by the rules add() applies pair by pair.
  void merge(const StreamingPartial& p) {
    simplices += p.simplices;
    points += p.points;
    if (certificate) {
      certificate->merge_findings({p.facet_counts, p.facet_failures, p.facet_worst_rank,
                                   p.facet_worst_cell, p.facet_worst_simplex, p.facet_worst});
    } else {
      facet_counts += p.facet_counts;
      facets.failures += p.facet_failures;
      // offend()'s rule: the higher rank, then the smaller simplex (earlier blocks' are smaller).
      if (p.facet_worst_rank > worst_rank ||
          (p.facet_worst_rank == worst_rank && p.facet_worst_rank > 0 &&
           p.facet_worst_simplex < facets.worst_index)) {
        worst_rank = p.facet_worst_rank;
        facets.worst = p.facet_worst;
        facets.worst_index = p.facet_worst_simplex;
        facets.worst_cell = p.facet_worst_cell;
      }
    }
    const VolumeCounts& n = p.volume_counts;
    volume_counts.positive += n.positive;
    volume_counts.inverted += n.inverted;
    volume_counts.zero += n.zero;
    volume_counts.zero_forced += n.zero_forced;
    volume_counts.wrong += n.wrong;
    volume_counts.vertical += n.vertical;
    volume_counts.vertical_undecided += n.vertical_undecided;
    // add()'s rule: the first failing block's worst, else the most inverted (the first of equals).
    if (p.orientation_worst_simplex >= 0) {
      if (p.orientation_failures > 0 && orientation_failures == 0) {
        orientation_worst = p.orientation_worst;
        orientation_worst_simplex = p.orientation_worst_simplex;
        orientation_worst_cell = p.orientation_worst_cell;
        orientation_worst_value = 0;
      } else if (p.orientation_failures == 0 && orientation_failures == 0 &&
                 (orientation_worst_simplex < 0 || p.orientation_worst_value < orientation_worst_value)) {
        orientation_worst = p.orientation_worst;
        orientation_worst_simplex = p.orientation_worst_simplex;
        orientation_worst_cell = p.orientation_worst_cell;
        orientation_worst_value = p.orientation_worst_value;
      }
    }
    orientation_failures += p.orientation_failures;
    if (p.first_pair) {
      first_pair = *p.first_pair;
      has_first = true;
    }
    if (p.last_pair) {
      last_pair = *p.last_pair;
      has_last = true;
    }
  }

  ConsistencyReport finish_blocks(std::span<const StreamingPartial> blocks, double whole_total) {
    forget_findings();
    simplices = points = 0;
    has_first = has_last = false;
    first_pair = last_pair = SimplexMesh4{};
    for (const StreamingPartial& p : blocks) merge(p);
    total = whole_total;
    pending.clear();  // this object's own block's, paired by the next block
    return finish();
  }

  ConsistencyReport finish() {
    ConsistencyReport r;
    r.simplices = simplices;
    r.vertices = points;
    if (options.facets && certificate) {
      r.checks.push_back(certificate->finish(r.facets));
    } else if (options.facets) {
      // Facets are held only for a step inside the volume, which the next pair counts.
      if (!pending.empty())
        throw std::logic_error("StreamingConsistency: the pieces stop before the volume's last step");
      const FacetCounts& n = facet_counts;
      facets.checked = n.facets;
      facets.passed = facets.failures == 0;
      std::ostringstream d;
      d << n.facets << " facets: " << n.interior << " interior, boundary alpha " << n.on_alpha
        << ", beta " << n.on_beta << ", grid " << n.on_grid << ", t1 " << n.on_time_start
        << ", t2 " << n.on_time_end << "; cracks " << n.unmatched << ", overshared "
        << n.overshared << ", same-orientation pairs " << n.same_orientation;
      facets.detail = d.str();
      r.checks.push_back(facets);
      r.facets = n;
    }
    volume_counts.total = total;
    if (options.orientations) {
      ConsistencyCheck c;
      c.name = "orientations";
      c.worst_kind = "simplex";
      c.checked = simplices;
      c.failures = orientation_failures;
      c.passed = c.failures == 0;
      c.worst = orientation_worst;
      c.worst_index = orientation_worst_simplex;
      c.worst_cell = orientation_worst_cell;
      c.worst_value = orientation_worst_value;
      c.detail = orientation_detail(simplices, volume_counts);
      r.checks.push_back(c);
      r.volumes = volume_counts;
    }
    if (options.expected_volume) {
      // check_total_volume's rule on the total summed above.
      const auto box = grid_bounds(*ctx.grid);
      double domain = ctx.times.at(ctx.last_step) - ctx.times.at(ctx.first_step);
      for (int a = 0; a < 3; ++a) domain *= box[1][a] - box[0][a];
      const double expected = *options.expected_volume;
      ConsistencyCheck c;
      c.name = "volume";
      c.checked = simplices;
      const double error = std::abs(total - expected);
      const double tolerance = 1e-9 * std::max(std::abs(expected), domain);  // as check_total_volume
      c.passed = error <= tolerance;
      c.failures = c.passed ? 0 : 1;
      c.worst_value = error;
      std::ostringstream d;
      d.precision(17);
      d << "total 4-volume " << total << " vs " << options.expected_volume_what << " " << expected
        << " (error " << error << ", tolerance " << tolerance << ")";
      c.detail = d.str();
      if (!c.passed) c.worst = "total 4-volume differs from " + options.expected_volume_what;
      r.checks.push_back(c);
    }
    // As validate_interval_volume, on the only pair that reaches each end step. A worst
    // simplex or cell named by these checks is the pair's own index (they name none today).
    if (options.table3 && options.series) {
      r.checks.push_back(check_slice_at_step(first_pair, *options.series, ctx.first_step, ctx, *options.table3));
      r.checks.push_back(check_slice_at_step(last_pair, *options.series, ctx.last_step, ctx, *options.table3));
    }
    add_end_step_checks(r, first_pair, last_pair, ctx, classifier, options);
    return r;
  }
};

StreamingConsistency::StreamingConsistency(const VolumeContext& context,
                                           const ValidateOptions& options,
                                           const FacetCheckForm& form)
    : impl_(std::make_unique<Impl>(context, options, form)) {}

StreamingConsistency::~StreamingConsistency() = default;

void StreamingConsistency::add(const ExtractedPiece& piece) { impl_->add(piece); }

ConsistencyReport StreamingConsistency::finish() { return impl_->finish(); }

void StreamingConsistency::start_after(const ExtractedPiece& previous, std::uint64_t first_simplex,
                                       const SimplexMesh4& carried,
                                       std::span<const std::uint64_t> carried_ids) {
  impl_->start_after(previous, first_simplex, carried, carried_ids);
}

void StreamingConsistency::send_volumes_to(std::function<void(std::span<const double>)> sink) {
  impl_->volume_sink = std::move(sink);
}

StreamingPartial StreamingConsistency::partial() { return impl_->partial(); }

ConsistencyReport StreamingConsistency::finish_blocks(std::span<const StreamingPartial> blocks,
                                                      double total) {
  return impl_->finish_blocks(blocks, total);
}

}  // namespace tviv

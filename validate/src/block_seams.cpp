// The facet check over spatial blocks, seams paired across blocks (block_seams.hpp).
#include "tviv/validate/block_seams.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "tviv/core/error.hpp"

namespace tviv {

namespace {

constexpr int kStepFacePlane = 6;

// Sorts the four keys ascending; returns the parity of the permutation (+1 even, -1 odd).
int sort_keys_with_parity(std::array<VertexKey, 4>& k) {
  int parity = 1;
  for (int i = 1; i < 4; ++i)
    for (int j = i; j > 0 && k[j] < k[j - 1]; --j) {
      std::swap(k[j], k[j - 1]);
      parity = -parity;
    }
  return parity;
}

std::string key_text(const VertexKey& k) {
  std::ostringstream os;
  if (k.is_node()) os << "node " << k.a;
  else os << "edge " << k.a << "-" << k.b << (k.level ? " beta" : " alpha");
  return os.str();
}

std::string seam_text(const SeamFacet& f) {
  std::ostringstream os;
  os << "facet (";
  for (int i = 0; i < 4; ++i) os << (i ? ", " : "") << key_text(f.keys[i]);
  os << ") of block " << f.block << ", space-time cell " << f.cell;
  return os.str();
}

void put(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
std::uint64_t get(const std::uint8_t*& p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= std::uint64_t{*p++} << (8 * i);
  return v;
}

}  // namespace

std::vector<std::uint8_t> encode_seam_facets(std::span<const SeamFacet> facets) {
  std::vector<std::uint8_t> out;
  out.reserve(facets.size() * kSeamFacetWireBytes);
  for (const SeamFacet& f : facets) {
    for (const VertexKey& k : f.keys) {
      put(out, k.a, 8);
      put(out, k.b, 8);
      put(out, k.level, 1);
    }
    put(out, static_cast<std::uint8_t>(f.sign), 1);
    put(out, static_cast<std::uint8_t>(f.plane), 1);
    put(out, static_cast<std::uint32_t>(f.block), 4);
    put(out, f.cell, 8);
  }
  return out;
}

std::vector<SeamFacet> decode_seam_facets(std::span<const std::uint8_t> bytes) {
  if (bytes.size() % kSeamFacetWireBytes != 0)
    throw InputError("", "seam facets",
                     std::to_string(bytes.size()) + " bytes are not a whole number of " +
                         std::to_string(kSeamFacetWireBytes) + "-byte seam facets");
  std::vector<SeamFacet> out(bytes.size() / kSeamFacetWireBytes);
  const std::uint8_t* p = bytes.data();
  for (SeamFacet& f : out) {
    for (VertexKey& k : f.keys) {
      k.a = get(p, 8);
      k.b = get(p, 8);
      k.level = static_cast<std::uint8_t>(get(p, 1));
    }
    f.sign = static_cast<std::int8_t>(static_cast<std::uint8_t>(get(p, 1)));
    f.plane = static_cast<std::int8_t>(static_cast<std::uint8_t>(get(p, 1)));
    f.block = static_cast<std::int32_t>(static_cast<std::uint32_t>(get(p, 4)));
    f.cell = get(p, 8);
  }
  return out;
}

BlockFacetCheck check_block_facets(const SimplexMesh4& mesh, const BlockDecomposition& blocks,
                                   int block_index, const BoundaryClassifier& classifier,
                                   bool defer_step_faces) {
  if (block_index < 0 || block_index >= static_cast<int>(blocks.blocks.size()))
    throw std::logic_error("check_block_facets: no block " + std::to_string(block_index));
  if (mesh.keys.size() != mesh.points.size() || mesh.simplex_cell.size() != mesh.simplices.size())
    throw std::logic_error("check_block_facets: the block mesh lacks keys or simplex_cell");
  const SpatialBlock& block = blocks.blocks[static_cast<std::size_t>(block_index)];
  const auto nodes = static_cast<SpaceTimeNode>(blocks.grid_nodes);
  std::vector<std::uint8_t> on_seam(static_cast<std::size_t>(blocks.grid_nodes), 0);
  for (std::int64_t n : block.seam_nodes) on_seam[static_cast<std::size_t>(n)] = 1;
  const bool structured = blocks.grid_kind != GridKind::Tetrahedral;
  const Index3 dims = grid_dims(classifier.grid());

  // The spatial nodes a face's vertices sit on (1 per node vertex, 2 per crossing).
  auto face_nodes = [&](const FacetRecord& f, std::array<std::int64_t, 8>& out) {
    int n = 0;
    for (int i = 0; i < 4; ++i) {
      const VertexKey& k = mesh.keys[f.v[i]];
      out[n++] = static_cast<std::int64_t>(k.a % nodes);
      if (!k.is_node()) out[n++] = static_cast<std::int64_t>(k.b % nodes);
    }
    return n;
  };
  // The one step all the face's vertices lie on, or -1.
  auto face_step = [&](const FacetRecord& f) -> std::int64_t {
    const SpaceTimeNode s = mesh.keys[f.v[0]].a / nodes;
    for (int i = 0; i < 4; ++i) {
      const VertexKey& k = mesh.keys[f.v[i]];
      if (k.a / nodes != s || k.b / nodes != s) return -1;
    }
    return static_cast<std::int64_t>(s);
  };
  const auto first_step = static_cast<std::int64_t>(classifier.first_step());
  const auto last_step = static_cast<std::int64_t>(classifier.last_step());
  int plane_of_group = -1;
  auto defer = [&](const FacetRecord& f) {
    if (defer_step_faces) {
      const std::int64_t s = face_step(f);
      if (s > first_step && s < last_step) {
        plane_of_group = kStepFacePlane;  // 6 or 7 decided per use, from its simplex's pair
        return true;
      }
    }
    std::array<std::int64_t, 8> nd{};
    const int n = face_nodes(f, nd);
    for (int i = 0; i < n; ++i)
      if (!on_seam[static_cast<std::size_t>(nd[i])]) return false;
    plane_of_group = -1;
    if (!structured) return true;
    // Structured: only faces in one seam plane can be shared with the block across it.
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        if (blocks.neighbour(block_index, axis, side ? 1 : -1) < 0) continue;
        const std::int64_t at = side ? block.cell_hi[axis] : block.cell_lo[axis];
        bool all = true;
        for (int i = 0; i < n && all; ++i) {
          const std::int64_t c = axis == 0   ? nd[i] % dims[0]
                                 : axis == 1 ? nd[i] / dims[0] % dims[1]
                                             : nd[i] / (dims[0] * dims[1]);
          all = c == at;
        }
        if (all) {
          plane_of_group = 2 * axis + side;
          return true;
        }
      }
    return false;
  };
  BlockFacetCheck out;
  auto deferred = [&](const FacetRecord& f) {
    SeamFacet s;
    for (int i = 0; i < 4; ++i) s.keys[static_cast<std::size_t>(i)] = mesh.keys[f.v[i]];
    s.sign = static_cast<std::int8_t>(f.sign * sort_keys_with_parity(s.keys));
    s.plane = static_cast<std::int8_t>(plane_of_group);
    s.block = block_index;
    s.cell = mesh.simplex_cell[f.simplex];
    if (plane_of_group == kStepFacePlane) {
      const auto pair_step = static_cast<std::int64_t>(s.cell / static_cast<std::uint64_t>(blocks.grid_cells));
      s.plane = static_cast<std::int8_t>(face_step(f) == pair_step ? 6 : 7);
    }
    out.seam.push_back(s);
  };
  out.check = check_facets_deferring(mesh, classifier, defer, deferred, &out.counts);
  return out;
}

ConsistencyCheck check_seam_facets(std::span<const std::vector<SeamFacet>> lists,
                                   const BoundaryClassifier& classifier,
                                   FacetCounts* counts_out) {
  std::vector<SeamFacet> all;
  std::size_t total = 0;
  for (const auto& l : lists) total += l.size();
  all.reserve(total);
  for (const auto& l : lists) all.insert(all.end(), l.begin(), l.end());
  // Keys, then block, cell and sign: a total order, so the groups and the worst offender do not
  // depend on the order of the lists.
  std::sort(all.begin(), all.end(), [](const SeamFacet& a, const SeamFacet& b) {
    if (a.keys != b.keys) return a.keys < b.keys;
    if (a.block != b.block) return a.block < b.block;
    if (a.cell != b.cell) return a.cell < b.cell;
    return a.sign < b.sign;
  });
  ConsistencyCheck c;
  c.name = "facets";
  c.worst_kind = "cell";
  FacetCounts n;
  int worst_rank = 0;
  auto offend = [&](int rank, const SeamFacet& f, const std::string& what) {
    ++c.failures;
    if (rank > worst_rank ||
        (rank == worst_rank && static_cast<std::int64_t>(f.cell) < c.worst_cell)) {
      worst_rank = rank;
      c.worst = what + ": " + seam_text(f);
      c.worst_index = static_cast<std::int64_t>(f.cell);
      c.worst_cell = static_cast<std::int64_t>(f.cell);
    }
  };
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i + 1;
    while (j < all.size() && all[j].keys == all[i].keys) ++j;
    ++n.facets;
    const std::size_t uses = j - i;
    if (uses > 2) {
      ++n.overshared;
      offend(3, all[i], "used by " + std::to_string(uses) + " simplices");
    } else if (uses == 2) {
      ++n.interior;
      if (all[i].sign == all[i + 1].sign) {
        ++n.same_orientation;
        offend(1, all[i], "shared with the same orientation");
      }
    } else if (!count_boundary_facet(n, classifier.facet_kinds(all[i].keys))) {
      offend(2, all[i], "used once but on no boundary (a crack)");
    }
    i = j;
  }
  c.checked = n.facets;
  c.passed = c.failures == 0;
  c.detail = "seams: " + facet_detail(n);
  if (counts_out) *counts_out = n;
  return c;
}

ConsistencyCheck merge_block_facet_checks(std::span<const BlockFacetCheck> blocks,
                                          const ConsistencyCheck& seam,
                                          const FacetCounts& seam_counts,
                                          FacetCounts* counts_out) {
  ConsistencyCheck c;
  c.name = "facets";
  c.worst_kind = "simplex";
  FacetCounts n = seam_counts;
  auto take = [&](const ConsistencyCheck& part, const std::string& where) {
    c.failures += part.failures;
    if (!part.passed && c.passed) {
      c.passed = false;
      c.worst = where + part.worst;
      c.worst_kind = part.worst_kind;
      c.worst_index = part.worst_index;
      c.worst_cell = part.worst_cell;
    }
  };
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    n += blocks[b].counts;
    take(blocks[b].check, "block " + std::to_string(b) + ": ");
  }
  take(seam, "seam: ");
  c.checked = n.facets;
  c.detail = facet_detail(n);
  if (counts_out) *counts_out = n;
  return c;
}

ConsistencyCheck check_facets_in_blocks(std::span<const SimplexMesh4> block_meshes,
                                        const BlockDecomposition& blocks,
                                        const BoundaryClassifier& classifier,
                                        FacetCounts* counts) {
  if (block_meshes.size() != blocks.blocks.size())
    throw std::logic_error("check_facets_in_blocks: " + std::to_string(block_meshes.size()) +
                           " meshes for " + std::to_string(blocks.blocks.size()) + " blocks");
  std::vector<BlockFacetCheck> parts;
  std::vector<std::vector<SeamFacet>> seams;
  for (std::size_t b = 0; b < block_meshes.size(); ++b) {
    parts.push_back(check_block_facets(block_meshes[b], blocks, static_cast<int>(b), classifier));
    seams.push_back(parts.back().seam);
  }
  FacetCounts seam_counts;
  const ConsistencyCheck seam = check_seam_facets(seams, classifier, &seam_counts);
  return merge_block_facet_checks(parts, seam, seam_counts, counts);
}

SeamTraffic seam_traffic(const BlockFacetCheck& block) {
  return {block.seam.size(), block.seam.size() * kSeamFacetWireBytes};
}

}  // namespace tviv

#pragma once
// Boundary pieces of the 4D interval volume, read off its boundary 3-faces without new hulls:
// a 3-face used by one 4-simplex lies on f = alpha, f = beta, the grid boundary (x time) or a
// time boundary, and which one is decided by its vertices' keys (every vertex knows the
// space-time edge or node it sits on and which isovalue it has), as the paper notes.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "tviv/core/grid.hpp"
#include "tviv/core/meshes.hpp"

namespace tviv {

// Kinds of boundary a vertex or facet lies on (bit flags).
enum BoundaryKind : std::uint32_t {
  kOnAlpha = 1u << 0,
  kOnBeta = 1u << 1,
  kOnTimeStart = 1u << 2,
  kOnTimeEnd = 1u << 3,
  kOnGrid = 1u << 4,
};

// Decides which boundaries vertices and facets lie on, for a volume extracted from steps
// first_step..last_step of a series on `grid`.
class BoundaryClassifier {
 public:
  BoundaryClassifier(std::shared_ptr<const Grid> grid, std::size_t first_step,
                     std::size_t last_step, double alpha, double beta);
  ~BoundaryClassifier();
  BoundaryClassifier(BoundaryClassifier&&) noexcept;

  // Alpha, beta, time and (structured grids) grid-face bits of one vertex, from its key alone:
  // f = alpha for an alpha crossing, f = beta for a beta crossing. A node vertex is on neither,
  // whatever its value: a node at exactly alpha is inside the interval (table_entry.hpp), and
  // the alpha boundary next to it runs through the crossing vertices on its edges to nodes
  // below alpha (same position, own key). So a facet with a node vertex (a 3-face inside a
  // plateau at alpha, or a grid-boundary face there) is never an alpha-boundary facet.
  std::uint32_t vertex_mask(const VertexKey& key) const;
  // The boundary kinds (BoundaryKind bits) shared by all the vertices of a facet.
  std::uint32_t facet_kinds(std::span<const VertexKey> keys) const;
  // The same, for callers that pass the vertices' values: the values do not enter the decision.
  std::uint32_t vertex_mask(const VertexKey& key, double value) const;
  std::uint32_t facet_kinds(std::span<const VertexKey> keys, std::span<const double> values) const;

  const Grid& grid() const;
  std::size_t first_step() const;
  std::size_t last_step() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A 3-face of a 4-simplex: sorted vertex indices, the simplex it belongs to, the local index of
// the opposite vertex, and the sign of the induced orientation relative to the sorted order.
struct FacetRecord {
  std::array<std::uint32_t, 4> v;
  std::uint32_t simplex;
  std::int8_t opposite;
  std::int8_t sign;
  friend bool operator<(const FacetRecord& a, const FacetRecord& b) {
    return a.v != b.v ? a.v < b.v : a.simplex < b.simplex;
  }
};

// All 5 facets of every simplex, sorted (vertex tuple, then simplex): equal facets are adjacent.
std::vector<FacetRecord> sorted_facets(const SimplexMesh4& mesh);

struct BoundaryPieces {
  TetMesh4 iso_alpha, iso_beta;           // the time-varying isosurfaces, 3-simplices in 4D
  TetMesh3 volume_start, volume_end;      // the interval volumes at t1 and t2 (positive tets)
  TriMesh3 surface_alpha_start, surface_beta_start;  // surface boundaries at t1
  TriMesh3 surface_alpha_end, surface_beta_end;      // and at t2
  std::uint64_t boundary_facets = 0;      // 3-faces used by one simplex
  std::uint64_t grid_facets = 0;          // of those, on the grid boundary (x time)
  std::uint64_t unclassified_facets = 0;  // on no boundary (a crack; the validator reports it)
};

struct BoundaryPointSources;

// `sources` (optional) gets, for each piece, the mesh vertex each of its points is.
BoundaryPieces extract_boundary_pieces(const SimplexMesh4& mesh,
                                       const BoundaryClassifier& classifier,
                                       BoundaryPointSources* sources = nullptr);

// --- The pieces read off given boundary faces (what extract_boundary_pieces does once it has
// found the 3-faces used by one simplex; a stream of step pairs, pipeline.hpp, finds them pair by
// pair and calls this). ---

// A 3-face used by one simplex, as that simplex lists it: its vertices without the opposite one,
// in the simplex's order, and the opposite vertex's place (its parity gives the orientation).
struct BoundaryFace {
  std::array<std::uint32_t, 4> v;
  std::int8_t opposite;
};

// The face of `simplex` opposite its vertex `opposite`, as a BoundaryFace.
inline BoundaryFace boundary_face(const std::array<std::uint32_t, 5>& simplex, int opposite) {
  BoundaryFace f{{}, static_cast<std::int8_t>(opposite)};
  int n = 0;
  for (int i = 0; i < 5; ++i)
    if (i != opposite) f.v[n++] = simplex[i];
  return f;
}

// Where the faces' vertex indices point: indices below mesh.points.size() into `mesh`, the rest
// into `extra` (points, keys and values only; vertices of faces carried over from another mesh).
struct BoundaryVertices {
  const SimplexMesh4& mesh;
  const SimplexMesh4* extra = nullptr;
};

// For each piece, the vertex index (as in BoundaryVertices) of each of its points.
struct BoundaryPointSources {
  std::vector<std::uint32_t> iso_alpha, iso_beta, volume_start, volume_end;
  std::vector<std::uint32_t> surface_alpha_start, surface_beta_start, surface_alpha_end,
      surface_beta_end;
};

// The pieces of the boundary faces `faces` (in the order given; boundary_facets = faces.size()),
// each piece's points compacted in order of first use. The surfaces at t1 and t2 are the faces
// used once among the volume's tetrahedra at t1 and at t2, so `faces` must hold all the faces on
// the first (last) step, or none, for those to be right.
BoundaryPieces boundary_pieces_of_faces(const BoundaryVertices& vertices,
                                        std::span<const BoundaryFace> faces,
                                        const BoundaryClassifier& classifier,
                                        BoundaryPointSources* sources = nullptr);

}  // namespace tviv

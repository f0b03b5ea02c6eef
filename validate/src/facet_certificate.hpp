#pragma once
// The facet certificate: the default form of the facet check of StreamingConsistency
// (consistency_stream.hpp states what it proves). Private to validate/.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv::detail {

// What a certificate has found so far (its counts and worst offence), to merge across blocks.
struct CertificateFindings {
  FacetCounts n;
  std::uint64_t failures = 0;
  int rank = 0;  // the worst offence's rank (0 = none)
  std::int64_t cell = -1, simplex = -1;
  std::string what;
};

class FacetCertificate {
 public:
  // `table` is the interval table the volume claims to come from (4-cube for hexahedral grids,
  // tetrahedron x time prism for tetrahedral ones).
  FacetCertificate(const VolumeContext& ctx, const BoundaryClassifier& classifier,
                   const IntervalTable& table);
  ~FacetCertificate();
  FacetCertificate(const FacetCertificate&) = delete;
  FacetCertificate& operator=(const FacetCertificate&) = delete;

  // Step pair k as one mesh: `local` holds the carried points first, local order = global
  // order; `first_simplex` is the global index of its first simplex; v0 and v1 are the values
  // of steps k and k + 1 at every grid node. Pairs come in order.
  // `table_sign`, when not empty (one per simplex of `local`), receives what the orientation
  // check may take as proved for each simplex (orientation_certified.hpp).
  void add(std::size_t k, const SimplexMesh4& local, std::uint64_t first_simplex,
           std::span<const double> v0, std::span<const double> v1,
           std::span<std::int8_t> table_sign = {});

  // The "facets" check and its counts: on a volume that passes, the very check check_facets
  // gives (name, counts, detail); on one that fails, the first offending cell.
  ConsistencyCheck finish(FacetCounts& counts) const;

  // Blocks of pairs: the findings so far; forget them (keeping what the next pair needs, the
  // previous pair's cells); add a later block's (worst offence by the same total order, so the
  // merge does not depend on how the pairs were split).
  CertificateFindings findings() const;
  void forget_findings();
  void merge_findings(const CertificateFindings& f);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tviv::detail

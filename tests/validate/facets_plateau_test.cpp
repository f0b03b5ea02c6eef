// check_facets on a plateau at alpha (issue 13, item 1): a simplex dropped inside the plateau
// leaves five facets of four nodes at alpha used once. They lie on no boundary (a node at alpha
// is inside the interval), so the facet check must report a crack.
#include <gtest/gtest.h>

#include <cmath>

#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/validate/consistency.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

TEST(FacetsPlateau, SimplexDroppedInsideAPlateauAtAlphaIsACrack) {
  constexpr double alpha = 2.0, beta = 5.0;
  // The stress family extract-plateau's shape: a slab of constant alpha, above beta elsewhere.
  const auto s = test::series_of(test::box(6), {0.0, 1.0}, [](const Vec3& p, double) {
    return std::abs(p[0] - 0.5) < 0.35 ? alpha : 9.0;
  });
  ExtractOptions o;
  o.alpha = alpha;
  o.beta = beta;
  SimplexMesh4 m = extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, o);
  const BoundaryClassifier cls(s.grid_ptr(), 0, 1, alpha, beta);
  ASSERT_TRUE(check_facets(m, cls).passed);
  // A simplex of five nodes at alpha, all of whose facets are shared.
  const std::int64_t drop = test::simplex_inside_plateau(m, alpha);
  ASSERT_GE(drop, 0) << "no simplex inside the plateau";
  m.simplices.erase(m.simplices.begin() + drop);
  m.simplex_cell.erase(m.simplex_cell.begin() + drop);
  FacetCounts n;
  const ConsistencyCheck c = check_facets(m, cls, &n);
  EXPECT_FALSE(c.passed) << c.detail;
  EXPECT_EQ(n.unmatched, 5u) << c.detail;
  EXPECT_NE(c.worst.find("crack"), std::string::npos) << c.worst;
}

}  // namespace
}  // namespace tviv

// Issue 13, item 10: the combustor's momentum_x and momentum_y as two steps, [0, 50]. Momentum
// is exactly 0 on the no-slip walls, so alpha = 0 is a plateau on the grid boundary. TetGen
// found 206 (t1) and 742 (t2) intersecting faces in the alpha surfaces: the surfaces were wrong,
// not the check. The classifier took the grid-wall faces of nodes at 0 for alpha boundary, and
// there they lie on top of the true alpha surface (its crossings on the edges from wall nodes
// to negative neighbours sit at the wall nodes), so the two copies intersected.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "tviv/core/derived_series.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/validate/consistency.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

TEST(CombustorPlateau, AlphaSurfacesAtAZeroWallPlateauDoNotIntersect) {
  TVIV_REQUIRE_DATA("plot3d-combustor/combq.bin");
  const std::string spec = test::data_file("plot3d-combustor/combxyz.bin").string() + "+" +
                           test::data_file("plot3d-combustor/combq.bin").string();
  const TimeSeries s = variables_as_steps(spec, {"momentum_x", "momentum_y"});
  constexpr double alpha = 0.0, beta = 50.0;
  // The premise: some grid node has momentum exactly alpha (the walls).
  std::size_t at_alpha = 0;
  for (std::size_t k = 0; k < 2; ++k)
    for (double f : s.values(k)) at_alpha += f == alpha;
  ASSERT_GT(at_alpha, 1000u);
  ExtractOptions o;
  o.alpha = alpha;
  o.beta = beta;
  const SimplexMesh4 m = extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, o);
  const BoundaryClassifier cls(s.grid_ptr(), 0, 1, alpha, beta);
  const ConsistencyCheck facets = check_facets(m, cls);
  EXPECT_TRUE(facets.passed) << facets.detail << "\n" << facets.worst;
  const BoundaryPieces b = extract_boundary_pieces(m, cls);
  for (const auto& [surface, name] : {std::pair{&b.surface_alpha_start, "alpha@t1"},
                                      std::pair{&b.surface_alpha_end, "alpha@t2"},
                                      std::pair{&b.surface_beta_start, "beta@t1"},
                                      std::pair{&b.surface_beta_end, "beta@t2"}}) {
    const ConsistencyCheck c = check_surface_self_intersections(*surface, name);
    EXPECT_FALSE(c.skipped) << name << ": " << c.detail;
    EXPECT_TRUE(c.passed) << name << ": " << c.detail;
    EXPECT_GT(c.checked, 1000u) << name;
  }
}

}  // namespace
}  // namespace tviv

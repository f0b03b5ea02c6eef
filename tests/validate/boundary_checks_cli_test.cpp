// The checks moved out of the mutation matrix, run by the commands: `tviv validate` reports
// "surfaces" (check_boundary_surfaces, consistency.hpp) and `tviv project` "point-times"
// (check_point_times, thickness.hpp); `tviv extract --boundaries` (the in-memory path, the
// facet certificate by default) gives the validation --exhaustive-checks gives.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace tviv::test {
namespace {

const nlohmann::json* find_named(const nlohmann::json& list, const std::string& name) {
  for (const auto& c : list)
    if (c["name"] == name) return &c;
  return nullptr;
}

// On an 11^3 grid the linear field puts alpha on nodes: the alpha surface has triangles with
// coincident points and the slice flat tets there, which the check must take as zero chains.
TEST(BoundaryChecksCli, ValidateReportsTheSurfacesCheck) {
  const auto r = run_tviv("validate --data linear --synth-dims 11 11 11 --alpha 0.8 --beta 1.6 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const nlohmann::json* c = find_named(j["validation"]["checks"], "surfaces");
  ASSERT_NE(c, nullptr) << j["validation"].dump(1);
  EXPECT_TRUE((*c)["passed"].get<bool>()) << c->dump(1);
  EXPECT_GT((*c)["checked"].get<std::uint64_t>(), 0u);
  EXPECT_GT((*c)["counts"]["on_grid"].get<std::uint64_t>(), 0u);
  EXPECT_GT((*c)["counts"]["degenerate"].get<std::uint64_t>(), 0u) << c->dump(1);
}

TEST(BoundaryChecksCli, ProjectReportsThePointTimesCheck) {
  TempDir tmp;
  const auto r = run_tviv("project --data constant-plate --alpha 0.5 --beta 1.5 -o '" +
                          (tmp / "plate.vtu").string() + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const nlohmann::json* c = find_named(j["validators"], "point-times");
  ASSERT_NE(c, nullptr) << j["validators"].dump(1);
  EXPECT_TRUE((*c)["passed"].get<bool>()) << c->dump(1);
  EXPECT_GT((*c)["checked"].get<std::uint64_t>(), 0u);
}

TEST(BoundaryChecksCli, ExtractBoundariesValidatesAsTheExhaustiveFormDoes) {
  TempDir tmp;
  const std::string args = "extract --data blobs --synth-dims 12 12 12 --synth-steps 3 --alpha 20 --beta 40 "
                           "--boundaries --json --quiet -o '";
  const auto fast = run_tviv(args + (tmp / "a.tv4").string() + "'");
  const auto full = run_tviv(args + (tmp / "b.tv4").string() + "' --exhaustive-checks");
  ASSERT_EQ(fast.exit_code, 0) << fast.err;
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const auto a = nlohmann::json::parse(fast.out)["validation"], b = nlohmann::json::parse(full.out)["validation"];
  EXPECT_TRUE(a["passed"].get<bool>()) << a.dump(1);
  EXPECT_EQ(a["facets"], b["facets"]);
  EXPECT_EQ((*find_named(a["checks"], "facets"))["detail"], (*find_named(b["checks"], "facets"))["detail"]);
  EXPECT_GT(a["facets"]["interior"].get<std::uint64_t>(), 0u);
}

}  // namespace
}  // namespace tviv::test

// tviv table ...: end to end through the CLI binary (exit codes 0 / 1 / 2, JSON reports).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>

#include "test_support.hpp"

namespace {

using tviv::test::run_tviv;
using tviv::test::TempDir;

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

TEST(TableCli, GenerateInfoCheckCompare) {
  TempDir dir;
  const auto a = dir / "c3i.xit";
  auto r = run_tviv("table generate --cell cube --dim 3 --interval --quiet -o " + q(a));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_tviv("table info --json " + q(a));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto info = nlohmann::json::parse(r.out);
  EXPECT_EQ(info["entries"], 6561);
  EXPECT_EQ(info["complete"], true);
  EXPECT_EQ(info["type"], "interval");
  r = run_tviv("table check --json " + q(a));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto check = nlohmann::json::parse(r.out);
  EXPECT_EQ(check["pass"], true);
  EXPECT_GE(check["checks"].size(), 4u);
  // A flipped simplex in the file: check fails with exit 1, compare notices.
  std::string text = tviv::test::read_text(a);
  const std::string all_inside = "<s> ";  // find an entry with several simplices and flip one
  std::size_t pos = 0;
  for (;;) {
    pos = text.find(all_inside, pos + 1);
    ASSERT_NE(pos, std::string::npos);
    std::istringstream is(text.substr(pos + 4, 20));
    int n = 0;
    is >> n;
    if (n >= 2) break;
  }
  const std::size_t line_end = text.find(" </s>", pos);
  std::istringstream is(text.substr(pos + 4, line_end - pos - 4));
  std::vector<int> xs;
  for (int x; is >> x;) xs.push_back(x);
  std::swap(xs[1], xs[2]);
  std::string line;
  for (int x : xs) line += std::to_string(x) + " ";
  line.pop_back();
  text.replace(pos + 4, line_end - pos - 4, line);
  const auto b = dir / "flipped.xit";
  tviv::test::write_text(b, text);
  r = run_tviv("table check " + q(b));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL"), std::string::npos);
  r = run_tviv("table compare " + q(a) + " " + q(a));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  r = run_tviv("table compare --json " + q(a) + " " + q(b));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["pass"], false);
}

// IJK's published 3-cube interval table (../shared/data/ijk) is oriented the other way and says
// so (isoPolyOrientation NegativeOrient): compare follows the declarations and says it did; one
// altered entry of a copy still fails, named.
TEST(TableCli, ComparesWithIjksTableInTheDeclaredOrientations) {
  TVIV_REQUIRE_DATA("ijk/ivol.cube.3D.xit");
  const auto ijk = tviv::test::data_file("ijk/ivol.cube.3D.xit");
  TempDir dir;
  const auto ours = dir / "c3i.xit";
  auto r = run_tviv("table generate --cell cube --dim 3 --interval --quiet -o " + q(ours));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_tviv("table compare " + q(ours) + " " + q(ijk));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("compare: PASS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("orientation opposite"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("B declared negative"), std::string::npos) << r.out;
  // Entry 3280 (every vertex inside the interval: the whole cube, several simplices): its first
  // simplex's first two iso-vertices swapped.
  std::string text = tviv::test::read_text(ijk);
  std::size_t at = 0;
  for (int i = 0; i <= 3280; ++i) at = text.find("<s>", at + 1);
  std::istringstream is(text.substr(at + 3, text.find("</s>", at) - at - 3));
  std::vector<int> xs;
  for (int x; is >> x;) xs.push_back(x);
  ASSERT_GE(xs.size(), 9u);
  std::swap(xs[1], xs[2]);
  std::string line = " ";
  for (int x : xs) line += std::to_string(x) + " ";
  text.replace(at + 3, text.find("</s>", at) - at - 3, line);
  const auto altered = dir / "ijk-altered.xit";
  tviv::test::write_text(altered, text);
  r = run_tviv("table compare " + q(ours) + " " + q(altered));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("compare: FAIL, 6561 checked, 1 failed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("worst: case 3280:"), std::string::npos) << r.out;
}

TEST(TableCli, ChecksIjksTableInItsDeclaredOrientation) {
  TVIV_REQUIRE_DATA("ijk/ivol.cube.3D.xit");
  const auto ijk = tviv::test::data_file("ijk/ivol.cube.3D.xit");
  auto r = run_tviv("table check " + q(ijk));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(": PASS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("declared negative orientation"), std::string::npos) << r.out;
  r = run_tviv("table info --json " + q(ijk));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["orientation"], "negative");
}

TEST(TableCli, BinaryCacheFormatAndSample) {
  TempDir dir;
  const auto t = dir / "prism.tvc";
  auto r = run_tviv("table generate --cell prism --dim 4 --interval --quiet -o " + q(t));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_tviv("table info --json " + q(t));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["entries"], 6561);
  const auto cache = dir / "cube4.tvc";
  r = run_tviv("table sample --cell cube --dim 4 --interval --count 40 --seed 3 --json --cache " + q(cache));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["pass"], true);
  EXPECT_GT(j["entries_per_second"].get<double>(), 0.0);
  EXPECT_GT(j["cache"]["misses"].get<int>(), 0);
  // Second run starts warm from the cache file: the sampled entries are hits.
  r = run_tviv("table sample --cell cube --dim 4 --interval --count 40 --seed 3 --pairs 1 --json --cache " + q(cache));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto k = nlohmann::json::parse(r.out);
  EXPECT_GE(k["cache"]["hits"].get<int>(), 40);
}

TEST(TableCli, BadInputExitsTwoWithOneLine) {
  TempDir dir;
  auto r = run_tviv("table generate --cell sphere --dim 3 -o " + q(dir / "x.xit"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sphere"), std::string::npos) << r.err;
  r = run_tviv("table generate --cell cube --dim 4 --interval -o " + q(dir / "x.xit"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sample"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.xit"));
  r = run_tviv("table check " + q(dir / "missing.xit"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.xit"), std::string::npos) << r.err;
  tviv::test::write_text(dir / "trunc.xit", "<?xml version=\"1.0\"?>\n<isotable>\n<version> 2.0 </ver");
  r = run_tviv("table info " + q(dir / "trunc.xit"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("trunc.xit"), std::string::npos) << r.err;
  r = run_tviv("table generate --cell cube --dim 3 --kernel fast -o " + q(dir / "y.xit"));
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace

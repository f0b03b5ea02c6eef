// tviv table ...: end to end through the CLI binary (exit codes 0 / 1 / 2, JSON reports).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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

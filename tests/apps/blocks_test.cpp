// `tviv extract|validate --blocks` in one process (distributed.hpp, "Spatial blocks"): each step
// pair extracted in spatial blocks and joined gives the files of the run without --blocks byte
// for byte, and the facet check in blocks (seam and step facets pooled by their keys) the same
// report. The runs under mpirun are in mpi_test.cpp.
//
// Why this can fail: the blocks are extracted on their own and meet at seam nodes, whose points
// each block makes again; a join that kept a seam point twice, or numbered the points in another
// order, changes the .tv4 from the first seam on. A facet check that lost the seam faces (judged
// them in one block only, or dropped them) changes the facet counts: a seam face used once in
// each block would count as two cracks instead of one interior face. The negative control
// (--test-seam-crack, a seam crossing renamed in one block) must be reported by the pooled seam
// check. Verified by hand (2026-12-22): with `pool` (distributed_blocks.cpp) returning an empty
// check, i.e. no seam group judged, all four tests here failed (the facet counts of the first
// three, seam_check passing in the last).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;

// The report without what differs by nature between a run with blocks and one without (times,
// the lazy cache's figures, the distinct case count: each block's lookups run in another order
// and the case sets are not merged; the "blocks" section itself).
nlohmann::json comparable(nlohmann::json j) {
  for (const char* k : {"blocks", "distributed", "seconds", "write_seconds", "files"}) j.erase(k);
  if (j.contains("stats")) {
    j["stats"].erase("seconds");
    j["stats"].erase("cache");
    j["stats"].erase("distinct_cases");
  }
  if (j.contains("validation")) j["validation"].erase("seconds");
  if (j.contains("slices"))
    for (auto& slice : j["slices"]) slice.erase("file");
  return j;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// Blobs: moving, merging components over 4 steps, 16^3 nodes (3 pairs, two interior steps).
const std::string kBlobs =
    "--data synthetic:blobs --synth-dims 16 16 16 --synth-steps 4 --alpha 20 --beta 40";

// The .tv4, the boundary pieces, a slice, and the report of extract's own checks (facets in
// blocks, orientations, the volume) at 1, 2, 4 and 8 blocks and at 3,1,2 parts per axis.
TEST(Blocks, ExtractIsIdenticalAtAnyBlockCount) {
  test::TempDir dir;
  const std::vector<std::string> files{"x.tv4", "x_iso_alpha.pvd", "x_iso_alpha/piece_00001.vtu",
                                       "x_iso_beta/piece_00002.vtu", "x_volume_t2.vtu",
                                       "x_surface_alpha_t1.vtu", "x_slice_1.5.vtu"};
  const std::vector<std::string> blocks{"", "1", "2", "4", "8", "3,1,2"};
  nlohmann::json one;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const std::string& b = blocks[i];
    SCOPED_TRACE("--blocks " + b);
    const fs::path out = dir / ("b" + std::to_string(i));
    fs::create_directories(out);
    const std::string with = b.empty() ? "" : " --blocks " + b;
    const auto r = test::run_tviv("extract " + kBlobs + with + " --boundaries --slice 1.5 --json --quiet -o " +
                                  quoted(out / "x.tv4"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    if (b.empty()) {
      one = j;
      EXPECT_FALSE(j.contains("blocks"));
      continue;
    }
    EXPECT_EQ(comparable(j), comparable(one));
    ASSERT_TRUE(j.contains("blocks"));
    if (b != "1") {  // the case must test seams: faces pooled across blocks, and paired there
      EXPECT_GT(j["blocks"]["seam_facets"].get<std::uint64_t>(), 0u);
      EXPECT_GT(j["blocks"]["seam_check"]["interior"].get<std::uint64_t>(), 0u);
    }
    for (const std::string& name : files) {
      const std::string a = test::read_text(dir / "b0" / name);
      std::string c = test::read_text(out / name);
      ASSERT_GT(a.size(), 200u) << name << " is too small to show anything";
      // .pvd indexes name their piece folder, which is per run here.
      const std::string from = "/" + out.filename().string() + "/";
      for (std::size_t at; (at = c.find(from)) != std::string::npos;) c.replace(at, from.size(), "/b0/");
      EXPECT_TRUE(a == c) << name << " differs with --blocks " << b;
    }
  }
}

// `tviv validate` (every check, the slices and TetGen included): the same report.
TEST(Blocks, ValidateReportIsTheSame) {
  const auto one = test::run_tviv("validate " + kBlobs + " --json --quiet");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  for (const char* b : {"2", "8"}) {
    SCOPED_TRACE(std::string("--blocks ") + b);
    const auto v = test::run_tviv("validate " + kBlobs + " --blocks " + b + " --json --quiet");
    ASSERT_EQ(v.exit_code, 0) << v.err;
    EXPECT_EQ(comparable(nlohmann::json::parse(v.out)), comparable(nlohmann::json::parse(one.out)));
  }
}

TEST(Blocks, CurvilinearGridIsIdentical) {
  test::TempDir dir;
  const std::string data = "extract --data synthetic:tapered-cylinder --synth-steps 3 --alpha 0.7 "
                           "--beta 0.9 --json --quiet -o ";
  const auto a = test::run_tviv(data + quoted(dir / "a.tv4"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto b = test::run_tviv(data + quoted(dir / "b.tv4") + " --blocks 4");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(comparable(nlohmann::json::parse(b.out)), comparable(nlohmann::json::parse(a.out)));
  EXPECT_TRUE(test::read_text(dir / "a.tv4") == test::read_text(dir / "b.tv4"));
}

// The negative control: one seam crossing of the last block renamed in the first pair (the
// explicit test hook --test-seam-crack). Its faces on the seam no longer meet the other block's:
// the pooled seam check reports cracks, and the facet check fails (exit 1).
TEST(Blocks, SeamCrackIsReported) {
  {
    const auto r = test::run_tviv("validate " + kBlobs + " --blocks 4 --test-seam-crack --json --quiet");
    ASSERT_EQ(r.exit_code, 1) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const auto& seam = j["blocks"]["seam_check"];
    EXPECT_FALSE(seam["passed"].get<bool>());
    EXPECT_GT(seam["cracks"].get<std::uint64_t>(), 0u);
    EXPECT_NE(seam["worst"].get<std::string>().find("crack"), std::string::npos) << seam;
    const auto& facets = j["validation"]["checks"][0];
    EXPECT_EQ(facets["name"], "facets");
    EXPECT_FALSE(facets["passed"].get<bool>());
  }
  // The hook needs blocks (it is no hidden global: without --blocks it is refused).
  const auto r = test::run_tviv("validate " + kBlobs + " --test-seam-crack --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
}

// Bad --blocks (the bad-input matrix's rule, kept here so the ASan pass takes no new rows): exit 2,
// one line naming --blocks, no output file.
TEST(Blocks, BadBlocksExitTwoWithOneLine) {
  for (const char* spec : {"0", "2,x", "2,2", "100000", "1,1,100000", "17"}) {
    SCOPED_TRACE(std::string("--blocks ") + spec);
    test::TempDir out;
    const auto r = test::run_tviv("extract " + kBlobs + " --blocks " + spec + " -o " + quoted(out / "x.tv4"));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--blocks"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(out.path())) << "a failed run left files behind";
  }
  const auto v = test::run_tviv("validate " + kBlobs + " --blocks 0");
  EXPECT_EQ(v.exit_code, 2) << v.err;
  EXPECT_EQ(test::count_lines(v.err), 1) << v.err;
}

}  // namespace
}  // namespace tviv

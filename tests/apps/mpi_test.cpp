// `mpirun -np N tviv ...` writes the same bytes as one process (issue 15; apps/tviv/distributed.hpp).
//
// Each case runs a command once as a plain process and then under mpirun at some of 1, 2, 3 and 4
// ranks (--oversubscribe: the machine may have fewer cores; each mpirun costs 0.3-1.5 s of
// start-up, so each case takes only the counts it needs) and compares every output file byte for
// byte, and the JSON reports modulo the fields that are per rank by nature (times, the lazy
// table cache's lookups and hits, which each rank's own cache makes differently, the distinct
// case count, and the "distributed" section itself).
//
// Why this can fail: the ranks' blocks of step pairs meet at an interior step, where the
// one-process run makes each vertex once (in the earlier pair) and the later pair names it by
// that index. If the later rank's copies were not dropped, or its points not renumbered by the
// exclusive prefix sum of the earlier ranks' new points, the .tv4's point count and every
// index after the first seam would differ. Verified by hand (2026-12-22): keeping the
// duplicates in distributed.cpp made ExtractIsIdenticalAtOneTwoFourRanks fail at 2 ranks (the
// extraction's own streamed checks then find two points with one key at the seam: exit 1). The validation reports are compared whole, so
// a facet pairing broken at a seam (a crack there) would show as a changed count.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;

#ifdef TVIV_TEST_MPIEXEC
constexpr const char* kMpiexec = TVIV_TEST_MPIEXEC;
#else
constexpr const char* kMpiexec = nullptr;
#endif

#define TVIV_REQUIRE_MPI()                                                                  \
  do {                                                                                      \
    if (!kMpiexec) GTEST_SKIP() << "tviv built without MPI (TVIV_MPI=OFF): nothing to test"; \
  } while (0)

// Runs tviv under mpirun with `ranks` ranks (0: a plain process); stdout, stderr and exit code.
// `shell_prefix` runs first in the same shell (a ulimit).
test::CommandResult run_ranks(int ranks, const std::string& args, const std::string& shell_prefix = "") {
  const char* bin = std::getenv("TVIV_BIN");
  EXPECT_NE(bin, nullptr);
  test::TempDir tmp;
  const auto out = tmp / "out.txt", err = tmp / "err.txt";
  // As root (CI containers) Open MPI needs both variables; -q drops its own banners.
  const std::string launcher =
      ranks == 0 ? std::string()
                 : std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '") +
                       kMpiexec + "' -q --oversubscribe -np " + std::to_string(ranks) + " ";
  const std::string cmd = shell_prefix + launcher + "'" + (bin ? bin : "tviv") + "' " + args +
                          " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(("bash -c \"" + cmd + "\"").c_str());
  test::CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = test::read_text(out);
  r.err = test::read_text(err);
  return r;
}

// The report without what differs between runs or ranks by nature.
nlohmann::json comparable(nlohmann::json j) {
  j.erase("distributed");
  j.erase("seconds");
  j.erase("write_seconds");
  j.erase("files");
  j.erase("written");
  j.erase("output");
  if (j.contains("timings_seconds")) j.erase("timings_seconds");
  if (j.contains("stats")) {
    j["stats"].erase("seconds");
    j["stats"].erase("cache");
    j["stats"].erase("distinct_cases");
  }
  if (j.contains("validation")) j["validation"].erase("seconds");
  if (j.contains("stages")) j.erase("stages");
  if (j.contains("slices"))
    for (auto& slice : j["slices"]) slice.erase("file");  // the run's own folder
  if (j.contains("total_seconds")) j.erase("total_seconds");
  return j;
}

std::string with_out(std::string args, const fs::path& out) {
  for (std::size_t at; (at = args.find("{out}")) != std::string::npos;)
    args.replace(at, 5, "'" + out.string() + "'");
  return args;
}

// Runs `args` as one process and at 1, 2 and 4 ranks; each of `files` must be byte-identical,
// and the --json report (when `json`) identical modulo per-rank fields.
void expect_same_as_one_process(const std::string& args, const std::vector<std::string>& files,
                                bool json = true, std::vector<int> rank_counts = {1, 2, 4}) {
  test::TempDir dir;
  std::vector<int> runs{0};
  runs.insert(runs.end(), rank_counts.begin(), rank_counts.end());
  nlohmann::json one;
  for (int ranks : runs) {
    SCOPED_TRACE("ranks " + std::to_string(ranks));
    const fs::path out = dir / ("n" + std::to_string(ranks));
    fs::create_directories(out);
    const auto r = run_ranks(ranks, with_out(args, out) + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    if (json) {
      const auto j = nlohmann::json::parse(r.out);
      if (ranks == 0) {
        one = j;
        EXPECT_FALSE(j.contains("distributed"));
      } else {
        EXPECT_EQ(comparable(j), comparable(one));
        ASSERT_TRUE(j.contains("distributed"));
        EXPECT_EQ(j["distributed"]["ranks"], ranks);
        // Where two ranks have pairs, their blocks meet at a step: the case must test a seam.
        int active = 0;
        std::uint64_t shared = 0;
        for (const auto& r : j["distributed"]["per_rank"]) {
          active += r["pairs"][0] != r["pairs"][1];
          shared += r["points_shared_with_previous_rank"].get<std::uint64_t>();
        }
        if (active >= 2) EXPECT_GT(shared, 0u) << "no point on a seam: the case tests no join";
      }
    }
    if (ranks == 0) continue;
    for (const std::string& name : files) {
      const std::string a = test::read_text(dir / "n0" / name);
      const std::string b = test::read_text(out / name);
      ASSERT_GT(a.size(), 200u) << name << " is too small to show anything";
      // .pvd indexes name their piece folder, which is per run here: compare with it replaced.
      std::string a2 = a, b2 = b;
      for (auto* s : {&a2, &b2})
        for (const std::string from : {std::string("/n0/"), "/n" + std::to_string(ranks) + "/"})
          for (std::size_t at; (at = s->find(from)) != std::string::npos;) s->replace(at, from.size(), "/nX/");
      EXPECT_TRUE(a2 == b2) << name << " differs between one process and " << ranks << " ranks";
    }
  }
}

// Blobs: moving, merging components over 5 steps (4 pairs: at 4 ranks one each, so every
// interior step is a seam between two ranks).
const std::string kBlobs =
    "--data synthetic:blobs --synth-dims 16 16 16 --synth-steps 5 --alpha 20 --beta 40";

TEST(Mpi, ExtractIsIdenticalAtOneTwoFourRanks) {
  TVIV_REQUIRE_MPI();
  expect_same_as_one_process("extract " + kBlobs + " --boundaries --slice 1.5 --json -o {out}/x.tv4",
                             {"x.tv4", "x_iso_alpha.pvd", "x_iso_alpha/piece_00001.vtu",
                              "x_iso_beta/piece_00003.vtu", "x_volume_t2.vtu",
                              "x_surface_alpha_t1.vtu", "x_slice_1.5.vtu"});
}

TEST(Mpi, ValidateReportIsIdenticalAtFourRanks) {
  TVIV_REQUIRE_MPI();
  expect_same_as_one_process("validate " + kBlobs + " --json", {}, true, {4});
}

TEST(Mpi, ProjectPiecesAreIdenticalAtTwoRanks) {
  TVIV_REQUIRE_MPI();
  expect_same_as_one_process("project " + kBlobs + " --json -o {out}/p.pvd",
                             {"p.pvd", "p/piece_00000.vtu", "p/piece_00002.vtu", "p/piece_00003.vtu"},
                             true, {2});
}

TEST(Mpi, RenderPngIsIdenticalAtThreeRanks) {
  TVIV_REQUIRE_MPI();
  expect_same_as_one_process("render --data synthetic:blobs --synth-dims 16 16 16 --synth-steps 5 "
                             "--interval 20 40 --effects volume,volumetric_boundaries,priority_sort "
                             "--size 64 64 -o {out}/r.png",
                             {"r.png"}, false, {3});
}

TEST(Mpi, CurvilinearAndTetGenSeriesAreIdentical) {
  TVIV_REQUIRE_MPI();
  // The curvilinear 4-cube path (3 pairs: at 4 ranks one rank is idle, and the seams pass it
  // by) and the prism path (TetGen box).
  expect_same_as_one_process("extract --data synthetic:tapered-cylinder --synth-steps 4 --alpha 0.7 "
                             "--beta 0.9 --json -o {out}/x.tv4",
                             {"x.tv4"}, true, {2, 4});
  // The TetGen box costs ~2.5 s to mesh per process: two pairs, two ranks.
  expect_same_as_one_process("extract --data synthetic:tet-box --synth-steps 3 --alpha 20 --beta 40 "
                             "--json -o {out}/x.tv4",
                             {"x.tv4"}, true, {2});
}

TEST(Mpi, ViscousFingersIsIdentical) {
  TVIV_REQUIRE_MPI();
  TVIV_REQUIRE_DATA("viscous-fingers/001_density_001_064_2.0.vti");
  // The real field made three steps (--scale-steps): two pairs, a seam at the middle step.
  const std::string f = test::data_file("viscous-fingers/001_density_001_064_2.0.vti").string();
  expect_same_as_one_process("validate --data '" + f + "' --scale-steps 3 --scale 0.05 "
                             "--alpha 20 --beta 40 --json",
                             {}, true, {2});
}

// A step no rank can read: every rank stops with exit 2, one line naming the file, no output.
TEST(Mpi, UnreadableStepStopsEveryRankWithOneLine) {
  TVIV_REQUIRE_MPI();
  test::TempDir dir;
  ASSERT_EQ(test::run_tviv("synth blobs --dims 10 10 10 --steps 6 -o '" + (dir / "s.pvd").string() +
                           "' --quiet")
                .exit_code,
            0);
  // Step 5 of 6 (pair 4, on rank 3 of 4; on rank 1 of 2) cut short.
  const fs::path bad = dir / "s_0004.vti";
  const std::string text = test::read_text(bad);
  test::write_text(bad, text.substr(0, 300));
  const fs::path out = dir / "out";
  fs::create_directories(out);
  const auto one = run_ranks(0, "extract --data '" + (dir / "s.pvd").string() +
                                    "' --alpha 20 --beta 40 --quiet -o '" + (out / "x.tv4").string() + "'");
  ASSERT_EQ(one.exit_code, 2);
  for (int ranks : {4}) {
    SCOPED_TRACE("ranks " + std::to_string(ranks));
    const auto r = run_ranks(ranks, "extract --data '" + (dir / "s.pvd").string() +
                                        "' --alpha 20 --beta 40 --quiet -o '" +
                                        (out / "x.tv4").string() + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err, one.err);
    EXPECT_NE(r.err.find("s_0004.vti"), std::string::npos) << r.err;
    const auto v = run_ranks(ranks, "validate --data '" + (dir / "s.pvd").string() +
                                        "' --alpha 20 --beta 40 --quiet");
    EXPECT_EQ(v.exit_code, 2);
    EXPECT_EQ(test::count_lines(v.err), 1) << v.err;
    EXPECT_NE(v.err.find("s_0004.vti"), std::string::npos) << v.err;
    // With spatial blocks (BlockRun): the same agreement, the same line.
    const auto b = run_ranks(ranks, "extract --data '" + (dir / "s.pvd").string() +
                                        "' --alpha 20 --beta 40 --blocks 2 --quiet -o '" +
                                        (out / "x.tv4").string() + "'");
    EXPECT_EQ(b.exit_code, 2);
    EXPECT_EQ(b.err, one.err);
    EXPECT_TRUE(fs::is_empty(out)) << "a failed run left files behind";
  }
}


// --blocks under mpirun (distributed.hpp, "Spatial blocks"): the (pair, block) items split
// pair-major over the ranks. Each run is compared with the one-process run WITHOUT --blocks: the
// files byte for byte, the reports modulo the per-run fields (and the "blocks" section). Blobs
// over 3 steps (2 pairs) in 4 blocks: at 1 rank every item goes through rank 0's spool; at 2
// ranks each rank has one pair (the step facets on the middle step go to rank 0), at 3 and 4
// ranks pairs are split over ranks by blocks (their seam facets go to rank 0 too); the seam
// bytes sent must show it. Why this can fail: a rank that
// pooled a group it holds only part of would count its seam faces as cracks; rank 0 pooling a
// group twice, or not at all, changes the facet counts; items taken out of order change the
// .tv4.
TEST(Mpi, BlocksAreIdenticalToOneProcessWithoutBlocks) {
  TVIV_REQUIRE_MPI();
  const std::string blobs =
      "--data synthetic:blobs --synth-dims 16 16 16 --synth-steps 3 --alpha 20 --beta 40";
  test::TempDir dir;
  const std::vector<std::string> files{"x.tv4", "x_iso_alpha/piece_00001.vtu", "x_volume_t2.vtu"};
  auto extract = [&](int ranks, const std::string& blocks, const fs::path& out) {
    fs::create_directories(out);
    return run_ranks(ranks, "extract " + blobs + blocks + " --boundaries --json --quiet -o '" +
                                (out / "x.tv4").string() + "'");
  };
  const auto one = extract(0, "", dir / "one");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto one_validate = run_ranks(0, "validate " + blobs + " --json --quiet");
  ASSERT_EQ(one_validate.exit_code, 0) << one_validate.err;
  auto drop_blocks = [](nlohmann::json j) {
    j.erase("blocks");
    return comparable(j);
  };
  for (int ranks : {1, 2, 4}) {
    SCOPED_TRACE("ranks " + std::to_string(ranks));
    const fs::path out = dir / ("n" + std::to_string(ranks));
    const auto r = extract(ranks, " --blocks 4", out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(drop_blocks(nlohmann::json::parse(r.out)), drop_blocks(nlohmann::json::parse(one.out)));
    for (const std::string& name : files) {
      std::string b = test::read_text(out / name);
      const std::string a = test::read_text(dir / "one" / name);
      ASSERT_GT(a.size(), 200u) << name;
      EXPECT_TRUE(a == b) << name << " differs at " << ranks << " ranks";
    }
    // extract --json carries its checks' report (the facet check in blocks) and the sections.
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.contains("distributed"));
    EXPECT_EQ(j["distributed"]["ranks"], ranks);
    if (ranks == 1) continue;  // one rank holds every group (the spool path alone)
    EXPECT_GT(j["distributed"]["seam_bytes_sent_summed"].get<std::uint64_t>(), 0u)
        << "no facet crossed a rank: the case tests no exchange";
    EXPECT_GT(j["blocks"]["facet_groups_pooled_on_rank_0"].get<std::uint64_t>(), 0u);
  }
  // validate (every check) at 3 ranks: 8 items split 2, 3, 3, a pair split over two ranks.
  const auto v = run_ranks(3, "validate " + blobs + " --blocks 4 --json --quiet");
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_EQ(drop_blocks(nlohmann::json::parse(v.out)), drop_blocks(nlohmann::json::parse(one_validate.out)));
  // A malformed --blocks: every rank refuses it, one line.
  const auto bad = run_ranks(2, "validate " + blobs + " --blocks 2,x --quiet");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(test::count_lines(bad.err), 1) << bad.err;
}

// The seam crack (the explicit hook --test-seam-crack) is found whichever rank extracts the
// block: the same failing report as one process with blocks, exit 1 on every rank.
TEST(Mpi, SeamCrackIsReportedAtFourRanks) {
  TVIV_REQUIRE_MPI();
  const std::string args = "validate --data synthetic:blobs --synth-dims 16 16 16 --synth-steps 3 "
                           "--alpha 20 --beta 40 --blocks 4 --test-seam-crack --json --quiet";
  const auto one = run_ranks(0, args);
  ASSERT_EQ(one.exit_code, 1) << one.err;
  const auto r = run_ranks(4, args);
  ASSERT_EQ(r.exit_code, 1) << r.err;
  auto j = nlohmann::json::parse(r.out), k = nlohmann::json::parse(one.out);
  EXPECT_FALSE(j["blocks"]["seam_check"]["passed"].get<bool>());
  EXPECT_EQ(j["blocks"]["seam_check"], k["blocks"]["seam_check"]);
  j.erase("blocks");
  k.erase("blocks");
  EXPECT_EQ(comparable(j), comparable(k));
}

}  // namespace
}  // namespace tviv

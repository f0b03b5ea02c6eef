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
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "test_support.hpp"

extern char** environ;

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
// `also`, when given, is called on every distributed run's report.
void expect_same_as_one_process(const std::string& args, const std::vector<std::string>& files,
                                bool json = true, std::vector<int> rank_counts = {1, 2, 4},
                                const std::function<void(const nlohmann::json&)>& also = {}) {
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
        if (also) also(j);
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

// --- Checks on every rank (distributed_checks.cpp) ---

// Each rank after the first must have checked its own pairs, starting from the previous rank's
// last pair (the seam), and the report must name the rank of every worst offender.
void expect_checked_on_every_rank(const nlohmann::json& j) {
  ASSERT_TRUE(j["distributed"].contains("checks")) << j["distributed"].dump();
  const auto& checks = j["distributed"]["checks"];
  const auto& ranks = j["distributed"]["per_rank"];
  bool first_active = true;
  for (std::size_t r = 0; r < ranks.size(); ++r) {
    if (ranks[r]["pairs"][0] == ranks[r]["pairs"][1]) continue;
    if (!first_active)
      EXPECT_GT(checks["per_rank"][r]["seam_bytes_received"].get<std::uint64_t>(), 0u) << "rank " << r;
    first_active = false;
  }
  for (const auto& w : checks["worst_from_rank"]) EXPECT_GE(w["rank"].get<int>(), 0) << w.dump();
}

// validate's report at 1, 2 and 4 ranks against one process, every rank checking its pairs.
void expect_same_validation(const std::string& args, std::vector<int> rank_counts) {
  expect_same_as_one_process("validate " + args + " --json", {}, true, rank_counts,
                             expect_checked_on_every_rank);
}

TEST(Mpi, ValidateOnEveryRankCurvilinearAndTetGenSeries) {
  TVIV_REQUIRE_MPI();
  // Curvilinear 4-cubes (3 pairs: at 4 ranks one rank is idle and the seam passes it by) and
  // the prism path (TetGen box: ~2.5 s of meshing per process, so two ranks only).
  expect_same_validation("--data synthetic:tapered-cylinder --synth-steps 4 --alpha 0.7 --beta 0.9",
                         {2, 4});
  expect_same_validation("--data synthetic:tet-box --synth-steps 3 --alpha 20 --beta 40", {2});
}

// The .tv4 of a one-process extraction, parsed as extract_io.hpp lays it out: the index of the
// first simplex of pair `step - 1` with a facet on step `step` (four vertices whose keys lie on
// it), i.e. one that the pair after it shares a facet with across that step.
std::int64_t simplex_with_a_facet_on_step(const fs::path& tv4, std::uint64_t nodes, std::uint64_t cells,
                                          std::uint64_t step) {
  const std::string b = test::read_text(tv4);
  auto u64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    std::memcpy(&v, b.data() + at, 8);
    return v;
  };
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, b.data() + at, 4);
    return v;
  };
  if (b.size() < 56 || b.compare(0, 8, "TVIV4SX\n") != 0) return -1;
  const std::uint64_t points = u64(16), simplices = u64(24);
  const std::size_t keys = 56 + points * 40, simplex_at = keys + points * 24, cell_at = simplex_at + simplices * 20;
  auto on_step = [&](std::uint32_t p) {
    const std::uint64_t a = u64(keys + 24 * p), c = u64(keys + 24 * p + 8);
    return a / nodes == step && c / nodes == step;
  };
  for (std::uint64_t s = 0; s < simplices; ++s) {
    if (u64(cell_at + 8 * s) / cells != step - 1) continue;
    int on = 0;
    for (int v = 0; v < 5; ++v) on += on_step(u32(simplex_at + 20 * s + 4 * v));
    if (on >= 4) return static_cast<std::int64_t>(s);
  }
  return -1;
}

// A crack at the seam of two ranks' blocks: a simplex of rank 0's last pair with a facet on the
// step it shares with rank 1's first pair, left out (validate --drop-simplex). Only the pairing
// across the seam sees that facet used once. Every rank exits 1; the report (printed once, by
// rank 0) is the one-process report, the crack counted and the worst offender named alike.
TEST(Mpi, CrackAtTheRankSeamFailsEveryRankWithTheOneProcessReport) {
  TVIV_REQUIRE_MPI();
  test::TempDir dir;
  // 4 pairs: at 2 ranks the seam is step 2 (rank 0 has pairs 0, 1); at 4 ranks every step is one.
  ASSERT_EQ(test::run_tviv("extract " + kBlobs + " --quiet -o '" + (dir / "x.tv4").string() + "'").exit_code, 0);
  const std::int64_t drop = simplex_with_a_facet_on_step(dir / "x.tv4", 16 * 16 * 16, 15 * 15 * 15, 2);
  ASSERT_GE(drop, 0) << "no simplex of pair 1 has a facet on step 2";
  // The per-facet form (the seam step's facet uses held and paired across the ranks) at 2 and 4
  // ranks, as text and JSON; the certificate (the seam pair's cells compared with the next
  // pair's) at 2, as JSON.
  for (const auto& [form, rank_counts] : std::vector<std::pair<std::string, std::vector<int>>>{
           {" --exhaustive-checks", {2, 4}}, {"", {2}}}) {
    SCOPED_TRACE("form" + form);
    const std::string args = "validate " + kBlobs + form + " --drop-simplex " + std::to_string(drop) + " --quiet";
    const auto one_json = run_ranks(0, args + " --json");
    ASSERT_EQ(one_json.exit_code, 1) << one_json.err;
    const auto expected = nlohmann::json::parse(one_json.out);
    ASSERT_FALSE(expected["validation"]["passed"].get<bool>());
    if (!form.empty())  // the per-facet form counts the seam facet as a crack
      EXPECT_GT(expected["validation"]["facets"]["cracks"].get<int>(), 0);
    const auto one = form.empty() ? test::CommandResult{} : run_ranks(0, args);
    for (int ranks : rank_counts) {
      SCOPED_TRACE("ranks " + std::to_string(ranks));
      const auto j = run_ranks(ranks, args + " --json");
      EXPECT_EQ(j.exit_code, 1) << j.err;
      EXPECT_EQ(j.err, "");
      const auto parsed = nlohmann::json::parse(j.out);
      EXPECT_EQ(comparable(parsed), comparable(expected));
      expect_checked_on_every_rank(parsed);
      if (!form.empty() && ranks == 2) {
        const auto r = run_ranks(ranks, args);
        EXPECT_EQ(r.exit_code, 1) << r.err;
        EXPECT_EQ(r.out, one.out);
        EXPECT_NE(r.out.find("FAIL  facets"), std::string::npos) << r.out;
      }
    }
  }
}

// SIGTERM to one rank (the last one mpirun started) while rank 0 writes a distributed
// extraction's boundary pieces: the run fails (mpirun stops the other ranks) and leaves nothing:
// no temporary, no .tv4 (joined only at the end), no .pvd index and no hidden piece folder.
// Seen to fail before main's 77b1dee (the hidden .x_iso_alpha.pieces-N/ folders stayed, 58
// complete pieces). Not covered: a signal to mpirun itself (bench/RESULTS.md, Session 8).
TEST(Mpi, InterruptedDistributedRunLeavesNoPartialOutput) {
  TVIV_REQUIRE_MPI();
  const char* bin = std::getenv("TVIV_BIN");
  ASSERT_NE(bin, nullptr);
  test::TempDir dir;
  const fs::path out = dir / "x.tv4";
  const std::string cmd = std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 exec '") +
                          kMpiexec + "' -q --oversubscribe -np 2 '" + bin +
                          "' extract --data synthetic:blobs --synth-dims 24 24 24 --synth-steps 60 "
                          "--alpha 20 --beta 40 --boundaries --no-validate --quiet -o '" +
                          out.string() + "' >/dev/null 2>&1";
  std::vector<std::string> args{"/bin/sh", "-c", cmd};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(::posix_spawn(&pid, "/bin/sh", nullptr, nullptr, argv.data(), environ), 0);
  // Wait until rank 0 has written something (so the signal lands mid-run), at most 120 s.
  auto anything = [&] {
    for (const auto& e : fs::recursive_directory_iterator(dir.path()))
      if (e.is_regular_file()) return true;
    return false;
  };
  bool mid_run = false;
  int status = 0;
  bool ended = false;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!mid_run && !ended && std::chrono::steady_clock::now() < give_up) {
    mid_run = anything();
    if (!mid_run) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ended = ::waitpid(pid, &status, WNOHANG) == pid;
  }
  ASSERT_FALSE(ended) << "the run ended before it wrote anything";
  // mpirun's children are the ranks (Open MPI starts local ranks itself).
  std::vector<pid_t> ranks;
  {
    std::ifstream children("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
    for (long child; children >> child;) ranks.push_back(static_cast<pid_t>(child));
  }
  ASSERT_FALSE(ranks.empty()) << "no rank process under mpirun";
  ::kill(ranks.back(), SIGTERM);
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(mid_run) << "nothing written within 120 s";
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the interrupted run succeeded";
  EXPECT_FALSE(fs::exists(out)) << "a .tv4 from an interrupted run";
  for (const auto& e : fs::recursive_directory_iterator(dir.path()))
    ADD_FAILURE() << "left behind by an interrupted run: " << e.path();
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


// --- Drawing and projecting on every rank (h-mpidraw) ---
//
// tviv render (a volume scene) and tviv project to a .pvd run their pairs on every rank:
// the pairs' depth images are added on rank 0 in pair order, the pieces written by their ranks
// (distributed.hpp). Why these can fail: a rank's first pair is assembled from the points the
// previous block made (StreamStart): named wrongly, its tetrahedra (and the .vtu) change; its
// pieces must be numbered by pair and its simplices offset by the earlier blocks' count
// (source_simplex, the checks' worst indices); and float sums depend on their order. Verified by
// hand (2026-12-22): rank 0 taking the other ranks' images in reverse rank order made the
// viscous-fingers PNG below differ at 3 ranks (byte 80; tau 0.497108251319819 became
// 0.4971082202636978). The blobs scene at 64 x 64 did NOT show that reversal (its few pairs
// overlap little; a one-ulp change rarely moves a 16-bit value): the viscous-fingers case is the
// one that tests the order.

// Runs `args` as one process and at each of `rank_counts`; every file in `files` must be
// byte-identical and the --json reports identical modulo per-rank fields; `inspect` sees each
// distributed report.
void expect_identical_on_every_rank(const std::string& args, const std::vector<std::string>& files,
                                    const std::vector<int>& rank_counts,
                                    const std::function<void(const nlohmann::json&, int)>& inspect) {
  test::TempDir dir;
  std::vector<int> runs{0};
  runs.insert(runs.end(), rank_counts.begin(), rank_counts.end());
  nlohmann::json one;
  for (int ranks : runs) {
    SCOPED_TRACE("ranks " + std::to_string(ranks));
    const fs::path out = dir / ("n" + std::to_string(ranks));
    fs::create_directories(out);
    const auto r = run_ranks(ranks, with_out(args, out) + " --quiet --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    if (ranks == 0) {
      one = j;
      continue;
    }
    EXPECT_EQ(comparable(j), comparable(one));
    ASSERT_TRUE(j.contains("distributed"));
    inspect(j["distributed"], ranks);
    for (const std::string& name : files) {
      const std::string a = test::read_text(dir / "n0" / name), b = test::read_text(out / name);
      ASSERT_GT(a.size(), 200u) << name << " is too small to show anything";
      EXPECT_TRUE(a == b) << name << " differs between one process and " << ranks << " ranks";
    }
  }
}

// The images rank 0 received from the others (the drawing ran on every rank).
std::uint64_t images_received(const nlohmann::json& d) {
  return d.contains("drawing_summed") ? d["drawing_summed"]["images_received"].get<std::uint64_t>() : 0;
}

TEST(Mpi, RenderDrawsOnEveryRankIdenticalAtOneToFourRanks) {
  TVIV_REQUIRE_MPI();
  const std::string scene = "render --data synthetic:blobs --synth-dims 16 16 16 --synth-steps 5 "
                            "--interval 20 40 --size 64 64 --bits 16";
  // 4 pairs: rank 0 draws its own (4 / R), the others' images come to it (per canvas).
  auto drawn_everywhere = [](unsigned canvases) {
    return [canvases](const nlohmann::json& d, int ranks) {
      EXPECT_EQ(images_received(d), canvases * (4u - 4u / unsigned(ranks)));
      if (ranks > 1) EXPECT_GT(d["drawing_summed"]["bytes_sent"].get<std::uint64_t>(), 0u);
    };
  };
  expect_identical_on_every_rank(scene + " -o {out}/r.png", {"r.png"}, {1, 2, 3, 4}, drawn_everywhere(1));
  // Maximum intensity, and an explicit tau with the CPU reference drawn and compared too.
  expect_identical_on_every_rank(scene + " --effects volume,maximum_intensity -o {out}/m.png",
                                 {"m.png"}, {4}, drawn_everywhere(1));
  expect_identical_on_every_rank(scene + " --tau 0.5 --compare -o {out}/c.png",
                                 {"c.png", "c_reference.png"}, {3}, drawn_everywhere(2));
  // Volumetric boundaries stay on rank 0 (their pieces carry faces from pair to pair).
  expect_identical_on_every_rank(
      scene + " --effects volume,volumetric_boundaries,priority_sort -o {out}/b.png", {"b.png"}, {2},
      [](const nlohmann::json& d, int) { EXPECT_EQ(images_received(d), 0u); });
}

TEST(Mpi, ViscousFingersRenderDrawsOnEveryRankIdentical) {
  TVIV_REQUIRE_MPI();
  TVIV_REQUIRE_DATA("viscous-fingers/data.csv");
  const std::string csv = test::data_file("viscous-fingers/data.csv").string();
  // Four real steps (three pairs: at 3 ranks one each, two seams) at 256 x 256, 16 bits: the order of the
  // per-pair sums shows in this PNG (see above).
  expect_identical_on_every_rank(
      "render --data '" + csv + "' --steps 1:4 --interval 20 40 --size 256 256 --bits 16 -o {out}/v.png",
      {"v.png"}, {3}, [](const nlohmann::json& d, int) { EXPECT_EQ(images_received(d), 2u); });
}

TEST(Mpi, ProjectWritesPiecesOnEveryRankIdentical) {
  TVIV_REQUIRE_MPI();
  const std::vector<std::string> files = {"p.pvd", "p/piece_00000.vtu", "p/piece_00001.vtu",
                                          "p/piece_00002.vtu", "p/piece_00003.vtu"};
  expect_identical_on_every_rank(
      "project " + kBlobs + " -o {out}/p.pvd", files, {1, 3, 4}, [](const nlohmann::json& d, int ranks) {
        // Every rank wrote the pieces of its own pairs.
        std::uint64_t written = 0;
        for (const auto& r : d["per_rank"]) {
          const auto mine = r["projecting"]["pieces_written"].get<std::uint64_t>();
          EXPECT_EQ(mine, r["pairs"][1].get<std::uint64_t>() - r["pairs"][0].get<std::uint64_t>());
          written += mine;
        }
        EXPECT_EQ(written, 4u);
        if (ranks > 1) EXPECT_GT(d["projecting_summed"]["bytes_sent"].get<std::uint64_t>(), 0u);
      });
  // One .vtu stays on rank 0 (the pairs come to it through the stream).
  expect_identical_on_every_rank("project " + kBlobs + " -o {out}/one.vtu", {"one.vtu"}, {2},
                                 [](const nlohmann::json& d, int) { EXPECT_FALSE(d.contains("projecting_summed")); });
}

// The negative control of the comparisons above: one changed byte in a piece is a difference.
TEST(Mpi, ProjectComparisonSeesOneTamperedByte) {
  TVIV_REQUIRE_MPI();
  test::TempDir dir;
  const auto r = run_ranks(2, "project " + kBlobs + " --quiet -o '" + (dir / "p.pvd").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto one = run_ranks(0, "project " + kBlobs + " --quiet -o '" + (dir / "q.pvd").string() + "'");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const fs::path piece = dir / "p" / "piece_00002.vtu";
  std::string text = test::read_text(piece);
  EXPECT_EQ(text, test::read_text(dir / "q" / "piece_00002.vtu"));
  const std::size_t at = text.find("<DataArray");
  ASSERT_NE(at, std::string::npos);
  text[text.find('>', at) + 2] ^= 1;  // a byte of the first array's values
  EXPECT_NE(text, test::read_text(dir / "q" / "piece_00002.vtu"));
}

// A rank that cannot write its piece (a file size limit on rank 1 alone: 500 KB, its pair's piece
// is 534 KB; the others' limits are unchanged): every rank exits 2, one line naming the file,
// and neither the .pvd nor any piece is left.
TEST(Mpi, ProjectPieceWriteFailureOnOneRankLeavesNothing) {
  TVIV_REQUIRE_MPI();
  const char* bin = std::getenv("TVIV_BIN");
  ASSERT_NE(bin, nullptr);
  test::TempDir dir;
  const std::string run = std::string("'") + bin + "' project " + kBlobs + " --quiet -o '" +
                          (dir / "p.pvd").string() + "'";
  test::TempDir logs;
  const fs::path err = logs / "err.txt";
  const std::string cmd = std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '") +
                          kMpiexec + "' -q --oversubscribe -np 1 " + run +
                          " : -np 1 bash -c \\\"ulimit -f 500; exec " + run + "\\\" : -np 2 " + run +
                          " >/dev/null 2>'" + err.string() + "' </dev/null";
  const int status = std::system(("bash -c \"" + cmd + "\"").c_str());
  const std::string text = test::read_text(err);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2) << text;
  EXPECT_EQ(test::count_lines(text), 1) << text;
  EXPECT_NE(text.find("piece_00001.vtu"), std::string::npos) << text;
  EXPECT_TRUE(fs::is_empty(dir.path())) << "a failed run left files behind";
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

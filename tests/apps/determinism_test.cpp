// Same input -> bit-identical output at any thread count (the team's standard, issue 8).
//
// Each stage is run through the tviv program at 1, 2 and 8 worker threads (--threads, a
// tbb::global_control in main.cpp) and the output files are compared byte for byte: the .tv4
// of `tviv extract` (streamed, and with its boundary pieces and a slice, streamed and in memory), the .vtu tetrahedra of `tviv project`, and the PNG of
// `tviv render` (projected tetrahedra and the CPU reference). The llvmpipe rasteriser's own
// thread count (LP_NUM_THREADS) is varied along with --threads.
//
// Why this can fail: extraction cuts cells into chunks of --chunk-cells (here 64, so a pair of
// 31^3-cell steps is ~470 chunks that the TBB scheduler hands to workers in a different order
// on every run) and merges the chunk buffers in cell order, numbering vertices by first use. If
// the merge instead appended buffers as workers finished (or numbered vertices in a shared
// concurrent map, or summed floating-point totals in task order), the vertex numbering, and so
// every byte after the .tv4 header, would differ between 1 and 8 threads. Verified once by hand
// (2026-12-12): merging the chunk buffers of extract_interval_volume.cpp in the order the chunks
// finished (an atomic counter) instead of chunk order made ExtractTv4IsIdenticalAtOneTwoEight-
// Threads fail (first difference at byte 17888 with 2 threads, 13280 with 8); restoring chunk
// order made it pass. (Merging in reverse chunk order would NOT fail it: that is a different
// but still thread-independent output.)
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;

const std::vector<int> kThreadCounts{1, 2, 8};

// Blobs on 32^3 nodes over 3 steps: moving, merging and vanishing components, so the interval
// volume crosses most chunks and many distinct cases (a field inside everywhere would give the
// same few simplices per chunk and hide a reordering).
const std::string kData =
    "--data synthetic:blobs --synth-dims 32 32 32 --synth-steps 3 --alpha 20 --beta 40";

// Runs tviv with `threads` TBB workers and as many llvmpipe threads; exit code 0 expected.
void run_at(int threads, const std::string& args) {
  const char* bin = std::getenv("TVIV_BIN");
  ASSERT_NE(bin, nullptr);
  const std::string cmd = "LP_NUM_THREADS=" + std::to_string(threads) + " '" + bin + "' " + args +
                          " --threads " + std::to_string(threads) + " --quiet >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

// The first byte offset where two files differ, or -1 when identical.
long first_difference(const std::string& a, const std::string& b) {
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i)
    if (a[i] != b[i]) return static_cast<long>(i);
  return a.size() == b.size() ? -1 : static_cast<long>(n);
}

// Runs `args` (with {out} replaced by a per-thread-count folder) at each thread count and
// checks that each of `files` is byte-identical across them, and not trivially small.
void expect_identical(const std::string& args, const std::vector<std::string>& files,
                      std::size_t min_bytes, const std::vector<int>& thread_counts = kThreadCounts) {
  test::TempDir dir;
  for (int threads : thread_counts) {
    const fs::path out = dir / ("t" + std::to_string(threads));
    fs::create_directories(out);
    std::string a = args;
    for (std::size_t at; (at = a.find("{out}")) != std::string::npos;)
      a.replace(at, 5, "'" + out.string() + "'");
    run_at(threads, a);
  }
  for (const std::string& name : files) {
    const std::string one = test::read_text(dir / "t1" / name);
    ASSERT_GE(one.size(), min_bytes) << name << " is too small to show anything";
    for (int threads : thread_counts) {
      const std::string other = test::read_text(dir / ("t" + std::to_string(threads)) / name);
      EXPECT_EQ(first_difference(one, other), -1)
          << name << " differs between 1 and " << threads << " threads";
    }
  }
}

TEST(Determinism, ExtractTv4IsIdenticalAtOneTwoEightThreads) {
  // Streamed to the file (and checked) pair by pair: ~470 chunks per step pair. (--no-validate
  // writes the same bytes through the same writer.)
  expect_identical("extract " + kData + " --chunk-cells 64 -o {out}/x.tv4", {"x.tv4"}, 100000);
}

TEST(Determinism, ExtractWithPiecesIsIdenticalAtOneTwoEightThreads) {
  // Streamed: the iso pieces one .vtu per pair, the pieces at t1/t2 and the slice from the
  // first and last pair (the --in-memory reference writes the same bytes for those and the .tv4:
  // StreamedAndInMemoryExtractionAgree).
  expect_identical("extract " + kData +
                       " --chunk-cells 64 --boundaries --slice 0.5 --no-validate -o {out}/x.tv4",
                   {"x.tv4", "x_iso_alpha.pvd", "x_iso_alpha/piece_00000.vtu",
                    "x_iso_beta/piece_00001.vtu", "x_volume_t2.vtu", "x_surface_beta_t1.vtu",
                    "x_slice_0.5.vtu"},
                   250);  // the .pvd of two pieces: 294 bytes
}

TEST(Determinism, ExtractOnTetrahedraAndCurvilinearIsIdentical) {
  // The prism path (TetGen box) and the curvilinear 4-cube path (orientation per cell).
  expect_identical("extract --data synthetic:tet-box --alpha 20 --beta 40 --chunk-cells 64 "
                   "--no-validate -o {out}/x.tv4",
                   {"x.tv4"}, 10000);
  expect_identical("extract --data synthetic:tapered-cylinder --alpha 0.7 --beta 0.9 "
                   "--chunk-cells 64 --no-validate -o {out}/x.tv4",
                   {"x.tv4"}, 10000);
}

// The two paths of `tviv extract`: streamed pair by pair (checked pair by pair,
// StreamingConsistency; boundary pieces and slices per pair, PairBoundaryExtractor and
// slice_pair_step) and the whole volume in memory (--in-memory). Same .tv4 bytes, the same
// validation report, the same boundary and slice counts, and the same bytes for what belongs to
// one step (the volumes and surfaces at t1 and t2, the slices: inside a pair, at an interior
// step and at the last time), on each grid kind. The iso pieces are one .vtu per pair against
// one file: the same number of tetrahedra in all.
TEST(Determinism, StreamedAndInMemoryExtractionAgree) {
  struct Run {
    std::string data, slices;
  };
  for (const Run& run :
       // Steps at times 0, 1, 2, ...: slices inside a pair, at interior steps, at the ends.
       {Run{"synthetic:blobs --synth-steps 4 --alpha 20 --beta 40", "--slice 0.5 --slice 1 --slice 3"},
        Run{"synthetic:linear --synth-steps 3 --alpha 0.2 --beta 0.6", "--slice 1 --slice 0.25"},
        Run{"synthetic:tet-box --alpha 20 --beta 40", "--slice 0.5 --slice 1"},
        Run{"synthetic:tapered-cylinder --alpha 0.7 --beta 0.9", "--slice 0 --slice 0.5"}}) {
    SCOPED_TRACE(run.data);
    test::TempDir dir;
    const auto streamed = test::run_tviv("extract --data " + run.data + " --boundaries " +
                                         run.slices + " --json --quiet -o '" +
                                         (dir / "a.tv4").string() + "'");
    const auto in_memory = test::run_tviv("extract --data " + run.data + " --boundaries " +
                                          run.slices + " --in-memory --json --quiet -o '" +
                                          (dir / "b.tv4").string() + "'");
    ASSERT_EQ(streamed.exit_code, 0) << streamed.err;
    ASSERT_EQ(in_memory.exit_code, 0) << in_memory.err;
    const auto a = nlohmann::json::parse(streamed.out), b = nlohmann::json::parse(in_memory.out);
    EXPECT_TRUE(a["streamed"].get<bool>());
    EXPECT_FALSE(b["streamed"].get<bool>());
    EXPECT_EQ(a["validation"], b["validation"]);
    EXPECT_TRUE(a["validation"]["passed"].get<bool>()) << a["validation"].dump(1);
    EXPECT_EQ(a["boundaries"], b["boundaries"]);
    EXPECT_GT(a["boundaries"]["iso_alpha_tets"].get<std::uint64_t>() +
                  a["boundaries"]["iso_beta_tets"].get<std::uint64_t>(), 100u);
    EXPECT_GT(a["stats"]["simplices"].get<std::uint64_t>(), 1000u);
    EXPECT_EQ(first_difference(test::read_text(dir / "a.tv4"), test::read_text(dir / "b.tv4")), -1);
    std::vector<std::string> one_step = {"_volume_t1.vtu", "_volume_t2.vtu", "_surface_alpha_t1.vtu",
                                         "_surface_beta_t1.vtu", "_surface_alpha_t2.vtu",
                                         "_surface_beta_t2.vtu"};
    ASSERT_EQ(a["slices"].size(), b["slices"].size());
    for (std::size_t i = 0; i < a["slices"].size(); ++i) {
      for (const char* key : {"time", "tets", "volume", "degenerate_dropped"})
        EXPECT_EQ(a["slices"][i][key], b["slices"][i][key]) << key;
      one_step.push_back(fs::path(a["slices"][i]["file"].get<std::string>()).filename().string().substr(1));
    }
    for (const std::string& suffix : one_step) {
      const std::string x = test::read_text(dir / ("a" + suffix));
      EXPECT_GT(x.size(), 200u) << suffix;
      EXPECT_EQ(first_difference(x, test::read_text(dir / ("b" + suffix))), -1) << suffix;
    }
    // The iso pieces: a .pvd naming one piece per step pair, all there.
    const std::string pvd = test::read_text(dir / "a_iso_alpha.pvd");
    const std::size_t pairs = a["stats"]["steps"].get<std::size_t>() - 1;
    for (std::size_t k = 0; k < pairs; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "piece_%05zu.vtu", k);
      EXPECT_NE(pvd.find(std::string("a_iso_alpha/") + name), std::string::npos) << name;
      EXPECT_TRUE(fs::exists(dir / "a_iso_alpha" / name)) << name;
      EXPECT_TRUE(fs::exists(dir / "a_iso_beta" / name)) << name;
    }
  }
}

TEST(Determinism, ProjectedTetrahedraAreIdenticalAtOneTwoEightThreads) {
  expect_identical("project " + kData + " --no-validate -o {out}/x.vtu", {"x.vtu"}, 100000);
}

TEST(Determinism, RenderedPngIsIdenticalAtOneTwoEightThreads) {
  expect_identical("render --effects volume,boundary_surfaces --data synthetic:blobs "
                   "--steps 1:2 --interval 20 40 --size 160 120 -o {out}/x.png",
                   {"x.png"}, 1000);
  expect_identical("render --reference --effects volume --data synthetic:blobs --steps 1:2 --interval 20 40 "
                   "--size 64 48 -o {out}/x.png",
                   {"x.png"}, 500);  // two blobs on black: ~800 bytes compressed
}

// Issue 14: a render streamed over several step pairs (every step by default: 4 here, so three
// pairs drawn one after the other and their depth images summed in pair order, the auto tau's
// estimate accumulated over the same pass) is byte-identical at any thread count; also with the
// CPU reference, which streams the same way. (Maximum compositing takes a maximum, exact in any
// order: tests/render/stream_render_test.cpp shows it equal to the whole frame.)
// At 1 and 2 threads (each row a few tenths of a second: this test stays within the 3 s a test
// may take; the 8-thread rows above cover the renderer itself).
TEST(Determinism, StreamedRenderIsIdenticalAtOneAndTwoThreads) {
  const std::string data = "--data synthetic:blobs --synth-dims 14 14 14 --synth-steps 4 --interval 20 40";
  expect_identical("render --effects volume " + data + " --size 96 72 --bits 16 -o {out}/x.png",
                   {"x.png"}, 1000, {1, 2});
  expect_identical("render --reference --effects volume " + data + " --size 32 24 --bits 16 -o {out}/x.png",
                   {"x.png"}, 300, {1, 2});
}

}  // namespace
}  // namespace tviv

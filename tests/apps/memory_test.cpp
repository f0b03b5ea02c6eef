// Memory stays flat over long series (issue 8): `tviv extract` streams the 4D interval volume
// to its .tv4 (and checks it) one step pair at a time, so 30 steps cost no more peak memory
// than 3 although the file is ~5 times larger. A resource assertion (peak resident set of the
// child, from wait4's ru_maxrss), not a timing one.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;

struct MeasuredRun {
  int exit_code = -1;
  long peak_kib = 0;  // ru_maxrss of the child (KiB on Linux)
};

// Runs the tviv program directly (fork + execv, no shell, so ru_maxrss is tviv's own) with
// `args` split on spaces; stdout and stderr go to /dev/null.
MeasuredRun run_measured(const std::string& args) {
  const char* bin = std::getenv("TVIV_BIN");
  EXPECT_NE(bin, nullptr);
  std::vector<std::string> words{bin ? bin : "tviv"};
  std::istringstream is(args);
  for (std::string w; is >> w;) words.push_back(w);
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  MeasuredRun r;
  int status = 0;
  struct rusage usage {};
  if (pid > 0 && ::wait4(pid, &status, 0, &usage) == pid) {
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.peak_kib = usage.ru_maxrss;
  }
  return r;
}

// Moving blobs on n^3 nodes (a synthetic series computed per step on demand, so the input
// itself costs two steps at a time).
std::string extract_args(int n, int steps, const fs::path& out, const std::string& extra) {
  const std::string d = std::to_string(n);
  return "extract --data synthetic:blobs --synth-dims " + d + " " + d + " " + d +
         " --synth-steps " + std::to_string(steps) + " --alpha 20 --beta 40 --quiet " + extra +
         " -o " + out.string();
}

// The program alone (its libraries: CGAL, TBB, OSMesa/LLVM, ~56 MB resident): the figures
// below compare what extraction adds on top of it.
long program_peak_kib() {
  const MeasuredRun r = run_measured("--version");
  EXPECT_EQ(r.exit_code, 0);
  return r.peak_kib;
}

// The factor. The streamed run holds the grid's node positions, two steps' values, one pair's
// piece and hash map (kept at the largest pair's capacity) and the keys on the shared step,
// none of which depends on the number of steps, plus the table entries of the cases met so far
// (more distinct cases over a longer series: ~2400 for 3 steps, ~5900 for 30, ~1 MB) and
// allocator slack. Measured on 48^3 blobs: +28 MB over the program for 3 steps, +32 MB for 30
// and 99 steps (x1.16). 1.3 leaves room for another allocator or thread count; holding the
// volume in memory instead adds ~15 MB per extra step pair here (x4 from 3 to 10 steps even
// on 32^3), far outside it, as the second test shows.
constexpr double kFlatFactor = 1.3;

TEST(Memory, StreamedExtractionPeakIsFlatFromThreeToThirtySteps) {
  test::TempDir dir;
  const long base = program_peak_kib();
  const MeasuredRun three = run_measured(extract_args(48, 3, dir / "three.tv4", "--no-validate"));
  const MeasuredRun thirty = run_measured(extract_args(48, 30, dir / "thirty.tv4", "--no-validate"));
  ASSERT_EQ(three.exit_code, 0);
  ASSERT_EQ(thirty.exit_code, 0);
  const auto size3 = fs::file_size(dir / "three.tv4"), size30 = fs::file_size(dir / "thirty.tv4");
  // The output really grows (so flat memory is not an empty or shrinking volume): the blobs'
  // motion is spread over the series, so 15 times the pairs give ~5 times the bytes.
  EXPECT_GT(size30, 4 * size3);
  std::cout << "peak RSS: program " << base << " KiB; 3 steps " << three.peak_kib << " KiB ("
            << size3 / 1024 << " KiB written), 30 steps " << thirty.peak_kib << " KiB ("
            << size30 / 1024 << " KiB written)\n";
  ASSERT_GT(three.peak_kib, base);
  EXPECT_LE(double(thirty.peak_kib - base), kFlatFactor * double(three.peak_kib - base))
      << "peak memory grows with the number of steps";
}

// The default `tviv extract` checks the volume too, pair by pair (StreamingConsistency): it
// holds one pair's facets (five per simplex, sorted) and the facets of the time step two pairs
// share, so its working set follows the largest pair, not the series. The factor is wider than
// for the bare extraction because the largest pair itself differs between the two series (the
// blobs merge in the middle of the motion, which the 30-step series samples and the 3-step one
// does not). Measured on 48^3: +67 MB for 3 steps, +84 MB for 30 and +82 MB for 99 (x1.25); on
// the 32^3 series used here (to keep the test short): +22 MB and +27 MB (x1.25). In memory, the
// same checks on 48^3 cost +100 MB for 3 steps and +387 MB for 10 (bench/RESULTS.md).
constexpr double kValidatedFlatFactor = 1.5;

TEST(Memory, StreamedValidatedExtractionPeakIsFlatFromThreeToThirtySteps) {
  test::TempDir dir;
  const long base = program_peak_kib();
  const MeasuredRun three = run_measured(extract_args(32, 3, dir / "three.tv4", ""));
  const MeasuredRun thirty = run_measured(extract_args(32, 30, dir / "thirty.tv4", ""));
  ASSERT_EQ(three.exit_code, 0) << "the checks failed";
  ASSERT_EQ(thirty.exit_code, 0) << "the checks failed";
  std::cout << "peak RSS validated: program " << base << " KiB; 3 steps " << three.peak_kib
            << " KiB, 30 steps " << thirty.peak_kib << " KiB\n";
  ASSERT_GT(three.peak_kib, base);
  EXPECT_LE(double(thirty.peak_kib - base), kValidatedFlatFactor * double(three.peak_kib - base));
}

// The measurement can tell: the in-memory path (--in-memory --boundaries: the whole volume held)
// grows with the series, well beyond the factor above.
TEST(Memory, InMemoryExtractionPeakGrowsWithTheSeries) {
  test::TempDir dir;
  const long base = program_peak_kib();
  const std::string extra = "--no-validate --in-memory --boundaries";
  const MeasuredRun three = run_measured(extract_args(32, 3, dir / "three.tv4", extra));
  const MeasuredRun ten = run_measured(extract_args(32, 10, dir / "ten.tv4", extra));
  ASSERT_EQ(three.exit_code, 0);
  ASSERT_EQ(ten.exit_code, 0);
  std::cout << "peak RSS in memory: program " << base << " KiB; 3 steps " << three.peak_kib
            << " KiB, 10 steps " << ten.peak_kib << " KiB\n";
  EXPECT_GT(double(ten.peak_kib - base), 2 * kFlatFactor * double(three.peak_kib - base));
}

// Issue 14: `tviv extract --boundaries --slice c` streams too: each pair is cut into its
// boundary pieces (its five facets per simplex sorted, the faces on the step it shares with the
// next pair held until that pair comes), its iso pieces written (one .vtu per pair) and sliced
// where c falls, then dropped; kept to the end is one step's worth (the volumes and surfaces at
// t1 and t2, the slice). None of that depends on the number of steps. Measured on 24^3 blobs,
// without the checks (the row above holds their memory): +12.3 MB over the program for 3 steps,
// +15.4 MB for 10 (x1.25; x1.25 on 32^3 too: +25.8 and +32.3 MB), the remaining growth being
// the table entries met so far and the largest pair of the longer series (as above). 1.5 leaves
// room for allocator and thread-count noise; the whole volume held (--in-memory --boundaries)
// grows x3.6 from 3 to 10 steps on 32^3 (InMemoryExtractionPeakGrowsWithTheSeries), far outside.
// With the checks on, 24^3 measured +16.8 and +24.4 MB (x1.45): the streamed checks alone grow
// x1.7 there (+9.7 and +16.5 MB), the pieces add the same ~7-8 MB at both lengths.
constexpr double kPiecesFlatFactor = 1.5;

TEST(Memory, StreamedPiecesAndSlicesPeakIsFlatFromThreeToTenSteps) {
  test::TempDir dir;
  const long base = program_peak_kib();
  const std::string extra = "--no-validate --boundaries --slice 1.5";  // in the second pair
  const MeasuredRun three = run_measured(extract_args(24, 3, dir / "three.tv4", extra));
  const MeasuredRun ten = run_measured(extract_args(24, 10, dir / "ten.tv4", extra));
  ASSERT_EQ(three.exit_code, 0);
  ASSERT_EQ(ten.exit_code, 0);
  // The pieces are really streamed: ten steps give more pieces than three.
  EXPECT_TRUE(fs::exists(dir / "ten_iso_alpha" / "piece_00008.vtu"));
  EXPECT_FALSE(fs::exists(dir / "three_iso_alpha" / "piece_00002.vtu"));
  std::cout << "peak RSS pieces and slices: program " << base << " KiB; 3 steps " << three.peak_kib
            << " KiB, 10 steps " << ten.peak_kib << " KiB\n";
  ASSERT_GT(three.peak_kib, base);
  EXPECT_LE(double(ten.peak_kib - base), kPiecesFlatFactor * double(three.peak_kib - base))
      << "peak memory of extract --boundaries --slice grows with the number of steps";
}

// Issue 14: `tviv project -o X.pvd` projects, validates and writes each step pair as it comes,
// so its peak does not grow with the steps; `-o X.vtu` (one file) holds every tetrahedron and
// does (the control that shows the measurement can tell). 24^3 blobs, 3 against 10 steps.
// Measured: +27 MB over the program for 3 steps, +30 MB for 10 (x1.13; x1.19 on 32^3 at 3 and 12
// steps); the one-file control +47 MB and +203 MB (x4.3, validators off to keep it short).
std::string project_args(int steps, const fs::path& out, const std::string& extra = "") {
  return "project --data synthetic:blobs --synth-dims 24 24 24 --synth-steps " +
         std::to_string(steps) + " --alpha 20 --beta 40 --quiet " + extra + " -o " + out.string();
}

TEST(Memory, StreamedProjectionPeakIsFlatAndOneFileGrows) {
  test::TempDir dir;
  const long base = program_peak_kib();
  const MeasuredRun three = run_measured(project_args(3, dir / "three.pvd"));
  const MeasuredRun ten = run_measured(project_args(10, dir / "ten.pvd"));
  const MeasuredRun three_one = run_measured(project_args(3, dir / "three.vtu", "--no-validate"));
  const MeasuredRun ten_one = run_measured(project_args(10, dir / "ten.vtu", "--no-validate"));
  for (const auto* r : {&three, &ten, &three_one, &ten_one}) ASSERT_EQ(r->exit_code, 0);
  std::cout << "peak RSS project: program " << base << " KiB; .pvd 3 steps " << three.peak_kib
            << " KiB, 10 steps " << ten.peak_kib << " KiB; .vtu 3 steps " << three_one.peak_kib
            << " KiB, 10 steps " << ten_one.peak_kib << " KiB\n";
  // The streamed run holds two steps' values, a pair's volume and tetrahedra and the table
  // entries met so far (more distinct cases over more steps): the validated-extraction factor.
  EXPECT_LE(double(ten.peak_kib - base), kValidatedFlatFactor * double(three.peak_kib - base))
      << "streamed projection's peak grows with the number of steps";
  EXPECT_GT(double(ten_one.peak_kib - base), 2 * kValidatedFlatFactor * double(three_one.peak_kib - base))
      << "the one-file control should grow: the measurement cannot tell";
}

// Issue 14: `tviv render` streams too: each step pair is extracted, projected, drawn into the
// accumulated depth image and dropped, with the auto tau's estimate summed in the same pass, so
// its peak does not grow with the steps. Blobs of 24^3, 3 against 10 steps, 128^2 images.
std::string render_args(int steps, const fs::path& out) {
  return "render --data synthetic:blobs --synth-dims 24 24 24 --synth-steps " + std::to_string(steps) +
         " --interval 20 40 --effects volume --size 128 128 --quiet -o " + out.string();
}

// The factor: what the streamed render holds beyond the program is the OpenGL context and its
// framebuffers, the images and the tau estimate (none of which depends on the steps), two
// steps' values, one pair's volume and tetrahedra and the GL buffers sized to the largest pair
// so far (which differs between the two series: the blobs merge in the middle of the motion,
// which the 10-step series samples and the 3-step one does not), and the table entries met so
// far. Measured (2026-12-22, the same blobs written by `tviv synth` and read back): +85 MB over
// the program for 3 steps, +102 MB for 10 (x1.20), so the validated-extraction factor covers it
// with room for another allocator or thread count. The render before issue 14, which held the
// whole volume and its tetrahedra, took +96 MB and +196 MB on the same input (x2.05): far
// outside the factor, so this test fails on it.
TEST(Memory, StreamedRenderPeakIsFlatFromThreeToTenSteps) {
  test::TempDir dir;
  const long base = program_peak_kib();
  const MeasuredRun three = run_measured(render_args(3, dir / "three.png"));
  const MeasuredRun ten = run_measured(render_args(10, dir / "ten.png"));
  ASSERT_EQ(three.exit_code, 0);
  ASSERT_EQ(ten.exit_code, 0);
  std::cout << "peak RSS render: program " << base << " KiB; 3 steps " << three.peak_kib
            << " KiB, 10 steps " << ten.peak_kib << " KiB\n";
  ASSERT_GT(three.peak_kib, base);
  EXPECT_LE(double(ten.peak_kib - base), kValidatedFlatFactor * double(three.peak_kib - base))
      << "streamed render's peak grows with the number of steps";
}

}  // namespace
}  // namespace tviv

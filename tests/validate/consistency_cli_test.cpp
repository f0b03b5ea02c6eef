// `tviv extract` and `tviv validate` end to end: synthetic and real series pass every check,
// outputs are byte-identical at 1 and 2 threads, slices at non-integral times are valid .vtu,
// and bad input is one error line with exit code 2 and no output file.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "test_support.hpp"
#include "tviv/core/io.hpp"
#include "tviv/geometry/extract_io.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;
using test::run_tviv;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(ConsistencyCli, ValidatePassesOnSyntheticFields) {
  for (const char* args : {"--data linear --alpha 0.8 --beta 1.6",
                           "--data constant-plate --alpha 0.5 --beta 1.5",
                           "--data ramp --alpha 8 --beta 12"}) {
    const auto r = run_tviv(std::string("validate ") + args);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.out << r.err;
    EXPECT_NE(r.out.find("PASS"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("pass  volume"), std::string::npos) << args << "\n" << r.out;
  }
}

TEST(ConsistencyCli, ExtractWritesTheVolumePiecesAndSlices) {
  test::TempDir dir;
  const auto r = run_tviv("extract --data blobs --synth-steps 2 --alpha 20 --beta 40 "
                          "--boundaries --slice 0.5 --slice 0.75 --json --quiet -o " +
                          q(dir / "v.tv4"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["stats"]["simplices"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(j["stats"]["cells_visited"].get<std::uint64_t>(), 31u * 31 * 31);
  EXPECT_GT(j["stats"]["cells_crossed"].get<std::uint64_t>(), 0u);
  EXPECT_GE(j["stats"]["cache"]["lookups"].get<std::uint64_t>(),
            j["stats"]["cache"]["misses"].get<std::uint64_t>());
  EXPECT_TRUE(j["validation"]["passed"].get<bool>()) << j["validation"].dump(1);
  EXPECT_TRUE(j["stats"]["seconds"].contains("scan"));
  const SimplexMesh4 m = read_simplex_mesh(dir / "v.tv4");
  EXPECT_EQ(m.simplices.size(), j["stats"]["simplices"].get<std::size_t>());
  for (const auto& s : j["slices"]) {
    const fs::path file = s["file"].get<std::string>();
    ASSERT_TRUE(fs::exists(file));
    const Dataset d = read_dataset(file.string());
    ASSERT_TRUE(std::holds_alternative<TetrahedralGrid>(d.grid));
    EXPECT_EQ(std::get<TetrahedralGrid>(d.grid).tets.size(), s["tets"].get<std::size_t>());
    ASSERT_NE(d.find_point_array("t"), nullptr);
    ASSERT_NE(d.find_point_array("f"), nullptr);
    for (double t : d.find_point_array("t")->values) EXPECT_EQ(t, s["time"].get<double>());
  }
  for (const char* piece : {"_iso_alpha.pvd", "_iso_alpha/piece_00000.vtu", "_volume_t1.vtu",
                            "_surface_alpha_t2.vtu"})
    EXPECT_TRUE(fs::exists(dir / (std::string("v") + piece))) << piece;
  const Dataset v1 = read_dataset((dir / "v_volume_t1.vtu").string());
  EXPECT_EQ(std::get<TetrahedralGrid>(v1.grid).tets.size(),
            j["boundaries"]["volume_t1_tets"].get<std::size_t>());
}

TEST(ConsistencyCli, OutputIsByteIdenticalAtOneAndTwoThreads) {
  test::TempDir dir;
  for (int threads : {1, 2}) {
    const fs::path out = dir / ("t" + std::to_string(threads) + ".tv4");
    const auto r = run_tviv("extract --data blobs --synth-steps 2 --alpha 20 --beta 40 "
                            "--boundaries --slice 0.7 --chunk-cells 64 --quiet --threads " +
                            std::to_string(threads) + " -o " + q(out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  for (const char* suffix : {".tv4", "_iso_beta/piece_00000.vtu", "_volume_t2.vtu",
                             "_surface_beta_t1.vtu", "_slice_0.7.vtu"}) {
    const auto a = test::read_text(dir / (std::string("t1") + suffix));
    const auto b = test::read_text(dir / (std::string("t2") + suffix));
    EXPECT_FALSE(a.empty()) << suffix;
    EXPECT_TRUE(a == b) << suffix << " differs between 1 and 2 threads";
  }
}

// A bounded table cache evicts (so entries are regenerated on later misses) yet the volume is
// the same bytes: entries are a function of the case alone, whichever policy drops them.
TEST(ConsistencyCli, BoundedTableCacheGivesTheSameVolumeUnderEveryPolicy) {
  test::TempDir dir;
  const std::string args =
      "extract --data blobs --synth-steps 2 --alpha 20 --beta 40 --json --quiet --no-validate";
  const auto unbounded = run_tviv(args + " -o " + q(dir / "unbounded.tv4"));
  ASSERT_EQ(unbounded.exit_code, 0) << unbounded.err;
  const auto distinct =
      nlohmann::json::parse(unbounded.out)["stats"]["cache"]["entries"].get<std::uint64_t>();
  ASSERT_GT(distinct, 64u) << "the series must need more cases than the bounded cache holds";
  const auto reference = test::read_text(dir / "unbounded.tv4");
  for (const char* policy : {"clock", "lru", "fifo", "random"}) {
    const fs::path out = dir / (std::string(policy) + ".tv4");
    const auto r = run_tviv(args + " --table-capacity 32 --table-policy " + policy + " -o " + q(out));
    ASSERT_EQ(r.exit_code, 0) << policy << ": " << r.err;
    const auto cache = nlohmann::json::parse(r.out)["stats"]["cache"];
    EXPECT_EQ(cache["policy"], policy);
    EXPECT_EQ(cache["capacity"].get<std::uint64_t>(), 32u);
    EXPECT_LE(cache["entries"].get<std::uint64_t>(), 32u) << policy;
    EXPECT_GT(cache["evictions"].get<std::uint64_t>(), 0u) << policy;
    EXPECT_TRUE(test::read_text(out) == reference) << policy << ": volume differs with eviction";
  }
  const auto bad = run_tviv(args + " --table-policy mru -o " + q(dir / "bad.tv4"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "bad.tv4"));
}

TEST(ConsistencyCli, BadInputIsOneLineAndExitTwoWithoutOutput) {
  test::TempDir dir;
  const std::string out = " -o " + q(dir / "v.tv4");
  const char* cases[] = {
      "extract --data linear --alpha 2 --beta 1",
      "extract --data linear --alpha nan --beta 1",
      "extract --data linear --alpha 0 --beta 1 --steps 2:5",
      "extract --data linear --alpha 0 --beta 1 --steps 2:2",
      "extract --data linear --alpha 0 --beta 1 --slice 7",
      "extract --data no-such-file.vti --alpha 0 --beta 1",
      "validate --data linear --alpha 3 --beta 1",
  };
  for (const char* c : cases) {
    const bool validate = std::string(c).rfind("validate", 0) == 0;
    const auto r = run_tviv(std::string(c) + (validate ? "" : out));
    EXPECT_EQ(r.exit_code, 2) << c << "\n" << r.err;
    EXPECT_EQ(test::count_lines(r.err), 1) << c << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir / "v.tv4")) << c;
  }
  const auto wrong_ext = run_tviv("extract --data linear --alpha 0 --beta 1 -o " + q(dir / "v.vtu"));
  EXPECT_EQ(wrong_ext.exit_code, 2);
  const auto no_folder = run_tviv("extract --data linear --alpha 0 --beta 1 -o " + q(dir / "no" / "v.tv4"));
  EXPECT_EQ(no_folder.exit_code, 2) << no_folder.err;
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

// Streamed pieces and slices: a step in the middle that cannot be read (found after the first
// pair's pieces were written to the temporary piece folders) gives exit 2 naming that step, and
// leaves nothing: no .tv4, no .pvd, no piece folder, no slice.
TEST(ConsistencyCli, ExtractWithPiecesLeavesNothingWhenAMiddleStepFails) {
  test::TempDir in, out;
  const auto synth = run_tviv("synth blobs --dims 16 16 16 --steps 3 --quiet -o " + q(in / "s.pvd"));
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  const fs::path last = in / "s_0002.vti";
  ASSERT_TRUE(fs::exists(last));
  fs::resize_file(last, fs::file_size(last) / 2);  // the header stays, the data is cut
  const auto r = run_tviv("extract --data " + q(in / "s.pvd") +
                          " --alpha 20 --beta 40 --boundaries --slice 0.5 --slice 2 --quiet -o " +
                          q(out / "v.tv4"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("s_0002.vti"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(out.path()));
}

// The acceptance runs on real data.
TEST(ConsistencyCli, ValidatePassesOnViscousFingers) {
  TVIV_REQUIRE_DATA("viscous-fingers/data.csv");
  const auto csv = q(test::data_file("viscous-fingers/data.csv"));
  for (const char* steps : {"1:2", "1:3"}) {
    const auto r = run_tviv("validate --data " + csv + " --steps " + steps + " --alpha 20 --beta 40");
    EXPECT_EQ(r.exit_code, 0) << steps << "\n" << r.out << r.err;
    EXPECT_EQ(r.out.find("FAIL"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("pass  tetgen:alpha@t1"), std::string::npos) << r.out;
  }
}

TEST(ConsistencyCli, ValidatePassesOnTheCombustorScaledInTime) {
  TVIV_REQUIRE_DATA("plot3d-combustor/combq.bin");
  // The steady density as two steps f_k = f (1 + 0.1 k) (a documented time transformation).
  const auto spec = q(test::data_file("plot3d-combustor/combxyz.bin").string() + "+" +
                      test::data_file("plot3d-combustor/combq.bin").string());
  const auto r = run_tviv("validate --data " + spec + " --scale-steps 2 --scale 0.1 --alpha 0.3 --beta 0.5");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto v = run_tviv("validate --data " + spec +
                          " --variables-as-steps momentum_x momentum_y --alpha -50 --beta 50");
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
}

TEST(ConsistencyCli, ValidatePassesOnATetGenMeshCarryingViscousFingers) {
  TVIV_REQUIRE_DATA("viscous-fingers/data.csv");
  const auto csv = q(test::data_file("viscous-fingers/data.csv"));
  for (const char* shape : {"box", "sphere"}) {
    const auto r = run_tviv("validate --data " + csv + " --steps 1:2 --alpha 20 --beta 40 " +
                            "--resample-tetgen " + shape + " --resample-max-volume 0.0001");
    EXPECT_EQ(r.exit_code, 0) << shape << "\n" << r.out << r.err;
  }
}

}  // namespace
}  // namespace tviv

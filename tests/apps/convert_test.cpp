// tviv convert writes what the README says (.vtk and .nrrd/.nhdr as well as VTK XML; refused
// before) and takes a series to a series (.pvd, .csv, .series index plus one file per step) with
// the same values and times; and every command that opens a series says the reader's warnings
// once (stderr, silenced by --quiet) and lists them in --json ("warnings").
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <bit>

#include "test_support.hpp"
#include "tviv/core/io.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;
using test::run_tviv;
using test::TempDir;

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

Dataset two_arrays() {
  Dataset d;
  d.grid = RegularGrid{{4, 3, 3}, {0.5, -1, 2}, {0.25, 1.0 / 3.0, 2}};
  DataArray f{"f", 1, {}}, g{"g", 1, {}};
  for (int n = 0; n < 36; ++n) {
    f.values.push_back(std::sin(0.3 * n) * 10 + 1.0 / 7.0);
    g.values.push_back(n);
  }
  d.point_arrays = {f, g};
  return d;
}

void expect_bit_identical(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a[i]), std::bit_cast<std::uint64_t>(b[i])) << i;
}

int warning_lines(const std::string& err) {
  int n = 0;
  for (std::size_t at = err.find("warning:"); at != std::string::npos; at = err.find("warning:", at + 1)) ++n;
  return n;
}

TEST(ConvertCli, WritesLegacyVtkAndNrrdThatReadBack) {
  TempDir dir;
  const Dataset d = two_arrays();
  write_dataset(dir / "in.vti", d);
  const auto vtk = run_tviv("convert --quiet " + quoted(dir / "in.vti") + " " + quoted(dir / "out.vtk"));
  ASSERT_EQ(vtk.exit_code, 0) << vtk.err;
  const Dataset back = read_dataset((dir / "out.vtk").string());
  EXPECT_EQ(back.grid, d.grid);
  ASSERT_EQ(back.point_arrays.size(), 2u);
  expect_bit_identical(back.point_arrays[0].values, d.point_arrays[0].values);
  expect_bit_identical(back.point_arrays[1].values, d.point_arrays[1].values);

  // NRRD holds one array: two are one clear error, and nothing written.
  const auto many = run_tviv("convert " + quoted(dir / "in.vti") + " " + quoted(dir / "out.nrrd"));
  EXPECT_EQ(many.exit_code, 2);
  EXPECT_EQ(test::count_lines(many.err), 1) << many.err;
  EXPECT_NE(many.err.find("out.nrrd"), std::string::npos) << many.err;
  EXPECT_NE(many.err.find("--array"), std::string::npos) << many.err;
  EXPECT_FALSE(fs::exists(dir / "out.nrrd"));

  for (const char* out : {"out.nrrd", "out.nhdr"}) {
    SCOPED_TRACE(out);
    const auto r = run_tviv("convert --quiet --array f --encoding gzip " + quoted(dir / "in.vti") +
                            " " + quoted(dir / out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    const Dataset n = read_dataset((dir / out).string());
    EXPECT_EQ(n.grid, d.grid);
    ASSERT_EQ(n.point_arrays.size(), 1u);
    expect_bit_identical(n.point_arrays[0].values, d.point_arrays[0].values);
  }
  EXPECT_TRUE(fs::exists(dir / "out.raw.gz"));  // the .nhdr's data file
  EXPECT_NE(test::read_text(dir / "out.nrrd").find("encoding: gzip\n"), std::string::npos);

  const auto bad = run_tviv("convert --encoding lzma " + quoted(dir / "in.vti") + " " + quoted(dir / "x.vtk"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("binary or ascii"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "x.vtk"));
}

// .pvd -> .csv (steps as .vtk) -> .series (steps as gzip .nhdr) -> .pvd: every index read back
// by open_series gives the first series' times and bit-identical values.
TEST(ConvertCli, SeriesToSeriesKeepsValuesAndTimes) {
  TempDir dir;
  const Dataset d = two_arrays();
  std::vector<std::vector<double>> fields;
  for (int k = 0; k < 3; ++k) {
    std::vector<double> v = d.point_arrays[0].values;
    for (double& x : v) x = x * (1 + k) + 1.0 / 3.0;
    fields.push_back(v);
  }
  const TimeSeries original =
      make_in_memory_series(d.grid, {0.5, 1.25, 4.0 / 3.0 + 2}, fields, "f");
  write_series(dir / "s.pvd", original);
  for (const char* sub : {"a", "b", "c"}) fs::create_directories(dir / sub);
  struct Step {
    std::string in, out, flags, step_file;
  };
  const std::vector<Step> chain = {
      {"s.pvd", "a/x.csv", "--step-format vtk", "a/x_0000.vtk"},
      {"a/x.csv", "b/y.series", "--step-format nhdr --encoding gzip", "b/y_0002.raw.gz"},
      {"b/y.series", "c/z.pvd", "", "c/z_0001.vti"},
  };
  for (const Step& s : chain) {
    SCOPED_TRACE(s.in + " -> " + s.out);
    const auto r = run_tviv("convert " + s.flags + " " + quoted(dir / s.in) + " " + quoted(dir / s.out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("3 step files"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(dir / s.step_file));
    const TimeSeries got = open_series({(dir / s.out).string()});
    ASSERT_EQ(got.step_count(), 3u);
    EXPECT_EQ(got.grid(), original.grid());
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(got.time(k), original.time(k)) << k;
      expect_bit_identical(got.values(k), original.values(k));
    }
  }
  // An unknown step format names the series asked for, before any step file is written.
  const auto png = run_tviv("convert --step-format png " + quoted(dir / "s.pvd") + " " + quoted(dir / "p.pvd"));
  EXPECT_EQ(png.exit_code, 2);
  EXPECT_EQ(test::count_lines(png.err), 1) << png.err;
  EXPECT_NE(png.err.find("p.pvd"), std::string::npos) << png.err;
  EXPECT_FALSE(fs::exists(dir / "p_0000.png"));
  // A series of several steps is not one file.
  const auto one = run_tviv("convert " + quoted(dir / "s.pvd") + " " + quoted(dir / "one.vti"));
  EXPECT_EQ(one.exit_code, 2);
  EXPECT_NE(one.err.find("series of 3 steps"), std::string::npos) << one.err;
  EXPECT_FALSE(fs::exists(dir / "one.vti"));
}

// The shared viscous-fingers layout in small: a CSV whose paths keep a "run01/" folder that the
// copy does not have. Each command says so once on stderr, not under --quiet, and in --json
// (info, extract, validate, project, render; convert on stderr).
class CsvByName : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int k = 0; k < 3; ++k) {
      Dataset d;
      d.grid = RegularGrid{{4, 4, 4}, {0, 0, 0}, {1, 1, 1}};
      DataArray f{"f", 1, {}};
      for (int n = 0; n < 64; ++n) f.values.push_back(double(n % 4 + n / 16) + 0.5 * k);
      d.point_arrays = {f};
      write_dataset(dir_ / ("s" + std::to_string(k) + ".vti"), d);
    }
    test::write_text(dir_ / "data.csv", "Time,FILE\n1,run01/s0.vti\n2,run01/s1.vti\n3,run01/s2.vti\n");
  }
  std::string data() const { return "--data " + quoted(dir_ / "data.csv"); }
  TempDir dir_;
};

// One run with --json: one warning line on stderr naming the listed and the used path, and the
// same warning in the report.
void expect_said_once(const std::string& name, const std::string& command) {
  const auto r = run_tviv(command + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(warning_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("tviv " + name + ": warning: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("3 of 3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("run01/s0.vti -> "), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("warnings")) << name;
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_NE(j["warnings"][0].get<std::string>().find("run01/s0.vti"), std::string::npos);
}

TEST_F(CsvByName, ExtractSaysItOnceAndInJsonAndNotUnderQuiet) {
  const std::string command = "extract " + data() + " --alpha 1 --beta 2.5 -o " + quoted(dir_ / "v.tv4");
  expect_said_once("extract", command);
  const auto quiet = run_tviv(command + " --json --quiet");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(warning_lines(quiet.err), 0) << quiet.err;
  EXPECT_EQ(nlohmann::json::parse(quiet.out)["warnings"].size(), 1u);
}

TEST_F(CsvByName, ValidateSaysIt) {
  expect_said_once("validate", "validate " + data() + " --alpha 1 --beta 2.5");
}

TEST_F(CsvByName, ProjectSaysIt) {
  expect_said_once("project", "project " + data() + " --alpha 1 --beta 2.5 -o " + quoted(dir_ / "t.vtu"));
}

TEST_F(CsvByName, RenderSaysIt) {
  expect_said_once("render", "render " + data() + " --interval 1 2.5 --effects volume --size 16 16 -o " +
                                 quoted(dir_ / "r.png"));
}

TEST_F(CsvByName, InfoSaysIt) {
  const auto r = run_tviv("info --json " + quoted(dir_ / "data.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(warning_lines(r.err), 1) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["warnings"].size(), 1u) << r.out;
}

TEST_F(CsvByName, ConvertSaysIt) {
  const auto c = run_tviv("convert " + quoted(dir_ / "data.csv") + " " + quoted(dir_ / "copy.pvd"));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(warning_lines(c.err), 1) << c.err;
  EXPECT_NE(c.err.find("tviv convert: warning: "), std::string::npos) << c.err;
}

// A reader warning of every step (a WholeExtent beyond the Piece): said once, not per step.
TEST(SeriesWarningsCli, AReaderWarningOfEveryStepIsOneLine) {
  TempDir dir;
  std::string files;
  for (int k = 0; k < 3; ++k) {
    Dataset d;
    d.grid = RegularGrid{{3, 3, 3}, {0, 0, 0}, {1, 1, 1}};
    DataArray f{"f", 1, {}};
    for (int n = 0; n < 27; ++n) f.values.push_back(n % 3 + 0.5 * k);
    d.point_arrays = {f};
    const fs::path file = dir / ("s" + std::to_string(k) + ".vti");
    write_dataset(file, d);
    std::string text = test::read_text(file);
    const std::string from = "WholeExtent=\"0 2 0 2 0 2\"";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "WholeExtent=\"0 2 0 2 0 4\"");
    test::write_text(file, text);
    files += " " + quoted(file);
  }
  const auto r = run_tviv("extract --data" + files + " --alpha 0.5 --beta 1.5 -o " + quoted(dir / "v.tv4"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(warning_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("WholeExtent 0 2 0 2 0 4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("and in 2 more steps"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace tviv

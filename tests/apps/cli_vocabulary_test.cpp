// Issue 16, "a newcomer's first hour": one vocabulary across the commands (the interval, the
// kernel, the table cache, comma lists), a misspelled option named before a missing one, one
// time convention in messages ("step N (t = X)"), and honest verdicts and values (--tau, --array
// on synthetic data, render of an empty interval, the paper's class numbers and f in tviv
// project's output). Each test fails on the behaviour the issue describes.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <string>

#include "test_support.hpp"
#include "tviv/core/io.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;
using test::run_tviv;

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

void expect_one_line_error(const test::CommandResult& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// ------------------------------------------------------------------ one vocabulary

TEST(CliVocabulary, AMisspelledOptionIsNamedBeforeAMissingOne) {
  test::TempDir dir;
  // --alpha is missing too (it was misspelled): CLI11 alone said "--alpha is required".
  const auto r = run_tviv("extract --data ramp --alhpa 1 --beta 2 -o " + quoted(dir / "x.tv4"));
  expect_one_line_error(r, "unknown option --alhpa");
  EXPECT_TRUE(contains(r.err, "did you mean --alpha?")) << r.err;
  EXPECT_FALSE(contains(r.err, "required")) << r.err;
  // Nested subcommands too, with the alias the old name keeps.
  const auto t = run_tviv("table sample --interval --dim 3 --table-cach x.tvc");
  expect_one_line_error(t, "unknown option --table-cach");
  EXPECT_TRUE(contains(t.err, "did you mean --table-cache?")) << t.err;
  // And a misspelled command.
  const auto c = run_tviv("extrct --data ramp");
  expect_one_line_error(c, "unknown command 'extrct'");
  EXPECT_TRUE(contains(c.err, "did you mean extract?")) << c.err;
  EXPECT_FALSE(fs::exists(dir / "x.tv4"));
}

TEST(CliVocabulary, TheIntervalIsAlphaBetaOrIntervalInEveryCommand) {
  test::TempDir dir;
  const std::string data = "--data ramp --synth-dims 6,5,4 --quiet ";
  const auto a = run_tviv("extract " + data + "--alpha 2 --beta 5 -o " + quoted(dir / "a.tv4"));
  const auto b = run_tviv("extract " + data + "--interval 2,5 -o " + quoted(dir / "b.tv4"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(test::read_text(dir / "a.tv4"), test::read_text(dir / "b.tv4"));
  const auto v = run_tviv("validate " + data + "--interval 2 5");
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  const auto p = run_tviv("project " + data + "--interval 2,5 --json --no-validate -o " +
                          quoted(dir / "p.vtu"));
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_EQ(nlohmann::json::parse(p.out)["alpha"], 2.0);
  // render takes --alpha/--beta as the others do (it had --interval only).
  const auto r = run_tviv("render " + data + "--alpha 2 --beta 5 --effects volume --size 16,16 "
                          "--json -o " + quoted(dir / "r.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["scene"]["interval"], nlohmann::json({2.0, 5.0})) << r.out;
  // Both forms at once, or half of one, is one clear error.
  expect_one_line_error(run_tviv("extract " + data + "--interval 2,5 --alpha 2 -o " + quoted(dir / "c.tv4")),
                        "--interval");
  expect_one_line_error(run_tviv("extract " + data + "--alpha 2 -o " + quoted(dir / "c.tv4")), "--beta");
  EXPECT_FALSE(fs::exists(dir / "c.tv4"));
}

TEST(CliVocabulary, OneKernelVocabularyWithTheCgalNamesAccepted) {
  test::TempDir dir;
  // table: filtered/exact/naive as in project, epick/epeck the same tables.
  for (const auto& [name, alias] : {std::pair{"filtered", "epick"}, std::pair{"exact", "epeck"}}) {
    const auto x = run_tviv(std::string("table generate --cell cube --dim 2 --interval --quiet --kernel ") +
                            name + " -o " + quoted(dir / (std::string(name) + ".xit")));
    const auto y = run_tviv(std::string("table generate --cell cube --dim 2 --interval --quiet --kernel ") +
                            alias + " -o " + quoted(dir / (std::string(alias) + ".xit")));
    ASSERT_EQ(x.exit_code, 0) << x.err;
    ASSERT_EQ(y.exit_code, 0) << y.err;
    EXPECT_EQ(test::read_text(dir / (std::string(name) + ".xit")),
              test::read_text(dir / (std::string(alias) + ".xit")));
  }
  // project: the CGAL name of the default is accepted and reported by the common name.
  const auto p = run_tviv("project --data ramp --synth-dims 4,4,4 --alpha 2 --beta 5 --kernel epick "
                          "--json --no-validate --quiet -o " + quoted(dir / "p.vtu"));
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_EQ(nlohmann::json::parse(p.out)["kernel"], "filtered");
  expect_one_line_error(run_tviv("table generate --kernel fast -o " + quoted(dir / "z.xit")), "fast");
}

TEST(CliVocabulary, TheTableCacheHasOneName) {
  test::TempDir dir;
  const auto r = run_tviv("table sample --cell cube --dim 3 --interval --count 5 --quiet --table-cache " +
                          quoted(dir / "c.tvc"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "c.tvc"));
  // The old name stays as an alias.
  const auto old = run_tviv("table sample --cell cube --dim 3 --interval --count 5 --quiet --cache " +
                            quoted(dir / "d.tvc"));
  ASSERT_EQ(old.exit_code, 0) << old.err;
  EXPECT_TRUE(fs::exists(dir / "d.tvc"));
}

TEST(CliVocabulary, ListsTakeCommas) {
  test::TempDir dir;
  const auto s = run_tviv("synth ramp --dims 5,4,3 --quiet -o " + quoted(dir / "x.pvd"));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto info = run_tviv("info --json " + quoted(dir / "x.pvd"));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["dims"], nlohmann::json({5, 4, 3})) << info.out;
  // Space-separated as before.
  const auto spaced = run_tviv("synth ramp --dims 5 4 3 --quiet -o " + quoted(dir / "y.pvd"));
  EXPECT_EQ(spaced.exit_code, 0) << spaced.err;
  const auto e = run_tviv("extract --data ramp --synth-dims 4,4,4 --interval 2,5 --slice 0.25,0.5 "
                          "--json --quiet -o " + quoted(dir / "e.tv4"));
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_EQ(nlohmann::json::parse(e.out)["slices"].size(), 2u) << e.out;
}

// ------------------------------------------------------------------ one time convention

TEST(CliVocabulary, StepsAreNumberedFromOneAndPrintedWithTheirTimes) {
  test::TempDir dir;
  ASSERT_EQ(run_tviv("synth ramp --dims 5,4,3 --steps 3 --quiet -o " + quoted(dir / "x.pvd")).exit_code, 0);
  // A list of files: times 0, 1, 2 (the index, as ParaView); the checks say step 1..3.
  const std::string files = quoted(dir / "x_0000.vti") + " " + quoted(dir / "x_0001.vti") + " " +
                            quoted(dir / "x_0002.vti");
  const auto v = run_tviv("validate --data " + files + " --interval 2,5");
  ASSERT_EQ(v.exit_code, 0) << v.out << v.err;
  EXPECT_TRUE(contains(v.out, "slice@step1: faces at step 1 (t = 0)")) << v.out;
  EXPECT_TRUE(contains(v.out, "slice@step3: faces at step 3 (t = 2)")) << v.out;
  EXPECT_FALSE(contains(v.out, "slice@0")) << v.out;
  // --steps 2:3 keeps the steps' own numbers (not 1..2 of the slice).
  const auto part = run_tviv("validate --data " + files + " --interval 2,5 --steps 2:3");
  ASSERT_EQ(part.exit_code, 0) << part.out << part.err;
  EXPECT_TRUE(contains(part.out, "slice@step2: faces at step 2 (t = 1)")) << part.out;
  EXPECT_TRUE(contains(part.out, "slice@step3: faces at step 3 (t = 2)")) << part.out;
  EXPECT_FALSE(contains(part.out, "slice@step1")) << part.out;
  // A CSV gives its own times (here 10, 20, 30): the step numbers stay 1..3.
  test::write_text(dir / "s.csv", "Time,FILE\n10,x_0000.vti\n20,x_0001.vti\n30,x_0002.vti\n");
  const auto c = run_tviv("validate --data " + quoted(dir / "s.csv") + " --interval 2,5");
  ASSERT_EQ(c.exit_code, 0) << c.out << c.err;
  EXPECT_TRUE(contains(c.out, "faces at step 1 (t = 10)")) << c.out;
  EXPECT_TRUE(contains(c.out, "faces at step 3 (t = 30)")) << c.out;
  // Times that do not increase: the message names both steps by number and time.
  test::write_text(dir / "bad.csv", "Time,FILE\n1,x_0000.vti\n1,x_0001.vti\n");
  const auto b = run_tviv("extract --data " + quoted(dir / "bad.csv") + " --interval 2,5 -o " +
                          quoted(dir / "b.tv4"));
  expect_one_line_error(b, "step 2 (t = 1) after step 1 (t = 1)");
}

// ------------------------------------------------------------------ honest verdicts and values

TEST(CliVocabulary, TauMustBePositiveOrAuto) {
  test::TempDir dir;
  for (const char* tau : {"0", "-1", "nope"}) {
    const auto r = run_tviv(std::string("render --data ramp --synth-dims 4,4,4 --interval 2,5 --effects volume "
                                        "--size 16,16 --quiet --tau ") + tau + " -o " + quoted(dir / "r.png"));
    expect_one_line_error(r, std::string("--tau ") + tau);
  }
  EXPECT_FALSE(fs::exists(dir / "r.png"));
  const auto ok = run_tviv("render --data ramp --synth-dims 4,4,4 --interval 2,5 --effects volume "
                           "--size 16,16 --quiet --tau auto -o " + quoted(dir / "r.png"));
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(CliVocabulary, AnArrayNameOnASyntheticFieldIsNotIgnored) {
  test::TempDir dir;
  expect_one_line_error(run_tviv("extract --data ramp --array foo --interval 2,5 -o " + quoted(dir / "x.tv4")),
                        "--array foo");
  EXPECT_FALSE(fs::exists(dir / "x.tv4"));
  // Its own name is accepted.
  EXPECT_EQ(run_tviv("extract --data ramp --synth-dims 4,4,4 --array ramp --interval 2,5 --quiet -o " +
                     quoted(dir / "x.tv4")).exit_code, 0);
}

TEST(CliVocabulary, RenderOfAnEmptyIntervalWarnsAsValidateDoes) {
  test::TempDir dir;
  const auto r = run_tviv("render --data ramp --synth-dims 4,4,4 --interval 500,600 --effects volume "
                          "--size 16,16 --quiet -o " + quoted(dir / "r.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
  EXPECT_TRUE(contains(r.err, "tviv render: warning: the interval [500, 600] contains no part")) << r.err;
}

// tviv project's .vtu: class is the paper's number, subclass tells 3(a) from 3(b), both integer
// arrays; counted against the --json histogram (keyed "1", "2", "3a", "3b", "4", "5") times the
// Table 2 tetrahedra per class. f at each point is the field there: on the synthetic linear field
// f = x + 0.5 y + 0.25 z + 2 t (its default coefficients) is exact at every point of the volume, R included (at the fibre's
// midpoint, where t is).
TEST(CliVocabulary, ProjectWritesThePapersClassNumbersAndF) {
  test::TempDir dir;
  const auto p = run_tviv("project --data linear --synth-dims 6,6,6 --interval 1.5,3 "
                          "--json --quiet -o " + quoted(dir / "p.vtu"));
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const auto hist = nlohmann::json::parse(p.out)["class_histogram"];
  const Dataset d = read_dataset(dir / "p.vtu");
  const DataArray *cls = nullptr, *sub = nullptr, *f = nullptr, *t = nullptr;
  for (const auto& a : d.cell_arrays) {
    if (a.name == "class") cls = &a;
    if (a.name == "subclass") sub = &a;
  }
  for (const auto& a : d.point_arrays) {
    if (a.name == "f") f = &a;
    if (a.name == "t") t = &a;
  }
  ASSERT_TRUE(cls && sub && f && t) << "class, subclass, f and t expected";
  std::map<std::string, std::uint64_t> tets;
  for (std::size_t i = 0; i < cls->values.size(); ++i) {
    const int c = int(cls->values[i]), s = int(sub->values[i]);
    ASSERT_TRUE(c >= 1 && c <= 5) << c;
    ASSERT_EQ(s != 0, c == 3) << "subclass only for class 3";
    ++tets[c == 3 ? (s == 1 ? "3a" : "3b") : std::to_string(c)];
  }
  const std::map<std::string, int> per_simplex{{"1", 6}, {"2", 4}, {"3a", 4}, {"3b", 3}, {"4", 2}, {"5", 1}};
  for (const auto& [name, n] : per_simplex)
    EXPECT_EQ(tets[name], hist[name].get<std::uint64_t>() * n) << "class " << name;
  EXPECT_GT(hist["5"].get<std::uint64_t>() + hist["4"].get<std::uint64_t>(), 0u) << hist.dump();
  // Integer arrays in the file.
  const std::string text = test::read_text(dir / "p.vtu");
  EXPECT_TRUE(contains(text, "type=\"Int32\" Name=\"class\"")) << "class not Int32";
  EXPECT_TRUE(contains(text, "type=\"Int32\" Name=\"subclass\""));
  // f: within the interval, and the linear field's value at every point. The tolerance is
  // rounding only: a weighted mean of five doubles and a four-term sum, scaled by |f| <= 12.
  const auto& pts = std::get<TetrahedralGrid>(d.grid).points;
  ASSERT_EQ(f->values.size(), pts.size());
  double worst = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double fv = f->values[i];
    EXPECT_TRUE(fv >= 1.5 && fv <= 3) << i << ": " << fv;
    const double expect = pts[i][0] + 0.5 * pts[i][1] + 0.25 * pts[i][2] + 2 * t->values[i];
    worst = std::max(worst, std::abs(fv - expect));
  }
  EXPECT_LT(worst, 1e-12) << "f differs from the linear field";
}

}  // namespace
}  // namespace tviv

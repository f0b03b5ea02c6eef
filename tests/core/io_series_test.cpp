// Time series: .pvd, .csv (Time,FILE), ParaView .series, lists of files; grids checked against
// step 0, strictly increasing times, lazy loading, and write_series round trips.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "io_fixtures.hpp"
#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/io_vtk.hpp"

namespace tviv::test {
namespace {

namespace fs = std::filesystem;

TimeSeries small_series(std::size_t steps) {
  RegularGrid g{{3, 2, 2}, {0, 0, 0}, {1, 1, 1}};
  std::vector<double> times;
  std::vector<std::vector<double>> fields;
  for (std::size_t k = 0; k < steps; ++k) {
    times.push_back(0.5 * double(k * k) + 0.1);  // non-uniform
    std::vector<double> f;
    for (int n = 0; n < 12; ++n) f.push_back(std::cos(double(n + 13 * k)));
    fields.push_back(f);
  }
  return make_in_memory_series(g, times, fields, "rho");
}

// Writes step files a.vti, b.vti ... with the given dims and returns their paths.
std::vector<std::string> write_steps(const TempDir& tmp, const std::vector<Index3>& dims) {
  std::vector<std::string> out;
  for (std::size_t k = 0; k < dims.size(); ++k) {
    Dataset d;
    d.grid = RegularGrid{dims[k], {0, 0, 0}, {1, 1, 1}};
    d.point_arrays.push_back({"rho", 1, std::vector<double>(node_count(d.grid), double(k))});
    const fs::path p = tmp / (std::string(1, char('a' + k)) + ".vti");
    write_dataset(p, d);
    out.push_back(p.string());
  }
  return out;
}

TEST(Series, WriteSeriesThenOpenPvdIsIdentical) {
  TempDir tmp;
  const TimeSeries s = small_series(4);
  const auto files = write_series(tmp / "run.pvd", s);
  ASSERT_EQ(files.size(), 4u);
  EXPECT_EQ(files[0].filename(), "run_0000.vti");
  const TimeSeries back = open_series({(tmp / "run.pvd").string()});
  ASSERT_EQ(back.step_count(), 4u);
  EXPECT_TRUE(back.grid() == s.grid());
  EXPECT_EQ(back.array_name(), "rho");
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(back.time(k), s.time(k));
    EXPECT_EQ(back.values(k), s.values(k));
  }
}

TEST(Series, CsvOfTheRealViscousFingers) {
  TVIV_REQUIRE_DATA("viscous-fingers/data.csv");
  // Its FILE column says run01/NNN.vti while the files lie beside the CSV: found by name.
  const TimeSeries s = open_series({data_file("viscous-fingers/data.csv").string()});
  ASSERT_EQ(s.step_count(), 8u);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(s.time(k), double(k + 1));
  EXPECT_EQ(grid_dims(s.grid()), (Index3{64, 64, 64}));
  EXPECT_EQ(s.array_name(), "ImageFile");
  const auto v0 = s.values(0), v7 = s.values(7);
  EXPECT_EQ(static_cast<float>(*std::max_element(v0.begin(), v0.end())), 76.763237f);
  EXPECT_EQ(static_cast<float>(*std::max_element(v7.begin(), v7.end())), 88.063179f);
}

TEST(Series, CsvAndSeriesJsonAndFileList) {
  TempDir tmp;
  const auto files = write_steps(tmp, {{3, 3, 3}, {3, 3, 3}, {3, 3, 3}});
  write_text(tmp / "s.csv", "Sim,Time,FILE\nx,0.5,a.vti\nx,2,b.vti\r\nx,2.25,\"c.vti\"\n\n");
  write_text(tmp / "s.series",
             R"({"file-series-version":"1.0","files":[{"name":"a.vti","time":0.5},)"
             R"({"name":"b.vti","time":2},{"name":"c.vti","time":2.25}]})");
  for (const char* name : {"s.csv", "s.series"}) {
    SCOPED_TRACE(name);
    const TimeSeries s = open_series({(tmp / name).string()});
    ASSERT_EQ(s.step_count(), 3u);
    EXPECT_EQ(s.time(0), 0.5);
    EXPECT_EQ(s.time(1), 2.0);
    EXPECT_EQ(s.time(2), 2.25);
    EXPECT_EQ(s.values(2)[0], 2.0);
  }
  const TimeSeries list = open_series(files);
  EXPECT_EQ(list.time(2), 2.0);  // 0, 1, 2 without times
  const TimeSeries timed = open_series(files, {}, {1.0, 1.5, 4.0});
  EXPECT_EQ(timed.time(2), 4.0);
  EXPECT_EQ(timed.values(1)[0], 1.0);
  const TimeSeries single = open_series({files[0]});
  EXPECT_EQ(single.step_count(), 1u);
  // One file keeps the time stored in it unless a time is given.
  const TimeSeries vtk_single = open_series({fixture("vti_ascii.vti").string()}, SeriesOptions{"f64", {}, false});
  EXPECT_EQ(vtk_single.time(0), 2.5);  // its FieldData TimeValue
  EXPECT_EQ(open_series({fixture("vti_ascii.vti").string()}, SeriesOptions{"f64", {}, false}, {7.0}).time(0), 7.0);
}

TEST(Series, StepsLoadOnDemand) {
  TempDir tmp;
  const auto files = write_steps(tmp, {{3, 3, 3}, {3, 3, 3}});
  const TimeSeries s = open_series(files);
  fs::remove(files[1]);  // after opening: only loading step 1 notices
  EXPECT_EQ(s.values(0)[0], 0.0);
  try {
    s.values(1);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.vti"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
  }
}

TEST(Series, GridsThatDifferAreRejectedNamingTheFile) {
  TempDir tmp;
  const auto files = write_steps(tmp, {{3, 3, 3}, {3, 3, 3}, {3, 4, 3}});
  try {
    open_series(files);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("c.vti"), std::string::npos) << msg;
    EXPECT_NE(msg.find("3 x 4 x 3"), std::string::npos) << msg;
  }
  // A different kind of grid with the same nodes: the .vti's grid as curvilinear points.
  Dataset c;
  CurvilinearGrid cg{{3, 3, 3}, {}};
  for (std::int64_t n = 0; n < 27; ++n) cg.points.push_back(node_position(RegularGrid{{3, 3, 3}}, n));
  c.grid = cg;
  c.point_arrays.push_back({"rho", 1, std::vector<double>(27, 0.0)});
  write_dataset(tmp / "k.vts", c);
  try {
    open_series({files[0], (tmp / "k.vts").string()});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("k.vts"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("curvilinear"), std::string::npos) << e.what();
  }
}

TEST(Series, NonIncreasingTimesAreRejected) {
  TempDir tmp;
  const auto files = write_steps(tmp, {{3, 3, 3}, {3, 3, 3}});
  write_pvd(tmp / "same.pvd", {{1.0, "a.vti"}, {1.0, "b.vti"}});
  write_pvd(tmp / "down.pvd", {{2.0, "a.vti"}, {1.0, "b.vti"}});
  write_text(tmp / "down.csv", "Time,FILE\n2,a.vti\n1,b.vti\n");
  for (const char* name : {"same.pvd", "down.pvd", "down.csv"}) {
    SCOPED_TRACE(name);
    try {
      open_series({(tmp / name).string()});
      FAIL() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("increase"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(open_series(files, {}, {1.0, 0.5}), InputError);
  EXPECT_THROW(open_series(files, {}, {1.0}), InputError);  // count mismatch
}

TEST(Series, UnknownArrayAndMissingStepFile) {
  TempDir tmp;
  const auto files = write_steps(tmp, {{3, 3, 3}, {3, 3, 3}});
  SeriesOptions o;
  o.array = "pressure";
  EXPECT_THROW(open_series(files, o), InputError);
  write_text(tmp / "gap.csv", "Time,FILE\n0,a.vti\n1,zzz.vti\n");
  try {
    open_series({(tmp / "gap.csv").string()});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gap.csv: line 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("zzz.vti"), std::string::npos) << e.what();
  }
  EXPECT_THROW(open_series({(tmp / "none.pvd").string()}), InputError);
  write_text(tmp / "nocols.csv", "a,b\n1,2\n");
  EXPECT_THROW(open_series({(tmp / "nocols.csv").string()}), InputError);
}

TEST(Series, NonFiniteValuesRejectedUnlessAllowed) {
  TempDir tmp;
  Dataset d;
  d.grid = RegularGrid{{2, 2, 2}, {0, 0, 0}, {1, 1, 1}};
  d.point_arrays.push_back({"rho", 1, {0, 1, 2, NAN, 4, 5, 6, INFINITY}});
  write_dataset(tmp / "nan.vti", d);  // writers do not judge values
  EXPECT_THROW(open_series({(tmp / "nan.vti").string()}), InputError);
  EXPECT_THROW(read_dataset((tmp / "nan.vti").string()), InputError);
  SeriesOptions o;
  o.allow_nonfinite = true;
  const TimeSeries s = open_series({(tmp / "nan.vti").string()}, o);
  const auto v = s.values(0);
  EXPECT_TRUE(std::isnan(v[3]));
  EXPECT_TRUE(std::isinf(v[7]));
  EXPECT_TRUE(s.slice(0, 0).allow_nonfinite());
}

}  // namespace
}  // namespace tviv::test

// Reading cost of a 64^3 VTK ImageData step: the real viscous-fingers file (VTK-written,
// appended raw + zlib, Float32), the grid-only read that open_series does for steps after the
// first, and the same field re-encoded by tviv's writer in each encoding (Float64), all in one
// run so that the ratios compare like with like. Counters: nodes/s and file bytes/s.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <random>

#include "tviv/core/io.hpp"
#include "tviv/core/io_vtk.hpp"

namespace {

namespace fs = std::filesystem;

fs::path data_dir() {
  const char* env = std::getenv("TVIV_DATA_DIR");
  return env ? fs::path(env) : fs::path(TVIV_DEFAULT_DATA_DIR);
}

fs::path real_step() { return data_dir() / "viscous-fingers" / "001_density_001_064_2.0.vti"; }

// Re-encoded copies, written once per process into a temporary folder.
const fs::path& encoded_dir() {
  static const fs::path dir = [] {
    std::random_device rd;
    fs::path d = fs::temp_directory_path() / ("tviv-io-bench-" + std::to_string(rd()));
    fs::create_directories(d);
    if (!fs::exists(real_step())) return d;
    const tviv::Dataset data = tviv::read_dataset(real_step().string());
    using E = tviv::VtkXmlEncoding;
    const std::pair<const char*, tviv::VtkXmlWriteOptions> variants[] = {
        {"appended_raw", {E::AppendedRaw, false, true, 32768, 1}},
        {"appended_raw_zlib", {E::AppendedRaw, true, true, 32768, 1}},
        {"base64", {E::Base64, false, true, 32768, 1}},
        {"base64_zlib", {E::Base64, true, true, 32768, 1}},
        {"ascii", {E::Ascii, false, true, 32768, 1}}};
    for (const auto& [name, options] : variants)
      tviv::write_vtk_xml(d / (std::string(name) + ".vti"), data, options);
    return d;
  }();
  return dir;
}

void read_file_bench(benchmark::State& state, const fs::path& file, bool grid_only) {
  if (!fs::exists(file)) {
    state.SkipWithError(("missing " + file.string() + " (set TVIV_DATA_DIR)").c_str());
    return;
  }
  tviv::ReadOptions options;
  options.grid_only = grid_only;
  std::int64_t nodes = 0;
  for (auto _ : state) {
    const tviv::Dataset d = tviv::read_dataset(file.string(), options);
    nodes = tviv::node_count(d.grid);
    benchmark::DoNotOptimize(d.point_arrays.data());
  }
  const auto iterations = static_cast<double>(state.iterations());
  state.counters["nodes/s"] = benchmark::Counter(double(nodes) * iterations, benchmark::Counter::kIsRate);
  state.counters["file_bytes/s"] =
      benchmark::Counter(double(fs::file_size(file)) * iterations, benchmark::Counter::kIsRate);
}

void BM_ReadRealVti(benchmark::State& state) { read_file_bench(state, real_step(), false); }
void BM_ReadRealVtiGridOnly(benchmark::State& state) { read_file_bench(state, real_step(), true); }
void BM_ReadTvivAppendedRaw(benchmark::State& state) {
  read_file_bench(state, encoded_dir() / "appended_raw.vti", false);
}
void BM_ReadTvivAppendedRawZlib(benchmark::State& state) {
  read_file_bench(state, encoded_dir() / "appended_raw_zlib.vti", false);
}
void BM_ReadTvivBase64(benchmark::State& state) {
  read_file_bench(state, encoded_dir() / "base64.vti", false);
}
void BM_ReadTvivBase64Zlib(benchmark::State& state) {
  read_file_bench(state, encoded_dir() / "base64_zlib.vti", false);
}
void BM_ReadTvivAscii(benchmark::State& state) {
  read_file_bench(state, encoded_dir() / "ascii.vti", false);
}

// Writing the step in the default encoding (appended raw, zlib) at zlib level state.range(0),
// and uncompressed (level 0): time and the file size it gives.
void BM_Write(benchmark::State& state) {
  if (!fs::exists(real_step())) {
    state.SkipWithError("missing real data (set TVIV_DATA_DIR)");
    return;
  }
  const tviv::Dataset data = tviv::read_dataset(real_step().string());
  const fs::path out = encoded_dir() / "write.vti";
  tviv::VtkXmlWriteOptions options;
  options.zlib = state.range(0) > 0;
  options.zlib_level = static_cast<int>(state.range(0));
  for (auto _ : state) tviv::write_vtk_xml(out, data, options);
  state.counters["nodes/s"] = benchmark::Counter(
      double(tviv::node_count(data.grid)) * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["file_MB"] = double(fs::file_size(out)) / 1e6;
}

BENCHMARK(BM_ReadRealVti)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadRealVtiGridOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadTvivAppendedRaw)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadTvivAppendedRawZlib)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadTvivBase64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadTvivBase64Zlib)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadTvivAscii)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Write)->Arg(0)->Arg(1)->Arg(6)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ec;
  fs::remove_all(encoded_dir(), ec);
  return 0;
}

// Notebook 7: the distributed run (issue 15). Measures `tviv extract` and `tviv render` as one
// process and under `mpirun -np 1` and `-np 2` (strong scaling on this machine), reads the
// per-rank figures of their `--json` "distributed" sections (pairs, seconds, bytes sent and
// received), times rank 0's share of the image reduction (one DepthAccumulator add per pair
// image) and, from those figures, models 1 to 1024 ranks: when does the image reduction
// dominate, and what a binomial tree or binary swap over an exact (associative) accumulation
// would change. The model's network figures are assumptions, stated in the report.
#include <cmath>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "notebook.hpp"
#include "tviv/render/accumulate.hpp"

using namespace tviv;
using namespace tviv::notebook;

namespace {

const std::string kTviv = std::string(TVIV_BINARY_DIR) + "/apps/tviv";

struct Workload {
  std::string name, series_args, interval;  // series options; --interval A,B
  int width = 256, height = 256;
  std::size_t pairs = 0;
};

struct Measured {
  int exit_code = -1;
  double wall = 0, peak_mb = 0;
  nlohmann::json report;  // --json of rank 0 (or of the plain process)
};

Measured run_json(const std::string& command, const fs::path& json_file) {
  Measured m;
  const CommandRun r = run_measured(command + " > '" + json_file.string() + "' 2>/dev/null");
  m.exit_code = r.exit_code;
  m.wall = r.seconds;
  m.peak_mb = r.peak_rss_mb;
  std::ifstream in(json_file);
  if (m.exit_code == 0 && in) m.report = nlohmann::json::parse(in, nullptr, false);
  return m;
}

double stage_seconds(const nlohmann::json& report, const std::string& name) {
  double s = 0;
  if (report.contains("stages"))
    for (const auto& st : report["stages"])
      if (st.value("name", "") == name) s += st.value("seconds", 0.0);
  return s;
}

// Sum of every number in a json object (a rank's "seconds" or "bytes" section).
double sum_numbers(const nlohmann::json& j) {
  double s = 0;
  if (j.is_number()) return j.get<double>();
  if (j.is_object() || j.is_array())
    for (const auto& v : j) s += sum_numbers(v);
  return s;
}

std::string bytes_text(double b) {
  if (b >= 1e9) return fmt(b / 1e9, 2) + " GB";
  if (b >= 1e6) return fmt(b / 1e6, 2) + " MB";
  if (b >= 1e3) return fmt(b / 1e3, 1) + " kB";
  return fmt(b, 0) + " B";
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse_options(argc, argv);
  Report report(options, "07_distributed", "Distributed runs: strong scaling and a model to 1024 ranks");
  const fs::path tmp = report.dir() / "runs";
  fs::create_directories(tmp);

  Workload w;
  if (options.quick) {
    w = {"Marschner-Lobb 16^3, 4 steps (synthetic)",
         "--data synthetic:marschner-lobb --synth-dims 16,16,16 --synth-steps 4", "0.45,0.55", 128, 128, 3};
  } else if (report.has_data("viscous-fingers/data.csv")) {
    w = {"viscous fingers, 8 steps (shared data)",
         "--data '" + report.data("viscous-fingers/data.csv").string() + "'", "20,40", 1024, 1024, 7};
  } else {
    report.skipped("viscous fingers (real data absent): the synthetic series instead");
    w = {"Marschner-Lobb 64^3, 10 steps (synthetic)",
         "--data synthetic:marschner-lobb --synth-dims 64,64,64 --synth-steps 10", "0.497,0.503", 1024,
         1024, 9};
  }
  const std::string size = std::to_string(w.width) + "," + std::to_string(w.height);
  const std::string mpirun = shell_line("command -v mpirun");
  const bool have_mpi = !mpirun.empty() && TVIV_NOTEBOOK_MPI;

  report.heading("What was run");
  report.text("Workload: **" + w.name + "**, interval [" + w.interval + "], " + std::to_string(w.pairs) +
              " step pairs, images " + std::to_string(w.width) + " x " + std::to_string(w.height) +
              ". Each command once as a plain process, then under `mpirun -np 1` and `-np 2` "
              "(`--oversubscribe --bind-to none`: Open MPI otherwise binds each rank to one core at -np 2 or "
              "less, which starves its oneTBB and llvmpipe threads); the wall time includes the launcher's start-up. The machine has " +
              std::to_string(std::thread::hardware_concurrency()) +
              " hardware threads, so -np 2 shares them with the oneTBB and llvmpipe threads of each "
              "rank (`--threads 1` per rank in the MPI runs, as one rank per core would run).");

  const std::string env = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ";
  auto command = [&](const std::string& kind, int ranks, const fs::path& out) {
    std::string c = kTviv + " " + kind + " " + w.series_args + " --interval " + w.interval +
                    " --quiet --json";
    if (kind == "render") c += " --effects volume --size " + size + " -o '" + out.string() + ".png'";
    else c += " --no-validate -o '" + out.string() + ".tv4'";
    if (ranks == 0) return c;
    return env + "'" + mpirun + "' -q --oversubscribe --bind-to none -np " + std::to_string(ranks) + " " + c +
           " --threads 1";
  };

  std::map<std::pair<std::string, int>, Measured> runs;
  // --quick (CI) skips -np 1: each launch costs about a second of start-up on this machine.
  const std::vector<int> rank_counts =
      !have_mpi ? std::vector<int>{0} : options.quick ? std::vector<int>{0, 2} : std::vector<int>{0, 1, 2};
  for (const std::string kind : {"extract", "render"})
    for (int ranks : rank_counts) {
      const fs::path out = tmp / (kind + "-" + std::to_string(ranks));
      runs[{kind, ranks}] = run_json(command(kind, ranks, out), out.string() + ".json");
    }
  if (!have_mpi)
    report.skipped("the MPI runs: " + std::string(mpirun.empty() ? "no mpirun on PATH"
                                                                  : "tviv was built without MPI") +
                   "; the model below uses the one-process figures only");

  // Outputs of the MPI runs must equal the plain process's (what mpi_test asserts; shown here).
  auto same_file = [](const fs::path& a, const fs::path& b) {
    std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
    if (!fa || !fb) return false;
    return std::string(std::istreambuf_iterator<char>(fa), {}) ==
           std::string(std::istreambuf_iterator<char>(fb), {});
  };

  report.heading("Strong scaling on this machine");
  std::vector<std::vector<std::string>> rows;
  bool all_identical = true;  // the notebook fails (exit 1) when a run fails or an output differs
  for (const std::string kind : {"extract", "render"})
    for (int ranks : rank_counts) {
      const Measured& m = runs[{kind, ranks}];
      const std::string ext = kind == "render" ? ".png" : ".tv4";
      const fs::path out = tmp / (kind + "-" + std::to_string(ranks) + ext);
      const fs::path ref = tmp / (kind + "-0" + ext);
      const double base = runs[{kind, 0}].wall;
      const bool identical = ranks == 0 || same_file(out, ref);
      all_identical = all_identical && m.exit_code == 0 && identical;
      rows.push_back({kind, ranks ? "mpirun -np " + std::to_string(ranks) : "plain process",
                      m.exit_code == 0 ? fmt(m.wall, 2) : "exit " + std::to_string(m.exit_code),
                      m.exit_code == 0 && base > 0 ? fmt(base / m.wall, 2) : "-",
                      fmt(m.peak_mb, 0),
                      ranks == 0 ? "(reference)" : identical ? "yes" : "**no**"});
    }
  report.table({"command", "run", "wall (s)", "speed-up vs plain", "peak RSS of the launcher's child (MB)",
                "output byte-identical"},
               rows);

  // Per-rank figures of the 2-rank runs.
  for (const std::string kind : {"extract", "render"}) {
    if (!have_mpi) break;
    const Measured& m = runs[{kind, 2}];
    if (m.exit_code != 0 || !m.report.contains("distributed")) continue;
    std::vector<std::vector<std::string>> per;
    for (const auto& r : m.report["distributed"]["per_rank"]) {
      const nlohmann::json pairs = r.value("pairs", nlohmann::json::array());
      per.push_back({std::to_string(r.value("rank", 0)), pairs.dump(),
                     fmt(sum_numbers(r.value("seconds", nlohmann::json::object())), 2),
                     bytes_text(r.contains("bytes") ? r["bytes"].value("sent", 0.0) : 0.0),
                     bytes_text(r.contains("bytes") ? r["bytes"].value("received", 0.0) : 0.0)});
    }
    report.text("`" + kind + "` at 2 ranks, per rank (from its `--json` \"distributed\" section; "
                "seconds are the sum of the rank's timed phases):");
    report.table({"rank", "pairs [first, last)", "seconds", "bytes sent", "bytes received"}, per);
  }

  // Rank 0's share of the reduction: one add of a pair image into the accumulator.
  const int W = w.width, H = w.height;
  render::ImageF piece(W, H);
  std::fill(piece.data.begin(), piece.data.end(), 0.25f);
  render::DepthAccumulator acc(W, H);
  const int adds = options.quick ? 20 : 10;
  const double add_seconds = time_best([&] {
                               for (int i = 0; i < adds; ++i) acc.add(piece);
                             }) / adds;
  const double image_bytes = double(W) * H * 4 * sizeof(float);

  // One-process per-pair figures.
  const Measured& plain_render = runs[{"render", 0}];
  const Measured& plain_extract = runs[{"extract", 0}];
  const double pairs = double(w.pairs);
  const double t_extract = plain_extract.exit_code == 0 ? plain_extract.wall / pairs : 0;
  const double t_draw = plain_render.exit_code == 0
                            ? (stage_seconds(plain_render.report, "project") +
                               stage_seconds(plain_render.report, "render_volume")) / pairs
                            : 0;
  double seam_bytes = 0;  // what rank 1 received from rank 0 in the 2-rank extraction: the seam
  if (have_mpi && runs[{"extract", 2}].exit_code == 0) {
    const auto& per = runs[{"extract", 2}].report["distributed"]["per_rank"];
    if (per.size() > 1 && per[1].contains("bytes")) seam_bytes = per[1]["bytes"].value("received", 0.0);
  }

  report.heading("Model: 16 to 1024 ranks");
  report.text(
      "Figures measured above: extraction " + fmt(t_extract, 3) + " s per pair (whole command over " +
      "its pairs), projection and drawing " + fmt(t_draw, 3) + " s per pair (the plain render's "
      "`project` and `render_volume` stages), one pair image of " + bytes_text(image_bytes) +
      " (W x H x 4 floats), rank 0 adding one image into the accumulator in " +
      fmt(add_seconds * 1e3, 2) + " ms, the seam between two ranks' blocks " + bytes_text(seam_bytes) +
      ". **Assumed** (not measured here: this machine has no network): a link bandwidth of 10 GB/s "
      "(InfiniBand EDR class) and 1 GB/s (10 Gb Ethernet class), 2 us latency per message, and a run "
      "of P = 990 pairs (ten times the 99-step run) of the same per-pair cost.");
  report.text(
      "Three reductions of the pair images. **Gather, pair order** (what tviv does: byte-identical "
      "to one process because rank 0 adds the per-pair images in pair order, as the one-process "
      "DepthAccumulator does): rank 0 receives and adds all P images, P (I / BW + t_add), whatever R. "
      "**Binomial tree over an exact accumulation** (fixed-point or a long accumulator per channel, so "
      "any order gives the same sum; each rank reduces its own pairs first): log2 R (I / BW + t_add). "
      "**Binary swap** (each rank ends with 1/R of the image, then a gather): about 2 I / BW + t_add. "
      "Work per rank: (P / R) (t_extract + t_draw) plus the seam exchange S / BW. Maximum intensity "
      "is a max-reduction, exact in any order: it can take the tree or the swap without changing a "
      "byte.");
  const double latency = 2e-6, P = 990;
  std::vector<std::vector<std::string>> model_rows;
  std::vector<std::vector<double>> plot_rows;
  std::optional<int> crossover_10, crossover_1;
  for (int R = 1; R <= 1024; R *= 2) {
    const double work = (P / R) * (t_extract + t_draw) + (R > 1 ? seam_bytes / 10e9 : 0);
    auto gather = [&](double bw) { return R > 1 ? P * (image_bytes / bw + latency + add_seconds) : P * add_seconds; };
    auto tree = [&](double bw) { return std::log2(double(R)) * (image_bytes / bw + latency + add_seconds) + (P / R) * add_seconds; };
    auto swap = [&](double bw) { return (R > 1 ? 2 * image_bytes / bw + std::log2(double(R)) * latency : 0) + add_seconds + (P / R) * add_seconds; };
    if (!crossover_10 && gather(10e9) > work) crossover_10 = R;
    if (!crossover_1 && gather(1e9) > work) crossover_1 = R;
    if (R >= 16 || R <= 2)
      model_rows.push_back({std::to_string(R), fmt(work, 2), fmt(gather(10e9), 2), fmt(gather(1e9), 2),
                            fmt(tree(10e9), 3), fmt(swap(10e9), 3),
                            fmt(work + gather(10e9), 2), fmt(work + tree(10e9), 2)});
    plot_rows.push_back({double(R), work, gather(10e9), gather(1e9), tree(10e9), swap(10e9)});
  }
  report.table({"ranks R", "work per rank (s)", "gather, 10 GB/s (s)", "gather, 1 GB/s (s)",
                "tree, 10 GB/s (s)", "swap, 10 GB/s (s)", "total with gather (s)",
                "total with tree (s)"},
               model_rows);
  report.plot("model", "P = 990 pairs: per-rank work against the image reduction", "ranks",
              "seconds", {"work per rank", "gather 10 GB/s", "gather 1 GB/s", "tree 10 GB/s", "swap 10 GB/s"},
              plot_rows, true);
  auto at = [](const std::optional<int>& r) {
    return r ? "from about " + std::to_string(*r) + " ranks" : std::string("not below 1024 ranks");
  };
  report.text("The pair-order gather dominates the per-rank work " + at(crossover_10) +
              " at 10 GB/s and " + at(crossover_1) +
              " at 1 GB/s (from there on, rank 0's P image receives and adds are the run). A tree or binary "
              "swap over an exact accumulation keeps the reduction near a few image transfers at any "
              "R, at the price of changing the one-process image's rounding too (one rounding at the "
              "end instead of one per pair) and of rank 0 no longer being the only reducer.");
  if (!all_identical)
    report.text("**A run failed or an output under mpirun differs from the plain process's** (table above).");
  report.write();
  if (!all_identical) std::cerr << "notebook_07_distributed: a run failed or an MPI output differs\n";
  return all_identical ? 0 : 1;
}

// tviv table generate|info|check|compare|sample: convex-hull lookup tables (geometry/) and their
// validators (validate/).
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <random>

#include "cli.hpp"
#include "tviv/core/error.hpp"
#include "tviv/geometry/table_cache.hpp"
#include "tviv/geometry/table_generation.hpp"
#include "tviv/geometry/table_xit.hpp"
#include "tviv/validate/table_checks.hpp"

namespace tviv::cli {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// --cell/--dim to a polytope. A prism of dimension D is the (D-1)-simplex x [0, 1] (D = 4: the
// tetrahedron x time cell).
Polytope cell_of(const std::string& cell, int dim) {
  if (cell == "cube") return make_cube(dim);
  if (cell == "simplex") return make_simplex(dim);
  if (cell == "prism") {
    if (dim < 2) throw InputError("", "", "a prism needs --dim >= 2 (the base simplex has dimension D - 1)");
    return make_prism(make_simplex(dim - 1));
  }
  throw InputError("", "", "unknown --cell '" + cell + "' (cube, simplex or prism)");
}

nlohmann::json table_json(const LookupTable& t) {
  std::uint64_t simplices = 0, max_simplices = 0, bytes = 0;
  for (const auto& e : t.entries) {
    simplices += e.simplex_count();
    max_simplices = std::max<std::uint64_t>(max_simplices, e.simplex_count());
    bytes += entry_bytes(e);
  }
  char sum[17];
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(table_checksum(t)));
  return {{"type", to_string(t.type)},
          {"cell", t.polytope.name},
          {"dim", t.polytope.dim},
          {"vertices", t.polytope.vertex_count()},
          {"edges", t.polytope.edge_count()},
          {"cases", case_count(t.polytope, t.type)},
          {"entries", t.entries.size()},
          {"complete", t.complete()},
          {"simplices", simplices},
          {"max_simplices_per_entry", max_simplices},
          {"bytes_per_entry", t.entries.empty() ? 0.0 : static_cast<double>(bytes) / t.entries.size()},
          {"checksum", sum},
          {"orientation", to_string(t.orientation)},
          {"generator", t.generator}};
}

void print_reports(const std::vector<validate::TableCheckReport>& reports) {
  for (const auto& r : reports) std::cout << r.summary() << "\n";
}

bool all_pass(const std::vector<validate::TableCheckReport>& reports) {
  for (const auto& r : reports)
    if (!r.passed) return false;
  return true;
}

// The checks of `table check`: entries, volumes (interval), facets (complete tables),
// interpolated quality (reported; passes unless max_inverted is exceeded).
std::vector<validate::TableCheckReport> run_checks(const LookupTable& t, double max_inverted,
                                                   std::uint64_t seed) {
  std::vector<validate::TableCheckReport> out;
  out.push_back(validate::check_entries(t));
  if (t.type == TableType::interval) out.push_back(validate::check_volumes(t));
  if (t.complete()) out.push_back(validate::check_facet_consistency(t));
  if (t.type == TableType::interval)
    out.push_back(validate::check_interpolated_quality(t, 4, seed, max_inverted));
  return out;
}

}  // namespace

void register_table(CLI::App& app, Context& ctx) {
  auto* table = app.add_subcommand("table", "convex-hull isosurface / interval-volume lookup tables");
  table->require_subcommand(1);

  // generate
  {
    auto* sub = table->add_subcommand("generate", "generate a whole table and write it (.xit, or .tvc cache file)");
    struct Args {
      std::string cell = "cube", kernel = "filtered", output;
      int dim = 3;
      bool interval = false, json = false;
    };
    auto a = std::make_shared<Args>();
    sub->add_option("--cell", a->cell, "cube, simplex or prism (prism of --dim D: (D-1)-simplex x [0,1])");
    sub->add_option("--dim", a->dim, "dimension of the cell")->check(CLI::Range(1, 6));
    sub->add_flag("--interval", a->interval, "interval-volume table (default: isosurface)");
    sub->add_option("--kernel", a->kernel, kKernelHelp)->check(CLI::IsMember(kKernelNames));
    sub->add_option("-o,--output", a->output, "output file (.xit; .tvc for the binary cache format)")->required();
    sub->add_flag("--json", a->json, "machine-readable summary on standard output");
    ctx.add(sub, [a, &ctx] {
      const Polytope cell = cell_of(a->cell, a->dim);
      const TableType type = a->interval ? TableType::interval : TableType::isosurface;
      const TableKernel kernel = table_kernel_from_string(a->kernel);
      const std::uint64_t cases = case_count(cell, type);
      if (cases > (std::uint64_t{1} << 24))
        throw InputError("", "", "the " + std::to_string(a->dim) + "D " + a->cell + " " + to_string(type) +
                                     " table has " + std::to_string(cases) +
                                     " cases, too many to generate whole; use 'tviv table sample' (lazy cache)");
      const auto t0 = Clock::now();
      const LookupTable t = generate_table(cell, type, kernel);
      const double secs = seconds_since(t0);
      const std::filesystem::path out = a->output;
      if (out.extension() == ".tvc") write_table_cache(out, t, kernel);
      else write_xit(out, t);
      nlohmann::json j = table_json(t);
      j["file"] = a->output;
      j["kernel"] = canonical_kernel(a->kernel);
      j["seconds"] = secs;
      j["entries_per_second"] = secs > 0 ? t.entries.size() / secs : 0.0;
      if (a->json) std::cout << j.dump() << "\n";
      else if (!ctx.common.quiet)
        std::cerr << "tviv table: " << t.entries.size() << " " << to_string(type) << " entries of the "
                  << a->dim << "D " << a->cell << " (" << j["simplices"] << " simplices) in " << secs
                  << " s (" << j["entries_per_second"].get<double>() << " entries/s, " << canonical_kernel(a->kernel)
                  << ") -> " << a->output << "\n";
      return kExitOk;
    });
  }

  // info
  {
    auto* sub = table->add_subcommand("info", "describe a table file");
    struct Args {
      std::string file;
      bool json = false;
    };
    auto a = std::make_shared<Args>();
    sub->add_option("FILE", a->file, ".xit or .tvc table")->required();
    sub->add_flag("--json", a->json, "JSON output");
    ctx.add(sub, [a] {
      const LookupTable t = read_table_file(a->file);
      nlohmann::json j = table_json(t);
      j["file"] = a->file;
      if (a->json) {
        std::cout << j.dump() << "\n";
      } else {
        std::cout << a->file << ": " << j["type"].get<std::string>() << " table of the " << t.polytope.dim
                  << "D " << t.polytope.name << " (" << t.polytope.vertex_count() << " vertices, "
                  << t.polytope.edge_count() << " edges)\n  entries: " << t.entries.size() << " of "
                  << j["cases"] << (t.complete() ? " (complete)" : " (sparse)") << ", " << j["simplices"]
                  << " simplices, at most " << j["max_simplices_per_entry"] << " per entry\n  checksum: "
                  << j["checksum"].get<std::string>() << "\n  orientation: " << to_string(t.orientation)
                  << (t.orientation == TableOrientation::undeclared ? " (read as positive)" : " (declared)")
                  << "\n  generator: " << t.generator << "\n";
      }
      return kExitOk;
    });
  }

  // check
  {
    auto* sub = table->add_subcommand("check", "validate a table file (exit 1 if a check fails)");
    struct Args {
      std::string file;
      bool json = false;
      double max_inverted = 1.0;
      std::uint64_t seed = 1;
    };
    auto a = std::make_shared<Args>();
    sub->add_option("FILE", a->file, ".xit or .tvc table")->required();
    sub->add_option("--max-inverted", a->max_inverted,
                    "fail if more than this fraction of simplices inverts under random interpolation")
        ->check(CLI::Range(0.0, 1.0));
    sub->add_option("--seed", a->seed, "seed of the interpolation samples");
    sub->add_flag("--json", a->json, "JSON output");
    ctx.add(sub, [a] {
      const LookupTable t = read_table_file(a->file);
      const auto reports = run_checks(t, a->max_inverted, a->seed);
      const bool pass = all_pass(reports);
      if (a->json) {
        nlohmann::json j{{"file", a->file}, {"pass", pass}, {"table", table_json(t)}};
        for (const auto& r : reports) j["checks"].push_back(to_json(r));
        std::cout << j.dump() << "\n";
      } else {
        std::cout << a->file << ": " << (pass ? "PASS" : "FAIL") << "\n";
        print_reports(reports);
      }
      return pass ? kExitOk : kExitCheckFailed;
    });
  }

  // compare
  {
    auto* sub = table->add_subcommand("compare", "compare two tables entry by entry by measure and boundary");
    struct Args {
      std::string a, b;
      bool json = false, orientation_free = false;
    };
    auto a = std::make_shared<Args>();
    sub->add_option("A", a->a, "first table")->required();
    sub->add_option("B", a->b, "second table")->required();
    sub->add_flag("--orientation-free", a->orientation_free,
                  "ignore orientation (tables from generators that do not orient); by default the files' "
                  "declared orientations are followed (IJK's isoPolyOrientation: B reversed when opposite)");
    sub->add_flag("--json", a->json, "JSON output");
    ctx.add(sub, [a] {
      const LookupTable ta = read_table_file(a->a), tb = read_table_file(a->b);
      const auto r = validate::compare_tables(ta, tb, a->orientation_free);
      if (a->json) {
        std::cout << nlohmann::json{{"a", a->a}, {"b", a->b}, {"pass", r.passed}, {"compare", to_json(r)}}.dump()
                  << "\n";
      } else {
        std::cout << r.summary() << "\n";
      }
      return r.passed ? kExitOk : kExitCheckFailed;
    });
  }

  // sample
  {
    auto* sub = table->add_subcommand("sample", "generate, time and check random entries (e.g. of the lazy 4-cube interval table)");
    struct Args {
      std::string cell = "cube", kernel = "filtered", cache, output;
      int dim = 4;
      bool interval = false, json = false;
      std::uint64_t count = 2000, seed = 1, pairs = 0, capacity = 0;
      double max_inverted = 1.0;
    };
    auto a = std::make_shared<Args>();
    sub->add_option("--cell", a->cell, "cube, simplex or prism");
    sub->add_option("--dim", a->dim, "dimension of the cell")->check(CLI::Range(1, 6));
    sub->add_flag("--interval", a->interval, "interval-volume entries (default: isosurface)");
    sub->add_option("--count", a->count, "random entries to generate and check")->check(CLI::PositiveNumber);
    sub->add_option("--seed", a->seed, "random seed");
    sub->add_option("--pairs", a->pairs, "random adjacent entry pairs for facet consistency (default: --count)");
    sub->add_option("--kernel", a->kernel, kKernelHelp)->check(CLI::IsMember(kKernelNames));
    // The names `tviv extract` and `tviv validate` take; --cache and --capacity as before.
    sub->add_option("--table-cache,--cache", a->cache,
                    "table cache file: loaded if present, saved after (interval tables)");
    sub->add_option("--table-capacity,--capacity", a->capacity,
                    "table cache: most entries held at once (0 = unbounded)");
    sub->add_option("--max-inverted", a->max_inverted, "fail above this inverted fraction")->check(CLI::Range(0.0, 1.0));
    sub->add_option("-o,--output", a->output, "write the sampled entries as a sparse .xit");
    sub->add_flag("--json", a->json, "JSON output");
    ctx.add(sub, [a, &ctx] {
      const Polytope cell = cell_of(a->cell, a->dim);
      const TableType type = a->interval ? TableType::interval : TableType::isosurface;
      const TableKernel kernel = table_kernel_from_string(a->kernel);
      const std::uint64_t cases = case_count(cell, type);
      // Entries come from a lazy cache (interval) or straight from the generator (isosurface).
      std::unique_ptr<LazyIntervalTable> lazy;
      std::unique_ptr<EntryGenerator> gen;
      if (type == TableType::interval) {
        lazy = std::make_unique<LazyIntervalTable>(cell, kernel, a->capacity);
        if (!a->cache.empty() && std::filesystem::exists(a->cache)) lazy->load(a->cache);
      } else {
        gen = std::make_unique<EntryGenerator>(cell, type, kernel);
      }
      validate::EntrySource source = [&](std::uint64_t c) -> std::shared_ptr<const TableEntry> {
        if (lazy) return lazy->entry(c);
        return std::make_shared<const TableEntry>(gen->generate(c));
      };
      std::mt19937_64 rng(a->seed);
      std::vector<std::uint64_t> codes(a->count);
      for (auto& c : codes) c = rng() % cases;
      std::sort(codes.begin(), codes.end());
      codes.erase(std::unique(codes.begin(), codes.end()), codes.end());
      LookupTable sample;
      sample.type = type;
      sample.polytope = cell;
      sample.generator = std::string("tviv convex hull, CGAL ") + to_string(kernel) + " (sample)";
      sample.case_codes = codes;
      sample.entries.resize(codes.size());
      const auto t0 = Clock::now();
      tbb::parallel_for(std::size_t{0}, codes.size(), [&](std::size_t i) { sample.entries[i] = *source(codes[i]); });
      const double gen_secs = seconds_since(t0);
      if (sample.entries.size() == cases) sample.case_codes.clear();
      std::vector<validate::TableCheckReport> reports;
      reports.push_back(validate::check_entries(sample));
      if (type == TableType::interval) reports.push_back(validate::check_volumes(sample));
      const auto t1 = Clock::now();
      reports.push_back(validate::check_facet_consistency(cell, type, source, a->pairs ? a->pairs : a->count,
                                                          a->seed + 1));
      const double pair_secs = seconds_since(t1);
      if (type == TableType::interval)
        reports.push_back(validate::check_interpolated_quality(sample, 4, a->seed, a->max_inverted));
      const bool pass = all_pass(reports);
      if (lazy && !a->cache.empty()) lazy->save(a->cache);
      if (!a->output.empty()) write_xit(a->output, sample);
      nlohmann::json j{{"pass", pass},
                       {"cell", cell.name},
                       {"dim", cell.dim},
                       {"type", to_string(type)},
                       {"kernel", canonical_kernel(a->kernel)},
                       {"entries", sample.entries.size()},
                       {"generate_seconds", gen_secs},
                       {"entries_per_second", gen_secs > 0 ? sample.entries.size() / gen_secs : 0.0},
                       {"pair_check_seconds", pair_secs}};
      if (lazy) {
        const TableStats s = lazy->stats();
        j["cache"] = {{"lookups", s.lookups}, {"hits", s.hits},       {"misses", s.misses},
                      {"entries", s.entries}, {"bytes", s.bytes},     {"evictions", s.evictions},
                      {"miss_seconds", s.miss_seconds}};
      }
      for (const auto& r : reports) j["checks"].push_back(to_json(r));
      if (a->json) {
        std::cout << j.dump() << "\n";
      } else {
        std::cout << "sample of " << sample.entries.size() << " " << to_string(type) << " entries of the " << cell.dim
                  << "D " << cell.name << ": " << (pass ? "PASS" : "FAIL") << "\n  generated in " << gen_secs
                  << " s: " << j["entries_per_second"].get<double>() << " entries/s (" << canonical_kernel(a->kernel)
                  << ", includes cache lookups)\n";
        if (lazy) std::cout << "  cache: " << j["cache"].dump() << "\n";
        print_reports(reports);
      }
      (void)ctx;
      return pass ? kExitOk : kExitCheckFailed;
    });
  }
}

}  // namespace tviv::cli

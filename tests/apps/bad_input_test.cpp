// The bad-input matrix (docs/bad-input.md): for every command and each class of bad input, the
// command exits 2 with exactly one line on standard error naming the file or parameter, and
// leaves no output file and no temporary behind. One test per row.
//
// The table in docs/bad-input.md is generated from these rows and the messages the program
// actually printed: TVIV_BAD_INPUT_TABLE=docs/bad-input-rows.md ctest -R BadInput (then paste
// the rows). Rows of a command that this build does not have are skipped with a message.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "tviv/core/io.hpp"

namespace tviv {
namespace {

namespace fs = std::filesystem;

// ------------------------------------------------------------------ input files

// The inputs every row draws from, written once per test process into one folder ({in}).
class Inputs {
 public:
  static const Inputs& get() {
    static const Inputs inputs;
    return inputs;
  }
  fs::path dir() const { return dir_.path(); }

 private:
  Inputs() {
    const fs::path d = dir_.path();
    Dataset small;
    small.grid = RegularGrid{{4, 3, 2}, {0, 0, 0}, {1, 1, 1}};
    DataArray f{"f", 1, {}};
    for (int i = 0; i < 24; ++i) f.values.push_back(i);
    small.point_arrays = {f};
    write_dataset(d / "valid.vti", small);
    Dataset curv;
    CurvilinearGrid cg{{4, 3, 2}, {}};
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i) cg.points.push_back({double(i), double(j), double(k)});
    curv.grid = cg;
    curv.point_arrays = {f};
    write_dataset(d / "valid.vts", curv);
    // A larger field (40^3 nodes of a smooth function: ~0.5 MB written) for disk-full rows.
    Dataset big;
    big.grid = RegularGrid{{40, 40, 40}, {0, 0, 0}, {1, 1, 1}};
    DataArray g{"f", 1, {}};
    for (int i = 0; i < 40 * 40 * 40; ++i) g.values.push_back(std::sin(0.37 * i) * i);
    big.point_arrays = {g};
    write_dataset(d / "big.vti", big);
    // A two-step series (values 0..23 and 1..24).
    Dataset step1 = small;
    for (double& v : step1.point_arrays[0].values) v += 1;
    write_dataset(d / "s0.vti", small);
    write_dataset(d / "s1.vti", step1);
    test::write_text(d / "series.csv", "Time,FILE\n0,s0.vti\n1,s1.vti\n");

    const std::string whole = test::read_text(d / "valid.vti");
    test::write_text(d / "truncated.vti", whole.substr(0, whole.size() / 2));
    test::write_text(d / "wrong-magic.vti", "this is not a VTK file\n");
    test::write_text(d / "wrong-magic.nrrd", "NRRX0004\ntype: float\n");
    const std::string legacy = "# vtk DataFile Version 3.0\nbad input\nASCII\n";
    // Polygons, not a volume grid (a StructuredGrid XML file named .vti is read by its XML
    // type, which is lenient by design, so it is not a bad input).
    test::write_text(d / "wrong-type.vtk", legacy + "DATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n"
                                                    "POLYGONS 1 4\n3 0 1 2\n");
    test::write_text(d / "big-series.csv", "Time,FILE\n0,big.vti\n1,big.vti\n");
    const auto points = [&](const std::string& dims, const std::string& values) {
      return legacy + "DATASET STRUCTURED_POINTS\nDIMENSIONS " + dims +
             "\nORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 8\nSCALARS f float 1\n"
             "LOOKUP_TABLE default\n" + values + "\n";
    };
    test::write_text(d / "nan.vtk", points("2 2 2", "0 1 2 nan 4 5 6 7"));
    test::write_text(d / "inf.vtk", points("2 2 2", "0 1 2 3 inf 5 6 7"));
    // 3e6^3 = 2.7e19 nodes: the product overflows a signed 64-bit count.
    test::write_text(d / "dims-overflow.vtk", points("3000000 3000000 3000000", "0 1 2 3 4 5 6 7"));
    // Both WholeExtent and the piece's Extent claim 3e6 nodes per axis.
    std::string vti = whole;
    for (const std::string key : {"WholeExtent=\"", " Extent=\""}) {
      const auto at = vti.find(key);
      if (at == std::string::npos) continue;
      const auto begin = at + key.size(), end = vti.find('"', begin);
      vti.replace(begin, end - begin, "0 2999999 0 2999999 0 2999999");
    }
    test::write_text(d / "dims-overflow.vti", vti);
    fs::create_directory(d / "a-folder.vti");  // unreadable as a file, also when root
    test::write_text(d / "no-access.vti", whole);
    fs::permissions(d / "no-access.vti", fs::perms::none);
    test::write_text(d / "regular-file", "a file where a folder is expected\n");
    test::write_text(d / "scene-unknown-key.json",
                     "{\"data\": \"synthetic:ramp\", \"interval\": [1, 5], \"effects\": [\"volume\"], "
                     "\"colour_map\": 3}\n");
    test::write_text(d / "scene-zero-direction.json",
                     "{\"data\": \"synthetic:ramp\", \"interval\": [1, 5], \"effects\": [\"volume\"], "
                     "\"projection_direction\": [0, 0, 0, 0]}\n");
    test::write_text(d / "scene-truncated.json", "{\"data\": \"synthetic:ramp\", \"inter");
    fs::create_directory(d / "read-only");
    fs::permissions(d / "read-only", fs::perms::owner_read | fs::perms::owner_exec);
  }
  test::TempDir dir_;
};

bool running_as_root() { return ::geteuid() == 0; }

// ------------------------------------------------------------------ the rows

struct Row {
  std::string command;  // the subcommand (its absence from the build skips the row)
  std::string klass;    // the class of bad input (docs/bad-input.md's column)
  std::string args;     // {in} = the inputs folder, {out} = an empty output folder
  std::string needle;   // what the one line must name (file or parameter)
  int file_size_limit_kb = 0;  // > 0: run under `ulimit -f` (disk full)
  bool needs_non_root = false;  // permission bits do not stop root
};

const std::vector<Row>& rows() {
  static const std::vector<Row> r = {
      // info
      {"info", "missing file", "info {in}/none.vti", "none.vti"},
      {"info", "unreadable (a folder)", "info {in}/a-folder.vti", "a-folder.vti"},
      {"info", "unreadable (chmod 000)", "info {in}/no-access.vti", "no-access.vti", 0, true},
      {"info", "truncated", "info {in}/truncated.vti", "truncated.vti"},
      {"info", "wrong magic", "info {in}/wrong-magic.vti", "wrong-magic.vti"},
      {"info", "wrong magic (NRRD)", "info {in}/wrong-magic.nrrd", "wrong-magic.nrrd"},
      {"info", "wrong type", "info {in}/wrong-type.vtk", "wrong-type.vtk"},
      {"info", "NaN", "info {in}/nan.vtk", "nan.vtk"},
      {"info", "Inf", "info {in}/inf.vtk", "inf.vtk"},
      {"info", "dims overflow (.vtk)", "info {in}/dims-overflow.vtk", "dims-overflow.vtk"},
      {"info", "dims overflow (.vti)", "info {in}/dims-overflow.vti", "dims-overflow.vti"},
      {"info", "unknown array", "info --array nope {in}/valid.vti", "nope"},
      // convert
      {"convert", "missing file", "convert {in}/none.vti {out}/x.vti", "none.vti"},
      {"convert", "unreadable (a folder)", "convert {in}/a-folder.vti {out}/x.vti", "a-folder.vti"},
      {"convert", "truncated", "convert {in}/truncated.vti {out}/x.vti", "truncated.vti"},
      {"convert", "wrong magic", "convert {in}/wrong-magic.vti {out}/x.vti", "wrong-magic.vti"},
      {"convert", "wrong type", "convert {in}/wrong-type.vtk {out}/x.vti", "wrong-type.vtk"},
      {"convert", "wrong type (output format)", "convert {in}/valid.vti {out}/x.png", "x.png"},
      {"convert", "NaN", "convert {in}/nan.vtk {out}/x.vti", "nan.vtk"},
      {"convert", "dims overflow", "convert {in}/dims-overflow.vtk {out}/x.vti", "dims-overflow.vtk"},
      {"convert", "output folder missing", "convert {in}/valid.vti {out}/no/such/x.vti", "no/such/x.vti"},
      {"convert", "output folder is a file", "convert {in}/valid.vti {in}/regular-file/x.vti",
       "x.vti"},
      {"convert", "output folder read-only", "convert {in}/valid.vti {in}/read-only/x.vti",
       "x.vti", 0, true},
      {"convert", "disk full (ulimit -f 64)", "convert {in}/big.vti {out}/x.vti", "x.vti", 64},
      {"convert", "disk full, series (ulimit -f 64)", "convert {in}/big-series.csv {out}/x.pvd",
       "{out}/x", 64},
      // synth
      {"synth", "wrong type (unknown field)", "synth no-such-field -o {out}/x.pvd",
       "no-such-field"},
      {"synth", "dims overflow", "synth ramp --dims 3000000 3000000 3000000 -o {out}/x.pvd",
       "dimensions"},
      {"synth", "NaN (time step)", "synth ramp --time-step nan -o {out}/x.pvd", "time"},
      {"synth", "output folder missing", "synth ramp -o {out}/no/such/x.pvd", "no/such"},
      {"synth", "output folder is a file", "synth ramp -o {in}/regular-file/x.pvd", "regular-file"},
      {"synth", "disk full (ulimit -f 16)", "synth blobs -o {out}/x.pvd", "{out}/x", 16},
      // demo
      {"demo", "output folder is a file", "demo -o {in}/regular-file/demo", "regular-file"},
      {"demo", "disk full (ulimit -f 16)", "demo -o {out}/demo", "demo", 16},
      // extract
      {"extract", "missing file", "extract --data {in}/none.vti --alpha 1 --beta 2 -o {out}/x.tv4",
       "none.vti"},
      {"extract", "truncated", "extract --data {in}/truncated.vti {in}/valid.vti --alpha 1 --beta 2 -o {out}/x.tv4",
       "truncated.vti"},
      {"extract", "NaN", "extract --data {in}/nan.vtk {in}/nan.vtk --alpha 1 --beta 2 -o {out}/x.tv4",
       "nan.vtk"},
      {"extract", "alpha > beta", "extract --data {in}/series.csv --alpha 5 --beta 1 -o {out}/x.tv4",
       "alpha"},
      {"extract", "NaN (alpha)", "extract --data {in}/series.csv --alpha nan --beta 1 -o {out}/x.tv4",
       "alpha"},
      {"extract", "time outside the series (--steps)",
       "extract --data {in}/series.csv --steps 2:5 --alpha 1 --beta 2 -o {out}/x.tv4", "--steps"},
      {"extract", "time outside the series (--slice)",
       "extract --data {in}/series.csv --slice 7 --alpha 1 --beta 2 -o {out}/x.tv4", "--slice"},
      {"extract", "output folder missing",
       "extract --data {in}/series.csv --alpha 1 --beta 2 -o {out}/no/such/x.tv4", "x.tv4"},
      {"extract", "output folder is a file",
       "extract --data {in}/series.csv --alpha 1 --beta 2 -o {in}/regular-file/x.tv4", "x.tv4"},
      {"extract", "disk full (ulimit -f 16)",
       "extract --data synthetic:blobs --alpha 0.2 --beta 0.6 -o {out}/x.tv4", "x.tv4", 16},
      // validate
      {"validate", "missing file", "validate --data {in}/none.vti --alpha 1 --beta 2", "none.vti"},
      {"validate", "alpha > beta", "validate --data {in}/series.csv --alpha 5 --beta 1", "alpha"},
      {"validate", "time outside the series (--steps)",
       "validate --data {in}/series.csv --steps 3:4 --alpha 1 --beta 2", "--steps"},
      // render
      {"render", "missing file (scene)", "render {in}/none.json -o {out}/x.png", "none.json"},
      {"render", "truncated (scene)", "render {in}/scene-truncated.json -o {out}/x.png",
       "scene-truncated.json"},
      {"render", "unknown scene key", "render {in}/scene-unknown-key.json -o {out}/x.png",
       "colour_map"},
      {"render", "bad projection direction (zero, scene)",
       "render {in}/scene-zero-direction.json -o {out}/x.png", "direction"},
      {"render", "bad projection direction (zero, flag)",
       "render --effects volume --data synthetic:ramp --interval 1 5 --direction 0 0 0 0 -o {out}/x.png",
       "direction"},
      {"render", "alpha > beta", "render --effects volume --data synthetic:ramp --interval 5 1 -o {out}/x.png",
       "alpha"},
      {"render", "missing file (data)", "render --effects volume --data {in}/none.vti --interval 1 5 -o {out}/x.png",
       "none.vti"},
      {"render", "output folder missing",
       "render --effects volume --data synthetic:ramp --interval 1 5 -o {out}/no/such/x.png", "x.png"},
      {"render", "output folder is a file",
       "render --effects volume --data synthetic:ramp --interval 1 5 -o {in}/regular-file/x.png", "x.png"},
      {"render", "disk full (ulimit -f 1)",
       "render --effects volume --data synthetic:ramp --interval 1 5 --size 256 256 -o {out}/x.png", "x.png", 1},
  };
  return r;
}

// ------------------------------------------------------------------ running a row

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = s.find(from, at)) != std::string::npos; at += to.size())
    s.replace(at, from.size(), to);
  return s;
}

// Runs tviv like test::run_tviv, optionally under a file-size limit (in a subshell, so only
// tviv and its redirections are limited; the captured stderr stays far below the limit).
test::CommandResult run_limited(const std::string& args, int limit_kb) {
  const char* bin = std::getenv("TVIV_BIN");
  test::TempDir tmp;
  const auto out = tmp / "out.txt", err = tmp / "err.txt";
  std::string cmd = std::string("'") + (bin ? bin : "tviv") + "' " + args + " >'" + out.string() +
                    "' 2>'" + err.string() + "' </dev/null";
  if (limit_kb > 0) cmd = "ulimit -f " + std::to_string(limit_kb) + "; " + cmd;
  const int status = std::system(cmd.c_str());  // sh -c: the limit applies to this shell only
  test::CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = test::read_text(out);
  r.err = test::read_text(err);
  return r;
}

// Every file (not folder: a command may create its output folder) under `dir`.
std::set<std::string> tree(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(
           dir, fs::directory_options::skip_permission_denied))
    if (!e.is_directory()) names.insert(fs::relative(e.path(), dir).string());
  return names;
}

bool has_command(const std::string& command) {
  static std::map<std::string, bool> known;
  static std::mutex m;
  std::lock_guard lock(m);
  auto it = known.find(command);
  if (it == known.end())
    it = known.emplace(command, test::run_tviv(command + " --help").exit_code == 0).first;
  return it->second;
}

// The generated table rows (command, class, input, exit code, message), for docs/bad-input.md.
struct Observed {
  Row row;
  int exit_code;
  std::string message;
};
std::vector<Observed>& observed() {
  static std::vector<Observed> v;
  return v;
}

class BadInput : public ::testing::TestWithParam<Row> {};

TEST_P(BadInput, ExitsTwoWithOneLineAndWritesNothing) {
  const Row& row = GetParam();
  if (!has_command(row.command)) {
    // The foundation's commands must exist (a wrong TVIV_BIN must not skip everything).
    for (const char* base : {"info", "convert", "synth", "demo"})
      ASSERT_NE(row.command, base) << "tviv " << base << " --help failed (TVIV_BIN wrong?)";
    GTEST_SKIP() << "tviv " << row.command << ": not yet in this build";
  }
  if (row.needs_non_root && running_as_root())
    GTEST_SKIP() << "running as root: permission bits do not stop root (covered by the "
                    "folder-as-file rows)";
  const fs::path in = Inputs::get().dir();
  const test::TempDir out;
  const std::string args = replace_all(replace_all(row.args, "{in}", in.string()), "{out}",
                                       out.path().string());
  const std::string needle = replace_all(row.needle, "{out}", out.path().string());
  const auto inputs_before = tree(in);
  const auto r = run_limited(args + " --quiet", row.file_size_limit_kb);
  SCOPED_TRACE("tviv " + args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "the line should name '" << needle
                                                   << "': " << r.err;
  EXPECT_TRUE(tree(out.path()).empty()) << "left in the output folder: " << [&] {
    std::string s;
    for (const auto& n : tree(out.path())) s += n + " ";
    return s;
  }();
  EXPECT_EQ(tree(in), inputs_before) << "the inputs folder changed";
  std::string message = r.err.substr(0, r.err.find('\n'));
  message = replace_all(replace_all(message, in.string(), "IN"), out.path().string(), "OUT");
  observed().push_back({row, r.exit_code, message});
}

std::string row_name(const ::testing::TestParamInfo<Row>& info) {
  std::string name = info.param.command + "_" + info.param.klass;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name + "_" + std::to_string(info.index);
}

INSTANTIATE_TEST_SUITE_P(Matrix, BadInput, ::testing::ValuesIn(rows()), row_name);

// Writes the observed rows as Markdown when TVIV_BAD_INPUT_TABLE names a file.
class TableWriter : public ::testing::Environment {
 public:
  void TearDown() override {
    const char* path = std::getenv("TVIV_BAD_INPUT_TABLE");
    if (!path || observed().empty()) return;
    std::ofstream os(path, std::ios::app);
    for (const Observed& o : observed()) {
      std::string input = replace_all(o.row.args, "{in}", "IN");
      input = replace_all(input, "{out}", "OUT");
      input = "tviv " + input;
      if (o.row.file_size_limit_kb > 0)
        input = "ulimit -f " + std::to_string(o.row.file_size_limit_kb) + "; " + input;
      os << "| " << o.row.command << " | " << o.row.klass << " | `" << input << "` | "
         << o.exit_code << " | `" << replace_all(o.message, "|", "\\|") << "` |\n";
    }
  }
};
const auto* const kTableWriter = ::testing::AddGlobalTestEnvironment(new TableWriter);

}  // namespace
}  // namespace tviv

// The bad-input matrix (docs/bad-input.md): for every command and each class of bad input, the
// command exits 2 with exactly one line on standard error naming the file or parameter, and
// leaves no output file and no temporary behind. One test per row.
//
// The table in docs/bad-input.md is generated from these rows and the messages the program
// actually printed: TVIV_BAD_INPUT_TABLE=docs/bad-input-rows.md ctest -R BadInput (then paste
// the rows). Rows of a command that this build does not have are skipped with a message.
#include <gtest/gtest.h>

#include <regex>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "hand_vtu.hpp"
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

  // Table files, written by the tviv program itself (the tables live in tviv_geometry, which
  // this test does not link): a 3-cube isosurface table as .xit and as the binary cache, and
  // their first halves. Only the table rows need them (ctest runs each row in its own process,
  // so the other rows skip the two tviv runs).
  void ensure_tables() const {
    std::call_once(tables_once_, [&] {
      for (const char* ext : {"xit", "tvc"}) {
        const fs::path table = dir() / (std::string("valid.") + ext);
        const auto r = test::run_tviv("table generate --cell cube --dim 3 --quiet -o '" +
                                      table.string() + "'");
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const std::string bytes = test::read_text(table);
        test::write_text(dir() / (std::string("truncated.") + ext), bytes.substr(0, bytes.size() / 2));
      }
    });
  }

  // Volume files for `validate --volume` and `info` on a .tv4: a .tv4 of series.csv written by
  // the tviv program, and broken copies; one of big.vti (another grid); a hand-written
  // tetrahedral .vtu reaching outside valid.vti's bounds; and two files VTK wrote (hexahedra;
  // wedges and pyramids, tests/data/io).
  void ensure_volumes() const {
    std::call_once(volumes_once_, [&] {
      const fs::path d = dir();
      for (const char* data : {"series.csv", "big-series.csv"}) {
        const std::string name = std::string(data) == "series.csv" ? "valid.tv4" : "big.tv4";
        const auto r = test::run_tviv("extract --data '" + (d / data).string() +
                                      "' --alpha 1 --beta 2 --no-validate --quiet -o '" +
                                      (d / name).string() + "'");
        ASSERT_EQ(r.exit_code, 0) << r.err;
      }
      const std::string bytes = test::read_text(d / "valid.tv4");
      test::write_text(d / "truncated.tv4", bytes.substr(0, bytes.size() / 2));
      std::string corrupt = bytes;
      corrupt[bytes.size() - 1] ^= 1;
      test::write_text(d / "checksum.tv4", corrupt);
      test::write_text(d / "wrong-magic.tv4", "this is not a volume\n");
      test::HandMesh outside = test::slab_mesh();
      outside.points[5][2] = 2.0;  // z = 2, above valid.vti's [0, 1]
      test::write_text(d / "outside.vtu", test::vtu_text(outside));
      const std::string vtu = test::vtu_text(test::slab_mesh());
      test::write_text(d / "truncated-volume.vtu", vtu.substr(0, vtu.size() / 2));
      const fs::path io = fs::path(TVIV_TEST_SOURCE_DIR) / "tests" / "data" / "io";
      for (const char* vtk : {"vtu_hexahedron.vtu", "vtu_wedge_pyramid.vtu"})
        fs::copy_file(io / vtk, d / vtk, fs::copy_options::overwrite_existing);
    });
  }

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
    test::write_text(d / "finite.vtk", points("2 2 2", "0 1 2 3 4 5 6 7"));
    test::write_text(d / "nan-later.csv", "Time,FILE\n0,finite.vtk\n1,nan.vtk\n");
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
    test::write_text(d / "scene-wrong-type.json", "[\"synthetic:ramp\", 1, 5]\n");
    test::write_text(d / "scene-steps-outside.json",
                     "{\"data\": \"synthetic:ramp\", \"interval\": [1, 5], \"effects\": [\"volume\"], "
                     "\"steps\": [1, 9]}\n");
    test::write_text(d / "wrong-magic.xit", "this is not a table\n");
    // A folder where `render --compare` would write its second image (IN/cmp_reference.png).
    fs::create_directory(d / "cmp_reference.png");
    fs::create_directory(d / "read-only");
    fs::permissions(d / "read-only", fs::perms::owner_read | fs::perms::owner_exec);
  }
  test::TempDir dir_;
  mutable std::once_flag tables_once_;
  mutable std::once_flag volumes_once_;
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
  // Not an error: exit 0, the output written, and exactly one warning line naming `needle`
  // (the empty interval: docs/bad-input.md says why).
  bool warning_only = false;
};

// How gtest (and so ctest's test list) prints a row: its command line, not the struct's bytes.
void PrintTo(const Row& row, std::ostream* os) { *os << "tviv " << row.args; }

// A row that is a warning, not an error (see Row::warning_only).
Row warning_row(std::string command, std::string klass, std::string args, std::string needle) {
  Row r{std::move(command), std::move(klass), std::move(args), std::move(needle)};
  r.warning_only = true;
  return r;
}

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
      {"info", "truncated (.tv4)", "info {in}/truncated.tv4", "truncated.tv4"},
      {"info", "checksum mismatch (.tv4)", "info {in}/checksum.tv4", "checksum.tv4"},
      {"info", "missing file (.tv4)", "info {in}/none.tv4", "none.tv4"},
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
      // The .pvd the user typed, not the first step file (x_0000.vti) tviv would have written.
      {"synth", "output folder missing", "synth ramp -o {out}/no/such/x.pvd", "no/such/x.pvd"},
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
       "extract --data synthetic:blobs --synth-dims 20 20 20 --alpha 0.2 --beta 0.6 -o {out}/x.tv4", "x.tv4", 16},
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
      // --- rows added for the remaining classes and commands
      // info / convert
      {"convert", "Inf", "convert {in}/inf.vtk {out}/x.vti", "inf.vtk"},
      // Step 0 is written before step 1's NaN is found; it must be removed again.
      {"convert", "NaN in a later step, series", "convert {in}/nan-later.csv {out}/x.pvd", "nan.vtk"},
      {"convert", "output folder missing, series", "convert {in}/series.csv {out}/no/such/x.pvd",
       "no/such/x.pvd"},
      {"convert", "unreadable (chmod 000)", "convert {in}/no-access.vti {out}/x.vti", "no-access.vti", 0, true},
      // synth / demo
      {"synth", "wrong type (output format)", "synth ramp -o {out}/x.vti", "x.vti"},
      {"synth", "output folder read-only", "synth ramp -o {in}/read-only/x.pvd", "x.pvd", 0, true},
      {"demo", "output folder read-only", "demo -o {in}/read-only/demo", "read-only", 0, true},
      // extract
      {"extract", "unreadable (a folder)",
       "extract --data {in}/a-folder.vti {in}/valid.vti --alpha 1 --beta 2 -o {out}/x.tv4", "a-folder.vti"},
      {"extract", "unreadable (chmod 000)",
       "extract --data {in}/no-access.vti {in}/valid.vti --alpha 1 --beta 2 -o {out}/x.tv4", "no-access.vti",
       0, true},
      {"extract", "wrong magic",
       "extract --data {in}/wrong-magic.vti {in}/valid.vti --alpha 1 --beta 2 -o {out}/x.tv4", "wrong-magic.vti"},
      {"extract", "wrong type",
       "extract --data {in}/wrong-type.vtk {in}/wrong-type.vtk --alpha 1 --beta 2 -o {out}/x.tv4", "wrong-type.vtk"},
      {"extract", "wrong type (output format)",
       "extract --data {in}/series.csv --alpha 1 --beta 2 -o {out}/x.vtu", "x.vtu"},
      {"extract", "Inf", "extract --data {in}/inf.vtk {in}/inf.vtk --alpha 1 --beta 2 -o {out}/x.tv4", "inf.vtk"},
      {"extract", "dims overflow",
       "extract --data {in}/dims-overflow.vtk {in}/dims-overflow.vtk --alpha 1 --beta 2 -o {out}/x.tv4",
       "dims-overflow.vtk"},
      {"extract", "mismatched grids",
       "extract --data {in}/valid.vti {in}/big.vti --alpha 1 --beta 2 -o {out}/x.tv4", "big.vti"},
      {"extract", "time outside the series (one step)",
       "extract --data {in}/series.csv --steps 2:2 --alpha 1 --beta 2 -o {out}/x.tv4", "--steps"},
      {"extract", "output folder read-only",
       "extract --data {in}/series.csv --alpha 1 --beta 2 -o {in}/read-only/x.tv4", "x.tv4", 0, true},
      {"extract", "disk full, streamed (ulimit -f 16)",
       "extract --data synthetic:blobs --synth-dims 20 20 20 --alpha 0.2 --beta 0.6 --no-validate -o {out}/x.tv4", "x.tv4", 16},
      warning_row("extract", "empty interval (warning, exit 0)",
                  "extract --data {in}/series.csv --alpha 100 --beta 200 -o {out}/x.tv4", "[100, 200]"),
      // validate
      {"validate", "unreadable (a folder)", "validate --data {in}/a-folder.vti {in}/valid.vti --alpha 1 --beta 2",
       "a-folder.vti"},
      {"validate", "truncated", "validate --data {in}/truncated.vti {in}/valid.vti --alpha 1 --beta 2",
       "truncated.vti"},
      {"validate", "wrong magic", "validate --data {in}/wrong-magic.vti {in}/valid.vti --alpha 1 --beta 2",
       "wrong-magic.vti"},
      {"validate", "wrong type", "validate --data {in}/wrong-type.vtk {in}/wrong-type.vtk --alpha 1 --beta 2",
       "wrong-type.vtk"},
      {"validate", "NaN", "validate --data {in}/nan.vtk {in}/nan.vtk --alpha 1 --beta 2", "nan.vtk"},
      {"validate", "Inf", "validate --data {in}/inf.vtk {in}/inf.vtk --alpha 1 --beta 2", "inf.vtk"},
      {"validate", "dims overflow",
       "validate --data {in}/dims-overflow.vtk {in}/dims-overflow.vtk --alpha 1 --beta 2", "dims-overflow.vtk"},
      {"validate", "NaN (alpha)", "validate --data {in}/series.csv --alpha nan --beta 1", "alpha"},
      warning_row("validate", "empty interval (warning, exit 0)",
                  "validate --data {in}/series.csv --alpha 100 --beta 200", "[100, 200]"),
      // validate --volume (a volume file against the data it claims to come from)
      {"validate", "missing file (--volume)",
       "validate --volume {in}/none.tv4 --data {in}/series.csv --alpha 1 --beta 2", "none.tv4"},
      {"validate", "truncated (.tv4)",
       "validate --volume {in}/truncated.tv4 --data {in}/series.csv --alpha 1 --beta 2", "truncated.tv4"},
      {"validate", "wrong magic (.tv4)",
       "validate --volume {in}/wrong-magic.tv4 --data {in}/series.csv --alpha 1 --beta 2",
       "wrong-magic.tv4"},
      {"validate", "checksum mismatch (.tv4)",
       "validate --volume {in}/checksum.tv4 --data {in}/series.csv --alpha 1 --beta 2", "checksum.tv4"},
      {"validate", "mismatched grids (.tv4 of other data)",
       "validate --volume {in}/big.tv4 --data {in}/series.csv --alpha 1 --beta 2", "big.tv4"},
      {"validate", "wrong type (--volume extension)",
       "validate --volume {in}/valid.vti --data {in}/series.csv --alpha 1 --beta 2", "valid.vti"},
      {"validate", "truncated (.vtu volume)",
       "validate --volume {in}/truncated-volume.vtu --data {in}/valid.vti --alpha 1 --beta 2",
       "truncated-volume.vtu"},
      {"validate", "wrong type (hexahedral volume)",
       "validate --volume {in}/vtu_hexahedron.vtu --data {in}/valid.vti --alpha 1 --beta 2",
       "vtu_hexahedron.vtu"},
      {"validate", "wrong type (wedges and pyramids)",
       "validate --volume {in}/vtu_wedge_pyramid.vtu --data {in}/valid.vti --alpha 1 --beta 2",
       "vtu_wedge_pyramid.vtu"},
      {"validate", "mismatched grids (.vtu outside the data)",
       "validate --volume {in}/outside.vtu --data {in}/valid.vti --alpha 1 --beta 2", "outside.vtu"},
      {"validate", "time outside the series (.vtu needs one step)",
       "validate --volume {in}/outside.vtu --data {in}/series.csv --alpha 1 --beta 2", "--steps"},
      {"validate", "alpha > beta (--volume)",
       "validate --volume {in}/valid.tv4 --data {in}/series.csv --alpha 5 --beta 1", "alpha"},
      {"validate", "NaN (--volume-tolerance)",
       "validate --volume {in}/valid.tv4 --data {in}/series.csv --alpha 1 --beta 2 --volume-tolerance nan",
       "--volume-tolerance"},
      // project
      {"project", "missing file", "project --data {in}/none.vti --alpha 1 --beta 2 -o {out}/x.vtu", "none.vti"},
      {"project", "unreadable (a folder)",
       "project --data {in}/a-folder.vti {in}/valid.vti --alpha 1 --beta 2 -o {out}/x.vtu", "a-folder.vti"},
      {"project", "unreadable (chmod 000)",
       "project --data {in}/no-access.vti {in}/valid.vti --alpha 1 --beta 2 -o {out}/x.vtu", "no-access.vti",
       0, true},
      {"project", "truncated",
       "project --data {in}/truncated.vti {in}/valid.vti --alpha 1 --beta 2 -o {out}/x.vtu", "truncated.vti"},
      {"project", "wrong magic",
       "project --data {in}/wrong-magic.vti {in}/valid.vti --alpha 1 --beta 2 -o {out}/x.vtu", "wrong-magic.vti"},
      {"project", "wrong type",
       "project --data {in}/wrong-type.vtk {in}/wrong-type.vtk --alpha 1 --beta 2 -o {out}/x.vtu", "wrong-type.vtk"},
      {"project", "wrong type (output format)",
       "project --data {in}/series.csv --alpha 1 --beta 2 -o {out}/x.png", "x.png"},
      {"project", "NaN", "project --data {in}/nan.vtk {in}/nan.vtk --alpha 1 --beta 2 -o {out}/x.vtu", "nan.vtk"},
      {"project", "Inf", "project --data {in}/inf.vtk {in}/inf.vtk --alpha 1 --beta 2 -o {out}/x.vtu", "inf.vtk"},
      {"project", "dims overflow",
       "project --data {in}/dims-overflow.vtk {in}/dims-overflow.vtk --alpha 1 --beta 2 -o {out}/x.vtu",
       "dims-overflow.vtk"},
      {"project", "alpha > beta", "project --data {in}/series.csv --alpha 5 --beta 1 -o {out}/x.vtu", "alpha"},
      {"project", "NaN (alpha)", "project --data {in}/series.csv --alpha nan --beta 1 -o {out}/x.vtu", "alpha"},
      {"project", "time outside the series (--steps)",
       "project --data {in}/series.csv --steps 2:5 --alpha 1 --beta 2 -o {out}/x.vtu", "--steps"},
      {"project", "bad projection direction (zero)",
       "project --data {in}/series.csv --alpha 1 --beta 2 --direction 0,0,0,0 -o {out}/x.vtu", "direction"},
      {"project", "bad projection direction (NaN)",
       "project --data {in}/series.csv --alpha 1 --beta 2 --direction 0,0,nan,1 -o {out}/x.vtu", "direction"},
      {"project", "output folder missing",
       "project --data {in}/series.csv --alpha 1 --beta 2 -o {out}/no/such/x.vtu", "x.vtu"},
      {"project", "output folder is a file",
       "project --data {in}/series.csv --alpha 1 --beta 2 -o {in}/regular-file/x.vtu", "x.vtu"},
      {"project", "output folder read-only",
       "project --data {in}/series.csv --alpha 1 --beta 2 -o {in}/read-only/x.vtu", "x.vtu", 0, true},
      {"project", "disk full (ulimit -f 16)",
       "project --data synthetic:blobs --synth-dims 20 20 20 --alpha 20 --beta 40 --no-validate -o {out}/x.vtu", "x.vtu", 16},
      warning_row("project", "empty interval (warning, exit 0)",
                  "project --data {in}/series.csv --alpha 100 --beta 200 -o {out}/x.vtu", "[100, 200]"),
      // render
      {"render", "unreadable (a folder as the scene)", "render {in}/a-folder.vti -o {out}/x.png", "a-folder.vti"},
      {"render", "wrong type (scene not an object)", "render {in}/scene-wrong-type.json -o {out}/x.png",
       "scene-wrong-type.json"},
      {"render", "wrong type (output format)",
       "render --effects volume --data synthetic:ramp --interval 1 5 -o {out}/x.jpg", "x.jpg"},
      {"render", "truncated (data)",
       "render --effects volume --data {in}/truncated.vti {in}/valid.vti --interval 1 5 -o {out}/x.png",
       "truncated.vti"},
      {"render", "NaN (data)", "render --effects volume --data {in}/nan.vtk {in}/nan.vtk --interval 1 5 -o {out}/x.png",
       "nan.vtk"},
      {"render", "NaN (interval)",
       "render --effects volume --data synthetic:ramp --interval nan 5 -o {out}/x.png", "interval"},
      {"render", "time outside the series (scene steps)", "render {in}/scene-steps-outside.json -o {out}/x.png",
       "scene-steps-outside.json: steps"},
      {"render", "time outside the series (--steps)",
       "render --effects volume --data synthetic:ramp --interval 1 5 --steps 1:9 -o {out}/x.png", "steps"},
      {"render", "unknown value (--classification)",
       "render --effects volume --data synthetic:ramp --interval 1 5 --classification gpu -o {out}/x.png",
       "classification"},
      // The first image is written before the second fails; it must be removed again (the
      // inputs folder, where this writes, must be unchanged).
      {"render", "output is a folder (second image of --compare)",
       "render --compare --effects volume --data synthetic:ramp --interval 1 5 --size 32 24 -o {in}/cmp.png",
       "cmp_reference.png"},
      {"render", "output folder read-only",
       "render --effects volume --data synthetic:ramp --interval 1 5 -o {in}/read-only/x.png", "x.png", 0, true},
      // table
      {"table", "missing file (info)", "table info {in}/none.xit", "none.xit"},
      {"table", "missing file (check)", "table check {in}/none.xit", "none.xit"},
      {"table", "missing file (compare, second)", "table compare {in}/valid.xit {in}/none.xit", "none.xit"},
      {"table", "unreadable (a folder)", "table info {in}/a-folder.vti", "a-folder.vti"},
      {"table", "truncated (.xit)", "table info {in}/truncated.xit", "truncated.xit"},
      {"table", "truncated (.tvc cache)", "table check {in}/truncated.tvc", "truncated.tvc"},
      {"table", "truncated (sample --cache)",
       "table sample --interval --dim 4 --count 10 --cache {in}/truncated.tvc", "truncated.tvc"},
      {"table", "wrong magic", "table info {in}/wrong-magic.xit", "wrong-magic.xit"},
      {"table", "wrong type (a dataset as a table)", "table info {in}/valid.vti", "valid.vti"},
      {"table", "wrong type (unknown cell)", "table generate --cell sphere -o {out}/x.xit", "sphere"},
      {"table", "wrong type (unknown kernel)", "table generate --kernel fast -o {out}/x.xit", "fast"},
      {"table", "dims overflow (too many cases)", "table generate --cell cube --dim 6 --interval -o {out}/x.xit",
       "cases"},
      {"table", "output folder missing", "table generate --cell cube --dim 3 -o {out}/no/such/x.xit", "x.xit"},
      {"table", "output folder is a file", "table generate --cell cube --dim 3 -o {in}/regular-file/x.xit", "x.xit"},
      {"table", "output folder read-only", "table generate --cell cube --dim 3 -o {in}/read-only/x.xit", "x.xit",
       0, true},
      {"table", "disk full (ulimit -f 1)", "table generate --cell cube --dim 3 -o {out}/x.xit", "x.xit", 1},
      {"table", "output folder missing (sample)",
       "table sample --dim 3 --count 10 -o {out}/no/such/x.xit", "x.xit"},
      // stress (reads no files: its parameters are the inputs)
      {"stress", "wrong type (unknown family)", "stress --family no-such-family", "no-such-family"},
      {"stress", "dims overflow (scale 0)", "stress --scale 0", "--scale"},
      {"stress", "NaN (fibre samples)", "stress --fibre-samples nan", "--fibre-samples"},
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
// As root, the permission rows run tviv as the unprivileged user nobody (setpriv drops the ids
// after the shell has opened the redirections), so that they run in CI too.
const char* kAsNobody = "setpriv --reuid=65534 --regid=65534 --clear-groups ";

// The suppressions file named in a sanitizer's options (e.g. LSAN_OPTIONS), or "".
std::string suppressions_file(const char* options_variable) {
  const char* options = std::getenv(options_variable);
  if (!options) return "";
  const std::string s = options, key = "suppressions=";
  const auto at = s.find(key);
  if (at == std::string::npos || (at > 0 && s[at - 1] != ':')) return "";
  const auto begin = at + key.size();
  return s.substr(begin, s.find(':', begin) - begin);
}

// Whether tviv runs as nobody here (setpriv present, the binary reachable by nobody, and the
// sanitizer suppressions file, which LSan reads only when the run leaks, readable by nobody).
bool can_run_as_nobody() {
  static const bool ok = [] {
    const char* bin = std::getenv("TVIV_BIN");
    std::string cmd = std::string(kAsNobody) + "'" + (bin ? bin : "tviv") +
                      "' --version >/dev/null 2>&1 </dev/null";
    const std::string suppressions = suppressions_file("LSAN_OPTIONS");
    if (!suppressions.empty())
      cmd += std::string(" && ") + kAsNobody + "test -r '" + suppressions + "'";
    return std::system(cmd.c_str()) == 0;
  }();
  return ok;
}

test::CommandResult run_limited(const std::string& args, int limit_kb, bool as_nobody = false) {
  const char* bin = std::getenv("TVIV_BIN");
  test::TempDir tmp;
  const auto out = tmp / "out.txt", err = tmp / "err.txt";
  std::string cmd = std::string(as_nobody ? kAsNobody : "") + "'" + (bin ? bin : "tviv") + "' " +
                    args + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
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
  const bool as_nobody = row.needs_non_root && running_as_root();
  if (as_nobody && !can_run_as_nobody())
    GTEST_SKIP() << "running as root and tviv cannot run as nobody here (setpriv missing, or the "
                    "binary or the LSan suppressions file not reachable by nobody): permission "
                    "bits do not stop root";
  const fs::path in = Inputs::get().dir();
  if (row.command == "table") Inputs::get().ensure_tables();
  // The volume inputs (made by running tviv extract, ~6 s under ASan) only for the rows that
  // read one: an input .tv4 or --volume, not a .tv4 output.
  static const std::regex reads_volume(R"(\{in\}/[^ ]*\.tv4|--volume)");
  if (std::regex_search(row.args, reads_volume)) Inputs::get().ensure_volumes();
  const test::TempDir out;
  const std::string args = replace_all(replace_all(row.args, "{in}", in.string()), "{out}",
                                       out.path().string());
  const std::string needle = replace_all(row.needle, "{out}", out.path().string());
  const auto inputs_before = tree(in);
  const auto r = run_limited(args + " --quiet", row.file_size_limit_kb, as_nobody);
  SCOPED_TRACE("tviv " + args);
  EXPECT_EQ(r.exit_code, row.warning_only ? 0 : 2) << r.err;
  EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "the line should name '" << needle
                                                   << "': " << r.err;
  const auto left = tree(out.path());
  if (row.warning_only) {
    // The (empty) result is written: a sweep over intervals gets a file for every interval.
    if (args.find(" -o ") != std::string::npos) EXPECT_EQ(left.size(), 1u);
  } else {
    EXPECT_TRUE(left.empty()) << "left in the output folder: " << [&] {
      std::string s;
      for (const auto& n : left) s += n + " ";
      return s;
    }();
  }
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
    // Grouped by command in the order the README lists them (rows were added per class).
    const std::vector<std::string> order = {"info",     "convert", "synth",  "demo",  "extract",
                                            "validate", "project", "render", "table", "stress"};
    auto rank = [&](const std::string& c) {
      return std::find(order.begin(), order.end(), c) - order.begin();
    };
    std::vector<Observed> sorted = observed();
    std::stable_sort(sorted.begin(), sorted.end(), [&](const Observed& a, const Observed& b) {
      return rank(a.row.command) < rank(b.row.command);
    });
    for (const Observed& o : sorted) {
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

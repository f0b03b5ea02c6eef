// tviv_fuzz_seeds OUT: writes small valid inputs for every fuzz target into OUT/<target>/.
// VTK XML, .pvd and table-cache seeds come from the project's own writers (every encoding they
// offer); formats the project only reads (legacy .vtk, NRRD, PLOT3D, CSV series) are composed
// here from their specifications, in each variant the readers accept. Nothing is committed:
// scripts/fuzz-smoke.sh regenerates the seeds and adds copies of small real files.
#include <zlib.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_inputs.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/io_vtk.hpp"
#include "tviv/geometry/polytope.hpp"
#include "tviv/geometry/table_cache.hpp"
#include "tviv/geometry/table_generation.hpp"
#include "tviv/geometry/table_xit.hpp"

namespace fs = std::filesystem;
using namespace tviv;

namespace {

fs::path g_out;

void put(const std::string& target, const std::string& name, const std::string& bytes) {
  fs::create_directories(g_out / target);
  std::ofstream(g_out / target / name, std::ios::binary) << bytes;
}

// A 3 x 2 x 2 node block: regular, curvilinear (sheared) and as 6 tets per cube (via the .vtu
// writer), with a scalar and a 3-component array.
constexpr std::int64_t kNx = 3, kNy = 2, kNz = 2, kNodes = kNx * kNy * kNz;

double value_at(std::int64_t i) { return 0.5 * static_cast<double>(i) - 1.0; }

Dataset regular_block() {
  Dataset d;
  d.grid = RegularGrid{{kNx, kNy, kNz}, {0.5, -1, 2}, {1, 0.5, 2}};
  DataArray s{"density", 1, {}}, v{"velocity", 3, {}};
  for (std::int64_t i = 0; i < kNodes; ++i) {
    s.values.push_back(value_at(i));
    for (int c = 0; c < 3; ++c) v.values.push_back(static_cast<double>(i * 3 + c));
  }
  d.point_arrays = {s, v};
  return d;
}

std::vector<Vec3> block_points() {
  std::vector<Vec3> pts;
  for (std::int64_t k = 0; k < kNz; ++k)
    for (std::int64_t j = 0; j < kNy; ++j)
      for (std::int64_t i = 0; i < kNx; ++i)
        pts.push_back({i + 0.25 * j, j + 0.1 * k, static_cast<double>(k)});
  return pts;
}

Dataset curvilinear_block() {
  Dataset d = regular_block();
  d.grid = CurvilinearGrid{{kNx, kNy, kNz}, block_points()};
  return d;
}

void vtk_xml_seeds() {
  const std::pair<VtkXmlEncoding, const char*> encodings[] = {
      {VtkXmlEncoding::Ascii, "ascii"},
      {VtkXmlEncoding::Base64, "base64"},
      {VtkXmlEncoding::AppendedRaw, "raw"},
      {VtkXmlEncoding::AppendedBase64, "appended64"}};
  const std::pair<const char*, Dataset> kinds[] = {
      {"vti", regular_block()}, {"vts", curvilinear_block()}, {"vtu", curvilinear_block()}};
  for (const auto& [ext, data] : kinds)
    for (const auto& [enc, enc_name] : encodings)
      for (bool zlib : {false, true})
        for (bool h64 : {false, true}) {
          if (enc == VtkXmlEncoding::Ascii && (zlib || h64)) continue;
          VtkXmlWriteOptions o;
          o.encoding = enc;
          o.zlib = zlib;
          o.header_uint64 = h64;
          o.block_size = 64;  // several zlib blocks even for this small block
          put(ext, std::string(enc_name) + (zlib ? "-zlib" : "") + (h64 ? "-u64" : "-u32") + "." + ext,
              vtk_xml_text(data, std::string(".") + ext, o));
        }
}

template <class T>
void append_be(std::string& s, T x) {
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));
  if constexpr (std::endian::native == std::endian::little)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  s.append(reinterpret_cast<const char*>(b), sizeof(T));
}

template <class T>
void append_le(std::string& s, T x) {
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  s.append(reinterpret_cast<const char*>(b), sizeof(T));
}

void legacy_vtk_seeds() {
  const std::string head = "# vtk DataFile Version 3.0\ntviv fuzz seed\n";
  auto scalars_ascii = [](std::int64_t n) {
    std::ostringstream os;
    os << "POINT_DATA " << n << "\nSCALARS density float 1\nLOOKUP_TABLE default\n";
    for (std::int64_t i = 0; i < n; ++i) os << value_at(i) << (i + 1 < n ? ' ' : '\n');
    return os.str();
  };
  auto scalars_binary = [](std::int64_t n) {
    std::string s = "POINT_DATA " + std::to_string(n) +
                    "\nSCALARS density float 1\nLOOKUP_TABLE default\n";
    for (std::int64_t i = 0; i < n; ++i) append_be(s, static_cast<float>(value_at(i)));
    return s + "\n";
  };
  const std::string dims = "DIMENSIONS 3 2 2\n";
  put("vtk", "points-ascii.vtk",
      head + "ASCII\nDATASET STRUCTURED_POINTS\n" + dims +
          "ORIGIN 0.5 -1 2\nSPACING 1 0.5 2\n" + scalars_ascii(kNodes));
  put("vtk", "points-binary.vtk",
      head + "BINARY\nDATASET STRUCTURED_POINTS\n" + dims +
          "ORIGIN 0.5 -1 2\nSPACING 1 0.5 2\n" + scalars_binary(kNodes));
  std::ostringstream pts_ascii;
  std::string pts_binary;
  for (const Vec3& p : block_points()) {
    pts_ascii << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
    for (double x : p) append_be(pts_binary, static_cast<float>(x));
  }
  put("vtk", "grid-ascii.vtk",
      head + "ASCII\nDATASET STRUCTURED_GRID\n" + dims + "POINTS 12 float\n" + pts_ascii.str() +
          scalars_ascii(kNodes));
  put("vtk", "grid-binary.vtk",
      head + "BINARY\nDATASET STRUCTURED_GRID\n" + dims + "POINTS 12 float\n" + pts_binary +
          "\n" + scalars_binary(kNodes));
  // Two tetrahedra sharing a face, and a triangle (dimension < 3: skipped with a warning).
  const std::string tet_points = "POINTS 5 float\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n";
  put("vtk", "tets-ascii.vtk",
      head + "ASCII\nDATASET UNSTRUCTURED_GRID\n" + tet_points +
          "CELLS 3 14\n4 0 1 2 3\n4 1 2 3 4\n3 0 1 2\nCELL_TYPES 3\n10\n10\n5\n" +
          scalars_ascii(5));
  std::string bin = head + "BINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 float\n";
  const float tp[5][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  for (const auto& p : tp)
    for (float x : p) append_be(bin, x);
  bin += "\nCELLS 2 10\n";
  for (int x : {4, 0, 1, 2, 3, 4, 1, 2, 3, 4}) append_be(bin, static_cast<std::int32_t>(x));
  bin += "\nCELL_TYPES 2\n";
  for (int i = 0; i < 2; ++i) append_be(bin, std::int32_t{10});
  put("vtk", "tets-binary.vtk", bin + "\n" + scalars_binary(5));
}

std::string gzip(const std::string& raw) {
  z_stream z{};
  deflateInit2(&z, Z_BEST_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);  // gzip wrapper
  std::string out(deflateBound(&z, raw.size()) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
  z.avail_in = static_cast<uInt>(raw.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

void nrrd_seeds() {
  std::string f32, f64be, u16;
  for (std::int64_t i = 0; i < kNodes; ++i) {
    append_le(f32, static_cast<float>(value_at(i)));
    append_be(f64be, value_at(i));
    append_le(u16, static_cast<std::uint16_t>(i * 7));
  }
  const std::string common = "dimension: 3\nsizes: 3 2 2\n";
  put("nrrd", "float-raw.nrrd",
      "NRRD0004\n# tviv fuzz seed\ntype: float\n" + common +
          "spacings: 1 0.5 2\nencoding: raw\nendian: little\n\n" + f32);
  put("nrrd", "double-big.nrrd",
      "NRRD0005\ntype: double\n" + common +
          "space dimension: 3\nspace origin: (0.5,-1,2)\n"
          "space directions: (1,0,0) (0,0.5,0) (0,0,2)\nencoding: raw\nendian: big\n\n" +
          f64be);
  put("nrrd", "ushort-gzip.nrrd",
      "NRRD0004\ntype: unsigned short\n" + common + "encoding: gzip\nendian: little\n\n" +
          gzip(u16));
}

// PLOT3D whole 3D single-block files; the fuzz input is GRID + separator + Q (fuzz_inputs.hpp).
void plot3d_seeds() {
  const std::string separator(fuzz::kPlot3dSeparator);
  const auto pts = block_points();
  for (bool big : {true, false})
    for (bool markers : {false, true}) {
      auto num = [&](std::string& s, auto x) { big ? append_be(s, x) : append_le(s, x); };
      auto record = [&](std::string& s, const std::string& body) {
        if (markers) num(s, static_cast<std::int32_t>(body.size()));
        s += body;
        if (markers) num(s, static_cast<std::int32_t>(body.size()));
      };
      std::string grid, q, dims, coords, header, values;
      for (std::int64_t n : {kNx, kNy, kNz}) num(dims, static_cast<std::int32_t>(n));
      for (int c = 0; c < 3; ++c)
        for (const Vec3& p : pts) num(coords, static_cast<float>(p[c]));
      record(grid, dims);
      record(grid, coords);
      for (float h : {0.5f, 0.0f, 1000.0f, 2.5f}) num(header, h);  // mach, alpha, re, time
      for (int v = 0; v < 5; ++v)
        for (std::int64_t i = 0; i < kNodes; ++i)
          num(values, static_cast<float>(v == 0 ? 1.0 + 0.1 * i : value_at(i) * v));
      record(q, dims);
      record(q, header);
      record(q, values);
      const std::string name = std::string(big ? "big" : "little") + (markers ? "-markers" : "");
      put("plot3d", name + "-grid", grid);
      put("plot3d", name + "-pair", grid + separator + q);
    }
}

void series_seeds() {
  // a.vti and b.vti are the step files fuzz_inputs.hpp writes beside each input.
  put("csv", "time-file.csv", "Time,FILE\n0,a.vti\n1.5,b.vti\n");
  put("csv", "sim-time-file.csv", "Sim,Time,FILE\nrun01,1,a.vti\nrun01,2,b.vti\n");
  put("csv", "quoted.csv", "\"Time\",\"FILE\"\r\n0.25,\"a.vti\"\r\n0.5,\"b.vti\"\r\n");
  const fs::path tmp = g_out / "pvd" / "seed.pvd";
  fs::create_directories(tmp.parent_path());
  write_pvd(tmp, {{0.0, "a.vti"}, {1.5, "b.vti"}});
  write_pvd(g_out / "pvd" / "one-step.pvd", {{2.0, "b.vti"}});
}

void table_cache_seeds() {
  const auto save = [](const std::string& name, const LookupTable& t) {
    const fs::path p = g_out / "table_cache" / name;
    fs::create_directories(p.parent_path());
    write_table_cache(p, t, TableKernel::filtered_exact);
  };
  save("simplex3-interval.tvlc", generate_table(make_simplex(3), TableType::interval));
  save("cube3-isosurface.tvlc", generate_table(make_cube(3), TableType::isosurface));
  save("prism-isosurface.tvlc",
       generate_table(make_prism(make_simplex(2)), TableType::isosurface));
  LookupTable sparse = generate_table(make_simplex(3), TableType::interval);
  LookupTable few{sparse.type, sparse.orientation, sparse.polytope, sparse.generator, {}, {}};
  for (std::uint64_t code : {1u, 5u, 40u, 80u}) {
    few.case_codes.push_back(code);
    few.entries.push_back(sparse.entries[code]);
  }
  save("simplex3-sparse.tvlc", few);
}

// .xit tables from the project's writer: dense interval and isosurface tables and a sparse one.
void xit_seeds() {
  const auto save = [](const std::string& name, const LookupTable& t) {
    const fs::path p = g_out / "xit" / name;
    fs::create_directories(p.parent_path());
    write_xit(p, t);
  };
  save("simplex3-interval.xit", generate_table(make_simplex(3), TableType::interval));
  save("cube3-isosurface.xit", generate_table(make_cube(3), TableType::isosurface));
  save("prism-isosurface.xit", generate_table(make_prism(make_simplex(2)), TableType::isosurface));
  LookupTable sparse = generate_table(make_simplex(3), TableType::interval);
  LookupTable few{sparse.type, sparse.orientation, sparse.polytope, sparse.generator, {}, {}};
  for (std::uint64_t code : {2u, 7u, 60u}) {
    few.case_codes.push_back(code);
    few.entries.push_back(sparse.entries[code]);
  }
  save("simplex3-sparse.xit", few);
}

// Scene files: the example of render/scene.hpp and smaller variants (written as text, so the
// seed writer does not need the renderer).
void scene_seeds() {
  put("scene", "full.json", R"({
  "data": "synthetic:blobs", "array": "", "interval": [20, 40], "steps": [1, 2],
  "projection_direction": [0, 0, 0, 1],
  "camera": {"projection": "orthographic", "view_direction": [0.3, -0.5, -1], "fovy": 30},
  "image": {"width": 64, "height": 48, "bits": 16},
  "transfer": {"tau": "auto", "colours": "paper", "surface_opacity": 0.5,
               "boundary_colours": {"volume_start": [1, 1, 0], "volume_end": [1, 0, 0]}},
  "variant": "exact",
  "effects": ["volume", {"boundary_surfaces": ["alpha_start", "beta_end"]},
              {"volumetric_boundaries": ["volume_start", "volume_end"]},
              "maximum_intensity", "priority_sort", "reference"]
})");
  put("scene", "minimal.json", R"({"data": "synthetic:ramp", "interval": [1, 5], "effects": ["volume"]})");
  put("scene", "perspective.json", R"({"data": ["a.vti", "b.vti"], "interval": [0.5, 0.75],
  "camera": {"projection": "perspective", "eye": [3, 2, 1], "target": [0, 0, 0], "up": [0, 0, 1]},
  "transfer": {"tau": 0.25, "colours": [[1, 0, 0], [0, 1, 0]]}, "variant": "ray",
  "effects": ["boundary_surfaces", "volumetric_boundaries"]})");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: tviv_fuzz_seeds OUT_FOLDER\n";
    return 2;
  }
  g_out = argv[1];
  vtk_xml_seeds();
  legacy_vtk_seeds();
  nrrd_seeds();
  plot3d_seeds();
  series_seeds();
  table_cache_seeds();
  xit_seeds();
  scene_seeds();
  return 0;
}

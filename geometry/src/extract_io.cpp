// .tv4 and .vtu writers for extraction outputs (see extract_io.hpp).
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tviv/core/error.hpp"
#include "tviv/core/interrupt_cleanup.hpp"
#include "tviv/core/io.hpp"
#include "tviv/geometry/extract_io.hpp"

namespace tviv {

static_assert(std::endian::native == std::endian::little, "the .tv4 writer assumes little-endian");

namespace {

constexpr char kMagic[8] = {'T', 'V', 'I', 'V', '4', 'S', 'X', '\n'};
// Version 3: the mesh's origin after the counts (points relative to it). Version 2: the checksum
// is FNV-1a 64 as documented, no origin (points absolute). Version 1 started the checksum from
// 1469598103934665603 (FNV's offset basis with its last digit dropped); such files are still read
// with that basis.
constexpr std::uint32_t kVersion = 3;
constexpr std::uint64_t kFnvOffsetBasis = 14695981039346656037ull;
constexpr std::uint64_t kVersion1Basis = 1469598103934665603ull;

struct Fnv {
  std::uint64_t h = kFnvOffsetBasis;
  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
};

struct Writer {
  std::ostream& out;
  Fnv fnv;
  void bytes(const void* data, std::size_t n) {
    fnv.add(data, n);
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
  }
  template <class T>
  void value(const T& v) { bytes(&v, sizeof v); }
  template <class T>
  void array(const std::vector<T>& v) { bytes(v.data(), v.size() * sizeof(T)); }
};

struct Reader {
  const std::string& file;
  const std::string& data;
  std::size_t pos = 0;
  Fnv fnv;
  void bytes(void* dst, std::size_t n, const char* what) {
    if (data.size() - pos < n)
      throw InputError(file, at_byte(pos),
                       std::string("file ends inside ") + what + " (truncated .tv4)");
    std::memcpy(dst, data.data() + pos, n);
    fnv.add(data.data() + pos, n);
    pos += n;
  }
  template <class T>
  T value(const char* what) {
    T v;
    bytes(&v, sizeof v, what);
    return v;
  }
  template <class T>
  void array(std::vector<T>& v, std::uint64_t n, const char* what) {
    if (n > (data.size() - pos) / sizeof(T))
      throw InputError(file, at_byte(pos),
                       std::string("file ends inside ") + what + " (truncated .tv4)");
    v.resize(static_cast<std::size_t>(n));
    bytes(v.data(), v.size() * sizeof(T), what);
  }
};

std::string base64(const void* data, std::size_t n) {
  static const char* tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const std::uint32_t v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += tbl[v >> 18];
    out += tbl[(v >> 12) & 63];
    out += tbl[(v >> 6) & 63];
    out += tbl[v & 63];
  }
  if (i < n) {
    std::uint32_t v = p[i] << 16;
    if (i + 1 < n) v |= p[i + 1] << 8;
    out += tbl[v >> 18];
    out += tbl[(v >> 12) & 63];
    out += i + 1 < n ? tbl[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// One binary DataArray: UInt64 byte count then the data, base64 together.
template <class T>
void data_array(std::ostream& os, const char* type, const char* name, int components,
                const std::vector<T>& values) {
  std::string buf(8 + values.size() * sizeof(T), '\0');
  const std::uint64_t bytes = values.size() * sizeof(T);
  std::memcpy(buf.data(), &bytes, 8);
  if (bytes) std::memcpy(buf.data() + 8, values.data(), bytes);
  os << "        <DataArray type=\"" << type << "\"";
  if (name) os << " Name=\"" << name << "\"";
  os << " NumberOfComponents=\"" << components << "\" format=\"binary\">\n          "
     << base64(buf.data(), buf.size()) << "\n        </DataArray>\n";
}

template <std::size_t N>
void write_cells(const std::filesystem::path& file, const std::vector<std::array<double, 3>>& pts,
                 const std::vector<double>& t, const std::vector<double>& f,
                 const std::vector<std::array<std::uint32_t, N>>& cells, std::uint8_t vtk_type) {
  write_file_atomically(file, [&](std::ostream& os) {
    os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
          "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n"
       << "    <Piece NumberOfPoints=\"" << pts.size() << "\" NumberOfCells=\"" << cells.size()
       << "\">\n      <PointData Scalars=\"f\">\n";
    if (!t.empty()) data_array(os, "Float64", "t", 1, t);
    if (!f.empty()) data_array(os, "Float64", "f", 1, f);
    os << "      </PointData>\n      <Points>\n";
    std::vector<double> flat;
    flat.reserve(pts.size() * 3);
    for (const auto& p : pts) flat.insert(flat.end(), p.begin(), p.end());
    data_array(os, "Float64", nullptr, 3, flat);
    os << "      </Points>\n      <Cells>\n";
    std::vector<std::int64_t> conn, offsets;
    conn.reserve(cells.size() * N);
    for (const auto& c : cells) {
      for (std::uint32_t v : c) conn.push_back(v);
      offsets.push_back(static_cast<std::int64_t>(conn.size()));
    }
    data_array(os, "Int64", "connectivity", 1, conn);
    data_array(os, "Int64", "offsets", 1, offsets);
    data_array(os, "UInt8", "types", 1, std::vector<std::uint8_t>(cells.size(), vtk_type));
    os << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  });
}

}  // namespace

void write_simplex_mesh(const std::filesystem::path& file, const SimplexMesh4& mesh) {
  write_file_atomically(file, [&](std::ostream& os) {
    Writer w{os, {}};
    w.bytes(kMagic, 8);
    w.value(kVersion);
    w.value(std::uint32_t{0});
    w.value(static_cast<std::uint64_t>(mesh.points.size()));
    w.value(static_cast<std::uint64_t>(mesh.simplices.size()));
    w.value(mesh.origin);
    w.array(mesh.points);
    std::vector<double> values = mesh.values;
    values.resize(mesh.points.size(), 0.0);
    w.array(values);
    std::vector<std::uint64_t> keys;
    keys.reserve(mesh.points.size() * 3);
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
      const VertexKey k = i < mesh.keys.size() ? mesh.keys[i] : VertexKey{};
      keys.insert(keys.end(), {k.a, k.b, k.level});
    }
    w.array(keys);
    w.array(mesh.simplices);
    std::vector<std::uint64_t> cells = mesh.simplex_cell;
    cells.resize(mesh.simplices.size(), 0);
    w.array(cells);
    const std::uint64_t sum = w.fnv.h;
    os.write(reinterpret_cast<const char*>(&sum), 8);
  });
}

SimplexMeshStreamWriter::SimplexMeshStreamWriter(std::filesystem::path file)
    : file_(std::move(file)) {
  namespace fs = std::filesystem;
  const fs::path folder = file_.has_parent_path() ? file_.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(file_.string(), "", "output folder '" + folder.string() + "' does not exist");
  std::random_device rd;
  for (std::size_t i = 0; i < sections_.size(); ++i) {
    const fs::path temp = folder / ("." + file_.filename().string() + ".section" +
                                    std::to_string(i) + ".tmp" + std::to_string(rd()));
    {
      // Registered for the instant between creating and unlinking it.
      const InterruptCleanupGuard cleanup(temp);
      sections_[i] = std::fopen(temp.c_str(), "w+b");
      if (sections_[i]) ::unlink(temp.c_str());
    }
    if (!sections_[i]) {
      for (std::FILE*& f : sections_)
        if (f) std::fclose(f), f = nullptr;
      throw InputError(file_.string(), "", "cannot open a temporary in '" + folder.string() + "'");
    }
  }
}

SimplexMeshStreamWriter::~SimplexMeshStreamWriter() {
  for (std::FILE* f : sections_)
    if (f) std::fclose(f);
}

void SimplexMeshStreamWriter::append(const SimplexMesh4& m) {
  auto put = [&](std::FILE* f, const void* data, std::size_t bytes) {
    if (bytes && std::fwrite(data, 1, bytes, f) != bytes)
      throw InputError(file_.string(), "", "write failed (disk full or file too large?)");
  };
  // Padded like write_simplex_mesh (a piece without values, keys or cells writes zeros), through
  // a small fixed block instead of a copy of each array: no allocation that grows with the piece.
  constexpr std::size_t kBlock = 4096;
  std::array<std::uint64_t, 3 * kBlock> block;
  const std::size_t np = m.points.size(), ns = m.simplices.size();
  // One origin per file: the pieces of one extraction share it.
  if (points_ == 0 && simplices_ == 0) origin_ = m.origin;
  else if (m.origin != origin_ && (np || ns))
    throw std::logic_error("SimplexMeshStreamWriter: pieces with different origins");
  put(sections_[0], m.points.data(), np * sizeof(m.points[0]));
  for (std::size_t i = 0; i < np; i += kBlock) {
    const std::size_t n = std::min(kBlock, np - i);
    auto* values = reinterpret_cast<double*>(block.data());
    for (std::size_t j = 0; j < n; ++j) values[j] = i + j < m.values.size() ? m.values[i + j] : 0.0;
    put(sections_[1], values, n * sizeof(double));
  }
  for (std::size_t i = 0; i < np; i += kBlock) {
    const std::size_t n = std::min(kBlock, np - i);
    for (std::size_t j = 0; j < n; ++j) {
      const VertexKey k = i + j < m.keys.size() ? m.keys[i + j] : VertexKey{};
      block[3 * j] = k.a;
      block[3 * j + 1] = k.b;
      block[3 * j + 2] = k.level;
    }
    put(sections_[2], block.data(), 3 * n * sizeof(std::uint64_t));
  }
  put(sections_[3], m.simplices.data(), ns * sizeof(m.simplices[0]));
  for (std::size_t i = 0; i < ns; i += kBlock) {
    const std::size_t n = std::min(kBlock, ns - i);
    for (std::size_t j = 0; j < n; ++j)
      block[j] = i + j < m.simplex_cell.size() ? m.simplex_cell[i + j] : 0;
    put(sections_[4], block.data(), n * sizeof(std::uint64_t));
  }
  points_ += np;
  simplices_ += ns;
}

void SimplexMeshStreamWriter::finish() {
  for (std::FILE* f : sections_)
    if (std::fflush(f) != 0 || std::ferror(f))
      throw InputError(file_.string(), "", "write failed (disk full or file too large?)");
  write_file_atomically(file_, [&](std::ostream& os) {
    Writer w{os, {}};
    w.bytes(kMagic, 8);
    w.value(kVersion);
    w.value(std::uint32_t{0});
    w.value(points_);
    w.value(simplices_);
    w.value(origin_);
    std::vector<char> buffer(1 << 20);
    for (std::FILE* f : sections_) {
      std::rewind(f);
      std::size_t n = 0;
      while ((n = std::fread(buffer.data(), 1, buffer.size(), f)) > 0) w.bytes(buffer.data(), n);
      if (std::ferror(f))
        throw InputError(file_.string(), "", "cannot read back a temporary section");
    }
    const std::uint64_t sum = w.fnv.h;
    os.write(reinterpret_cast<const char*>(&sum), 8);
  });
  for (std::FILE*& f : sections_) std::fclose(f), f = nullptr;
}

SimplexMesh4 read_simplex_mesh(const std::filesystem::path& path, SimplexMeshFileInfo* info) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(file, "", "file not found");
  if (std::filesystem::is_directory(path, ec))
    throw InputError(file, "", "is a folder, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(file, "", "cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string data = ss.str();
  Reader r{file, data, 0, {}};
  char magic[8];
  r.bytes(magic, 8, "the magic");
  if (std::memcmp(magic, kMagic, 8) != 0)
    throw InputError(file, at_byte(0), "not a .tv4 file (expected magic \"TVIV4SX\")");
  // The magic's bytes are hashed with the basis of the version that follows; version 1 files
  // restart the hash from their own basis.
  const auto version = r.value<std::uint32_t>("the version");
  if (version < 1 || version > kVersion)
    throw InputError(file, at_byte(8),
                     "unsupported .tv4 version " + std::to_string(version) + " (reads 1 to 3)");
  if (version == 1) {
    r.fnv = Fnv{kVersion1Basis};
    r.fnv.add(data.data(), 12);
  }
  r.value<std::uint32_t>("the header");
  const auto np = r.value<std::uint64_t>("the point count");
  const auto ns = r.value<std::uint64_t>("the simplex count");
  SimplexMesh4 m;
  if (version >= 3) {  // else absolute points: origin 0
    const std::size_t at = r.pos;
    m.origin = r.value<MeshOrigin>("the origin");
    for (double c : m.origin)
      if (!std::isfinite(c)) throw InputError(file, at_byte(at), "the origin is NaN or infinite");
  }
  r.array(m.points, np, "the points");
  r.array(m.values, np, "the values");
  std::vector<std::uint64_t> keys;
  r.array(keys, np * 3, "the keys");
  m.keys.resize(static_cast<std::size_t>(np));
  for (std::size_t i = 0; i < m.keys.size(); ++i)
    m.keys[i] = VertexKey{keys[3 * i], keys[3 * i + 1], static_cast<std::uint8_t>(keys[3 * i + 2])};
  r.array(m.simplices, ns, "the simplices");
  r.array(m.simplex_cell, ns, "the simplex cells");
  const std::uint64_t expected = r.fnv.h;
  std::uint64_t sum = 0;
  const std::size_t at = r.pos;
  r.bytes(&sum, 8, "the checksum");
  if (sum != expected) throw InputError(file, at_byte(at), "checksum mismatch (corrupt .tv4)");
  if (r.pos != data.size())
    throw InputError(file, at_byte(r.pos), "unexpected bytes after the checksum");
  for (std::size_t s = 0; s < m.simplices.size(); ++s)
    for (std::uint32_t v : m.simplices[s])
      if (v >= np)
        throw InputError(file, "simplex " + std::to_string(s),
                         "vertex index " + std::to_string(v) + " out of range");
  if (info) *info = SimplexMeshFileInfo{version, sum, static_cast<std::uint64_t>(data.size())};
  return m;
}

SimplexMeshFileReader::SimplexMeshFileReader(const std::filesystem::path& path) : file_(path.string()) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(file_, "", "file not found");
  if (std::filesystem::is_directory(path, ec))
    throw InputError(file_, "", "is a folder, expected a file");
  in_ = std::fopen(path.c_str(), "rb");
  if (!in_) throw InputError(file_, "", "cannot open for reading");
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(file_, "", "cannot read its size");
  // The header: magic, version, reserved, counts (32 bytes), as read_simplex_mesh reads it.
  char header[32] = {};
  if (size < 8) throw InputError(file_, at_byte(0), "file ends inside the magic (truncated .tv4)");
  read_at(0, header, static_cast<std::size_t>(std::min<std::uint64_t>(size, 32)));
  if (std::memcmp(header, kMagic, 8) != 0)
    throw InputError(file_, at_byte(0), "not a .tv4 file (expected magic \"TVIV4SX\")");
  auto need = [&](std::uint64_t at, std::uint64_t bytes, const char* what) {
    if (size < at + bytes)
      throw InputError(file_, at_byte(at), std::string("file ends inside ") + what + " (truncated .tv4)");
  };
  need(8, 4, "the version");
  std::uint32_t version = 0;
  std::memcpy(&version, header + 8, 4);
  if (version < 1 || version > kVersion)
    throw InputError(file_, at_byte(8),
                     "unsupported .tv4 version " + std::to_string(version) + " (reads 1 to " +
                         std::to_string(kVersion) + ")");
  need(12, 4, "the header");
  need(16, 8, "the point count");
  need(24, 8, "the simplex count");
  std::memcpy(&points_, header + 16, 8);
  std::memcpy(&simplices_, header + 24, 8);
  if (version >= 3) {  // the origin after the counts; earlier versions: absolute points
    need(32, 24, "the origin");
    read_at(32, origin_.data(), 24);
    for (double c : origin_)
      if (!std::isfinite(c)) throw InputError(file_, at_byte(32), "the origin is NaN or infinite");
    base_ = 56;
  }
  // The sections in order, each named (and placed) as read_simplex_mesh names a truncation.
  struct Section {
    const char* what;
    std::uint64_t count, bytes_each;
  };
  const Section sections[] = {{"the points", points_, 32}, {"the values", points_, 8},
                              {"the keys", points_, 24},   {"the simplices", simplices_, 20},
                              {"the simplex cells", simplices_, 8}, {"the checksum", 1, 8}};
  std::uint64_t at = base_;
  for (const Section& sec : sections) {
    if (sec.count > (size - at) / sec.bytes_each)
      throw InputError(file_, at_byte(at), std::string("file ends inside ") + sec.what + " (truncated .tv4)");
    at += sec.count * sec.bytes_each;
  }
  const std::uint64_t checksum_at = at - 8;
  if (size != checksum_at + 8)
    throw InputError(file_, at_byte(checksum_at + 8), "unexpected bytes after the checksum");
  Fnv fnv{version == 1 ? kVersion1Basis : kFnvOffsetBasis};
  std::vector<char> buffer(1 << 20);
  for (std::uint64_t pos = 0; pos < checksum_at;) {
    const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(buffer.size(), checksum_at - pos));
    read_at(pos, buffer.data(), n);
    fnv.add(buffer.data(), n);
    pos += n;
  }
  std::uint64_t sum = 0;
  read_at(checksum_at, &sum, 8);
  if (sum != fnv.h) throw InputError(file_, at_byte(checksum_at), "checksum mismatch (corrupt .tv4)");
  info_ = SimplexMeshFileInfo{version, sum, size};
}

SimplexMeshFileReader::~SimplexMeshFileReader() {
  if (in_) std::fclose(in_);
}

void SimplexMeshFileReader::read_at(std::uint64_t offset, void* data, std::size_t bytes) {
  if (bytes == 0) return;
  if (::fseeko(in_, static_cast<off_t>(offset), SEEK_SET) != 0 || std::fread(data, 1, bytes, in_) != bytes)
    throw InputError(file_, at_byte(offset), "read failed");
}

void SimplexMeshFileReader::read_points(std::uint64_t first, std::uint64_t count, SimplexMesh4& out) {
  if (first > points_ || count > points_ - first)
    throw std::out_of_range("SimplexMeshFileReader::read_points: range beyond the file's points");
  const auto n = static_cast<std::size_t>(count);
  out.points.resize(n);
  out.values.resize(n);
  out.keys.resize(n);
  out.origin = origin_;
  read_at(base_ + 32 * first, out.points.data(), n * 32);
  read_at(base_ + 32 * points_ + 8 * first, out.values.data(), n * 8);
  std::vector<std::uint64_t> keys(3 * n);
  read_at(base_ + 40 * points_ + 24 * first, keys.data(), n * 24);
  for (std::size_t i = 0; i < n; ++i)
    out.keys[i] = VertexKey{keys[3 * i], keys[3 * i + 1], static_cast<std::uint8_t>(keys[3 * i + 2])};
}

void SimplexMeshFileReader::read_simplices(std::uint64_t first, std::uint64_t count, SimplexMesh4& out) {
  if (first > simplices_ || count > simplices_ - first)
    throw std::out_of_range("SimplexMeshFileReader::read_simplices: range beyond the file's simplices");
  const auto n = static_cast<std::size_t>(count);
  out.simplices.resize(n);
  out.simplex_cell.resize(n);
  out.origin = origin_;
  read_at(base_ + 64 * points_ + 20 * first, out.simplices.data(), n * 20);
  read_at(base_ + 64 * points_ + 20 * simplices_ + 8 * first, out.simplex_cell.data(), n * 8);
  for (std::size_t s = 0; s < n; ++s)
    for (std::uint32_t v : out.simplices[s])
      if (v >= points_)
        throw InputError(file_, "simplex " + std::to_string(first + s),
                         "vertex index " + std::to_string(v) + " out of range");
}

// World coordinates (origin + p, meshes.hpp): other programs know nothing of the origin.
void write_vtu(const std::filesystem::path& file, const TetMesh3& mesh) {
  write_cells<4>(file, world_points(mesh), mesh.t, mesh.f, mesh.tets, 10);
}

void write_vtu(const std::filesystem::path& file, const TriMesh3& mesh) {
  write_cells<3>(file, world_points(mesh), mesh.t, mesh.f, mesh.triangles, 5);
}

void write_vtu(const std::filesystem::path& file, const TetMesh4& mesh) {
  std::vector<double> t;
  t.reserve(mesh.points.size());
  for (const auto& p : mesh.points) t.push_back(p[3]);
  write_cells<4>(file, world_points(mesh), t, mesh.f, mesh.tets, 10);
}

bool identical(const SimplexMesh4& a, const SimplexMesh4& b) {
  auto same = [](const auto& x, const auto& y) {
    using T = typename std::decay_t<decltype(x)>::value_type;
    return x.size() == y.size() &&
           (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(T)) == 0);
  };
  return a.origin == b.origin && same(a.points, b.points) && same(a.values, b.values) && a.keys == b.keys &&
         same(a.simplices, b.simplices) && same(a.simplex_cell, b.simplex_cell);
}

}  // namespace tviv

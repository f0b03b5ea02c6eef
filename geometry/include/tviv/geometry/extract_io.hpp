#pragma once
// Files for the extraction outputs.
//
// 4-simplices: the ".tv4" binary form (little-endian), read back identically:
//   bytes 0..7    magic "TVIV4SX\n"
//   u32 version (3), u32 reserved (0)
//   u64 P (points), u64 S (simplices)
//   3 f64         origin (x, y, z): the points are relative to it (meshes.hpp)
//   P x 4 f64     points (x, y, z, t): x, y, z relative to the origin, t absolute
//   P x f64       values (f at each point)
//   P x 3 u64     keys (a, b, level) as in meshes.hpp VertexKey
//   S x 5 u32     simplices (point indices, positively oriented)
//   S x u64       space-time cell of each simplex (cell + step * cell_count)
//   u64           FNV-1a 64 checksum of every byte before it (offset basis 14695981039346656037,
//                 prime 1099511628211, one byte at a time)
// Version 2 files have no origin (their points are absolute; read with origin 0). Version 1
// files (written before 2026-12) are version 2's layout, but their checksum starts from
// 1469598103934665603 (the basis with its last digit dropped); both are still read.
// Slices and boundary pieces: VTK XML UnstructuredGrid (.vtu), inline base64 binary, UInt64
// headers, Float64 points in world coordinates (origin + p), point arrays "t" and "f" (ParaView opens them). A TetMesh4 (3-simplices
// in 4D) is written with (x, y, z) as points and t as a point array.
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "tviv/core/meshes.hpp"

namespace tviv {

void write_simplex_mesh(const std::filesystem::path& file, const SimplexMesh4& mesh);
// Writes the same .tv4 as write_simplex_mesh from pieces given in order (the pieces of
// extract_interval_volume_streaming: points appended, simplices with global indices), holding
// none of them: each of the five sections goes to its own temporary beside the output, unlinked
// as soon as it is opened (so nothing is left behind even on SIGKILL), and finish() joins them
// into `file` through write_file_atomically. Without finish() no file appears. Errors (missing
// output folder at construction, a failed write such as a full disk) are InputErrors naming
// `file`.
class SimplexMeshStreamWriter {
 public:
  explicit SimplexMeshStreamWriter(std::filesystem::path file);
  ~SimplexMeshStreamWriter();
  SimplexMeshStreamWriter(const SimplexMeshStreamWriter&) = delete;
  SimplexMeshStreamWriter& operator=(const SimplexMeshStreamWriter&) = delete;
  void append(const SimplexMesh4& piece);
  void finish();
  std::uint64_t points() const { return points_; }
  std::uint64_t simplices() const { return simplices_; }

 private:
  std::filesystem::path file_;
  std::array<std::FILE*, 5> sections_{};  // points, values, keys, simplices, cells
  std::uint64_t points_ = 0, simplices_ = 0;
  MeshOrigin origin_{0, 0, 0};  // the first piece's (every piece must share it)
};

// What a .tv4 says about itself besides the mesh (for `tviv info`).
struct SimplexMeshFileInfo {
  std::uint32_t version = 0;
  std::uint64_t checksum = 0;  // stored, and equal to the one computed (else the read throws)
  std::uint64_t bytes = 0;
};

// Throws InputError naming the file and the byte offset on a wrong magic, version, size or
// checksum, or on simplex indices out of range.
SimplexMesh4 read_simplex_mesh(const std::filesystem::path& file,
                               SimplexMeshFileInfo* info = nullptr);

// A .tv4 read a range at a time, without holding it (for checks that go pair by pair). The
// constructor checks what read_simplex_mesh checks of the file as a whole (magic, version, the
// sizes its counts imply, the checksum: one pass through a fixed buffer) with the same
// InputErrors; the ranges are read on demand. read_simplices also checks the indices' range.
class SimplexMeshFileReader {
 public:
  explicit SimplexMeshFileReader(const std::filesystem::path& file);
  ~SimplexMeshFileReader();
  SimplexMeshFileReader(const SimplexMeshFileReader&) = delete;
  SimplexMeshFileReader& operator=(const SimplexMeshFileReader&) = delete;
  std::uint64_t points() const { return points_; }
  std::uint64_t simplices() const { return simplices_; }
  const SimplexMeshFileInfo& info() const { return info_; }
  // Points [first, first + count): out.points, out.values and out.keys are replaced, and
  // out.origin set to the file's (0 before version 3).
  void read_points(std::uint64_t first, std::uint64_t count, SimplexMesh4& out);
  // Simplices [first, first + count): out.simplices and out.simplex_cell are replaced.
  void read_simplices(std::uint64_t first, std::uint64_t count, SimplexMesh4& out);

 private:
  void read_at(std::uint64_t offset, void* data, std::size_t bytes);
  std::string file_;
  std::FILE* in_ = nullptr;
  std::uint64_t points_ = 0, simplices_ = 0;
  std::uint64_t base_ = 32;  // where the points start (56 from version 3: the origin first)
  MeshOrigin origin_{0, 0, 0};
  SimplexMeshFileInfo info_;
};

void write_vtu(const std::filesystem::path& file, const TetMesh3& mesh);
void write_vtu(const std::filesystem::path& file, const TriMesh3& mesh);
void write_vtu(const std::filesystem::path& file, const TetMesh4& mesh);

// Bit-identical content (points compared as bytes).
bool identical(const SimplexMesh4& a, const SimplexMesh4& b);

}  // namespace tviv

#pragma once
// The byte forms the distributed runs share (distributed.cpp: step pairs; distributed_blocks.cpp:
// spatial blocks): a packer and unpacker of plain values, a piece record, and the spool a rank
// keeps its records in until rank 0 asks for them. The ranks run the same binary on the same kind
// of machine, so values travel as their bytes.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "tviv/core/error.hpp"
#include "tviv/core/meshes.hpp"
#include "tviv/geometry/extract.hpp"

namespace tviv::cli {

struct Packer {
  std::vector<std::uint8_t> bytes;
  template <class T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  template <class T>
  void put_all(const std::vector<T>& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(v.data());
    bytes.insert(bytes.end(), p, p + v.size() * sizeof(T));
  }
};

struct Unpacker {
  const std::vector<std::uint8_t>& bytes;
  std::size_t at = 0;
  template <class T>
  T get() {
    T v;
    take(&v, sizeof(T));
    return v;
  }
  template <class T>
  void get_all(std::vector<T>& v, std::size_t n) {
    v.resize(n);
    take(v.data(), n * sizeof(T));
  }
  void take(void* out, std::size_t n) {
    if (at + n > bytes.size()) throw std::runtime_error("distributed: truncated message");
    std::memcpy(out, bytes.data() + at, n);
    at += n;
  }
};

// A piece as a record: step, first point, counts, origin, points, values, keys, simplices, cells.
inline void pack_piece(Packer& p, std::size_t step, std::uint64_t first_point, const SimplexMesh4& m) {
  p.put<std::uint64_t>(step);
  p.put<std::uint64_t>(first_point);
  p.put<std::uint64_t>(m.points.size());
  p.put<std::uint64_t>(m.simplices.size());
  p.put(m.origin);
  p.put_all(m.points);
  p.put_all(m.values);
  for (const VertexKey& k : m.keys) {
    p.put(k.a);
    p.put(k.b);
    p.put<std::uint64_t>(k.level);
  }
  p.put_all(m.simplices);
  p.put_all(m.simplex_cell);
}

inline void unpack_piece(Unpacker& u, std::size_t& step, std::uint64_t& first_point, SimplexMesh4& m) {
  step = u.get<std::uint64_t>();
  first_point = u.get<std::uint64_t>();
  const auto np = u.get<std::uint64_t>(), ns = u.get<std::uint64_t>();
  m.origin = u.get<MeshOrigin>();
  u.get_all(m.points, np);
  u.get_all(m.values, np);
  m.keys.resize(np);
  for (auto& k : m.keys) {
    k.a = u.get<std::uint64_t>();
    k.b = u.get<std::uint64_t>();
    k.level = static_cast<std::uint8_t>(u.get<std::uint64_t>());
  }
  u.get_all(m.simplices, ns);
  u.get_all(m.simplex_cell, ns);
}

// This rank's pieces in its own numbering, in an unlinked temporary (nothing is left behind,
// even on SIGKILL).
class Spool {
 public:
  Spool() : file_(std::tmpfile()) {
    if (!file_) throw InputError("", "distributed", "cannot create a spool file in the temporary folder");
  }
  ~Spool() { std::fclose(file_); }
  Spool(const Spool&) = delete;
  Spool& operator=(const Spool&) = delete;
  void write(const std::vector<std::uint8_t>& record) {
    const std::uint64_t n = record.size();
    if (std::fwrite(&n, sizeof n, 1, file_) != 1 ||
        (n && std::fwrite(record.data(), 1, n, file_) != n))
      throw InputError("", "distributed", "cannot write the spool file (temporary folder full?)");
    bytes_ += n + sizeof n;
  }
  void rewind() { std::rewind(file_); }
  std::vector<std::uint8_t> read() {
    std::uint64_t n = 0;
    if (std::fread(&n, sizeof n, 1, file_) != 1)
      throw InputError("", "distributed", "cannot read back the spool file");
    std::vector<std::uint8_t> record(n);
    if (n && std::fread(record.data(), 1, n, file_) != n)
      throw InputError("", "distributed", "cannot read back the spool file");
    return record;
  }
  std::uint64_t bytes() const { return bytes_; }

 private:
  std::FILE* file_;
  std::uint64_t bytes_ = 0;
};

// Adds one rank's (or one work item's) extraction counters and phase times into `into`. Not
// step_pairs or vertices (the callers count those their own way). The union of the case sets
// is not known from counts: the largest is kept, a lower bound.
inline void add_extraction_work(ExtractStats& into, const ExtractStats& s) {
  into.cells_visited += s.cells_visited;
  into.cells_trivial += s.cells_trivial;
  into.cells_crossed += s.cells_crossed;
  into.cells_flipped += s.cells_flipped;
  into.cells_folded += s.cells_folded;
  into.cells_degenerate += s.cells_degenerate;
  into.simplices += s.simplices;
  into.distinct_cases = std::max(into.distinct_cases, s.distinct_cases);
  into.lookups += s.lookups;
  into.hits += s.hits;
  into.misses += s.misses;
  into.miss_seconds += s.miss_seconds;
  into.load_seconds += s.load_seconds;
  into.scan_seconds += s.scan_seconds;
  into.lookup_seconds += s.lookup_seconds;
  into.emit_seconds += s.emit_seconds;
  into.merge_seconds += s.merge_seconds;
}

}  // namespace tviv::cli

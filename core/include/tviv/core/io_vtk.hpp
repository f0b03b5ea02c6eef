#pragma once
// VTK XML writing with a chosen encoding, and .pvd collections. write_dataset uses the default
// options (appended raw, zlib, UInt64 headers); the others exist so that every encoding the
// readers accept can be produced and read back.
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tviv/core/dataset.hpp"

namespace tviv {

enum class VtkXmlEncoding {
  Ascii,           // format="ascii", shortest round-trip decimal text
  Base64,          // format="binary": inline base64
  AppendedRaw,     // format="appended", <AppendedData encoding="raw">
  AppendedBase64,  // format="appended", <AppendedData encoding="base64">
};

struct VtkXmlWriteOptions {
  VtkXmlEncoding encoding = VtkXmlEncoding::AppendedRaw;
  bool zlib = true;            // vtkZLibDataCompressor blocks (binary encodings only)
  bool header_uint64 = true;   // header_type UInt64 (else UInt32)
  std::size_t block_size = 32768;  // uncompressed bytes per zlib block (VTK's default)
  int zlib_level = 1;  // 1 = fastest; see bench/RESULTS.md (io) for the size/speed trade-off
};

// Writes .vti / .vts / .vtu by extension (see write_dataset), atomically.
void write_vtk_xml(const std::filesystem::path& file, const Dataset& data,
                   const VtkXmlWriteOptions& options = {});

// The XML text of the file write_vtk_xml writes (for tests and in-memory use).
std::string vtk_xml_text(const Dataset& data, const std::string& extension,
                         const VtkXmlWriteOptions& options = {});

// Writes a .pvd collection of (time, file) entries; file names are written as given (relative
// to the .pvd's folder), times in shortest round-trip form.
void write_pvd(const std::filesystem::path& pvd,
               const std::vector<std::pair<double, std::string>>& entries);

// The same with every entry a part (part="0", "1", ...) of its timestep: entries of one timestep
// are shown together, as one multiblock.
void write_pvd_parts(const std::filesystem::path& pvd,
                     const std::vector<std::pair<double, std::string>>& entries);

// A dataset written piece by piece as it is produced (a streamed projection: one .vtu per step
// pair), indexed by one .pvd that ParaView opens as a single multiblock (every piece a part of
// the same timestep). Layout: OUT.pvd and the folder OUT/ holding piece_00000.vtu, ...
// Nothing partial is left: pieces go to a temporary folder beside the .pvd; finish() replaces
// OUT/ by it and then writes the .pvd. A writer destroyed unfinished (an error in a later piece)
// removes its temporary folder, so neither a .pvd pointing at missing pieces nor stray pieces
// remain. An existing OUT/ is replaced only if it holds nothing but piece_*.vtu files (a previous
// run's); otherwise the constructor throws InputError before any work.
class InterruptFolderCleanupGuard;

class PieceCollectionWriter {
 public:
  explicit PieceCollectionWriter(std::filesystem::path pvd);
  ~PieceCollectionWriter();
  PieceCollectionWriter(const PieceCollectionWriter&) = delete;
  PieceCollectionWriter& operator=(const PieceCollectionWriter&) = delete;
  void add(const Dataset& piece);
  void finish();
  std::size_t pieces() const { return count_; }
  const std::filesystem::path& folder() const { return folder_; }

  // One collection written by several processes (a distributed run: apps/tviv/distributed.hpp):
  // the owner makes the temporary folder as above; each other process joins it, adding its
  // pieces from number `first_piece` on. A joined writer neither finishes nor removes anything
  // (the owner does both, once every process has written); the owner's set_pieces(n) says the
  // collection holds pieces 0 .. n-1, which finish() then indexes. Interrupted, each process
  // removes the pieces numbered below its count and then the folder if it is empty.
  static std::unique_ptr<PieceCollectionWriter> join(std::filesystem::path pvd, std::filesystem::path temporary,
                                    std::size_t first_piece);
  const std::filesystem::path& temporary_folder() const { return temporary_; }
  void set_pieces(std::size_t count);

 private:
  PieceCollectionWriter() = default;
  std::filesystem::path pvd_, folder_, temporary_;
  std::size_t count_ = 0;
  bool finished_ = false;
  bool joined_ = false;
  // Removes the pieces and their folder if the process is interrupted (interrupt_cleanup.hpp).
  std::unique_ptr<InterruptFolderCleanupGuard> cleanup_;
};

}  // namespace tviv

// PieceCollectionWriter (io_vtk.hpp): pieces into a temporary folder, swapped in at the end.
#include <cstdio>
#include <random>
#include <stdexcept>
#include <system_error>

#include "tviv/core/error.hpp"
#include "tviv/core/interrupt_cleanup.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/io_vtk.hpp"

namespace tviv {
namespace fs = std::filesystem;

namespace {
// piece_NNNNN.vtu; the interrupt cleanup is told the same rule.
constexpr const char* kPiecePrefix = "piece_";
constexpr int kPieceDigits = 5;
constexpr const char* kPieceSuffix = ".vtu";
std::string piece_name(std::size_t k) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s%0*zu%s", kPiecePrefix, kPieceDigits, k, kPieceSuffix);
  return buf;
}

// A folder a previous run left: only piece_*.vtu files.
bool is_piece_folder(const fs::path& folder) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string n = e.path().filename().string();
    if (!e.is_regular_file() || n.rfind("piece_", 0) != 0 || e.path().extension() != ".vtu")
      return false;
  }
  return !ec;
}
}  // namespace

PieceCollectionWriter::PieceCollectionWriter(fs::path pvd) : pvd_(std::move(pvd)) {
  if (pvd_.extension() != ".pvd")
    throw InputError(pvd_.string(), "", "a piece collection is indexed by a .pvd file");
  folder_ = pvd_.parent_path() / pvd_.stem();
  std::error_code ec;
  if (fs::exists(folder_, ec) && !(fs::is_directory(folder_, ec) && is_piece_folder(folder_)))
    throw InputError(folder_.string(), "",
                     "exists and is not a folder of tviv pieces (piece_*.vtu); will not replace it");
  const std::string tag = std::to_string(std::random_device{}());
  temporary_ = pvd_.parent_path() / ("." + pvd_.stem().string() + ".pieces-" + tag);
  // Registered before the folder exists, so a signal at any point finds it.
  cleanup_ = std::make_unique<InterruptFolderCleanupGuard>(temporary_, kPiecePrefix, kPieceDigits,
                                                           kPieceSuffix);
  if (!fs::create_directory(temporary_, ec) || ec)
    throw InputError(pvd_.string(), "", "cannot create the piece folder beside it (" +
                                            (ec ? ec.message() : std::string("exists")) + ")");
}

std::unique_ptr<PieceCollectionWriter> PieceCollectionWriter::join(fs::path pvd, fs::path temporary,
                                                                   std::size_t first_piece) {
  std::unique_ptr<PieceCollectionWriter> w(new PieceCollectionWriter());
  w->pvd_ = std::move(pvd);
  w->folder_ = w->pvd_.parent_path() / w->pvd_.stem();
  w->temporary_ = std::move(temporary);
  w->count_ = first_piece;
  w->joined_ = true;
  w->cleanup_ = std::make_unique<InterruptFolderCleanupGuard>(w->temporary_, kPiecePrefix,
                                                              kPieceDigits, kPieceSuffix);
  w->cleanup_->set_count(first_piece);
  return w;
}

void PieceCollectionWriter::set_pieces(std::size_t count) {
  count_ = count;
  if (cleanup_) cleanup_->set_count(count_);
}

PieceCollectionWriter::~PieceCollectionWriter() {
  if (finished_ || joined_) return;
  std::error_code ec;
  fs::remove_all(temporary_, ec);
}

void PieceCollectionWriter::add(const Dataset& piece) {
  write_dataset(temporary_ / piece_name(count_), piece);
  ++count_;
  cleanup_->set_count(count_);
}

void PieceCollectionWriter::finish() {
  if (joined_) throw std::logic_error("PieceCollectionWriter: a joined writer does not finish");
  std::error_code ec;
  if (fs::exists(folder_, ec)) {
    if (!is_piece_folder(folder_))
      throw InputError(folder_.string(), "", "changed while writing; not replaced");
    fs::remove_all(folder_, ec);
    if (ec) throw InputError(folder_.string(), "", "cannot remove the old pieces: " + ec.message());
  }
  // Both names registered across the rename, so a signal at any point finds the pieces.
  auto placed = std::make_unique<InterruptFolderCleanupGuard>(folder_, kPiecePrefix, kPieceDigits,
                                                              kPieceSuffix);
  placed->set_count(count_);
  fs::rename(temporary_, folder_, ec);
  if (ec) throw InputError(folder_.string(), "", "cannot move the pieces in place: " + ec.message());
  cleanup_ = std::move(placed);
  finished_ = true;
  std::vector<std::pair<double, std::string>> entries;
  const std::string dir = folder_.filename().string();
  for (std::size_t k = 0; k < count_; ++k) entries.emplace_back(0.0, dir + "/" + piece_name(k));
  try {
    write_pvd_parts(pvd_, entries);
  } catch (...) {
    fs::remove_all(folder_, ec);  // no pieces without their index
    throw;
  }
  cleanup_.reset();  // complete: the pieces and their index stay
}

}  // namespace tviv

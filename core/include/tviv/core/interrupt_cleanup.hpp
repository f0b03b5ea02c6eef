#pragma once
// Leaving no half-written file behind when the program is interrupted.
//
// write_file_atomically (io.hpp) writes into a temporary beside the target and renames it into
// place at the end. A signal that kills the process mid-write (Ctrl-C, kill, a closed terminal)
// would leave that temporary behind, so while a temporary is being written its path is held in a
// small fixed registry that a signal handler can read without allocating or locking.
//
// install_interrupt_cleanup() (called once, at the start of the tviv command's main):
//   - SIGINT, SIGTERM, SIGHUP: remove every registered temporary (unlink is async-signal-safe),
//     then re-raise the signal with its default action, so the process still dies "by SIGINT"
//     (shell exit status 130) and callers see the interruption;
//   - SIGXFSZ is ignored: exceeding a file-size limit (ulimit -f) then makes the write fail with
//     EFBIG, which write_file_atomically reports as an InputError after removing the temporary,
//     instead of the default action killing the process with the temporary left behind.
// Files already renamed into place are complete and stay; the target of an interrupted write is
// either absent or its previous content. A folder being filled with numbered files (the pieces
// of a .pvd collection, io_vtk.hpp) is registered too (InterruptFolderCleanupGuard): the handler
// removes its first `count` numbered files (and the next one), then the folder itself.
#include <filesystem>

namespace tviv {

void install_interrupt_cleanup();

// Registers a temporary file for removal on interruption for the lifetime of this object. If
// the registry is full or the path too long the file is simply not registered (the write still
// happens; only the cleanup on a signal is lost).
class InterruptCleanupGuard {
 public:
  explicit InterruptCleanupGuard(const std::filesystem::path& temporary);
  ~InterruptCleanupGuard();
  InterruptCleanupGuard(const InterruptCleanupGuard&) = delete;
  InterruptCleanupGuard& operator=(const InterruptCleanupGuard&) = delete;
  bool registered() const { return slot_ >= 0; }

 private:
  int slot_ = -1;
};

// Registers a folder of numbered files `prefix` + index (zero-padded to `digits`) + `suffix`,
// indices 0 .. count - 1, for removal (files, then the folder) on interruption, for the lifetime
// of this object. The file being written is a registered temporary of its own. Unregistered
// (the cleanup on a signal only is lost) when the registry is full or a name too long.
class InterruptFolderCleanupGuard {
 public:
  InterruptFolderCleanupGuard(const std::filesystem::path& folder, const char* prefix, int digits,
                              const char* suffix);
  ~InterruptFolderCleanupGuard();
  InterruptFolderCleanupGuard(const InterruptFolderCleanupGuard&) = delete;
  InterruptFolderCleanupGuard& operator=(const InterruptFolderCleanupGuard&) = delete;
  // Files 0 .. count - 1 exist (or may); called after each file is in place.
  void set_count(std::size_t count);
  bool registered() const { return slot_ >= 0; }

 private:
  int slot_ = -1;
};

}  // namespace tviv

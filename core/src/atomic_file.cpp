#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>

#include "tviv/core/error.hpp"
#include "tviv/core/interrupt_cleanup.hpp"
#include "tviv/core/io.hpp"

namespace tviv {

namespace {

// The registry of temporaries being written. It is process-wide static storage by necessity: a
// signal handler can reach nothing else, and may neither allocate nor lock. A slot is claimed
// with a compare-exchange (so writers on several threads need no lock), filled, then armed; the
// handler only reads armed slots.
constexpr int kSlotCount = 64;          // concurrent atomic writes that get cleanup on a signal
constexpr std::size_t kPathBytes = 1024;
enum SlotState : int { kFree = 0, kFilling = 1, kArmed = 2 };
struct Slot {
  std::atomic<int> state{kFree};
  char path[kPathBytes];
};
Slot g_slots[kSlotCount];
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

extern "C" void remove_temporaries_and_reraise(int sig) {
  const int saved_errno = errno;
  for (Slot& slot : g_slots)
    if (slot.state.load(std::memory_order_acquire) == kArmed) ::unlink(slot.path);
  errno = saved_errno;
  // SA_RESETHAND restored the default action on entry; the signal stays blocked until this
  // handler returns, and is then delivered again with that default action.
  ::raise(sig);
}

}  // namespace

void install_interrupt_cleanup() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    // A signal the parent chose to ignore (e.g. SIGINT for a background job) stays ignored.
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction sa {};
    sa.sa_handler = remove_temporaries_and_reraise;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    ::sigaction(sig, &sa, nullptr);
  }
  ::signal(SIGXFSZ, SIG_IGN);
}

InterruptCleanupGuard::InterruptCleanupGuard(const std::filesystem::path& temporary) {
  const std::string& p = temporary.native();
  if (p.size() + 1 > kPathBytes) return;
  for (int i = 0; i < kSlotCount; ++i) {
    int expected = kFree;
    if (!g_slots[i].state.compare_exchange_strong(expected, kFilling, std::memory_order_acq_rel))
      continue;
    std::memcpy(g_slots[i].path, p.c_str(), p.size() + 1);
    g_slots[i].state.store(kArmed, std::memory_order_release);
    slot_ = i;
    return;
  }
}

InterruptCleanupGuard::~InterruptCleanupGuard() {
  if (slot_ >= 0) g_slots[slot_].state.store(kFree, std::memory_order_release);
}

void write_file_atomically(const std::filesystem::path& file,
                           const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  const fs::path folder = file.has_parent_path() ? file.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(file.string(), "", "output folder '" + folder.string() + "' does not exist");
  std::random_device rd;
  const fs::path temp = folder / ("." + file.filename().string() + ".tmp" + std::to_string(rd()));
  // Registered before the temporary exists and released only after it was renamed or removed,
  // so a signal at any point in between finds it.
  const InterruptCleanupGuard cleanup(temp);
  try {
    {
      std::ofstream out(temp, std::ios::binary | std::ios::trunc);
      if (!out) throw InputError(file.string(), "", "cannot open for writing");
      write(out);
      out.flush();
      if (!out) throw InputError(file.string(), "", "write failed (disk full or file too large?)");
      out.close();
      if (!out) throw InputError(file.string(), "", "write failed (disk full or file too large?)");
    }
    fs::rename(temp, file, ec);
    if (ec) throw InputError(file.string(), "", "cannot rename into place: " + ec.message());
  } catch (...) {
    fs::remove(temp, ec);
    throw;
  }
}

}  // namespace tviv

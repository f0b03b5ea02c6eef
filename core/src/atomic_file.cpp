#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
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

// Folders of numbered files (pieces of a .pvd): same discipline; only `count` changes once armed.
constexpr int kFolderSlotCount = 8;
constexpr std::size_t kAffixBytes = 32;
struct FolderSlot {
  std::atomic<int> state{kFree};
  std::atomic<std::uint64_t> count{0};
  int digits = 0;
  char path[kPathBytes];
  char prefix[kAffixBytes], suffix[kAffixBytes];
};
FolderSlot g_folders[kFolderSlotCount];
static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "the signal handler reads the count");

// Appends `text` to out[n..] (bounded by kPathBytes); false when it does not fit.
bool append(char* out, std::size_t& n, const char* text) {
  for (; *text; ++text) {
    if (n + 1 >= kPathBytes) return false;
    out[n++] = *text;
  }
  out[n] = '\0';
  return true;
}

// Async-signal-safe: no allocation, no locale, no stdio.
void remove_numbered_files_and_folder(const FolderSlot& slot) {
  char name[kPathBytes];
  const std::uint64_t count = slot.count.load(std::memory_order_acquire);
  for (std::uint64_t k = 0; k <= count; ++k) {  // and the next one, in case it was just renamed
    std::size_t n = 0;
    name[0] = '\0';
    if (!append(name, n, slot.path) || !append(name, n, "/") || !append(name, n, slot.prefix)) return;
    char digits[24];
    int d = 0;
    for (std::uint64_t v = k; v > 0 || d == 0; v /= 10) digits[d++] = char('0' + v % 10);
    while (d < slot.digits) digits[d++] = '0';
    if (n + std::size_t(d) + 1 >= kPathBytes) return;
    while (d > 0) name[n++] = digits[--d];
    name[n] = '\0';
    if (!append(name, n, slot.suffix)) return;
    ::unlink(name);
  }
  ::rmdir(slot.path);
}

extern "C" void remove_temporaries_and_reraise(int sig) {
  const int saved_errno = errno;
  for (Slot& slot : g_slots)
    if (slot.state.load(std::memory_order_acquire) == kArmed) ::unlink(slot.path);
  for (FolderSlot& slot : g_folders)
    if (slot.state.load(std::memory_order_acquire) == kArmed) remove_numbered_files_and_folder(slot);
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

InterruptFolderCleanupGuard::InterruptFolderCleanupGuard(const std::filesystem::path& folder,
                                                         const char* prefix, int digits,
                                                         const char* suffix) {
  const std::string& p = folder.native();
  if (p.size() + 1 > kPathBytes || std::strlen(prefix) + 1 > kAffixBytes ||
      std::strlen(suffix) + 1 > kAffixBytes || digits < 0 || digits > 20)
    return;
  for (int i = 0; i < kFolderSlotCount; ++i) {
    int expected = kFree;
    if (!g_folders[i].state.compare_exchange_strong(expected, kFilling, std::memory_order_acq_rel))
      continue;
    FolderSlot& slot = g_folders[i];
    std::memcpy(slot.path, p.c_str(), p.size() + 1);
    std::memcpy(slot.prefix, prefix, std::strlen(prefix) + 1);
    std::memcpy(slot.suffix, suffix, std::strlen(suffix) + 1);
    slot.digits = digits;
    slot.count.store(0, std::memory_order_release);
    slot.state.store(kArmed, std::memory_order_release);
    slot_ = i;
    return;
  }
}

void InterruptFolderCleanupGuard::set_count(std::size_t count) {
  if (slot_ >= 0) g_folders[slot_].count.store(count, std::memory_order_release);
}

InterruptFolderCleanupGuard::~InterruptFolderCleanupGuard() {
  if (slot_ >= 0) g_folders[slot_].state.store(kFree, std::memory_order_release);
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

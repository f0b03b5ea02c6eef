#pragma once
// Shared by the libFuzzer targets: the readers take file paths, so each run writes its input to
// a file in a per-process temporary folder (reused across runs) and calls the reader on it.
// A reader may reject its input only with tviv::InputError (what the CLI prints as one line and
// exit 2); any other exception escapes LLVMFuzzerTestOneInput and libFuzzer reports it as a
// crash, as it does sanitizer errors, huge allocations (-malloc_limit_mb) and hangs (-timeout).
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "tviv/core/error.hpp"

namespace tviv::fuzz {

// Memory-backed when possible: writing each input to a disk-backed /tmp made the runs ~15x
// slower (183 against 3000 executions/s for fuzz_table_cache on this machine).
inline const std::filesystem::path& scratch_dir() {
  // Never destroyed, so that the atexit cleanup below can still read it.
  static const std::filesystem::path* dir = [] {
    namespace fs = std::filesystem;
    std::error_code ec;
    const char* base = std::getenv("TVIV_FUZZ_TMPDIR");
    if (!base || !*base) base = fs::is_directory("/dev/shm", ec) ? "/dev/shm" : std::getenv("TMPDIR");
    fs::path d = fs::path(base && *base ? base : "/tmp") / ("tviv-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(scratch_dir(), ignored);
    });
    return new fs::path(d);
  }();
  return *dir;
}

inline std::filesystem::path put_file(const std::string& name, std::string_view bytes) {
  const std::filesystem::path p = scratch_dir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return p;
}

inline std::string_view as_view(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `read`; a clean InputError is an accepted outcome, so is success.
template <class Read>
int expect_clean(Read&& read) {
  try {
    read();
  } catch (const tviv::InputError&) {
  }
  return 0;
}

}  // namespace tviv::fuzz

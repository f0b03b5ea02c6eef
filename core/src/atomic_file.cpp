#include <fstream>
#include <random>

#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv {

void write_file_atomically(const std::filesystem::path& file,
                           const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  const fs::path folder = file.has_parent_path() ? file.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(file.string(), "", "output folder '" + folder.string() + "' does not exist");
  std::random_device rd;
  const fs::path temp = folder / ("." + file.filename().string() + ".tmp" + std::to_string(rd()));
  try {
    {
      std::ofstream out(temp, std::ios::binary | std::ios::trunc);
      if (!out) throw InputError(file.string(), "", "cannot open for writing");
      write(out);
      out.flush();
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

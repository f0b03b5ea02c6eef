#pragma once
// One exception type for every bad input: the CLI prints what() as one line and exits 2.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace tviv {

// A file (or a parameter) that cannot be used. `file` names the file ("" for a parameter),
// `where` locates the problem ("byte 1234", "line 5", "array 'rho'", or ""), `what` says what
// was expected. what() is "FILE: WHERE: WHAT" with empty parts left out.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string where, std::string what);
  const std::string& file() const noexcept { return file_; }
  const std::string& where() const noexcept { return where_; }
  const std::string& detail() const noexcept { return detail_; }

 private:
  std::string file_, where_, detail_;
};

inline std::string at_byte(std::uint64_t offset) { return "byte " + std::to_string(offset); }
inline std::string at_line(std::uint64_t line) { return "line " + std::to_string(line); }

}  // namespace tviv

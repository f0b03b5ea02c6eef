#include "tviv/core/error.hpp"

namespace tviv {

static std::string join_message(const std::string& file, const std::string& where,
                                const std::string& what) {
  std::string msg;
  for (const std::string* part : {&file, &where, &what}) {
    if (part->empty()) continue;
    if (!msg.empty()) msg += ": ";
    msg += *part;
  }
  return msg;
}

InputError::InputError(std::string file, std::string where, std::string what)
    : std::runtime_error(join_message(file, where, what)),
      file_(std::move(file)),
      where_(std::move(where)),
      detail_(std::move(what)) {}

}  // namespace tviv

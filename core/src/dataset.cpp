#include "tviv/core/dataset.hpp"

#include <cmath>
#include <sstream>

#include "tviv/core/error.hpp"

namespace tviv {

const DataArray* Dataset::find_point_array(const std::string& name) const {
  for (const DataArray& a : point_arrays)
    if (a.name == name) return &a;
  return nullptr;
}

std::vector<double> select_scalar(const Dataset& data, const std::string& name,
                                  const std::string& source) {
  auto available = [&data] {
    std::ostringstream os;
    for (std::size_t i = 0; i < data.point_arrays.size(); ++i)
      os << (i ? ", " : "") << "'" << data.point_arrays[i].name << "'("
         << data.point_arrays[i].components << ")";
    return data.point_arrays.empty() ? std::string("none") : os.str();
  };
  std::string base = name;
  int component = -1;
  if (const auto colon = name.rfind(':'); colon != std::string::npos && colon + 1 < name.size()) {
    const std::string tail = name.substr(colon + 1);
    if (tail.find_first_not_of("0123456789") == std::string::npos) {
      base = name.substr(0, colon);
      component = std::stoi(tail);
    }
  }
  const DataArray* array = nullptr;
  if (base.empty()) {
    for (const DataArray& a : data.point_arrays)
      if (a.components == 1) {
        array = &a;
        break;
      }
    if (!array)
      throw InputError(source, "", "no scalar point array; available: " + available());
  } else {
    array = data.find_point_array(base);
    if (!array)
      throw InputError(source, "array '" + base + "'",
                       "no point array of that name; available: " + available());
  }
  if (array->components == 1 && component <= 0) return array->values;
  if (component < 0)
    throw InputError(source, "array '" + array->name + "'",
                     "has " + std::to_string(array->components) +
                         " components; name one as '" + array->name + ":C'");
  if (component >= array->components)
    throw InputError(source, "array '" + array->name + "'",
                     "component " + std::to_string(component) + " out of range");
  const std::size_t n = array->values.size() / array->components;
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = array->values[i * array->components + component];
  return out;
}

void check_finite(const std::vector<double>& values, const std::string& source,
                  const std::string& array_name) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw InputError(source, "array '" + array_name + "' value " + std::to_string(i),
                       std::isnan(values[i]) ? "NaN is not allowed" : "infinity is not allowed");
}

}  // namespace tviv

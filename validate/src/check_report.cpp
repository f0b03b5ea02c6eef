// The one validator report and its JSON (check_report.hpp).
#include "tviv/validate/check_report.hpp"

#include <cmath>
#include <sstream>

namespace tviv {

std::string CheckReport::summary() const {
  std::ostringstream os;
  os << name << ": " << (skipped ? "SKIP" : passed ? "PASS" : "FAIL") << ", " << checked
     << " checked, " << failures << " failed";
  if (skipped_items) os << ", " << skipped_items << " skipped";
  if (fraction >= 0) os << ", inverted fraction " << fraction;
  for (const auto& [k, v] : counts)
    if (v) os << ", " << k << " " << v;
  if (!detail.empty()) os << "; " << detail;
  if (has_worst() || !worst.empty()) {
    os << "; worst:";
    if (has_worst()) os << " " << (worst_kind.empty() ? "item" : worst_kind) << " " << worst_index << ":";
    os << " " << worst;
  }
  return os.str();
}

namespace {
// JSON has no NaN or infinity: such a value is written as null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
}  // namespace

nlohmann::json to_json(const CheckReport& r) {
  return {{"name", r.name},
          {"passed", r.passed},
          {"skipped", r.skipped},
          {"checked", r.checked},
          {"failures", r.failures},
          {"skipped_items", r.skipped_items},
          {"counts", r.counts},
          {"detail", r.detail},
          {"worst", r.worst},
          {"worst_kind", r.worst_kind},
          {"worst_index", r.worst_index},
          {"worst_cell", r.worst_cell},
          {"worst_value", number(r.worst_value)},
          {"worst_ratio", number(r.worst_ratio)},
          {"max_relative_error", number(r.max_relative_error)},
          {"fraction", number(r.fraction)}};
}

}  // namespace tviv

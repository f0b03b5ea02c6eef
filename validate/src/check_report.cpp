// The one validator report and its JSON (check_report.hpp).
#include "tviv/validate/check_report.hpp"

#include <algorithm>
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

void merge_part(CheckReport& total, const CheckReport& part, std::int64_t index_offset) {
  const bool first = total.name.empty();
  if (first) {
    total.name = part.name;
    total.detail = part.detail;
    total.skipped = part.skipped;
  } else {
    total.skipped = total.skipped && part.skipped;
  }
  total.passed = total.passed && part.passed;
  total.checked += part.checked;
  total.failures += part.failures;
  total.skipped_items += part.skipped_items;
  for (const auto& [k, v] : part.counts) total.counts[k] += v;
  const bool worse = part.has_worst() && (!total.has_worst() || part.worst_ratio > total.worst_ratio);
  if (worse) {
    total.worst = part.worst;
    total.worst_kind = part.worst_kind;
    total.worst_index = part.worst_index + index_offset;
    total.worst_cell = part.worst_cell;
    total.worst_value = part.worst_value;
    total.worst_ratio = part.worst_ratio;
    if (!first) total.detail = part.detail;
  }
  total.max_relative_error = std::max(total.max_relative_error, part.max_relative_error);
  if (part.fraction >= 0) total.fraction = std::max(total.fraction, part.fraction);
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

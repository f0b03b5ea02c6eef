// The consistency report as JSON (tviv validate --json, tviv extract --json, the Python module).
#include "tviv/validate/consistency.hpp"

namespace tviv {

nlohmann::json report_json(const ConsistencyReport& r) {
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& c : r.checks) checks.push_back(to_json(c));
  return {{"passed", r.passed()},
          {"checks", checks},
          {"facets",
           {{"distinct", r.facets.facets},
            {"interior", r.facets.interior},
            {"alpha", r.facets.on_alpha},
            {"beta", r.facets.on_beta},
            {"grid", r.facets.on_grid},
            {"time_start", r.facets.on_time_start},
            {"time_end", r.facets.on_time_end},
            {"cracks", r.facets.unmatched},
            {"overshared", r.facets.overshared},
            {"same_orientation", r.facets.same_orientation}}},
          {"simplex_volumes",
           {{"positive", r.volumes.positive},
            {"inverted", r.volumes.inverted},
            {"zero", r.volumes.zero},
            {"zero_forced", r.volumes.zero_forced},
            {"total_4_volume", r.volumes.total}}}};
}

}  // namespace tviv

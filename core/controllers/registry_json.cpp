#include "core/controllers/registry_json.hpp"

#include <cmath>

#include "core/controllers/registry.hpp"
#include "core/util/json_number.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

const char* kind_name(GainKind k) { return k == GainKind::scalar ? "scalar" : "per_joint"; }

}  // namespace

json controller_json(const ControllerDescription& c) {
  json gains = json::array();
  for (const GainDescription& g : c.gains)
    gains.push_back({{"name", g.name},
                     {"description", g.description},
                     {"kind", kind_name(g.kind)},
                     {"default", g.default_value},
                     {"low", finite_or_null(g.range.low)},
                     {"high", finite_or_null(g.range.high)},
                     {"low_open", g.range.low_open},
                     {"high_open", g.range.high_open},
                     {"log_scale", g.log_scale},
                     {"unit", g.unit ? json(*g.unit) : json(nullptr)}});
  json states = json::array();
  for (const StateDescription& s : c.states) states.push_back({{"name", s.name}, {"kind", kind_name(s.kind)}});
  json estimates = json::array();
  for (const EstimateDescription& e : c.estimates)
    estimates.push_back({{"metric", e.metric}, {"unit", e.unit}, {"description", e.description}});
  return {{"name", c.name},
          {"description", c.description},
          {"source", c.source},
          {"gains", gains},
          {"states", c.states_from_law ? json(nullptr) : states},
          {"estimates", estimates}};
}

}  // namespace ftclab

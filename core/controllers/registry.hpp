// The controller registry: every controller, built-in law or plugin, is
// described here once (type name, gains with defaults and valid ranges, states,
// the estimates it reports, the law). The scenario reader and writer, every
// spec's controller names, the tunable gains, the metrics of estimates, the
// API's controller list and the docs' gain table all derive from it.
//
// A new built-in law is its own file, defining `ControllerDescription
// <name>_controller()`, plus one line in registry.cpp (docs/controllers.md).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/controllers/controller.hpp"

#include "core/util/value_range.hpp"

namespace ftclab {

// A gain is one number, or one per joint (n values in controller.gains).
enum class GainKind { scalar, per_joint };

// The valid values of a gain (core/util/value_range.hpp).
using GainRange = ValueRange;

struct GainDescription {
  std::string name;  // the key in controller.gains
  std::string description;
  GainKind kind = GainKind::scalar;
  double default_value = 0.0;  // per-joint gains: every joint's default
  GainRange range;
  bool log_scale = false;  // tune on a log scale unless the tune spec says "scale"
  // SI as a metric's ("1/s", "N m s/rad"; "" for a pure number). None where
  // the law fixes no unit: a weight whose unit follows an exponent gain, one
  // gain in two laws of different units, a plugin's gain.
  std::optional<std::string> unit = std::nullopt;
};

// One state, or a per-joint group named name1..namen.
struct StateDescription {
  std::string name;
  GainKind kind = GainKind::scalar;
};

// A state-derived value reported as a metric at the end of a run.
struct EstimateDescription {
  std::string metric;  // its name in metrics, samples.csv and summaries
  std::string unit;    // as a metric's (core/sim/metrics.hpp): "" for a pure number, stated
  std::string description;
  std::function<double(const double* x)> value;  // from the final controller state
};

// The law of one controller for a robot of n links and compile-time size N.
template <int N>
using LawFactory = std::function<std::unique_ptr<Controller<N>>(const ControllerParams& params, int n)>;

struct LawFactories {
  LawFactory<1> one;
  LawFactory<2> two;
  LawFactory<3> three;
  LawFactory<Eigen::Dynamic> any;

  template <int N>
  const LawFactory<N>& of() const {
    if constexpr (N == 1) return one;
    else if constexpr (N == 2) return two;
    else if constexpr (N == 3) return three;
    else return any;
  }
};

// The factories of a law class template Law<N> constructible from (params, n).
template <template <int> class Law>
LawFactories law_factories() {
  auto make = []<int N>() -> LawFactory<N> {
    return [](const ControllerParams& p, int n) -> std::unique_ptr<Controller<N>> {
      return std::make_unique<Law<N>>(p, n);
    };
  };
  return {make.template operator()<1>(), make.template operator()<2>(), make.template operator()<3>(),
          make.template operator()<Eigen::Dynamic>()};
}

struct ControllerDescription {
  std::string name;  // controller.type
  std::string description;
  std::vector<GainDescription> gains;
  // Built-in laws list their states; a plugin sets states_from_law: its
  // state size is known only at run time (named x1..xk).
  std::vector<StateDescription> states;
  bool states_from_law = false;
  std::vector<EstimateDescription> estimates;
  std::string source = "built-in";  // or the plugin's path
  LawFactories law;

  // The gain called `name`, or nullptr.
  const GainDescription* find_gain(std::string_view name) const;
  std::size_t gain_index(std::string_view name) const;  // throws std::invalid_argument when absent
  // State names for n links (the declared states; empty when states_from_law).
  std::vector<std::string> state_names(int n) const;
};

// Every registered controller, built-in laws first in registration order.
const std::vector<const ControllerDescription*>& registered_controllers();
// The controller called `name`, or nullptr.
const ControllerDescription* find_controller(std::string_view name);
// The controller called `name`; throws std::invalid_argument when absent.
const ControllerDescription& controller_description(std::string_view name);
// The registered names as a message lists them: "aftc", "ntsmc", ...
std::string controller_names_text();
// The controller a spec names by the JSON value at `path`; throws SpecError
// ("expected a string, got number", "must be one of "aftc", ..., got "x"").
const ControllerDescription& controller_named(const nlohmann::json& v, const std::string& path);
// The default controller of a scenario (the first built-in, the paper's AFTC).
const ControllerDescription& default_controller();

// Adds a controller (a plugin's). Throws std::invalid_argument when its name
// is taken or a gain's default lies outside its range. Not thread-safe: call
// it before any run starts.
void register_controller(ControllerDescription description);
// What register_controller checks of a description itself (not whether its
// name is taken): identifiers for the names, gains listed once, low <= high,
// defaults in range. Throws std::invalid_argument naming the controller and gain.
void check_controller_description(const ControllerDescription& d);

// Controller `type` with its default gains for n links (by name: throws
// std::invalid_argument when no such controller is registered).
ControllerParams default_controller_params(const ControllerDescription& type, int n);
ControllerParams default_controller_params(std::string_view type, int n);

// The law of params.type for a robot of n links.
template <int N>
std::unique_ptr<Controller<N>> make_controller(const ControllerParams& params, int n) {
  return controller_description(params.type).law.of<N>()(params, n);
}

}  // namespace ftclab

// A controller's description as JSON: the entries of the document
// `ftclab controllers` prints and GET /api/v1/controllers returns
// (core/sim/registry_document.hpp, docs/controllers.md).
#pragma once

#include <nlohmann/json.hpp>

namespace ftclab {

// Declared only: this header stays free of Eigen (the HTTP layer includes it
// after headers whose macros clash with Eigen's names).
struct ControllerDescription;

// {"name", "description", "source", "gains": [{"name", "description", "kind",
// "default", "low", "high", "low_open", "high_open", "log_scale", "unit"}]
// (unit null where the law fixes none), "states":
// [{"name", "kind"}] (null when the law sizes its state at run time),
// "estimates": [{"metric", "unit", "description"}]}; infinite ends are null.
nlohmann::json controller_json(const ControllerDescription& c);

}  // namespace ftclab

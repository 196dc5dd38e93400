// The document `ftclab controllers` prints and GET /api/v1/controllers
// returns (docs/controllers.md): every registered controller and the metrics
// every run has, each with its unit. It lives beside the metrics, above the
// registry, since it joins the two.
#pragma once

#include <nlohmann/json.hpp>

namespace ftclab {

// {"controllers": [controller_json(c) for every registered controller, in
// registry order], "metrics": metric_descriptions_json()}. A run's metrics
// are "metrics", then its controller's "estimates".
nlohmann::json registry_document();

}  // namespace ftclab

// The search keys that the tune and falsify specs share, read from and
// written to the top level of their documents: "algorithm", "local_algorithm",
// "max_evaluations", "max_seconds", "xtol_abs", "ftol_rel", "gradient_step",
// "algorithm_seed".
#pragma once

#include <nlohmann/json.hpp>

#include "core/util/document_fields.hpp"
#include "optimizer/search.hpp"
#include "core/util/json_reader.hpp"

namespace ftclab {

// The search keys' fields ("/algorithm", ...): a document lists them at its
// own place with prefixed() (document_fields.hpp).
const DocumentFields& search_fields();
// The same for a worst-case search: `algorithm` among the global algorithms.
const DocumentFields& worst_case_search_fields();

// Reads the search keys of `doc` over `defaults` (algorithm names checked
// against NLopt; numbers range-checked). check_search_setup is the caller's,
// once it knows the number of free variables and constraints.
SearchSettings read_search_settings(const spec::Object& doc, const SearchSettings& defaults);

// A "scale" key of a searched variable: "linear" (false) or "log" (true).
bool read_log_scale(const nlohmann::json& v, const std::string& path);

// Writes the keys into `out`.
void write_search_settings(const SearchSettings& s, nlohmann::json& out);

}  // namespace ftclab

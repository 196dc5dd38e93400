// The tune and falsify job kinds, on the optimizer (optimizer/). Built only
// when the optimizer is (FTCLAB_HAVE_OPTIMIZER); otherwise these kinds are
// refused by name at validation.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "server/jobs.hpp"

namespace ftclab::server {

bool optimizer_available();

// The JSON Schema of an optimizer document ("tune", "falsify", "compare"),
// nullopt for another kind or without the optimizer.
std::optional<nlohmann::json> optimizer_document_schema(const std::string& kind);

// tune: a tune document (as `ftclab tune` reads, the campaign's scenario
// inline); falsify: a falsify document. SpecError with the path on failure.
NormalisedSpec normalise_optimizer_spec(JobKind kind, const nlohmann::json& spec, const Limits& limits);

// Runs a claimed tune or falsify job. The history is stored when the run
// ends, is cancelled or the server stops; a run killed outright is marked
// interrupted at the next start (see docs/server.md).
JobOutcome run_optimizer_job(const JobRecord& job, JobStore& store, JobControl& control, const RunSettings& settings);

}  // namespace ftclab::server

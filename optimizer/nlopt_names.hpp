// NLopt algorithms by name and NLopt's result codes in words. The names are
// NLopt's own ("LN_BOBYQA", "GN_DIRECT_L", "G_MLSL_LDS"), as returned by
// nlopt_algorithm_to_string in NLopt 2.7.1.
#pragma once

#include <string>
#include <vector>

#include <nlopt.h>

namespace ftclab {

// The algorithm named `name` ("LN_BOBYQA"; an "NLOPT_" prefix is accepted).
// Returns false when NLopt has no such algorithm.
bool nlopt_algorithm_by_name(const std::string& name, nlopt_algorithm& out);

// NLopt's name of the algorithm ("LN_BOBYQA").
std::string nlopt_name(nlopt_algorithm a);

// Every algorithm's name, in NLopt's enum order.
std::vector<std::string> nlopt_algorithm_names();

// Whether NLopt was built with the algorithm (Debian 12 lacks StoGO, AGS and
// Nocedal's L-BFGS: their descriptions end in "(NOT COMPILED)").
bool nlopt_algorithm_compiled(nlopt_algorithm a);

// Global: the name starts with "G" (GN_, GD_, G_MLSL). These need finite
// bounds and a budget (they do not converge by tolerance).
bool nlopt_is_global(nlopt_algorithm a);

// Uses gradients ("LD_", "GD_"). ftclab's objectives are Monte-Carlo
// aggregates without gradients; such algorithms get forward differences.
bool nlopt_uses_gradient(nlopt_algorithm a);

// Accepts nonlinear inequality constraints (NLopt 2.7.1): LN_COBYLA,
// GN_ISRES, the AUGLAG family, LD_MMA, LD_CCSAQ, LD_SLSQP, GN_ORIG_DIRECT(_L)
// and GN_AGS.
bool nlopt_accepts_inequality_constraints(nlopt_algorithm a);

// Needs a local optimiser (AUGLAG, AUGLAG_EQ, G_MLSL, G_MLSL_LDS) or can take
// one instead of its default (the MLSL and LN_/LD_AUGLAG variants).
bool nlopt_requires_local(nlopt_algorithm a);
bool nlopt_accepts_local(nlopt_algorithm a);

// Uses random numbers (seeded with nlopt_srand): CRS2, ISRES, ESCH, MLSL
// (not MLSL_LDS: its points are a Sobol sequence), the _RAND DIRECT variants
// and StoGO_RAND. Deterministic otherwise.
bool nlopt_is_stochastic(nlopt_algorithm a);

// "NLOPT_XTOL_REACHED" for the code.
std::string nlopt_result_name(nlopt_result r);

}  // namespace ftclab

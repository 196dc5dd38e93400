#include "optimizer/nlopt_names.hpp"

#include <cstring>

namespace ftclab {
namespace {

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

bool nlopt_algorithm_by_name(const std::string& name, nlopt_algorithm& out) {
  const std::string bare = starts_with(name, "NLOPT_") ? name.substr(6) : name;
  // nlopt_algorithm_from_string is exact; compare ourselves to stay independent
  // of its handling of prefixes and case.
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const char* s = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (s && bare == s) {
      out = static_cast<nlopt_algorithm>(a);
      return true;
    }
  }
  return false;
}

std::string nlopt_name(nlopt_algorithm a) {
  const char* s = nlopt_algorithm_to_string(a);
  return s ? s : "unknown";
}

std::vector<std::string> nlopt_algorithm_names() {
  std::vector<std::string> out;
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) out.push_back(nlopt_name(static_cast<nlopt_algorithm>(a)));
  return out;
}

bool nlopt_algorithm_compiled(nlopt_algorithm a) {
  const char* d = nlopt_algorithm_name(a);
  return d && std::strstr(d, "NOT COMPILED") == nullptr;
}

bool nlopt_is_global(nlopt_algorithm a) { return starts_with(nlopt_name(a), "G"); }

bool nlopt_uses_gradient(nlopt_algorithm a) {
  const std::string n = nlopt_name(a);
  return starts_with(n, "LD_") || starts_with(n, "GD_");
}

bool nlopt_accepts_inequality_constraints(nlopt_algorithm a) {
  switch (a) {
    case NLOPT_LN_COBYLA:
    case NLOPT_GN_ISRES:
    case NLOPT_LN_AUGLAG:
    case NLOPT_LD_AUGLAG:
    case NLOPT_LN_AUGLAG_EQ:
    case NLOPT_LD_AUGLAG_EQ:
    case NLOPT_AUGLAG:
    case NLOPT_AUGLAG_EQ:
    case NLOPT_LD_MMA:
    case NLOPT_LD_CCSAQ:
    case NLOPT_LD_SLSQP:
    case NLOPT_GN_ORIG_DIRECT:
    case NLOPT_GN_ORIG_DIRECT_L:
    case NLOPT_GN_AGS: return true;
    default: return false;
  }
}

bool nlopt_requires_local(nlopt_algorithm a) {
  return a == NLOPT_AUGLAG || a == NLOPT_AUGLAG_EQ || a == NLOPT_G_MLSL || a == NLOPT_G_MLSL_LDS;
}

bool nlopt_accepts_local(nlopt_algorithm a) {
  switch (a) {
    case NLOPT_AUGLAG:
    case NLOPT_AUGLAG_EQ:
    case NLOPT_G_MLSL:
    case NLOPT_G_MLSL_LDS:
    case NLOPT_GN_MLSL:
    case NLOPT_GD_MLSL:
    case NLOPT_GN_MLSL_LDS:
    case NLOPT_GD_MLSL_LDS:
    case NLOPT_LN_AUGLAG:
    case NLOPT_LD_AUGLAG:
    case NLOPT_LN_AUGLAG_EQ:
    case NLOPT_LD_AUGLAG_EQ: return true;
    default: return false;
  }
}

bool nlopt_is_stochastic(nlopt_algorithm a) {
  switch (a) {
    case NLOPT_GN_DIRECT_L_RAND:
    case NLOPT_GN_DIRECT_L_RAND_NOSCAL:
    case NLOPT_GN_CRS2_LM:
    case NLOPT_GN_ISRES:
    case NLOPT_GN_ESCH:
    case NLOPT_GN_MLSL:
    case NLOPT_GD_MLSL:
    case NLOPT_G_MLSL:
    case NLOPT_GD_STOGO_RAND: return true;
    default: return false;
  }
}

std::string nlopt_result_name(nlopt_result r) {
  switch (r) {
    case NLOPT_FAILURE: return "NLOPT_FAILURE";
    case NLOPT_INVALID_ARGS: return "NLOPT_INVALID_ARGS";
    case NLOPT_OUT_OF_MEMORY: return "NLOPT_OUT_OF_MEMORY";
    case NLOPT_ROUNDOFF_LIMITED: return "NLOPT_ROUNDOFF_LIMITED";
    case NLOPT_FORCED_STOP: return "NLOPT_FORCED_STOP";
    case NLOPT_SUCCESS: return "NLOPT_SUCCESS";
    case NLOPT_STOPVAL_REACHED: return "NLOPT_STOPVAL_REACHED";
    case NLOPT_FTOL_REACHED: return "NLOPT_FTOL_REACHED";
    case NLOPT_XTOL_REACHED: return "NLOPT_XTOL_REACHED";
    case NLOPT_MAXEVAL_REACHED: return "NLOPT_MAXEVAL_REACHED";
    case NLOPT_MAXTIME_REACHED: return "NLOPT_MAXTIME_REACHED";
    default: return "NLOPT_RESULT_" + std::to_string(static_cast<int>(r));
  }
}

}  // namespace ftclab

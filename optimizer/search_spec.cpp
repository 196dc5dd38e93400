#include "optimizer/search_spec.hpp"

#include "core/util/error.hpp"
#include "optimizer/nlopt_names.hpp"

namespace ftclab {
namespace {

nlopt_algorithm read_algorithm(const nlohmann::json& v, const std::string& path) {
  const std::string& name = spec::string(v, path);
  nlopt_algorithm a{};
  if (!nlopt_algorithm_by_name(name, a))
    throw SpecError(path, "unknown NLopt algorithm \"" + name +
                              "\"; NLopt's names look like LN_BOBYQA, LN_COBYLA, LN_SBPLX, GN_DIRECT_L, GN_CRS2_LM, "
                              "GN_ISRES, G_MLSL_LDS (docs/optimizer.md lists them all)");
  return a;
}

enum class Algorithms { any, global, local };

std::vector<std::string> compiled_algorithm_names(Algorithms which) {
  std::vector<std::string> names;
  for (const std::string& n : nlopt_algorithm_names()) {
    nlopt_algorithm a{};
    if (!nlopt_algorithm_by_name(n, a) || !nlopt_algorithm_compiled(a)) continue;
    if (which == Algorithms::global && !nlopt_is_global(a)) continue;
    if (which == Algorithms::local && n.rfind("L", 0) != 0) continue;  // LN_, LD_
    names.push_back(n);
  }
  return names;
}

std::vector<FieldDoc> make_fields(Algorithms algorithms) {
  using T = FieldType;
  return {
      field("/algorithm", T::string, "", "The NLopt algorithm, by NLopt's name (docs/optimizer.md).", {}, compiled_algorithm_names(algorithms)),
      nullable(field("/local_algorithm", T::string, "", "The local optimiser of G_MLSL, G_MLSL_LDS and the AUGLAG family (null: none).", {}, compiled_algorithm_names(Algorithms::local))),
      field("/max_evaluations", T::integer, "", "Stop after this many evaluations (0: no limit).", ValueRange::closed(0, 1'000'000'000)),
      field("/max_seconds", T::number, "s", "Stop after this long (0: no limit).", ValueRange::at_least(0)),
      field("/xtol_abs", T::number, "", "Stop when a step moves every coordinate of the unit cube by less than this (0: off).", ValueRange{0, 1, false, true}),
      field("/ftol_rel", T::number, "", "Stop when the objective changes by less than this fraction (0: off).", ValueRange{0, 1, false, true}),
      field("/gradient_step", T::number, "", "Forward-difference step in the unit cube, for the gradient-based algorithms.", ValueRange{0, 0.5, true, false}),
      field("/algorithm_seed", T::seed, "", "Seed of NLopt's random choices (the stochastic algorithms)."),
  };
}

}  // namespace

const DocumentFields& search_fields() {
  static const DocumentFields fields(make_fields(Algorithms::any));
  return fields;
}

const DocumentFields& worst_case_search_fields() {
  static const DocumentFields fields(make_fields(Algorithms::global));
  return fields;
}

SearchSettings read_search_settings(const spec::Object& doc, const SearchSettings& defaults) {
  SearchSettings s = defaults;
  if (const auto* v = doc.find("algorithm")) s.algorithm = read_algorithm(*v, doc.path("algorithm"));
  if (const auto* v = doc.find_nullable("local_algorithm")) {  // null: none (what write_search_settings writes then)
    s.has_local = true;
    s.local_algorithm = read_algorithm(*v, doc.path("local_algorithm"));
  }
  const DocumentFields& f = search_fields();
  if (const auto* v = doc.find("max_evaluations"))
    s.max_evaluations = read_integer(f.field("/max_evaluations"), *v, doc.path("max_evaluations"));
  if (const auto* v = doc.find("max_seconds")) s.max_seconds = read_number(f.field("/max_seconds"), *v, doc.path("max_seconds"));
  if (const auto* v = doc.find("xtol_abs")) s.xtol_abs = read_number(f.field("/xtol_abs"), *v, doc.path("xtol_abs"));
  if (const auto* v = doc.find("ftol_rel")) s.ftol_rel = read_number(f.field("/ftol_rel"), *v, doc.path("ftol_rel"));
  if (const auto* v = doc.find("gradient_step"))
    s.gradient_step = read_number(f.field("/gradient_step"), *v, doc.path("gradient_step"));
  if (const auto* v = doc.find("algorithm_seed")) s.seed = spec::seed(*v, doc.path("algorithm_seed"));
  if (s.max_evaluations == 0 && s.max_seconds == 0 && s.xtol_abs == 0 && s.ftol_rel == 0)
    throw SpecError(doc.path("max_evaluations"),
                    "no stopping rule: give max_evaluations, max_seconds, xtol_abs or ftol_rel");
  return s;
}

bool read_log_scale(const nlohmann::json& v, const std::string& path) {
  return spec::one_of(v, path, {"linear", "log"}) == 1;
}

void write_search_settings(const SearchSettings& s, nlohmann::json& out) {
  out["algorithm"] = nlopt_name(s.algorithm);
  out["local_algorithm"] = s.has_local ? nlohmann::json(nlopt_name(s.local_algorithm)) : nlohmann::json(nullptr);
  out["max_evaluations"] = s.max_evaluations;
  out["max_seconds"] = s.max_seconds;
  out["xtol_abs"] = s.xtol_abs;
  out["ftol_rel"] = s.ftol_rel;
  out["gradient_step"] = s.gradient_step;
  out["algorithm_seed"] = s.seed;
}

}  // namespace ftclab

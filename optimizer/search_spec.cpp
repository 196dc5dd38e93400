#include "optimizer/search_spec.hpp"

#include "core/util/error.hpp"
#include "core/util/number_text.hpp"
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

}  // namespace

SearchSettings read_search_settings(const spec::Object& doc, const SearchSettings& defaults) {
  SearchSettings s = defaults;
  if (const auto* v = doc.find("algorithm")) s.algorithm = read_algorithm(*v, doc.path("algorithm"));
  if (const auto* v = doc.find_nullable("local_algorithm")) {  // null: none (what write_search_settings writes then)
    s.has_local = true;
    s.local_algorithm = read_algorithm(*v, doc.path("local_algorithm"));
  }
  if (const auto* v = doc.find("max_evaluations"))
    s.max_evaluations = spec::integer(*v, doc.path("max_evaluations"), 0, 1'000'000'000);
  if (const auto* v = doc.find("max_seconds")) {
    s.max_seconds = spec::number(*v, doc.path("max_seconds"));
    if (s.max_seconds < 0) throw SpecError::out_of_range(doc.path("max_seconds"), "must be >= 0 (0: no limit)", number_text(s.max_seconds));
  }
  if (const auto* v = doc.find("xtol_abs")) {
    s.xtol_abs = spec::number(*v, doc.path("xtol_abs"));
    if (!(s.xtol_abs >= 0 && s.xtol_abs < 1))
      throw SpecError::out_of_range(doc.path("xtol_abs"), "must be in [0, 1) (a step in the unit cube; 0: off)",
                                    number_text(s.xtol_abs));
  }
  if (const auto* v = doc.find("ftol_rel")) {
    s.ftol_rel = spec::number(*v, doc.path("ftol_rel"));
    if (!(s.ftol_rel >= 0 && s.ftol_rel < 1))
      throw SpecError::out_of_range(doc.path("ftol_rel"), "must be in [0, 1) (0: off)", number_text(s.ftol_rel));
  }
  if (const auto* v = doc.find("gradient_step")) {
    s.gradient_step = spec::number(*v, doc.path("gradient_step"));
    if (!(s.gradient_step > 0 && s.gradient_step <= 0.5))
      throw SpecError::out_of_range(doc.path("gradient_step"), "must be in (0, 0.5]", number_text(s.gradient_step));
  }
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

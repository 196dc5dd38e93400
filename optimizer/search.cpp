#include "optimizer/search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include <nlopt.hpp>  // nlopt::forced_stop, the objective's way to stop the search

#include "core/util/error.hpp"
#include "core/util/number_text.hpp"
#include "optimizer/nlopt_names.hpp"

namespace ftclab {
namespace {

using Clock = std::chrono::steady_clock;

// A request to stop, raised inside the evaluation path and turned into
// nlopt_force_stop at the callback boundary (no exception crosses NLopt's C code).
struct StopRequest {
  SearchStop reason;
};

double transform(const Variable& v, double x) { return v.log ? std::log(x) : x; }

// NaN has no order: it ranks with +inf, as a point without a value.
double ordered(double f) { return std::isnan(f) ? std::numeric_limits<double>::infinity() : f; }

double violation(const PointValue& p) {
  double s = 0.0;
  for (double c : p.constraints) s += c > 0 ? c : (std::isnan(c) ? std::numeric_limits<double>::infinity() : 0.0);
  return s;
}

bool better(const SearchRecord& a, const SearchRecord& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (!a.feasible) {
    const double va = violation(a.value), vb = violation(b.value);
    if (va != vb) return va < vb;
  }
  return ordered(a.value.objective) < ordered(b.value.objective);
}

class NloptHandle {
 public:
  NloptHandle(nlopt_algorithm a, unsigned n) : o_(nlopt_create(a, n)) {
    if (!o_) throw std::bad_alloc();
  }
  ~NloptHandle() { nlopt_destroy(o_); }
  NloptHandle(const NloptHandle&) = delete;
  NloptHandle& operator=(const NloptHandle&) = delete;
  nlopt_opt get() const { return o_; }

 private:
  nlopt_opt o_;
};

std::string nlopt_message(nlopt_opt o, const std::string& fallback) {
  const char* m = nlopt_get_errmsg(o);
  return m && *m ? std::string(m) : fallback;
}

void check_setter(nlopt_result r, nlopt_opt o, const std::string& what) {
  if (r < 0) throw SpecError("/algorithm", "NLopt rejects " + what + ": " + nlopt_message(o, nlopt_result_name(r)));
}

// The same NLopt setup for the dry run and the real run: unit-cube bounds,
// the tolerances, the local optimiser. xtol_abs is always set: NLopt 2.7.1's
// MLSL copies it into its default local optimiser and crashes on a NULL one.
void configure(nlopt_opt o, const SearchSettings& s, unsigned n) {
  check_setter(nlopt_set_lower_bounds1(o, 0.0), o, "the bounds");
  check_setter(nlopt_set_upper_bounds1(o, 1.0), o, "the bounds");
  check_setter(nlopt_set_xtol_abs1(o, s.xtol_abs), o, "xtol_abs");
  check_setter(nlopt_set_ftol_rel(o, s.ftol_rel), o, "ftol_rel");
  if (s.has_local) {
    NloptHandle local(s.local_algorithm, n);
    check_setter(nlopt_set_lower_bounds1(local.get(), 0.0), local.get(), "the local bounds");
    check_setter(nlopt_set_upper_bounds1(local.get(), 1.0), local.get(), "the local bounds");
    check_setter(nlopt_set_xtol_abs1(local.get(), s.xtol_abs > 0 ? s.xtol_abs : 1e-4), local.get(), "xtol_abs");
    check_setter(nlopt_set_ftol_rel(local.get(), s.ftol_rel), local.get(), "ftol_rel");
    const nlopt_result r = nlopt_set_local_optimizer(o, local.get());
    if (r < 0) throw SpecError("/local_algorithm", "NLopt rejects " + nlopt_name(s.local_algorithm) + " as the local algorithm of " +
                                                       nlopt_name(s.algorithm) + ": " + nlopt_message(o, nlopt_result_name(r)));
  }
}

// Dry run: a dummy objective that stops NLopt at its second call (not the
// first: NLopt 2.7.1's GN_ORIG_DIRECT reads uninitialised memory when stopped
// at the very first evaluation).
struct DryRun {
  nlopt_opt o = nullptr;
  int calls = 0;
};

double dry_objective(unsigned n, const double* z, double* grad, void* data) {
  auto* d = static_cast<DryRun*>(data);
  if (++d->calls >= 2) nlopt_force_stop(d->o);
  double s = 0.0;
  for (unsigned i = 0; i < n; ++i) {
    s += z[i];
    if (grad) grad[i] = 1.0;
  }
  return s;
}

double dry_constraint(unsigned n, const double*, double* grad, void*) {
  if (grad)
    for (unsigned i = 0; i < n; ++i) grad[i] = 0.0;
  return -1.0;
}

class Run {
 public:
  Run(const std::vector<Variable>& vars, const SearchSettings& s, const PointFunction& f, const SearchControl& c)
      : vars_(vars), s_(s), f_(f), control_(c), start_(Clock::now()) {
    for (std::size_t i = 0; i < vars.size(); ++i)
      if (!vars[i].fixed()) free_.push_back(i);
  }

  unsigned dimension() const { return static_cast<unsigned>(free_.size()); }
  void set_opt(nlopt_opt o) { opt_ = o; }

  std::vector<double> initial_unit() const {
    std::vector<double> z;
    for (std::size_t i : free_) z.push_back(to_unit(vars_[i], vars_[i].initial));
    return z;
  }

  // Evaluates (or finds) the point; returns its record index. Throws
  // StopRequest. `exact`: the values themselves (the initial point, which
  // the round trip through the cube could move by an ulp).
  std::size_t value_at(const double* z, bool probe, const std::vector<double>* exact = nullptr) {
    const unsigned n = dimension();
    // A local algorithm run without any tolerance shrinks its step until its
    // arithmetic breaks down (COBYLA then proposes NaN): that is the end of
    // its progress in double precision, not a point to evaluate.
    if (!std::all_of(z, z + n, [](double c) { return std::isfinite(c); }))
      throw StopRequest{SearchStop::roundoff_limited};
    for (std::size_t k = 0; k < units_.size(); ++k)
      if (std::equal(z, z + n, units_[k].begin())) return k;
    const bool cancel = control_.cancel && control_.cancel->load(std::memory_order_relaxed);
    const bool out_of_time = s_.max_seconds > 0 && elapsed() >= s_.max_seconds;
    const bool budget_spent = s_.max_evaluations > 0 && static_cast<long long>(history_.size()) >= s_.max_evaluations;
    const bool stop = control_.agree_stop ? control_.agree_stop(cancel || out_of_time) : cancel || out_of_time;
    if (stop && (cancel || !out_of_time)) throw StopRequest{SearchStop::cancelled};  // another process's cancel too
    if (budget_spent) throw StopRequest{SearchStop::max_evaluations};
    if (stop) throw StopRequest{SearchStop::max_seconds};

    std::vector<double> zz(z, z + n);
    std::vector<double> values(vars_.size());
    for (std::size_t i = 0; i < vars_.size(); ++i) values[i] = vars_[i].low;
    for (unsigned k = 0; k < n; ++k) {
      zz[k] = std::clamp(zz[k], 0.0, 1.0);
      values[free_[k]] = from_unit(vars_[free_[k]], zz[k]);
    }
    if (exact) values = *exact;
    PointValue v;
    try {
      v = f_(values);
    } catch (const nlopt::forced_stop&) {
      throw StopRequest{SearchStop::cancelled};
    }
    if (static_cast<int>(v.constraints.size()) != s_.constraints)
      throw std::logic_error("minimize_box: the objective returned " + std::to_string(v.constraints.size()) +
                             " constraint values, expected " + std::to_string(s_.constraints));
    SearchRecord rec;
    rec.evaluation = static_cast<long long>(history_.size());
    rec.values = std::move(values);
    rec.feasible = std::all_of(v.constraints.begin(), v.constraints.end(), [](double c) { return c <= 0; });
    rec.value = std::move(v);
    rec.gradient_probe = probe;
    rec.seconds = elapsed();
    history_.push_back(std::move(rec));
    units_.push_back(std::vector<double>(z, z + n));  // keyed by what NLopt asked for, before clamping
    if (best_ < 0 || better(history_.back(), history_[static_cast<std::size_t>(best_)]))
      best_ = static_cast<long long>(history_.size()) - 1;
    if (control_.on_record) control_.on_record(history_.back());
    report();
    return history_.size() - 1;
  }

  // Objective (j < 0) or constraint j (with its margin) with forward
  // differences when grad is asked for.
  double value_with_gradient(int j, unsigned n, const double* z, double* grad) {
    const double margin = j >= 0 && static_cast<std::size_t>(j) < s_.constraint_margins.size()
                              ? s_.constraint_margins[static_cast<std::size_t>(j)]
                              : 0.0;
    const auto pick = [&](std::size_t k) {
      const PointValue& p = history_[k].value;
      return j < 0 ? p.objective : p.constraints[static_cast<std::size_t>(j)] + margin;
    };
    const std::size_t k0 = value_at(z, false);
    const double f0 = pick(k0);
    if (grad) {
      std::vector<double> zp(z, z + n);
      for (unsigned i = 0; i < n; ++i) {
        const double h = z[i] + s_.gradient_step <= 1.0 ? s_.gradient_step : -s_.gradient_step;
        zp[i] = z[i] + h;
        grad[i] = (pick(value_at(zp.data(), true)) - f0) / h;
        zp[i] = z[i];
      }
    }
    return f0;
  }

  // Every NLopt callback goes through here: no exception leaves it.
  template <class Body>
  double guarded(Body body) {
    ++callbacks_;
    if (stopping_) {
      stop_nlopt();
      return HUGE_VAL;
    }
    try {
      return body();
    } catch (const StopRequest& r) {
      stopping_ = true;
      reason_ = r.reason;
    } catch (...) {
      stopping_ = true;
      reason_ = SearchStop::failure;
      error_ = std::current_exception();
    }
    stop_nlopt();
    return HUGE_VAL;
  }

  void evaluate_initial() {
    const std::vector<double> z = initial_unit();
    std::vector<double> values;
    for (const Variable& v : vars_) values.push_back(v.fixed() ? v.low : v.initial);
    try {
      value_at(z.data(), false, &values);
    } catch (const StopRequest& r) {
      stopping_ = true;
      reason_ = r.reason;
    }
  }

  bool stopping() const { return stopping_; }
  SearchStop reason() const { return reason_; }
  const std::exception_ptr& error() const { return error_; }
  std::vector<SearchRecord>& history() { return history_; }
  long long best() const { return best_; }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  void stop_nlopt() {
    // Not at NLopt's first callback (see DryRun); the next callback stops it.
    if (opt_ && callbacks_ > 1) nlopt_force_stop(opt_);
  }

  void report() {
    if (!control_.progress) return;
    SearchProgress p;
    p.evaluations = static_cast<long long>(history_.size());
    p.max_evaluations = s_.max_evaluations;
    const SearchRecord& b = history_[static_cast<std::size_t>(best_)];
    p.best_objective = b.value.objective;
    p.best_feasible = b.feasible;
    p.elapsed_s = elapsed();
    const double per = p.elapsed_s / static_cast<double>(p.evaluations);
    double eta = -1.0;
    if (s_.max_evaluations > 0) eta = per * static_cast<double>(s_.max_evaluations - p.evaluations);
    if (s_.max_seconds > 0) eta = eta < 0 ? s_.max_seconds - p.elapsed_s : std::min(eta, s_.max_seconds - p.elapsed_s);
    p.eta_s = eta < 0 && (s_.max_evaluations > 0 || s_.max_seconds > 0) ? 0.0 : eta;
    try {
      control_.progress(p);
    } catch (...) {
    }
  }

  const std::vector<Variable>& vars_;
  const SearchSettings& s_;
  const PointFunction& f_;
  const SearchControl& control_;
  Clock::time_point start_;
  std::vector<std::size_t> free_;
  nlopt_opt opt_ = nullptr;
  std::vector<SearchRecord> history_;
  std::vector<std::vector<double>> units_;  // the cube point of each record (free dimensions)
  long long best_ = -1;
  long long callbacks_ = 0;
  bool stopping_ = false;
  SearchStop reason_ = SearchStop::success;
  std::exception_ptr error_;
};

double objective_callback(unsigned n, const double* z, double* grad, void* data) {
  Run& run = *static_cast<Run*>(data);
  return run.guarded([&] { return run.value_with_gradient(-1, n, z, grad); });
}

struct ConstraintData {
  Run* run;
  int index;
};

double constraint_callback(unsigned n, const double* z, double* grad, void* data) {
  const auto* c = static_cast<ConstraintData*>(data);
  return c->run->guarded([&] { return c->run->value_with_gradient(c->index, n, z, grad); });
}

SearchStop stop_of(nlopt_result r) {
  switch (r) {
    case NLOPT_FTOL_REACHED: return SearchStop::ftol;
    case NLOPT_XTOL_REACHED: return SearchStop::xtol;
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED: return SearchStop::success;
    case NLOPT_MAXEVAL_REACHED: return SearchStop::max_evaluations;
    case NLOPT_MAXTIME_REACHED: return SearchStop::max_seconds;
    case NLOPT_FORCED_STOP: return SearchStop::cancelled;
    case NLOPT_ROUNDOFF_LIMITED: return SearchStop::roundoff_limited;
    default: return SearchStop::failure;
  }
}

void check_variables(const std::vector<Variable>& vars) {
  for (const Variable& v : vars) {
    if (!std::isfinite(v.low) || !std::isfinite(v.high) || !(v.low <= v.high))
      throw std::invalid_argument("minimize_box: variable " + v.name + " needs finite low <= high");
    if (v.log && !(v.low > 0)) throw std::invalid_argument("minimize_box: log-scale variable " + v.name + " needs low > 0");
    if (!(v.initial >= v.low && v.initial <= v.high))
      throw std::invalid_argument("minimize_box: variable " + v.name + " starts outside [low, high]");
  }
}

}  // namespace

const char* to_string(SearchStop s) {
  switch (s) {
    case SearchStop::ftol: return "ftol";
    case SearchStop::xtol: return "xtol";
    case SearchStop::success: return "success";
    case SearchStop::max_evaluations: return "max_evaluations";
    case SearchStop::max_seconds: return "max_seconds";
    case SearchStop::cancelled: return "cancelled";
    case SearchStop::roundoff_limited: return "roundoff_limited";
    case SearchStop::failure: return "failure";
    case SearchStop::fixed: return "fixed";
  }
  return "unknown";
}

double to_unit(const Variable& var, double v) {
  if (var.fixed()) return 0.0;
  if (v <= var.low) return 0.0;
  if (v >= var.high) return 1.0;
  const double a = transform(var, var.low), b = transform(var, var.high);
  return std::clamp((transform(var, v) - a) / (b - a), 0.0, 1.0);
}

double from_unit(const Variable& var, double z) {
  if (var.fixed() || z <= 0.0) return var.low;
  if (z >= 1.0) return var.high;
  const double a = transform(var, var.low), b = transform(var, var.high);
  const double t = a + z * (b - a);
  return std::clamp(var.log ? std::exp(t) : t, var.low, var.high);
}

std::string describe_stop(SearchStop stop, const SearchSettings& s, nlopt_result code) {
  switch (stop) {
    case SearchStop::ftol:
      return "converged: the objective changed by less than ftol_rel = " + number_text(s.ftol_rel) + " of its value";
    case SearchStop::xtol:
      return "converged: the last step moved less than xtol_abs = " + number_text(s.xtol_abs) +
             " in every unit-cube coordinate";
    case SearchStop::success:
      return code == NLOPT_STOPVAL_REACHED ? "the objective reached stopval" : "NLopt reports success";
    case SearchStop::max_evaluations:
      return "evaluation budget used (" + std::to_string(s.max_evaluations) + " evaluations)";
    case SearchStop::max_seconds: return "time limit reached (" + number_text(s.max_seconds) + " s)";
    case SearchStop::cancelled: return "cancelled: the best point so far is kept";
    case SearchStop::roundoff_limited: return "stopped by roundoff: NLopt can make no further progress in double precision";
    case SearchStop::failure: return "NLopt failed (" + nlopt_result_name(code) + ")";
    case SearchStop::fixed: return "nothing to optimise: every variable is fixed (low == high); the initial point was evaluated";
  }
  return "unknown";
}

long long best_index(const std::vector<SearchRecord>& history) {
  long long best = -1;
  for (std::size_t k = 0; k < history.size(); ++k)
    if (best < 0 || better(history[k], history[static_cast<std::size_t>(best)])) best = static_cast<long long>(k);
  return best;
}

void check_search_setup(const SearchSettings& s, int free_variables) {
  const std::string name = nlopt_name(s.algorithm);
  if (!nlopt_algorithm_compiled(s.algorithm))
    throw SpecError("/algorithm", name + " is not compiled into this NLopt build (" + nlopt_algorithm_name(s.algorithm) + ")");
  if (s.constraints > 0 && !nlopt_accepts_inequality_constraints(s.algorithm))
    throw SpecError("/constraints", name + " does not accept constraints; use LN_COBYLA, GN_ISRES, GN_ORIG_DIRECT, "
                                           "AUGLAG (with a local algorithm), LD_MMA, LD_CCSAQ or LD_SLSQP");
  if (nlopt_requires_local(s.algorithm) && !s.has_local)
    throw SpecError("/local_algorithm", "required for " + name + " (e.g. \"LN_BOBYQA\")");
  if (s.has_local) {
    const std::string local = nlopt_name(s.local_algorithm);
    if (!nlopt_accepts_local(s.algorithm)) throw SpecError("/local_algorithm", name + " takes no local algorithm");
    if (local.rfind("L", 0) != 0) throw SpecError("/local_algorithm", "must be a local algorithm (LN_ or LD_), got " + local);
    if (!nlopt_algorithm_compiled(s.local_algorithm))
      throw SpecError("/local_algorithm", local + " is not compiled into this NLopt build");
  }
  if (nlopt_is_global(s.algorithm) && s.max_evaluations <= 0 && s.max_seconds <= 0)
    throw SpecError("/max_evaluations", "the global algorithm " + name +
                                            " needs a budget: max_evaluations > 0 or max_seconds > 0");
  if (!(s.gradient_step > 0 && s.gradient_step <= 0.5))
    throw SpecError("/gradient_step", "must be in (0, 0.5], got " + number_text(s.gradient_step));
  if (!s.constraint_margins.empty() && static_cast<int>(s.constraint_margins.size()) != s.constraints)
    throw std::invalid_argument("check_search_setup: one margin per constraint");
  if (free_variables <= 0) return;

  const auto n = static_cast<unsigned>(free_variables);
  NloptHandle opt(s.algorithm, n);
  configure(opt.get(), s, n);
  DryRun dry;
  dry.o = opt.get();
  check_setter(nlopt_set_min_objective(opt.get(), dry_objective, &dry), opt.get(), "the objective");
  for (int j = 0; j < s.constraints; ++j)
    check_setter(nlopt_add_inequality_constraint(opt.get(), dry_constraint, nullptr, 0.0), opt.get(), "the constraints");
  nlopt_set_maxeval(opt.get(), 1000);  // in case the algorithm ignores the forced stop
  std::vector<double> z(n, 0.5);
  double f = 0.0;
  const nlopt_result r = nlopt_optimize(opt.get(), z.data(), &f);
  if (r == NLOPT_OUT_OF_MEMORY) throw std::bad_alloc();
  if (r == NLOPT_INVALID_ARGS || r == NLOPT_FAILURE)
    throw SpecError("/algorithm", "NLopt rejects " + name + (s.has_local ? " with " + nlopt_name(s.local_algorithm) : "") +
                                      " on " + std::to_string(n) + " free variables: " +
                                      nlopt_message(opt.get(), nlopt_result_name(r)));
}

SearchResult minimize_box(const std::vector<Variable>& variables, const SearchSettings& settings,
                          const PointFunction& objective, const SearchControl& control) {
  check_variables(variables);
  Run run(variables, settings, objective, control);
  check_search_setup(settings, static_cast<int>(run.dimension()));

  SearchResult result;
  nlopt_result code = NLOPT_SUCCESS;
  run.evaluate_initial();
  if (run.dimension() == 0 && !run.stopping()) {
    result.stop = SearchStop::fixed;
  } else if (!run.stopping()) {
    const unsigned n = run.dimension();
    NloptHandle opt(settings.algorithm, n);
    configure(opt.get(), settings, n);
    run.set_opt(opt.get());
    std::vector<ConstraintData> cdata(static_cast<std::size_t>(settings.constraints));
    check_setter(nlopt_set_min_objective(opt.get(), objective_callback, &run), opt.get(), "the objective");
    for (int j = 0; j < settings.constraints; ++j) {
      cdata[static_cast<std::size_t>(j)] = {&run, j};
      check_setter(nlopt_add_inequality_constraint(opt.get(), constraint_callback, &cdata[static_cast<std::size_t>(j)], 0.0),
                   opt.get(), "the constraints");
    }
    // Stochastic algorithms draw from NLopt's thread-local generator: seed it
    // here, on the thread that runs the search, so that a seed gives one history.
    nlopt_srand(static_cast<unsigned long>(settings.seed));
    std::vector<double> z = run.initial_unit();
    double f = 0.0;
    code = nlopt_optimize(opt.get(), z.data(), &f);
    if (run.error()) std::rethrow_exception(run.error());
    if (code == NLOPT_OUT_OF_MEMORY) throw std::bad_alloc();
    result.stop = stop_of(code);
    if (!run.stopping() && result.stop == SearchStop::failure)
      result.message = "NLopt failed: " + nlopt_message(opt.get(), nlopt_result_name(code));
  }
  if (run.stopping()) result.stop = run.reason();  // ours: budget, time limit or cancel
  result.nlopt_code = code;
  if (result.message.empty()) result.message = describe_stop(result.stop, settings, code);
  result.history = std::move(run.history());
  result.best = run.best();
  result.wall_s = run.elapsed();
  return result;
}

}  // namespace ftclab

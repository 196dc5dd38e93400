#include "optimizer/pareto.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/moead.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/nspso.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/threading.hpp>
#include <pagmo/utils/hypervolume.hpp>
#include <pagmo/utils/multi_objective.hpp>

#include "core/util/error.hpp"
#include "core/util/number_text.hpp"
#include "core/util/random.hpp"

namespace ftclab {
namespace {

using Clock = std::chrono::steady_clock;
using pagmo::vector_double;

constexpr std::uint64_t kPopulationStream = 0x706f70756c617465ULL;  // "populate"
constexpr std::uint64_t kAlgorithmStream = 0x616c676f72697468ULL;   // "algorith"
constexpr std::uint64_t kRandomStream = 0x72616e646f6d7873ULL;      // "randomxs"

// Thrown through pagmo when a batch is cancelled; caught by pareto_search.
struct BatchCancelled {};

// The state pagmo's problem and batch evaluator reach through a pointer: the
// variables, the batch function, the history being written.
class Driver {
 public:
  Driver(const std::vector<Variable>& variables, int objectives, int constraints, const BatchFunction& evaluate,
         const ParetoControl& control, ParetoResult& result)
      : variables_(variables), objectives_(objectives), constraints_(constraints), evaluate_(evaluate),
        control_(control), result_(result), start_(Clock::now()) {
    for (std::size_t k = 0; k < variables.size(); ++k)
      if (!variables[k].fixed()) free_.push_back(k);
  }

  std::size_t dimension() const { return free_.size(); }
  int objectives() const { return objectives_; }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  void set_generation(int g) { generation_ = g; }

  // pagmo's fitness of `count` cube points laid end to end in `dvs`.
  vector_double evaluate(const vector_double& dvs, std::size_t count) {
    bool stop = control_.cancel && control_.cancel->load();
    if (control_.agree_stop) stop = control_.agree_stop(stop);
    if (stop) throw BatchCancelled{};
    const std::size_t d = dimension();
    std::vector<std::vector<double>> points(count);
    for (std::size_t i = 0; i < count; ++i) {
      std::vector<double> x(variables_.size());
      for (std::size_t k = 0; k < variables_.size(); ++k) x[k] = variables_[k].initial;
      for (std::size_t j = 0; j < d; ++j) {
        const Variable& v = variables_[free_[j]];
        x[free_[j]] = from_unit(v, std::clamp(dvs[i * d + j], 0.0, 1.0));
      }
      points[i] = std::move(x);
    }
    std::vector<ParetoValue> values;
    if (!evaluate_(points, values)) throw BatchCancelled{};
    if (values.size() != count) throw std::logic_error("pareto_search: the batch function returned a wrong count");
    const double seconds = elapsed();
    const std::size_t first = result_.history.size();
    for (std::size_t i = 0; i < count; ++i) {
      ParetoRecord rec;
      rec.evaluation = static_cast<long long>(result_.history.size());
      rec.generation = generation_;
      rec.values = std::move(points[i]);
      rec.value = std::move(values[i]);
      if (rec.value.objectives.size() != static_cast<std::size_t>(objectives_) ||
          rec.value.constraints.size() != static_cast<std::size_t>(constraints_))
        throw std::logic_error("pareto_search: a value has the wrong number of objectives or constraints");
      for (double c : rec.value.constraints) rec.violation += std::isnan(c) ? kInfeasibleFitness : std::max(0.0, c);
      rec.feasible = rec.violation == 0.0;
      for (double f : rec.value.objectives) rec.feasible = rec.feasible && std::isfinite(f);
      rec.seconds = seconds;
      index_[vector_double(dvs.begin() + static_cast<std::ptrdiff_t>(i * d),
                           dvs.begin() + static_cast<std::ptrdiff_t>((i + 1) * d))] = rec.evaluation;
      result_.history.push_back(std::move(rec));
    }
    if (scale_.empty()) scale_ = objective_scales(first);
    vector_double fitness;
    fitness.reserve(count * static_cast<std::size_t>(objectives_));
    for (std::size_t i = first; i < result_.history.size(); ++i) {
      const ParetoRecord& rec = result_.history[i];
      // Constrained dominance in the fitness pagmo sees (pareto.hpp), each
      // objective divided by its fixed scale.
      for (double f : constrained_dominance_point(rec.value.objectives, rec.feasible, rec.violation, scale_))
        fitness.push_back(f);
      if (control_.on_record) control_.on_record(rec);
    }
    return fitness;
  }

  // The history record of a population member.
  const ParetoRecord& record(const vector_double& x) const {
    return result_.history[static_cast<std::size_t>(record_of(x))];
  }

  // The history index of the latest evaluation of cube point x.
  long long record_of(const vector_double& x) const {
    const auto it = index_.find(x);
    if (it == index_.end()) throw std::logic_error("pareto_search: a population member was never evaluated");
    return it->second;
  }

 private:
  const std::vector<Variable>& variables_;
  std::vector<std::size_t> free_;
  int objectives_, constraints_;
  const BatchFunction& evaluate_;
  const ParetoControl& control_;
  ParetoResult& result_;
  Clock::time_point start_;
  int generation_ = 0;
  std::map<vector_double, long long> index_;
  std::vector<double> scale_;  // set by the first batch (the initial population)

  // Per objective, the range of the feasible values of the records from
  // `first` on (the initial population), else max(|max|, 1), else 1. A
  // positive scale per objective leaves Pareto dominance as it is and puts
  // the objectives on comparable scales for MOEA/D's decomposition.
  std::vector<double> objective_scales(std::size_t first) const {
    std::vector<double> scale(static_cast<std::size_t>(objectives_), 1.0);
    for (std::size_t j = 0; j < scale.size(); ++j) {
      bool any = false;
      double lo = 0.0, hi = 0.0;
      for (std::size_t i = first; i < result_.history.size(); ++i) {
        const ParetoRecord& rec = result_.history[i];
        if (!rec.feasible) continue;
        const double f = rec.value.objectives[j];
        lo = any ? std::min(lo, f) : f;
        hi = any ? std::max(hi, f) : f;
        any = true;
      }
      if (!any) continue;
      const double range = hi - lo;
      scale[j] = range > 0 && std::isfinite(range) ? range : std::max(std::abs(hi), 1.0);
      if (!std::isfinite(scale[j])) scale[j] = 1.0;
    }
    return scale;
  }
};

// The user-defined problem: the unit cube, the driver's fitness.
struct CubeProblem {
  Driver* driver = nullptr;
  vector_double fitness(const vector_double& x) const { return driver->evaluate(x, 1); }
  std::pair<vector_double, vector_double> get_bounds() const {
    return {vector_double(driver->dimension(), 0.0), vector_double(driver->dimension(), 1.0)};
  }
  vector_double::size_type get_nobj() const { return static_cast<vector_double::size_type>(driver->objectives()); }
  // The driver is not thread-safe: pagmo must never call it from two threads.
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::none; }
  std::string get_name() const { return "ftclab tuning objectives"; }
};

// The user-defined batch evaluator: the whole batch to the driver at once.
struct DriverBatch {
  vector_double operator()(const pagmo::problem& p, const vector_double& dvs) const {
    const CubeProblem* cube = p.extract<CubeProblem>();
    if (!cube) throw std::logic_error("pareto_search: the batch evaluator got another problem");
    const std::size_t d = cube->driver->dimension();
    return cube->driver->evaluate(dvs, dvs.size() / d);
  }
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::none; }
  std::string get_name() const { return "ftclab batch"; }
};

unsigned stream_seed(std::uint32_t seed, std::uint64_t stream) {
  return static_cast<unsigned>(random_bits(seed, stream, 0) >> 32);
}

pagmo::algorithm make_algorithm(const ParetoSettings& s, std::size_t dimension, int objectives) {
  const unsigned seed = stream_seed(s.seed, kAlgorithmStream);
  switch (s.algorithm) {
    case ParetoAlgorithm::nsga2: {
      // pagmo's defaults, but a mutation probability of 1 / dimension.
      pagmo::nsga2 a(1u, 0.95, 10., 1.0 / static_cast<double>(dimension), 50., seed);
      a.set_bfe(pagmo::bfe(DriverBatch{}));
      return pagmo::algorithm(a);
    }
    case ParetoAlgorithm::moead: {
      // Grid weights for two objectives (any population); low-discrepancy ones for three.
      const auto neighbours = static_cast<pagmo::population::size_type>(std::min(20, s.population - 1));
      return pagmo::algorithm(pagmo::moead(1u, objectives == 2 ? "grid" : "low discrepancy", "tchebycheff", neighbours,
                                           1.0, 0.5, 20., 0.9, 2u, true, seed));
    }
    case ParetoAlgorithm::nspso: {
      // memory: the velocities and the best positions carry over between
      // the one-generation evolve calls (without it every call restarts the swarm).
      pagmo::nspso a(1u, 0.6, 2.0, 2.0, 1.0, 0.5, 60u, "crowding distance", true, seed);
      a.set_bfe(pagmo::bfe(DriverBatch{}));
      return pagmo::algorithm(a);
    }
    case ParetoAlgorithm::random: break;  // no pagmo algorithm: pareto_search draws the points
  }
  throw std::logic_error("make_algorithm: not a pagmo algorithm");
}

// The objectives of the population's feasible members (from their records: pagmo's fitness is scaled).
std::vector<std::vector<double>> feasible_objectives(const pagmo::population& pop, const Driver& driver) {
  std::vector<std::vector<double>> out;
  for (const vector_double& x : pop.get_x()) {
    const ParetoRecord& rec = driver.record(x);
    if (rec.feasible) out.push_back(rec.value.objectives);
  }
  return out;
}

// The population's members that no other one dominates (constrained
// dominance: pagmo's fitness), one per distinct fitness: random search's archive.
pagmo::population non_dominated_members(const pagmo::problem& problem, const pagmo::population& all) {
  const std::vector<std::vector<double>> fitness(all.get_f().begin(), all.get_f().end());
  pagmo::population kept(problem);
  for (std::size_t i : non_dominated(fitness)) kept.push_back(all.get_x()[i], all.get_f()[i]);
  return kept;
}

// One generation of random search: `population` uniform points of the cube
// (counter-based draws: point e of the history, coordinate j, from counter
// e * dimension + j) evaluated as one batch, then the archive of the old
// archive and them.
pagmo::population random_generation(const pagmo::problem& problem, const pagmo::population& archive, Driver& driver,
                                    std::uint32_t seed, long long evaluated, std::size_t count) {
  const std::size_t d = driver.dimension();
  vector_double dvs(count * d);
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t j = 0; j < d; ++j)
      dvs[i * d + j] = random_uniform(seed, kRandomStream, (static_cast<std::uint64_t>(evaluated) + i) * d + j);
  const vector_double f = driver.evaluate(dvs, count);
  const std::size_t m = static_cast<std::size_t>(driver.objectives());
  pagmo::population all = archive;
  for (std::size_t i = 0; i < count; ++i)
    all.push_back(vector_double(dvs.begin() + static_cast<std::ptrdiff_t>(i * d), dvs.begin() + static_cast<std::ptrdiff_t>((i + 1) * d)),
                  vector_double(f.begin() + static_cast<std::ptrdiff_t>(i * m), f.begin() + static_cast<std::ptrdiff_t>((i + 1) * m)));
  return non_dominated_members(problem, all);
}

}  // namespace

std::vector<double> derived_reference_point(const std::vector<std::vector<double>>& points) {
  if (points.empty()) return {};
  std::vector<double> ref(points[0].size());
  for (std::size_t j = 0; j < ref.size(); ++j) {
    double lo = points[0][j], hi = points[0][j];
    for (const auto& p : points) {
      lo = std::min(lo, p[j]);
      hi = std::max(hi, p[j]);
    }
    const double span = hi > lo ? hi - lo : std::max(std::abs(hi), 1.0);
    ref[j] = hi + 0.1 * span;
  }
  return ref;
}

std::vector<double> constrained_dominance_point(const std::vector<double>& objectives, bool feasible, double violation,
                                                const std::vector<double>& scale) {
  std::vector<double> out(objectives.size());
  for (std::size_t j = 0; j < out.size(); ++j)
    out[j] = feasible ? std::min(objectives[j] / (scale.empty() ? 1.0 : scale[j]), 0.5 * kInfeasibleFitness)
                      : kInfeasibleFitness * (1.0 + std::min(violation, 1e100));
  return out;
}

const char* to_string(ParetoAlgorithm a) {
  switch (a) {
    case ParetoAlgorithm::nsga2: return "nsga2";
    case ParetoAlgorithm::moead: return "moead";
    case ParetoAlgorithm::nspso: return "nspso";
    case ParetoAlgorithm::random: return "random";
  }
  return "?";
}

bool pareto_algorithm_by_name(const std::string& name, ParetoAlgorithm& out) {
  for (ParetoAlgorithm a : kParetoAlgorithms)
    if (name == to_string(a)) {
      out = a;
      return true;
    }
  return false;
}

std::string reference_rule() {
  return "per objective, the worst value among the feasible points of the first population that has any (the "
         "initial one unless it has none) plus 10% of their range (of max(|worst|, 1) when the range is 0); fixed "
         "from then on (earlier generations have hypervolume 0)";
}

std::string knee_rule() {
  return "objectives scaled to [0, 1] over the front; the point farthest below the line (2 objectives) or plane "
         "(3) through the extreme points; when none lies below it, the point closest to the ideal point";
}

void check_pareto_setup(const ParetoSettings& s, int free_variables, int objectives) {
  if (free_variables < 1)
    throw SpecError("/parameters", "multi-objective tuning needs at least one parameter with low < high");
  if (s.algorithm == ParetoAlgorithm::nsga2 && (s.population < 8 || s.population % 4 != 0))
    throw SpecError::out_of_range("/population", "nsga2 needs a multiple of 4, at least 8", std::to_string(s.population));
  if (s.algorithm != ParetoAlgorithm::nsga2 && s.population < 4)
    throw SpecError::out_of_range("/population", std::string(to_string(s.algorithm)) + " needs at least 4",
                                  std::to_string(s.population));
  if (!s.reference_point.empty() && s.reference_point.size() != static_cast<std::size_t>(objectives))
    throw SpecError("/reference_point", "expected one value per objective (" + std::to_string(objectives) + "), got " +
                                            std::to_string(s.reference_point.size()));
}

double hypervolume(const std::vector<std::vector<double>>& points, const std::vector<double>& reference) {
  std::vector<vector_double> inside;
  for (const auto& p : points) {
    bool below = p.size() == reference.size();
    for (std::size_t j = 0; below && j < p.size(); ++j) below = p[j] < reference[j];
    if (below) inside.push_back(p);
  }
  if (inside.empty()) return 0.0;
  return pagmo::hypervolume(inside, true).compute(reference);
}

std::vector<std::size_t> non_dominated(const std::vector<std::vector<double>>& points) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool keep = true;
    for (std::size_t k = 0; keep && k < points.size(); ++k)
      keep = !(k != i && (pagmo::pareto_dominance(points[k], points[i]) || (k < i && points[k] == points[i])));
    if (keep) out.push_back(i);
  }
  return out;
}

long long knee_index(const std::vector<std::vector<double>>& front) {
  if (front.empty()) return -1;
  const std::size_t n = front.size(), m = front[0].size();
  std::vector<double> lo(m), hi(m);
  for (std::size_t j = 0; j < m; ++j) {
    lo[j] = hi[j] = front[0][j];
    for (const auto& p : front) {
      lo[j] = std::min(lo[j], p[j]);
      hi[j] = std::max(hi[j], p[j]);
    }
  }
  std::vector<std::vector<double>> z(n, std::vector<double>(m));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < m; ++j) z[i][j] = hi[j] > lo[j] ? (front[i][j] - lo[j]) / (hi[j] - lo[j]) : 0.0;
  // The extreme points: the lowest value of each objective (the first such).
  std::vector<std::size_t> extreme(m, 0);
  for (std::size_t j = 0; j < m; ++j)
    for (std::size_t i = 1; i < n; ++i)
      if (z[i][j] < z[extreme[j]][j]) extreme[j] = i;
  // The plane's normal w with w . (z - z_e0) = 0 through the extremes, oriented towards the ideal point.
  std::vector<double> w(m, 0.0);
  if (m == 2) {
    const auto& a = z[extreme[0]];
    const auto& b = z[extreme[1]];
    w = {b[1] - a[1], a[0] - b[0]};
  } else if (m == 3) {
    const auto& a = z[extreme[0]];
    std::vector<double> u(3), v(3);
    for (std::size_t j = 0; j < 3; ++j) {
      u[j] = z[extreme[1]][j] - a[j];
      v[j] = z[extreme[2]][j] - a[j];
    }
    w = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  }
  double norm = 0.0;
  for (double x : w) norm += x * x;
  norm = std::sqrt(norm);
  long long best = -1;
  double best_distance = 0.0;
  if (norm > 1e-12) {
    // Orient w so that the ideal point (0, ..., 0) lies on its negative side.
    double ideal_side = 0.0;
    for (std::size_t j = 0; j < m; ++j) ideal_side += w[j] * (0.0 - z[extreme[0]][j]);
    const double sign = ideal_side < 0 ? 1.0 : -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      double s = 0.0;
      for (std::size_t j = 0; j < m; ++j) s += w[j] * (z[i][j] - z[extreme[0]][j]);
      const double below = -sign * s / norm;  // > 0: on the ideal point's side
      if (below > best_distance + 1e-12) {
        best_distance = below;
        best = static_cast<long long>(i);
      }
    }
  }
  if (best >= 0) return best;
  double closest = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double d = 0.0;
    for (double x : z[i]) d += x * x;
    if (best < 0 || d < closest) {
      closest = d;
      best = static_cast<long long>(i);
    }
  }
  return best;
}

ParetoResult pareto_search(const std::vector<Variable>& variables, int objectives, int constraints,
                           const ParetoSettings& settings, const BatchFunction& evaluate, const ParetoControl& control) {
  ParetoResult result;
  Driver driver(variables, objectives, constraints, evaluate, control, result);
  check_pareto_setup(settings, static_cast<int>(driver.dimension()), objectives);
  result.reference_point = settings.reference_point;
  result.reference_given = !settings.reference_point.empty();
  pagmo::problem problem{CubeProblem{&driver}};
  const bool random = settings.algorithm == ParetoAlgorithm::random;
  const pagmo::algorithm algorithm =
      random ? pagmo::algorithm{} : make_algorithm(settings, driver.dimension(), objectives);

  const auto pop_size = static_cast<pagmo::population::size_type>(settings.population);
  const auto close = [&](const pagmo::population& pop, int generation) {
    ParetoGeneration g;
    g.generation = generation;
    g.evaluations = result.evaluations();
    const std::vector<std::vector<double>> feasible = feasible_objectives(pop, driver);
    if (result.reference_point.empty()) result.reference_point = derived_reference_point(feasible);
    g.feasible = static_cast<long long>(feasible.size());
    g.hypervolume = result.reference_point.empty() ? 0.0 : hypervolume(feasible, result.reference_point);
    std::vector<std::vector<double>> fitness(pop.get_f().begin(), pop.get_f().end());
    const std::vector<std::size_t> front = non_dominated(fitness);
    result.front.clear();
    for (std::size_t i : front) result.front.push_back(driver.record_of(pop.get_x()[i]));
    std::sort(result.front.begin(), result.front.end());
    result.front.erase(std::unique(result.front.begin(), result.front.end()), result.front.end());
    g.front_size = static_cast<long long>(result.front.size());
    result.generations.push_back(g);
    if (control.progress) {
      ParetoProgress p;
      p.generation = generation;
      p.generations = settings.generations;
      p.evaluations = g.evaluations;
      p.max_evaluations = settings.evaluation_budget();
      p.hypervolume = g.hypervolume;
      p.front_size = g.front_size;
      p.elapsed_s = driver.elapsed();
      if (g.evaluations > 0)
        p.eta_s = p.elapsed_s / static_cast<double>(g.evaluations) *
                  static_cast<double>(p.max_evaluations - g.evaluations);
      control.progress(p);
    }
  };

  try {
    driver.set_generation(0);
    pagmo::population pop(problem, pagmo::bfe(DriverBatch{}), pop_size, stream_seed(settings.seed, kPopulationStream));
    close(pop, 0);
    if (random) pop = non_dominated_members(problem, pop);
    result.stop = SearchStop::max_evaluations;
    for (int g = 1; g <= settings.generations; ++g) {
      bool out_of_time = settings.max_seconds > 0 && driver.elapsed() >= settings.max_seconds;
      if (control.agree_stop) out_of_time = control.agree_stop(out_of_time);
      if (out_of_time) {
        result.stop = SearchStop::max_seconds;
        break;
      }
      driver.set_generation(g);
      pop = random ? random_generation(problem, pop, driver, settings.seed, result.evaluations(), pop_size)
                   : algorithm.evolve(pop);
      close(pop, g);
    }
  } catch (const BatchCancelled&) {
    result.stop = SearchStop::cancelled;
  }
  const long long done = result.generations.empty() ? -1 : result.generations.back().generation;
  if (result.stop == SearchStop::cancelled)
    result.message = "cancelled after " + std::to_string(done + 1) + " complete population" + (done == 0 ? "" : "s") +
                     " (" + std::to_string(result.evaluations()) + " evaluations)";
  else if (result.stop == SearchStop::max_seconds)
    result.message = "time limit of " + number_text(settings.max_seconds) + " s reached after generation " +
                     std::to_string(done);
  else
    result.message = "every generation ran (" + std::to_string(settings.generations) + " generations, " +
                     std::to_string(result.evaluations()) + " evaluations)";
  result.wall_s = driver.elapsed();
  return result;
}

}  // namespace ftclab

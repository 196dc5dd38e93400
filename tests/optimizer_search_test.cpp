// The NLopt engine on objectives with known optima: convergence (local,
// constrained, gradient by finite differences, global), the unit-cube and
// log-scale mapping, fixed variables left out, the budget, the best point
// kept by us, seeded determinism, cancellation with the best so far, and the
// setup errors with their JSON Pointers.
#include "optimizer/search.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>
#include <nlopt.hpp>

#include "core/util/error.hpp"
#include "optimizer/nlopt_names.hpp"

namespace ftclab {
namespace {

// (x - 0.3)^2 + (y - 0.7)^2 scaled to a box [-1, 2] x [0, 5]: optimum (0.3, 0.7).
PointValue bowl(const std::vector<double>& v) {
  PointValue p;
  p.objective = (v[0] - 0.3) * (v[0] - 0.3) + (v[1] - 0.7) * (v[1] - 0.7);
  return p;
}

std::vector<Variable> bowl_box() { return {{"x", -1.0, 2.0, false, 1.5}, {"y", 0.0, 5.0, false, 4.0}}; }

SearchSettings local(nlopt_algorithm a, long long budget = 300) {
  SearchSettings s;
  s.algorithm = a;
  s.max_evaluations = budget;
  s.xtol_abs = 1e-7;
  return s;
}

SpecError setup_error(const SearchSettings& s, int free = 2) {
  try {
    check_search_setup(s, free);
  } catch (const SpecError& e) {
    return e;
  }
  ADD_FAILURE() << "no SpecError";
  return SpecError("<none>", "<none>");
}

TEST(Search, UnitCubeMappingIsExactAtTheEndsAndGeometricOnLogScale) {
  const Variable lin{"a", -2.0, 6.0, false, 0.0};
  EXPECT_EQ(to_unit(lin, -2.0), 0.0);
  EXPECT_EQ(to_unit(lin, 6.0), 1.0);
  EXPECT_DOUBLE_EQ(to_unit(lin, 2.0), 0.5);
  EXPECT_EQ(from_unit(lin, 0.0), -2.0);
  EXPECT_EQ(from_unit(lin, 1.0), 6.0);
  const Variable lg{"k", 0.01, 100.0, true, 1.0};
  EXPECT_EQ(from_unit(lg, 1.0), 100.0);  // not exp(log(100)), which may be off by an ulp
  EXPECT_NEAR(from_unit(lg, 0.5), 1.0, 1e-12);  // the geometric middle
  EXPECT_NEAR(to_unit(lg, 0.1), 0.25, 1e-12);
  for (double z : {0.0, 0.1, 0.37, 0.9, 1.0}) EXPECT_NEAR(to_unit(lg, from_unit(lg, z)), z, 1e-12);
}

TEST(Search, BobyqaFindsTheMinimumOfABowlAndStartsAtTheInitialPoint) {
  const SearchResult r = minimize_box(bowl_box(), local(NLOPT_LN_BOBYQA), bowl);
  ASSERT_GE(r.evaluations(), 2);
  EXPECT_EQ(r.history[0].values, (std::vector<double>{1.5, 4.0}));  // the initial point first
  const SearchRecord& b = r.best_record();
  EXPECT_NEAR(b.values[0], 0.3, 1e-4);
  EXPECT_NEAR(b.values[1], 0.7, 1e-4);
  EXPECT_LT(b.value.objective, 1e-8);
  EXPECT_TRUE(r.stop == SearchStop::xtol || r.stop == SearchStop::ftol || r.stop == SearchStop::success) << r.message;
  EXPECT_EQ(r.best, best_index(r.history));
}

TEST(Search, AToleranceFreeLocalSearchEndsByRoundoffAndNeverEvaluatesANonFinitePoint) {
  // With no xtol_abs and no ftol_rel, COBYLA shrinks its trust region until
  // its arithmetic breaks down and proposes NaN: the search must end there,
  // keep its best point and never hand the non-finite point to the objective.
  SearchSettings s = local(NLOPT_LN_COBYLA, 20000);
  s.xtol_abs = 0.0;
  s.ftol_rel = 0.0;
  long long non_finite = 0;
  const PointFunction f = [&](const std::vector<double>& v) {
    for (double x : v) non_finite += !std::isfinite(x);
    return bowl(v);
  };
  const SearchResult r = minimize_box(bowl_box(), s, f);
  EXPECT_EQ(non_finite, 0);
  EXPECT_NE(r.stop, SearchStop::failure) << r.message;
  EXPECT_NE(r.stop, SearchStop::max_evaluations) << "the case no longer reaches the breakdown it tests";
  EXPECT_NEAR(r.best_record().values[0], 0.3, 1e-6);
  EXPECT_NEAR(r.best_record().values[1], 0.7, 1e-6);
}

TEST(Search, LogScaleOptimisesTheLogarithm) {
  // Minimum at k = 2 on [1e-3, 1e3]; symmetric in log(k), so the search
  // converges in log space from far away.
  std::vector<double> seen;
  const PointFunction f = [&](const std::vector<double>& v) {
    seen.push_back(v[0]);
    const double d = std::log10(v[0]) - std::log10(2.0);
    return PointValue{d * d, {}, {}};
  };
  const SearchResult r = minimize_box({{"k", 1e-3, 1e3, true, 500.0}}, local(NLOPT_LN_COBYLA), f);
  EXPECT_NEAR(r.best_record().values[0], 2.0, 2e-3);
  for (double k : seen) {
    EXPECT_GE(k, 1e-3);
    EXPECT_LE(k, 1e3);
  }
}

TEST(Search, FixedVariablesAreLeftOutAndKeepTheirValue) {
  long long calls = 0;
  const PointFunction f = [&](const std::vector<double>& v) {
    ++calls;
    EXPECT_EQ(v[1], 3.25);  // fixed: low == high
    PointValue p;
    p.objective = (v[0] - 1) * (v[0] - 1) + (v[2] + 1) * (v[2] + 1);
    return p;
  };
  const std::vector<Variable> vars = {{"a", -4, 4, false, 3.0}, {"fixed", 3.25, 3.25, false, 3.25}, {"b", -4, 4, false, 3.0}};
  const SearchResult r = minimize_box(vars, local(NLOPT_LN_BOBYQA), f);
  EXPECT_EQ(calls, r.evaluations());  // no point evaluated twice
  EXPECT_NEAR(r.best_record().values[0], 1.0, 1e-4);
  EXPECT_NEAR(r.best_record().values[2], -1.0, 1e-4);

  // The NLopt vector has the free variables only: a gradient takes one
  // forward-difference probe per free variable.
  SearchSettings mma = local(NLOPT_LD_MMA, 10);
  const SearchResult g = minimize_box(vars, mma, f);
  ASSERT_GE(g.evaluations(), 4);
  EXPECT_FALSE(g.history[0].gradient_probe);
  EXPECT_TRUE(g.history[1].gradient_probe);
  EXPECT_TRUE(g.history[2].gradient_probe);
  EXPECT_FALSE(g.history[3].gradient_probe);

  // Everything fixed: the initial point is evaluated once.
  const SearchResult all = minimize_box({{"fixed", 2, 2, false, 2}}, local(NLOPT_LN_BOBYQA),
                                        [](const std::vector<double>& v) { return PointValue{v[0], {}, {}}; });
  EXPECT_EQ(all.stop, SearchStop::fixed);
  EXPECT_EQ(all.evaluations(), 1);
}

TEST(Search, TheBudgetIsTheNumberOfEvaluations) {
  const SearchResult r = minimize_box(bowl_box(), local(NLOPT_LN_NELDERMEAD, 7), bowl);
  EXPECT_EQ(r.evaluations(), 7);
  EXPECT_EQ(r.stop, SearchStop::max_evaluations);
  EXPECT_EQ(r.message, "evaluation budget used (7 evaluations)");
  // A global algorithm ignores the start; the budget still holds, with gradients too.
  SearchSettings g = local(NLOPT_GN_CRS2_LM, 25);
  EXPECT_EQ(minimize_box(bowl_box(), g, bowl).evaluations(), 25);
  SearchSettings d = local(NLOPT_LD_MMA, 10);
  const SearchResult rd = minimize_box(bowl_box(), d, bowl);
  EXPECT_EQ(rd.evaluations(), 10);
  EXPECT_TRUE(rd.history[1].gradient_probe);  // x0, then its forward-difference probes
}

TEST(Search, CobylaHonoursAnInequalityConstraint) {
  // min (x - 1)^2 + (y - 1)^2  s.t.  x + y <= 1: optimum (0.5, 0.5).
  const PointFunction f = [](const std::vector<double>& v) {
    PointValue p;
    p.objective = (v[0] - 1) * (v[0] - 1) + (v[1] - 1) * (v[1] - 1);
    p.constraints = {v[0] + v[1] - 1};
    return p;
  };
  const std::vector<Variable> box = {{"x", -2, 2, false, -1.0}, {"y", -2, 2, false, 0.0}};
  for (nlopt_algorithm a : {NLOPT_LN_COBYLA, NLOPT_LD_SLSQP}) {
    SearchSettings s = local(a, 400);
    s.constraints = 1;
    s.gradient_step = 1e-7;  // SLSQP on forward differences is sensitive to the last bits: 1e-6 and 1e-5 stop at feasible non-optimal points without FMA contraction
    const SearchResult r = minimize_box(box, s, f);
    const SearchRecord& b = r.best_record();
    EXPECT_TRUE(b.feasible) << nlopt_algorithm_name(a);
    EXPECT_NEAR(b.values[0], 0.5, 2e-3) << nlopt_algorithm_name(a);
    EXPECT_NEAR(b.values[1], 0.5, 2e-3) << nlopt_algorithm_name(a);
  }
}

TEST(Search, AMarginKeepsCobylaInsideTheConstraint) {
  // COBYLA approaches the boundary from outside: without a margin its best
  // feasible point may stay far from the optimum; with NLopt seeing c + 0.01
  // it converges to x + y = 0.99 from outside, that is between 0.99 and the
  // true bound 1, where our best feasible point is.
  const PointFunction f = [](const std::vector<double>& v) {
    PointValue p;
    p.objective = (v[0] - 1) * (v[0] - 1) + (v[1] - 1) * (v[1] - 1);
    p.constraints = {v[0] + v[1] - 1};
    return p;
  };
  SearchSettings s = local(NLOPT_LN_COBYLA, 400);
  s.constraints = 1;
  s.constraint_margins = {0.01};
  const SearchResult r = minimize_box({{"x", -2, 2, false, 2.0}, {"y", -2, 2, false, 2.0}}, s, f);
  const SearchRecord& b = r.best_record();
  ASSERT_TRUE(b.feasible);
  EXPECT_GE(b.values[0] + b.values[1], 0.99 - 1e-6);
  EXPECT_LE(b.values[0] + b.values[1], 1.0);
  EXPECT_NEAR(b.values[0], b.values[1], 2e-3);
}

TEST(Search, TheBestRecordIsFeasibleFirstThenLowestThenEarliest) {
  std::vector<SearchRecord> h(5);
  h[0].value.objective = 1.0;
  h[0].feasible = false;
  h[0].value.constraints = {0.5};
  h[1].value.objective = 3.0;
  h[2].value.objective = 2.0;
  h[3].value.objective = 2.0;
  h[4].value.objective = -5.0;
  h[4].feasible = false;
  h[4].value.constraints = {0.1};
  EXPECT_EQ(best_index(h), 2);  // feasible beats a lower infeasible one; ties: the earlier
  h[1].feasible = h[2].feasible = h[3].feasible = false;
  h[1].value.constraints = h[2].value.constraints = h[3].value.constraints = {1.0};
  EXPECT_EQ(best_index(h), 4);  // none feasible: the smallest violation
  h[4].value.objective = std::nan("");
  h[4].feasible = true;
  h[4].value.constraints = {};
  EXPECT_EQ(best_index(h), 4);  // the only feasible one, even without a value
}

TEST(Search, TheBestPointIsOursNotNloptsLastPoint) {
  // A deceptive objective: the initial point is the best that the budget
  // allows, every other point is worse; the result must still be the start.
  const PointFunction f = [](const std::vector<double>& v) {
    PointValue p;
    p.objective = (v[0] == 0.5 && v[1] == 0.5) ? -1.0 : std::abs(v[0] - 0.5) + std::abs(v[1] - 0.5);
    return p;
  };
  const SearchResult r = minimize_box({{"x", 0, 1, false, 0.5}, {"y", 0, 1, false, 0.5}}, local(NLOPT_LN_COBYLA, 12), f);
  EXPECT_EQ(r.best, 0);
  EXPECT_EQ(r.best_record().value.objective, -1.0);
}

TEST(Search, AGlobalAlgorithmFindsTheGlobalOfTwoBasins) {
  // A shallow local minimum at x = 0.8 (where the start is) and the global one at x = -0.6.
  const PointFunction f = [](const std::vector<double>& v) {
    const double x = v[0];
    PointValue p;
    p.objective = -0.5 * std::exp(-40 * (x - 0.8) * (x - 0.8)) - 1.0 * std::exp(-40 * (x + 0.6) * (x + 0.6));
    return p;
  };
  const std::vector<Variable> box = {{"x", -1, 1, false, 0.8}};
  EXPECT_NEAR(minimize_box(box, local(NLOPT_LN_BOBYQA, 100), f).best_record().values[0], 0.8, 1e-3);
  EXPECT_NEAR(minimize_box(box, local(NLOPT_GN_DIRECT_L, 100), f).best_record().values[0], -0.6, 1e-3);
}

TEST(Search, ASeedGivesOneHistoryForStochasticAlgorithms) {
  const auto run = [](nlopt_algorithm a, std::uint64_t seed) {
    SearchSettings s = local(a, 60);
    s.seed = seed;
    if (a == NLOPT_G_MLSL || a == NLOPT_G_MLSL_LDS) {
      s.has_local = true;
      s.local_algorithm = NLOPT_LN_BOBYQA;
    }
    return minimize_box(bowl_box(), s, bowl);
  };
  for (nlopt_algorithm a : {NLOPT_GN_ISRES, NLOPT_GN_CRS2_LM, NLOPT_G_MLSL, NLOPT_GN_ESCH}) {
    ASSERT_TRUE(nlopt_is_stochastic(a));
    const SearchResult r1 = run(a, 11), r2 = run(a, 11), r3 = run(a, 12);
    ASSERT_EQ(r1.evaluations(), r2.evaluations()) << nlopt_algorithm_name(a);
    for (std::size_t k = 0; k < r1.history.size(); ++k) EXPECT_EQ(r1.history[k].values, r2.history[k].values);
    bool differs = r1.evaluations() != r3.evaluations();
    for (std::size_t k = 1; !differs && k < r1.history.size(); ++k) differs = r1.history[k].values != r3.history[k].values;
    EXPECT_TRUE(differs) << nlopt_algorithm_name(a) << ": another seed gave the same history";
    EXPECT_EQ(r1.evaluations(), 60) << nlopt_algorithm_name(a);  // MLSL's local searches share the budget
  }
  // MLSL_LDS draws its starts from a Sobol sequence: the seed does not matter.
  ASSERT_FALSE(nlopt_is_stochastic(NLOPT_G_MLSL_LDS));
  const SearchResult l1 = run(NLOPT_G_MLSL_LDS, 11), l2 = run(NLOPT_G_MLSL_LDS, 12);
  ASSERT_EQ(l1.evaluations(), 60);
  for (std::size_t k = 0; k < l1.history.size(); ++k) EXPECT_EQ(l1.history[k].values, l2.history[k].values);
}

TEST(Search, ConcurrentSearchesWithOneSeedAgreeWithASerialOne) {
  // NLopt's generator is thread-local and seeded on the searching thread, so
  // jobs running side by side (the server's workers) do not disturb each other.
  const auto run = [] {
    SearchSettings s = local(NLOPT_GN_ISRES, 80);
    s.seed = 3;
    return minimize_box(bowl_box(), s, bowl);
  };
  const SearchResult serial = run();
  SearchResult a, b;
  std::thread ta([&] { a = run(); }), tb([&] { b = run(); });
  ta.join();
  tb.join();
  ASSERT_EQ(a.evaluations(), serial.evaluations());
  ASSERT_EQ(b.evaluations(), serial.evaluations());
  for (std::size_t k = 0; k < serial.history.size(); ++k) {
    EXPECT_EQ(a.history[k].values, serial.history[k].values);
    EXPECT_EQ(b.history[k].values, serial.history[k].values);
  }
}

TEST(Search, CancellationKeepsTheBestSoFar) {
  std::atomic<bool> cancel{false};
  SearchControl control;
  control.cancel = &cancel;
  control.progress = [&](const SearchProgress& p) {
    if (p.evaluations == 5) cancel = true;
  };
  const SearchResult r = minimize_box(bowl_box(), local(NLOPT_LN_BOBYQA), bowl, control);
  EXPECT_EQ(r.stop, SearchStop::cancelled);
  EXPECT_EQ(r.evaluations(), 5);
  EXPECT_EQ(r.best, best_index(r.history));
  EXPECT_LE(r.best_record().value.objective, r.history[0].value.objective);

  // The objective may notice the cancel itself and throw nlopt::forced_stop:
  // the interrupted evaluation is not recorded.
  long long calls = 0;
  const PointFunction f = [&](const std::vector<double>& v) {
    if (++calls == 4) throw nlopt::forced_stop();
    return bowl(v);
  };
  const SearchResult r2 = minimize_box(bowl_box(), local(NLOPT_LN_COBYLA), f);
  EXPECT_EQ(r2.stop, SearchStop::cancelled);
  EXPECT_EQ(r2.evaluations(), 3);
}

TEST(Search, CancelRightAfterTheStartIsSafeForEveryGlobalAlgorithm) {
  // NLopt 2.7.1's GN_ORIG_DIRECT misbehaves when stopped at its first
  // callback; the engine defers the stop by one callback.
  for (nlopt_algorithm a : {NLOPT_GN_ORIG_DIRECT, NLOPT_GN_ORIG_DIRECT_L, NLOPT_GN_DIRECT_L, NLOPT_GN_CRS2_LM,
                            NLOPT_GN_ISRES, NLOPT_GN_ESCH}) {
    std::atomic<bool> cancel{false};
    SearchControl control;
    control.cancel = &cancel;
    control.progress = [&](const SearchProgress&) { cancel = true; };
    const SearchResult r = minimize_box(bowl_box(), local(a, 50), bowl, control);
    EXPECT_EQ(r.stop, SearchStop::cancelled) << nlopt_algorithm_name(a);
    EXPECT_EQ(r.evaluations(), 1) << nlopt_algorithm_name(a);
  }
}

TEST(Search, AnObjectiveErrorIsRethrown) {
  const PointFunction f = [](const std::vector<double>& v) -> PointValue {
    if (v[0] != 1.5) throw std::runtime_error("plant exploded");
    return bowl(v);
  };
  EXPECT_THROW(
      {
        try {
          minimize_box(bowl_box(), local(NLOPT_LN_BOBYQA), f);
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "plant exploded");
          throw;
        }
      },
      std::runtime_error);
}

TEST(Search, TimeLimit) {
  SearchSettings s = local(NLOPT_GN_DIRECT_L, 0);
  s.max_seconds = 0.05;
  s.xtol_abs = 0;
  const PointFunction slow = [](const std::vector<double>& v) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(5);
    while (std::chrono::steady_clock::now() < until) {
    }
    return bowl(v);
  };
  const SearchResult r = minimize_box(bowl_box(), s, slow);
  EXPECT_EQ(r.stop, SearchStop::max_seconds);
  // Each evaluation takes at least 5 ms of wall time, so 50 ms allow at most
  // about 11; a loaded machine only lowers the count, so no lower bound but 1.
  EXPECT_GE(r.evaluations(), 1);
  EXPECT_LE(r.evaluations(), 12);
}

TEST(Search, SetupErrorsNameTheField) {
  SearchSettings s = local(NLOPT_LN_BOBYQA);
  s.constraints = 1;
  EXPECT_EQ(setup_error(s).path(), "/constraints");

  s = local(NLOPT_GN_DIRECT_L, 0);
  EXPECT_EQ(setup_error(s).path(), "/max_evaluations");

  s = local(NLOPT_AUGLAG);
  EXPECT_EQ(setup_error(s).path(), "/local_algorithm");  // required
  s = local(NLOPT_LN_BOBYQA);
  s.has_local = true;
  EXPECT_EQ(setup_error(s).path(), "/local_algorithm");  // not taken
  s = local(NLOPT_G_MLSL_LDS);
  s.has_local = true;
  s.local_algorithm = NLOPT_GN_DIRECT;
  EXPECT_EQ(setup_error(s).path(), "/local_algorithm");  // not local

  s = local(NLOPT_LD_LBFGS_NOCEDAL);
  const SpecError e = setup_error(s);
  EXPECT_EQ(e.path(), "/algorithm");
  EXPECT_NE(e.message().find("not compiled"), std::string::npos);

  s = local(NLOPT_LN_BOBYQA);
  s.gradient_step = 0;
  EXPECT_EQ(setup_error(s).path(), "/gradient_step");
}

TEST(Search, EveryCompiledAlgorithmPassesTheDryRunOrGivesASpecError) {
  // No crash, no hang, whatever NLopt thinks of the setup.
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    SearchSettings s = local(static_cast<nlopt_algorithm>(a), 50);
    if (a == NLOPT_AUGLAG || a == NLOPT_AUGLAG_EQ || a == NLOPT_G_MLSL || a == NLOPT_G_MLSL_LDS) {
      s.has_local = true;
      s.local_algorithm = NLOPT_LN_COBYLA;
    }
    try {
      check_search_setup(s, 2);
    } catch (const SpecError& e) {
      EXPECT_FALSE(e.path().empty()) << nlopt_algorithm_name(s.algorithm);
    }
  }
}

}  // namespace
}  // namespace ftclab

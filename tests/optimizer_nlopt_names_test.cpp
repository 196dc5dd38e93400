// NLopt algorithm names and properties, checked against NLopt itself.
#include "optimizer/nlopt_names.hpp"

#include <gtest/gtest.h>

namespace ftclab {
namespace {

double zero(unsigned, const double*, double*, void*) { return 0.0; }

TEST(NloptNames, EveryNameRoundTripsAndThePrefixIsAccepted) {
  const std::vector<std::string> names = nlopt_algorithm_names();
  ASSERT_EQ(names.size(), static_cast<std::size_t>(NLOPT_NUM_ALGORITHMS));
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    nlopt_algorithm got{};
    ASSERT_TRUE(nlopt_algorithm_by_name(names[a], got)) << names[a];
    EXPECT_EQ(got, a);
    ASSERT_TRUE(nlopt_algorithm_by_name("NLOPT_" + names[a], got));
    EXPECT_EQ(got, a);
  }
  nlopt_algorithm got{};
  EXPECT_FALSE(nlopt_algorithm_by_name("LN_BOBYQ", got));
  EXPECT_FALSE(nlopt_algorithm_by_name("ln_bobyqa", got));
  EXPECT_FALSE(nlopt_algorithm_by_name("", got));
  EXPECT_EQ(nlopt_name(NLOPT_LN_BOBYQA), "LN_BOBYQA");
  EXPECT_EQ(nlopt_name(NLOPT_G_MLSL_LDS), "G_MLSL_LDS");
}

TEST(NloptNames, TheConstraintListIsWhatNloptAccepts) {
  // nlopt_add_inequality_constraint refuses algorithms without constraint support.
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const auto alg = static_cast<nlopt_algorithm>(a);
    if (!nlopt_algorithm_compiled(alg)) continue;
    nlopt_opt o = nlopt_create(alg, 2);
    ASSERT_NE(o, nullptr);
    const bool accepted = nlopt_add_inequality_constraint(o, zero, nullptr, 0.0) == NLOPT_SUCCESS;
    nlopt_destroy(o);
    EXPECT_EQ(nlopt_accepts_inequality_constraints(alg), accepted) << nlopt_name(alg);
  }
}

TEST(NloptNames, Properties) {
  EXPECT_TRUE(nlopt_is_global(NLOPT_GN_DIRECT_L));
  EXPECT_TRUE(nlopt_is_global(NLOPT_G_MLSL_LDS));
  EXPECT_FALSE(nlopt_is_global(NLOPT_LN_BOBYQA));
  EXPECT_TRUE(nlopt_uses_gradient(NLOPT_LD_MMA));
  EXPECT_FALSE(nlopt_uses_gradient(NLOPT_LN_COBYLA));
  EXPECT_TRUE(nlopt_requires_local(NLOPT_G_MLSL_LDS));
  EXPECT_TRUE(nlopt_accepts_local(NLOPT_GN_MLSL));
  EXPECT_FALSE(nlopt_requires_local(NLOPT_GN_MLSL));
  EXPECT_FALSE(nlopt_accepts_local(NLOPT_LN_BOBYQA));
  EXPECT_TRUE(nlopt_is_stochastic(NLOPT_GN_ISRES));
  EXPECT_FALSE(nlopt_is_stochastic(NLOPT_GN_DIRECT_L));
  EXPECT_FALSE(nlopt_algorithm_compiled(NLOPT_LD_LBFGS_NOCEDAL));  // never built by NLopt 2.7
  EXPECT_TRUE(nlopt_algorithm_compiled(NLOPT_LN_BOBYQA));
  EXPECT_EQ(nlopt_result_name(NLOPT_XTOL_REACHED), "NLOPT_XTOL_REACHED");
  EXPECT_EQ(nlopt_result_name(NLOPT_FORCED_STOP), "NLOPT_FORCED_STOP");
}

}  // namespace
}  // namespace ftclab

// Nonsingular fast terminal sliding mode control:
//   s   = e + (1/alpha) sig(e)^a + (1/phi) sig(edot)^b
//   tau = M_hat [qdd_d - (phi/b) sig(edot)^(2-b) (1 + (a/alpha)|e|^(a-1))
//                - sigma1 sig(s)^c1 - sigma2 sig(s)^c2] + C_hat qdot_r
#include <cmath>

#include "core/controllers/registry.hpp"

namespace ftclab {
namespace {

// x^p for x >= 0, exact and cheap for the exponents gains usually take.
double power(double x, double p) {
  if (p == 1.0) return x;
  if (p == 2.0) return x * x;
  if (p == 0.5) return std::sqrt(x);
  return std::pow(x, p);
}

template <int N>
class Ntsmc final : public Controller<N> {
 public:
  using D = Dims<N>;
  Ntsmc(const ControllerParams& p, int)
      : alpha_(p.gain("alpha")[0]), phi_(p.gain("phi")[0]), sigma1_(p.gain("sigma1")[0]),
        sigma2_(p.gain("sigma2")[0]), a_(p.gain("a")[0]), b_(p.gain("b")[0]), c1_(p.gain("c1")[0]),
        c2_(p.gain("c2")[0]) {}
  int state_size() const override { return 0; }
  std::vector<std::string> state_names() const override { return {}; }
  void initial_state(ControllerState& x) const override { x.resize(0); }

  void compute(const ControlInput<N>& in, const ControllerState&, typename D::VecN& tau,
               ControllerState&) const override {
    const int n = static_cast<int>(in.qr.size());
    typename D::VecN v;
    v.resize(n);
    // Powers shared between terms (|e|^a = |e| |e|^(a-1), |de|^(2-b) = |de| / |de|^(b-1),
    // |s|^c = exp(c log|s|)): 2 pow, 1 log and 2 exp per joint instead of 6 pow.
    for (int i = 0; i < n; ++i) {
      const double e = in.qr[i] - in.qd[i];
      const double de = in.dqr[i] - in.dqd[i];
      const double abs_e = std::abs(e), abs_de = std::abs(de);
      const double e_pow_a1 = power(abs_e, a_ - 1.0);  // a > 1: 0 at e = 0
      const double de_pow_b = power(abs_de, b_);
      const double de_pow_2b = de_pow_b > 0.0 ? (abs_de / de_pow_b) * abs_de : power(abs_de, 2.0 - b_);
      const double s = e + sgn(e) * abs_e * e_pow_a1 / alpha_ + sgn(de) * de_pow_b / phi_;
      const double equivalent = (phi_ / b_) * sgn(de) * de_pow_2b * (1.0 + (a_ / alpha_) * e_pow_a1);
      double reaching = 0.0;
      if (s != 0.0) {
        const double log_s = std::log(std::abs(s));
        reaching = sgn(s) * (sigma1_ * std::exp(c1_ * log_s) + sigma2_ * std::exp(c2_ * log_s));
      }
      v[i] = in.ddqd[i] - equivalent - reaching;
    }
    tau.noalias() = in.M * v;
    tau.noalias() += in.C * in.dqr;
  }

 private:
  double alpha_, phi_, sigma1_, sigma2_, a_, b_, c1_, c2_;
};

}  // namespace

ControllerDescription ntsmc_controller() {
  const GainRange positive{0.0, INFINITY, true, false};
  ControllerDescription d;
  d.name = "ntsmc";
  d.description = "nonsingular fast terminal sliding mode control on the nominal model";
  d.gains = {
      {"alpha", "weight 1/alpha of sig(e)^a in s", GainKind::scalar, 1.8, positive, true},
      {"phi", "weight 1/phi of sig(edot)^b in s", GainKind::scalar, 3.0, positive, true},
      {"sigma1", "reaching gain on sig(s)^c1", GainKind::scalar, 2.0, positive, true},
      {"sigma2", "reaching gain on sig(s)^c2", GainKind::scalar, 3.0, positive, true},
      {"a", "exponent of e in s", GainKind::scalar, 2.0, {1.0, INFINITY, true, false}, false},
      {"b", "exponent of edot in s", GainKind::scalar, 5.0 / 3.0, {1.0, 2.0, true, true}, false},
      {"c1", "fast reaching exponent", GainKind::scalar, 1.1, positive, false},
      {"c2", "slow reaching exponent", GainKind::scalar, 0.1, positive, false},
  };
  d.law = law_factories<Ntsmc>();
  return d;
}

}  // namespace ftclab

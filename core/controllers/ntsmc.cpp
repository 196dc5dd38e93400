#include "core/controllers/ntsmc.hpp"

#include <cmath>

namespace ftclab {
namespace {

// x^p for x >= 0, exact and cheap for the exponents gains usually take.
double power(double x, double p) {
  if (p == 1.0) return x;
  if (p == 2.0) return x * x;
  if (p == 0.5) return std::sqrt(x);
  return std::pow(x, p);
}

}  // namespace

template <int N>
void NtsmcController<N>::compute(const ControlInput<N>& in, const typename D::VecX&, typename D::VecN& tau,
                                 typename D::VecX& xdot) const {
  const int n = static_cast<int>(in.qr.size());
  typename D::VecN v;
  v.resize(n);
  // Powers shared between terms (|e|^a = |e| |e|^(a-1), |de|^(2-b) = |de| / |de|^(b-1),
  // |s|^c = exp(c log|s|)): 2 pow, 1 log and 2 exp per joint instead of 6 pow.
  for (int i = 0; i < n; ++i) {
    const double e = in.qr[i] - in.qd[i];
    const double de = in.dqr[i] - in.dqd[i];
    const double abs_e = std::abs(e), abs_de = std::abs(de);
    const double e_pow_a1 = power(abs_e, g_.a - 1.0);  // a > 1: 0 at e = 0
    const double de_pow_b = power(abs_de, g_.b);
    const double de_pow_2b = de_pow_b > 0.0 ? (abs_de / de_pow_b) * abs_de : power(abs_de, 2.0 - g_.b);
    const double s = e + sgn(e) * abs_e * e_pow_a1 / g_.alpha + sgn(de) * de_pow_b / g_.phi;
    const double equivalent = (g_.phi / g_.b) * sgn(de) * de_pow_2b * (1.0 + (g_.a / g_.alpha) * e_pow_a1);
    double reaching = 0.0;
    if (s != 0.0) {
      const double log_s = std::log(std::abs(s));
      reaching = sgn(s) * (g_.sigma1 * std::exp(g_.c1 * log_s) + g_.sigma2 * std::exp(g_.c2 * log_s));
    }
    v[i] = in.ddqd[i] - equivalent - reaching;
  }
  tau.noalias() = in.M * v;
  tau.noalias() += in.C * in.dqr;
  xdot.resize(0);
}

FTCLAB_INSTANTIATE_FOR_LINKS(NtsmcController)

}  // namespace ftclab

#include "core/faults/actuator_faults.hpp"

#include <algorithm>
#include <cmath>

namespace ftclab {

FaultSchedule::FaultSchedule(const std::vector<FaultEvent>& events, int n) : by_actuator_(n) {
  for (const FaultEvent& e : events) by_actuator_.at(e.actuator).push_back(Event{e});
  for (auto& list : by_actuator_) {
    std::stable_sort(list.begin(), list.end(), [](const Event& a, const Event& b) { return a.e.start < b.e.start; });
    for (std::size_t k = 1; k < list.size(); ++k) law(list[k - 1], list[k].e.start, list[k].from_rho, list[k].from_bias);
  }
}

void FaultSchedule::law(const Event& ev, double t, double& rho, double& bias) {
  const FaultEvent& e = ev.e;
  switch (e.kind) {
    case FaultKind::step:
      rho = e.effectiveness;
      bias = e.bias;
      return;
    case FaultKind::ramp: {
      const double f = e.duration > 0.0 ? std::min(1.0, (t - e.start) / e.duration) : 1.0;
      rho = ev.from_rho + f * (e.effectiveness - ev.from_rho);
      bias = ev.from_bias + f * (e.bias - ev.from_bias);
      return;
    }
    case FaultKind::intermittent: {
      const bool faulty = std::fmod(t - e.start, e.period) < e.duty * e.period;
      rho = faulty ? e.effectiveness : 1.0;
      bias = faulty ? e.bias : 0.0;
      return;
    }
  }
}

void FaultSchedule::at(int i, double t, double& rho, double& bias) const {
  const auto& list = by_actuator_[i];
  // Last event started at or before t; lists hold a handful of events.
  const Event* active = nullptr;
  for (const Event& ev : list) {
    if (ev.e.start > t) break;
    active = &ev;
  }
  if (active == nullptr) {
    rho = 1.0;
    bias = 0.0;
    return;
  }
  law(*active, t, rho, bias);
}

}  // namespace ftclab

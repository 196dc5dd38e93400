#include "core/faults/actuator_faults.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ftclab {

FaultSchedule::FaultSchedule(const std::vector<FaultEvent>& events, int n) : by_actuator_(n) {
  for (const FaultEvent& e : events) by_actuator_.at(e.actuator).push_back(Event{e});
  for (auto& list : by_actuator_) {
    std::stable_sort(list.begin(), list.end(), [](const Event& a, const Event& b) { return a.e.start < b.e.start; });
    for (std::size_t k = 1; k < list.size(); ++k) {
      const double s = list[k].e.start;
      law(list[k - 1], s, s, list[k].from_rho, list[k].from_bias);
    }
  }
}

void FaultSchedule::law(const Event& ev, double t, double piece, double& rho, double& bias) {
  const FaultEvent& e = ev.e;
  switch (e.kind) {
    case FaultKind::step:
      rho = e.effectiveness;
      bias = e.bias;
      return;
    case FaultKind::ramp: {
      // On the ramp's own piece the line is continued to t; after it, its end value.
      const bool ramping = e.duration > 0.0 && piece < e.start + e.duration;
      const double f = ramping ? std::clamp((t - e.start) / e.duration, 0.0, 1.0) : 1.0;
      rho = ev.from_rho + f * (e.effectiveness - ev.from_rho);
      bias = ev.from_bias + f * (e.bias - ev.from_bias);
      return;
    }
    case FaultKind::intermittent: {
      const bool faulty = std::fmod(piece - e.start, e.period) < e.duty * e.period;
      rho = faulty ? e.effectiveness : 1.0;
      bias = faulty ? e.bias : 0.0;
      return;
    }
  }
}

const FaultSchedule::Event* FaultSchedule::active(int i, double piece) const {
  // Lists hold a handful of events.
  const Event* last = nullptr;
  for (const Event& ev : by_actuator_[i]) {
    if (ev.e.start > piece) break;
    last = &ev;
  }
  return last;
}

void FaultSchedule::at(int i, double t, double piece, double& rho, double& bias) const {
  const Event* ev = active(i, piece);
  if (ev == nullptr) {
    rho = 1.0;
    bias = 0.0;
    return;
  }
  law(*ev, t, piece, rho, bias);
}

double FaultSchedule::steady_until(double piece) const {
  // A step, an intermittent fault between its edges and a finished ramp are
  // constant on their piece (law() reads t only while a ramp is under way).
  for (int i = 0; i < static_cast<int>(by_actuator_.size()); ++i) {
    const Event* ev = active(i, piece);
    if (ev != nullptr && ev->e.kind == FaultKind::ramp && ev->e.duration > 0.0 && piece < ev->e.start + ev->e.duration)
      return piece;
  }
  return next_event_after(piece);
}

// The first edge of e's own law strictly after t (its start included).
double FaultSchedule::next_edge(const FaultEvent& e, double t) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  if (e.start > t) return e.start;
  switch (e.kind) {
    case FaultKind::step:
      return kNone;
    case FaultKind::ramp:
      return e.duration > 0.0 && e.start + e.duration > t ? e.start + e.duration : kNone;
    case FaultKind::intermittent: {
      if (e.duty >= 1.0) return kNone;  // faulty throughout: no edge after the start
      // Edges at start + m period and start + (m + duty) period, m = 0, 1, ...
      const double m = std::floor((t - e.start) / e.period);
      for (double k = std::max(0.0, m - 1.0); k <= m + 2.0; k += 1.0) {
        const double on = e.start + k * e.period, off = on + e.duty * e.period;
        if (on > t) return on;
        if (off > t) return off;
      }
      return kNone;
    }
  }
  return kNone;
}

double FaultSchedule::next_event_after(double t) const {
  double next = std::numeric_limits<double>::infinity();
  for (const auto& list : by_actuator_)
    for (std::size_t k = 0; k < list.size(); ++k) {
      const double edge = next_edge(list[k].e, t);
      // An event's edges end where the next event on its actuator starts.
      if (k + 1 < list.size() && edge >= list[k + 1].e.start) continue;
      next = std::min(next, edge);
    }
  return next;
}

}  // namespace ftclab

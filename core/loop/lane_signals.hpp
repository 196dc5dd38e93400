// The reference and the disturbance (reference.hpp, disturbance.hpp) of
// every lane of a batch, on the lane type T: each lane's constants in rows
// ([joint][lane]), each lane at a time of its own. For wave i of a bank,
//   s = sin(w t + p) = sin(w t) cos p + cos(w t) sin p,  c = cos(w t) cos p - sin(w t) sin p,
//   q_d = a s + offset,  q_d' = (a w) c,  q_d'' = (-a w w) s,  d = a s,
// with sin(w t), cos(w t) once per run of equal frequencies. A lone run is
// T = double: a lane gives the same bits alone and next to any other.
#pragma once

#include <bit>
#include <cstdint>

#include "core/loop/lane_block.hpp"
#include "core/model/max_links.hpp"
#include "core/simd/lane_ops.hpp"

namespace ftclab {

// One bank of sinusoids a_i sin(w_i t + p_i) per lane.
struct LaneWaveRows {
  alignas(64) double sincos_w[kMaxLinks][kBatchLanes];  // SinusoidBank::sincos_frequency
  alignas(64) double cos_p[kMaxLinks][kBatchLanes];
  alignas(64) double sin_p[kMaxLinks][kBatchLanes];
  // Wave i takes wave i - 1's sin and cos of w t in every lane (the same bits of w): computed once for both.
  bool reuses_previous[kMaxLinks];

  // Lane `lane` of a SinusoidBank.
  template <class Bank>
  void set(int lane, const Bank& bank) {
    for (int i = 0; i < bank.size(); ++i) {
      sincos_w[i][lane] = bank.sincos_frequency(i);
      cos_p[i][lane] = bank.cos_phase(i);
      sin_p[i][lane] = bank.sin_phase(i);
    }
  }
};

// The constants of every lane's reference and disturbance.
struct LaneSignalRows {
  LaneWaveRows reference, disturbance;
  alignas(64) double qd_a[kMaxLinks][kBatchLanes];       // a
  alignas(64) double qd_offset[kMaxLinks][kBatchLanes];  // offset
  alignas(64) double dqd_aw[kMaxLinks][kBatchLanes];     // a w
  alignas(64) double ddqd_aww[kMaxLinks][kBatchLanes];   // -a w w
  alignas(64) double d_a[kMaxLinks][kBatchLanes];        // the disturbance's a

  // Lane `lane` of n joints: a Reference and a Disturbance.
  template <class Reference, class Disturbance>
  void set(int lane, int n, const Reference& r, const Disturbance& d) {
    const auto& rw = r.wave();
    const auto& dw = d.wave();
    reference.set(lane, rw);
    disturbance.set(lane, dw);
    for (int i = 0; i < n; ++i) {
      // The products of SinusoidBank::apply, left to right.
      qd_a[i][lane] = rw.amplitude(i);
      qd_offset[i][lane] = r.offset(i);
      dqd_aw[i][lane] = rw.amplitude(i) * rw.frequency(i);
      ddqd_aww[i][lane] = -rw.amplitude(i) * rw.frequency(i) * rw.frequency(i);
      d_a[i][lane] = dw.amplitude(i);
    }
  }
  // Every lane's sincos frequencies are lane 0's (the same bits): at a time
  // common to all lanes, one sin and cos of w t serves every lane (lane_signals_shared).
  bool uniform = false;

  // After every lane of 0 .. lanes - 1 is set: where one sin and cos serves two waves, or every lane.
  void share(int n, int lanes) {
    const auto same = [](double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); };
    uniform = true;
    for (LaneWaveRows* w : {&reference, &disturbance}) {
      w->reuses_previous[0] = false;
      for (int i = 0; i < n; ++i) {
        bool reuses = i > 0;
        for (int l = 0; l < lanes; ++l) {
          reuses = reuses && same(w->sincos_w[i][l], w->sincos_w[i - 1][l]);
          uniform = uniform && same(w->sincos_w[i][l], w->sincos_w[i][0]);
        }
        w->reuses_previous[i] = reuses;
      }
    }
  }
  // Copies lane `from`'s constants to lane `to` (lanes beyond a batch).
  void copy_lane(int from, int to) {
    for (auto* rows : {reference.sincos_w, reference.cos_p, reference.sin_p, disturbance.sincos_w, disturbance.cos_p,
                       disturbance.sin_p, qd_a, qd_offset, dqd_aw, ddqd_aww, d_a})
      for (int i = 0; i < kMaxLinks; ++i) rows[i][to] = rows[i][from];
  }
};

// Where the signals go: rows of kBatchLanes doubles (a LaneBlock's Signals).
struct LaneSignalsOut {
  double* t;
  double (*qd)[kBatchLanes];
  double (*dqd)[kBatchLanes];
  double (*ddqd)[kBatchLanes];
  double (*disturbance)[kBatchLanes];
};

namespace lanes {

// sin(w t + p) and cos(w t + p) of wave i of one chunk from sw = sin(w t), cw = cos(w t).
template <class T>
FTCLAB_LANE_INLINE void shift_phase(const LaneWaveRows& w, int i, int lane, const T& sw, const T& cw, T& s, T& c) {
  using L = Lanes<T>;
  const T cos_p = L::load(w.cos_p[i] + lane), sin_p = L::load(w.sin_p[i] + lane);
  s = sw * cos_p + cw * sin_p;
  c = cw * cos_p - sw * sin_p;
}

// The same, from the sin and cos
// of w t (sw, cw: computed here unless the wave reuses the previous one's).
template <class T>
FTCLAB_LANE_INLINE void lane_wave(const LaneWaveRows& w, int i, int lane, const T& t, T& sw, T& cw, T& s, T& c) {
  using L = Lanes<T>;
  if (i == 0 || !w.reuses_previous[i]) sincos(L::load(w.sincos_w[i] + lane) * t, sw, cw);
  shift_phase(w, i, lane, sw, cw, s, c);
}

// Reference wave i of one chunk from s = sin(w t + p), c = cos(w t + p): q_d and its derivatives.
template <class T>
FTCLAB_LANE_INLINE void store_reference(const LaneSignalRows& r, int i, int lane, const T& s, const T& c,
                                        const LaneSignalsOut& out) {
  using L = Lanes<T>;
  L::store(L::load(r.qd_a[i] + lane) * s + L::load(r.qd_offset[i] + lane), out.qd[i] + lane);
  L::store(L::load(r.dqd_aw[i] + lane) * c, out.dqd[i] + lane);
  L::store(L::load(r.ddqd_aww[i] + lane) * s, out.ddqd[i] + lane);
}

// Disturbance wave i of one chunk from s = sin(w t + p).
template <class T>
FTCLAB_LANE_INLINE void store_disturbance(const LaneSignalRows& r, int i, int lane, const T& s, const LaneSignalsOut& out) {
  using L = Lanes<T>;
  L::store(L::load(r.d_a[i] + lane) * s, out.disturbance[i] + lane);
}

// The signals of lanes 0 .. lanes - 1 (a multiple of T's width), each at its
// time t[lane], into `out`: q_d, its two derivatives and the disturbance.
template <class T>
void lane_signals(const LaneSignalRows& r, int n, int lanes, const double* t, const LaneSignalsOut& out) {
  using L = Lanes<T>;
  for (int lane = 0; lane < lanes; lane += L::width) {
    const T tl = L::load(t + lane);
    L::store(tl, out.t + lane);
    T sw = T(0.0), cw = T(1.0), s, c;
    for (int i = 0; i < n; ++i) {
      lane_wave(r.reference, i, lane, tl, sw, cw, s, c);
      store_reference(r, i, lane, s, c, out);
    }
    for (int i = 0; i < n; ++i) {
      lane_wave(r.disturbance, i, lane, tl, sw, cw, s, c);
      store_disturbance(r, i, lane, s, out);
    }
  }
}

// The most times lane_signals_shared evaluates in one call.
inline constexpr int kSharedSignalTimes = 2;

// lane_signals for lanes that all share the times t[0 .. count - 1] and, with
// LaneSignalRows::uniform, their sincos frequencies: the sin and cos of each
// distinct w t once, packed into the lanes of T, then every lane's signals
// from them (the same bits: the same arguments, the same operations after).
template <class T>
void lane_signals_shared(const LaneSignalRows& r, int n, int lanes, const double* t, int count,
                         const LaneSignalsOut* out) {
  using L = Lanes<T>;
  constexpr int kMaxArgs = kSharedSignalTimes * 2 * kMaxLinks;
  alignas(64) double x[kMaxArgs + 8], sx[kMaxArgs + 8], cx[kMaxArgs + 8];
  int at[kSharedSignalTimes][2][kMaxLinks];  // where time k, bank b, wave i finds its sin and cos
  const LaneWaveRows* banks[2] = {&r.reference, &r.disturbance};
  int m = 0;
  for (int k = 0; k < count; ++k)
    for (int b = 0; b < 2; ++b)
      for (int i = 0; i < n; ++i) {
        if (i == 0 || !banks[b]->reuses_previous[i]) x[m++] = banks[b]->sincos_w[i][0] * t[k];
        at[k][b][i] = m - 1;
      }
  for (int j = m; j % L::width != 0; ++j) x[j] = 0.0;
  for (int j = 0; j < m; j += L::width) {
    T s, c;
    sincos(L::load(x + j), s, c);
    L::store(s, sx + j);
    L::store(c, cx + j);
  }
  for (int k = 0; k < count; ++k) {
    const LaneSignalsOut& o = out[k];
    for (int lane = 0; lane < lanes; lane += L::width) {
      L::store(T(t[k]), o.t + lane);
      const auto wave = [&](int b, int i, T& s, T& c) {
        shift_phase(*banks[b], i, lane, T(sx[at[k][b][i]]), T(cx[at[k][b][i]]), s, c);
      };
      T s, c;
      for (int i = 0; i < n; ++i) {
        wave(0, i, s, c);
        store_reference(r, i, lane, s, c, o);
      }
      for (int i = 0; i < n; ++i) {
        wave(1, i, s, c);
        store_disturbance(r, i, lane, s, o);
      }
    }
  }
}

}  // namespace lanes
}  // namespace ftclab

/* Adaptive boundary-layer sliding-mode control, an ftclab controller plugin
 * (docs/plugins.md walks through writing it).
 *
 * With the tracking error e = q - q_d and the sliding variable
 *   s = de + lambda e,
 * the law follows Slotine and Li's reference-velocity form on the nominal
 * model (M_hat, C_hat), adds damping on s, and a switching term smoothed in a
 * boundary layer of width phi whose gain eta is adapted online:
 *   dq_r  = dq_d - lambda e,   ddq_r = ddq_d - lambda de
 *   tau   = M_hat ddq_r + C_hat dq_r - kd s - eta sat(s / phi)
 *   deta  = gamma * sum_i max(|s_i| - phi, 0),   eta(0) = eta0.
 * eta grows only while some s_i is outside the boundary layer, so it stops
 * once tracking is inside it (no drift from chattering inside the layer).
 * A loss of actuator effectiveness scales tau down; the adapted eta makes up
 * for it without knowing the fault.
 *
 * One state (eta). compute() keeps nothing between calls, so it is reentrant. */
#include <math.h>

#include "ftclab/controller_plugin.h"

enum { LAMBDA, KD, ETA0, GAMMA, PHI, GAIN_COUNT };

static const ftclab_gain_info gains[GAIN_COUNT] = {
    /* name     default  low    high      log_scale */
    {"lambda", 3.0, 1e-6, INFINITY, 1}, /* sliding-surface slope [1/s] */
    {"kd", 30.0, 0.0, INFINITY, 1},     /* damping on s [N m s/rad] */
    {"eta0", 1.0, 0.0, INFINITY, 0},    /* initial switching gain [N m] */
    {"gamma", 20.0, 0.0, INFINITY, 1},  /* adaptation rate of eta [N m s/rad per s] */
    {"phi", 0.01, 1e-9, INFINITY, 1},   /* boundary-layer width [rad/s] */
};

static int state_size(int n, const double *g) {
  (void)n;
  (void)g;
  return 1;
}

static void initial_state(int n, const double *g, double *x) {
  (void)n;
  x[0] = g[ETA0];
}

static double sat(double v) { return v > 1.0 ? 1.0 : (v < -1.0 ? -1.0 : v); }

static int compute(const ftclab_control_input *in, const double *g, double *tau, double *xdot) {
  const int n = in->n;
  const double lambda = g[LAMBDA], phi = g[PHI], eta = in->x[0];
  double outside = 0.0;
  for (int i = 0; i < n; ++i) {
    /* tau_i = sum_j M_ij ddq_r,j + C_ij dq_r,j, with the references formed on the fly (no arrays) */
    double model = 0.0;
    for (int j = 0; j < n; ++j) {
      const double e = in->q[j] - in->qd[j], de = in->dq[j] - in->dqd[j];
      model += in->M[i * n + j] * (in->ddqd[j] - lambda * de) + in->C[i * n + j] * (in->dqd[j] - lambda * e);
    }
    const double s = (in->dq[i] - in->dqd[i]) + lambda * (in->q[i] - in->qd[i]);
    tau[i] = model - g[KD] * s - eta * sat(s / phi);
    if (fabs(s) > phi) outside += fabs(s) - phi;
  }
  xdot[0] = g[GAMMA] * outside;
  return 0;
}

static const ftclab_controller controllers[] = {
    {FTCLAB_CONTROLLER_ABI_VERSION, "adaptive_smc",
     "boundary-layer sliding mode on the nominal model, switching gain adapted online", GAIN_COUNT, gains,
     state_size, initial_state, compute},
};

const ftclab_controller *ftclab_controllers(int *count) {
  *count = (int)(sizeof controllers / sizeof controllers[0]);
  return controllers;
}

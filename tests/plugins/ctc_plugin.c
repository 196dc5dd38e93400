/* Computed torque control through the plugin ABI, written from the equation
 *   tau = M (qdd_d - kv edot - kp e) + C qdot
 * so that a test can compare it with the built-in ctc law to 1e-12. Built with
 * -D flags into the bad plugins of the loader tests as well (BAD_*). */
#include <math.h>
#include <stddef.h>

#include "ftclab/controller_plugin.h"

/* Some BAD_* variants leave a function or the table unreferenced. */
#define MAYBE_UNUSED __attribute__((unused))

static int no_state(int n, const double *gains) {
  (void)n;
  (void)gains;
  return 0;
}

static void no_initial_state(int n, const double *gains, double *x) {
  (void)n;
  (void)gains;
  (void)x;
}

MAYBE_UNUSED static int ctc_compute(const ftclab_control_input *in, const double *gains, double *tau, double *xdot) {
  (void)xdot;
  const int n = in->n;
  const double kv = gains[0], kp = gains[1];
  for (int i = 0; i < n; ++i) {
    double mv = 0.0, cq = 0.0;
    for (int j = 0; j < n; ++j) {
      const double v = in->ddqd[j] - kv * (in->dq[j] - in->dqd[j]) - kp * (in->q[j] - in->qd[j]);
      mv += in->M[i * n + j] * v;
      cq += in->C[i * n + j] * in->dq[j];
    }
    tau[i] = mv + cq;
  }
  /* A non-finite torque, for the divergence reason: kv = 666 makes joint 1's NaN from t = 0.25 s. */
  if (kv == 666.0 && in->t >= 0.25) tau[1] = NAN;
  /* A failing law, for the per-sample error test: kp = 123 makes compute fail. */
  return kp == 123.0 ? 42 : 0;
}

/* Integral action: x_i = integral of e_i, tau = -kp e - kd edot - ki x. */
static int pid_state(int n, const double *gains) {
  /* An absurd state count, for the bound test: ki = 7777 asks for 2^30 states. */
#ifdef BAD_STATE_SIZE
  /* ... and with the default gains from 3 joints on, refused at load. */
  if (n >= 3) return -1;
#endif
  return gains[2] == 7777.0 ? 1 << 30 : n;
}

static int pid_compute(const ftclab_control_input *in, const double *gains, double *tau, double *xdot) {
  for (int i = 0; i < in->n; ++i) {
    const double e = in->q[i] - in->qd[i];
    tau[i] = -gains[0] * e - gains[1] * (in->dq[i] - in->dqd[i]) - gains[2] * in->x[i];
    /* A non-finite state, for the divergence reason: kd = 555 makes x1's rate infinite from t = 0.25 s. */
    xdot[i] = gains[1] == 555.0 && in->t >= 0.25 && i == 1 ? INFINITY : e;
  }
  return 0;
}

static const ftclab_gain_info ctc_gains[] = {
    {"kv", 0.28, 0.0, INFINITY, 1},
#ifdef BAD_GAIN_RANGE
    {"kp", 0.4, 1.0, 0.5, 1},
#elif defined(BAD_GAIN_DEFAULT)
    {"kp", -0.4, 0.0, INFINITY, 1},
#else
    {"kp", 0.4, 0.0, INFINITY, 1},
#endif
};

static const ftclab_gain_info pid_gains[] = {
    {"kp", 1000.0, 0.0, INFINITY, 1},
#ifdef BAD_GAIN_DUPLICATE
    {"kp", 60.0, 0.0, INFINITY, 1},
#elif defined(BAD_GAIN_NULL_NAME)
    {NULL, 60.0, 0.0, INFINITY, 1},
#elif defined(BAD_GAIN_NAN_DEFAULT)
    {"kd", NAN, 0.0, INFINITY, 1},
#elif defined(BAD_GAIN_NAN_RANGE)
    {"kd", 60.0, 0.0, NAN, 1},
#else
    {"kd", 60.0, 0.0, INFINITY, 1},
#endif
    {"ki", 100.0, 0.0, INFINITY, 0}};

#ifdef BAD_GAIN_COUNT
#define PID_GAIN_COUNT -3
#else
#define PID_GAIN_COUNT 3
#endif

MAYBE_UNUSED static const ftclab_controller controllers[] = {
    {
#ifdef BAD_ABI
        99,
#else
        FTCLAB_CONTROLLER_ABI_VERSION,
#endif
#ifdef BAD_NAME_CLASH
        "ctc",
#elif defined(BAD_NAME_CHARS)
        "plugin/ctc",
#elif defined(HIDDEN_VISIBILITY)
        "hidden_ctc",
#else
        "plugin_ctc",
#endif
        "computed torque control through the plugin ABI", 2, ctc_gains, no_state, no_initial_state,
#ifdef BAD_NULL_COMPUTE
        NULL,
#else
        ctc_compute,
#endif
    },
#ifdef HIDDEN_VISIBILITY
    {FTCLAB_CONTROLLER_ABI_VERSION, "hidden_pid", "PD plus integral action, one state per joint", 3, pid_gains,
     pid_state, no_initial_state, pid_compute},
#else
    {FTCLAB_CONTROLLER_ABI_VERSION, "plugin_pid", "PD plus integral action, one state per joint", PID_GAIN_COUNT, pid_gains,
     pid_state, no_initial_state, pid_compute},
#endif
};

#ifndef BAD_NO_SYMBOL
const ftclab_controller *ftclab_controllers(int *count) {
  *count = 2;
  return controllers;
}
#endif

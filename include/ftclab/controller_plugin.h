/* ftclab controller plugin ABI, version 1 (docs/plugins.md).
 *
 * A plugin is a shared library exporting one symbol, ftclab_controllers(),
 * that returns its controllers. ftclab loads it with `--plugin PATH` and
 * registers every controller beside the built-in laws: campaigns, tuning,
 * falsification and the service then treat it as one of their own.
 *
 * Plain C, usable from C++, Rust, Fortran or generated code. Plugins are
 * trusted code running inside the ftclab process. compute() must be
 * reentrant: it is called from several threads at once, each run with its
 * own state. Matrices are row-major, n*n. */
#ifndef FTCLAB_CONTROLLER_PLUGIN_H
#define FTCLAB_CONTROLLER_PLUGIN_H

#ifdef __cplusplus
extern "C" {
#endif

#define FTCLAB_CONTROLLER_ABI_VERSION 1

typedef struct {
  double t;                                    /* time [s] */
  int n;                                       /* joints */
  const double *q, *dq;                        /* measured joint angles [rad], rates [rad/s], n each */
  const double *qd, *dqd, *ddqd;               /* reference and its derivatives, n each */
  const double *M;                             /* nominal reduced inertia M_hat(q), n*n, row-major */
  const double *C;                             /* nominal Christoffel matrix C_hat(q, dq), n*n, row-major */
  const double *x;                             /* the controller's state, state_size entries */
} ftclab_control_input;

typedef struct {
  const char *name;                            /* gain name, as in controller.gains */
  double default_value, low, high;             /* valid range low <= g <= high (use -INFINITY/INFINITY) */
  int log_scale;                               /* nonzero: tune on a log scale by default */
} ftclab_gain_info;

typedef struct {
  int abi_version;                             /* FTCLAB_CONTROLLER_ABI_VERSION */
  const char *name;                            /* controller.type; must not clash with a registered name */
  const char *description;
  int gain_count;
  const ftclab_gain_info *gains;               /* scalar gains */
  int (*state_size)(int n, const double *gains);
  void (*initial_state)(int n, const double *gains, double *x);
  /* writes tau (n) and xdot (state_size); returns 0, or a nonzero code that fails this run */
  int (*compute)(const ftclab_control_input *in, const double *gains, double *tau, double *xdot);
} ftclab_controller;

/* Marks the one exported symbol, so that a plugin built with
 * -fvisibility=hidden (or a linker version script that hides the rest)
 * still exports it: the definition takes the declaration's visibility. */
#if defined(_WIN32)
#define FTCLAB_PLUGIN_EXPORT __declspec(dllexport)
#else
#define FTCLAB_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

/* the one symbol a plugin exports; a plugin may export several controllers */
FTCLAB_PLUGIN_EXPORT const ftclab_controller *ftclab_controllers(int *count);

#ifdef __cplusplus
}
#endif

#endif /* FTCLAB_CONTROLLER_PLUGIN_H */

/* adrcsm: the controller core from C (C99), for firmware and Simulink S-functions.
 *
 * The caller provides the controller's storage, so nothing allocates:
 *
 *   static double storage[ADRCSM_CONTROLLER_STORAGE / sizeof(double)];   (double-aligned)
 *   adrcsm_param law_params[] = {{"epsilon", 30.0, NULL}, {"a", 0.5, NULL}};
 *   adrcsm_param obs_params[] = {{"omega0", 10.0, NULL}};
 *   adrcsm_config cfg = adrcsm_config_default();
 *   cfg.c1 = 10.0;
 *   cfg.law = "brl";       cfg.law_params = law_params;      cfg.law_param_count = 2;
 *   cfg.observer = "reso"; cfg.observer_params = obs_params; cfg.observer_param_count = 1;
 *   char err[256];
 *   adrcsm_controller* ctl =
 *       adrcsm_controller_init(storage, sizeof storage, &cfg, err, sizeof err);
 *   if (!ctl) { ... err says which parameter and its allowed range ... }
 *   every T seconds:
 *     u = adrcsm_controller_update(ctl, xd, xd_dot, xd_ddot, y, y_dot, NAN, T);
 *
 * Laws and observers are named by the keys of scenario files ("brl", "reso"; the functions
 * adrcsm_law_key() and adrcsm_observer_key() list them all) and their parameters by the
 * fields of docs/scenarios.md; a parameter not given keeps the C++ default, except those a
 * scenario file must give (reso and leso omega0, usde k). docs/c_api.md.
 */
#ifndef ADRCSM_ADRCSM_H
#define ADRCSM_ADRCSM_H

#include <stddef.h>

/** Marks the functions the shared library exports. */
#if defined(__GNUC__)
#define ADRCSM_C_API __attribute__((visibility("default")))
#else
#define ADRCSM_C_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** Bytes of storage one controller needs at most (any law and observer); the storage must
 * be aligned like a double (adrcsm_controller_init checks both). */
#define ADRCSM_CONTROLLER_STORAGE 512

/** One parameter: a number field by its value (text NULL), a choice field ("method") by
 * its text (value ignored). */
typedef struct adrcsm_param {
  const char* name; /**< the field's key, e.g. "epsilon" or "method" */
  double value;     /**< a number field's value; ignored for a choice field */
  const char* text; /**< NULL for a number field */
} adrcsm_param;

/** What adrcsm_controller_init builds: the controller's parameters, and the law and the
 * observer by their keys with their parameters. Start from adrcsm_config_default(). */
typedef struct adrcsm_config {
  double c1;        /**< sliding-surface slope [1/s], (0, inf); required (no default) */
  double b0;        /**< nominal input gain, finite and nonzero (default 1) */
  double u_max;     /**< saturation |u| <= u_max, (0, inf] (default inf: none) */
  int sampled_safe; /**< nonzero: the cap, so that one sample cannot carry s across the
                         surface of the loop's nominal zoh map; law_params may add "kappa" and
                         "layer" (the slope limit and its layer; the one not given by the rule:
                         kappa = 5 c1, the layer inf beside kappa, else 0, deadbeat) and, with
                         the cap off, "discretization" = "implicit" (docs/c_api.md) */
  const char* law;  /**< the law's key, e.g. "brl" */
  const adrcsm_param* law_params;      /**< the law's parameters; NULL when law_param_count is 0 */
  size_t law_param_count;              /**< the number of law_params */
  const char* observer;                /**< the observer's key, e.g. "reso" */
  const adrcsm_param* observer_params; /**< the observer's; NULL when observer_param_count is 0 */
  size_t observer_param_count;         /**< the number of observer_params */
} adrcsm_config;

/** The fault bits of adrcsm_controller_faults() (sticky until reset). */
enum {
  ADRCSM_FAULT_MEASUREMENT = 1u << 0,      /**< y or y_dot not finite: last command held */
  ADRCSM_FAULT_REFERENCE = 1u << 1,        /**< xd, xd' or xd'' not finite: held */
  ADRCSM_FAULT_SAMPLE_TIME = 1u << 2,      /**< dt < 0 or not finite: held */
  ADRCSM_FAULT_ESTIMATE = 1u << 3,         /**< e3_hat or the command not finite: held */
  ADRCSM_FAULT_OBSERVER_RESTART = 1u << 4, /**< the observer restarted (this sample or the next) */
  /** C API only: ctl is no controller (NULL, storage adrcsm_controller_init never filled or
   * failed on, or destroyed); every call on it is refused */
  ADRCSM_FAULT_NOT_INITIALIZED = 1u << 14
};

/** What the controller computed at its last good sample. */
typedef struct adrcsm_state {
  /** \var e1
   * e1 = xd - x1.
   * \var e2
   * e2 = xd' - x1', with x1' measured or, for "leso", estimated.
   * \var s
   * s = c1 e1 + e2.
   * \var e3_hat
   * The observer's estimate of e3.
   * \var u_unsaturated
   * The command before saturation.
   * \var u
   * The command applied. */
  double e1, e2, s, e3_hat, u_unsaturated, u;
} adrcsm_state;

/** A controller, opaque: it lives in the caller's storage (adrcsm_controller_init). */
typedef struct adrcsm_controller adrcsm_controller;

/** c1 = NaN (must be set), b0 = 1, u_max = inf, sampled_safe = 0, no law, no observer. */
ADRCSM_C_API adrcsm_config adrcsm_config_default(void);

/** The key of law i ("crl" for i = 0, ...), in the order of docs/scenarios.md; NULL for i at
 * or past the number of laws. The string is static. */
ADRCSM_C_API const char* adrcsm_law_key(size_t i);

/** The key of observer i ("none" for i = 0, ...); NULL past the last. The string is static. */
ADRCSM_C_API const char* adrcsm_observer_key(size_t i);

/** The bytes of storage a controller needs (at most ADRCSM_CONTROLLER_STORAGE). */
ADRCSM_C_API size_t adrcsm_controller_size(void);

/** Builds a controller in `storage` (storage_len bytes, aligned like a double). Returns it,
 * or NULL with the reason in err (err_len bytes, always terminated when err_len > 0): an
 * unknown law, observer or parameter (the message lists the known ones), a value outside
 * its range ("BRL: a = -1 is outside the allowed range (0, inf)", the C++ core's text), a
 * missing required one, kappa or layer without sampled_safe, sampled_safe with
 * discretization = "implicit", or storage too small or misaligned. Allocates nothing. */
ADRCSM_C_API adrcsm_controller* adrcsm_controller_init(void* storage, size_t storage_len,
                                                       const adrcsm_config* config, char* err,
                                                       size_t err_len);

/** One sample: the command for the reference (xd, xd', xd'') and the measurement (y,
 * y' = x2 + g; y' is ignored by "leso", e3_model read by "model" only, pass NAN otherwise),
 * then the observer steps over dt [s], the period the command is held. A bad input holds
 * the last command and sets a fault bit; dt == 0 returns the last command and changes
 * nothing.
 *
 * Every function taking ctl wants a controller adrcsm_controller_init returned that
 * adrcsm_controller_destroy has not ended. Init writes a tag word at the start of the storage
 * (destroy, and an init that fails, clear it), and every function refuses storage without
 * it (NULL, zeroed or garbage memory, a destroyed controller) and changes nothing: update
 * returns NaN, state all NaN, faults ADRCSM_FAULT_NOT_INITIALIZED alone, reset, clear_faults
 * and destroy do nothing. A byte-for-byte copy of a controller's storage is the same
 * controller. */
ADRCSM_C_API double adrcsm_controller_update(adrcsm_controller* ctl, double xd, double xd_dot,
                                             double xd_ddot, double y, double y_dot,
                                             double e3_model, double dt);

/** The fault bits set since init or the last reset or clear_faults (sticky). */
ADRCSM_C_API unsigned adrcsm_controller_faults(const adrcsm_controller* ctl);
/** Clears the fault bits; every state stays as it is. */
ADRCSM_C_API void adrcsm_controller_clear_faults(adrcsm_controller* ctl);
/** Every state back to its initial value; faults cleared. */
ADRCSM_C_API void adrcsm_controller_reset(adrcsm_controller* ctl);
/** What the controller computed at its last good sample. */
ADRCSM_C_API adrcsm_state adrcsm_controller_state(const adrcsm_controller* ctl);
/** Ends the controller's lifetime (it holds no resource): clears the tag, so the storage is
 * refused until the next init. */
ADRCSM_C_API void adrcsm_controller_destroy(adrcsm_controller* ctl);

#ifdef __cplusplus
}
#endif

#endif /* ADRCSM_ADRCSM_H */

/* adrcsm_controller: the modified ADRC-SM controller in MATLAB and Octave, through the C API
 * (include/adrcsm/adrcsm.h). Written to the MATLAB MEX API: `mex` builds it in MATLAB,
 * `mkoctfile --mex` in Octave (docs/matlab.md).
 *
 *   h = adrcsm_controller('create', cfg)
 *       cfg: struct with c1 (required), b0, u_max, sampled_safe, and law and observer, each
 *       a struct with the key in `type` and the parameters as fields, e.g.
 *       struct('c1', 10, 'law', struct('type', 'brl', 'epsilon', 30, 'a', 0.5),
 *              'observer', struct('type', 'reso', 'omega0', 10))
 *   u = adrcsm_controller('update', h, [xd xd_dot xd_ddot], [y y_dot (e3_model)], T)
 *   adrcsm_controller('reset', h)       every state back to its start, faults cleared
 *   f = adrcsm_controller('faults', h)  the fault bits (ADRCSM_FAULT_* of adrcsm.h)
 *   s = adrcsm_controller('state', h)   struct e1, e2, s, e3_hat, u_unsaturated, u
 *   adrcsm_controller('destroy', h)
 *
 * Errors are MATLAB errors with the C API's message (the C++ core's text for a value out
 * of range). Up to SLOTS controllers live in a static table; nothing is allocated. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "adrcsm/adrcsm.h"
#include "mex.h"

#define SLOTS 256
#define MAX_PARAMS 16

static double storage[SLOTS][ADRCSM_CONTROLLER_STORAGE / sizeof(double)];
static adrcsm_controller* live[SLOTS];

static double field_number(const mxArray* s, const char* name, double fallback) {
  const mxArray* f = mxGetField(s, 0, name);
  if (!f) return fallback;
  if (!mxIsDouble(f) && !mxIsLogical(f))
    mexErrMsgIdAndTxt("adrcsm:config", "cfg.%s must be a number", name);
  if (mxGetNumberOfElements(f) != 1)
    mexErrMsgIdAndTxt("adrcsm:config", "cfg.%s must be a scalar", name);
  return mxGetScalar(f);
}

/* The key in s.type and every other field as a parameter; names and texts point into
 * `text` (MATLAB owns nothing of it). */
static const char* read_part(const mxArray* s, const char* what, adrcsm_param* params, size_t* n,
                             char text[][64], char* key, size_t key_len) {
  int i, count;
  const mxArray* type;
  if (!s || !mxIsStruct(s) || mxGetNumberOfElements(s) != 1)
    mexErrMsgIdAndTxt("adrcsm:config", "cfg.%s must be a struct with a field 'type'", what);
  type = mxGetField(s, 0, "type");
  if (!type || !mxIsChar(type) || mxGetString(type, key, (mwSize)key_len) != 0)
    mexErrMsgIdAndTxt("adrcsm:config", "cfg.%s.type must be a key such as 'brl' or 'reso'", what);
  count = mxGetNumberOfFields(s);
  *n = 0;
  for (i = 0; i < count; ++i) {
    const char* name = mxGetFieldNameByNumber(s, i);
    const mxArray* v = mxGetFieldByNumber(s, 0, i);
    if (strcmp(name, "type") == 0) continue;
    if (*n >= MAX_PARAMS) mexErrMsgIdAndTxt("adrcsm:config", "cfg.%s: too many fields", what);
    params[*n].name = name;
    params[*n].value = 0.0;
    params[*n].text = NULL;
    if (v && mxIsChar(v)) {
      if (mxGetString(v, text[*n], 64) != 0)
        mexErrMsgIdAndTxt("adrcsm:config", "cfg.%s.%s: a text of at most 63 characters", what,
                          name);
      params[*n].text = text[*n];
    } else if (v && (mxIsDouble(v) || mxIsLogical(v)) && mxGetNumberOfElements(v) == 1) {
      params[*n].value = mxGetScalar(v);
    } else {
      mexErrMsgIdAndTxt("adrcsm:config", "cfg.%s.%s must be a number or a text", what, name);
    }
    ++*n;
  }
  return key;
}

static int handle_of(int nrhs, const mxArray* prhs[]) {
  double h;
  int slot;
  if (nrhs < 2 || !mxIsDouble(prhs[1]) || mxGetNumberOfElements(prhs[1]) != 1)
    mexErrMsgIdAndTxt("adrcsm:handle", "the second argument must be a controller handle");
  h = mxGetScalar(prhs[1]);
  slot = (int)h - 1;
  if (h != floor(h) || slot < 0 || slot >= SLOTS || !live[slot])
    mexErrMsgIdAndTxt("adrcsm:handle", "no controller with handle %g", h);
  return slot;
}

static void create(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  static adrcsm_param law_params[MAX_PARAMS], obs_params[MAX_PARAMS];
  static char law_text[MAX_PARAMS][64], obs_text[MAX_PARAMS][64], law_key[32], obs_key[32];
  char err[512];
  adrcsm_config cfg = adrcsm_config_default();
  const mxArray* s;
  int slot;
  (void)nlhs;
  if (nrhs != 2 || !mxIsStruct(prhs[1]) || mxGetNumberOfElements(prhs[1]) != 1)
    mexErrMsgIdAndTxt("adrcsm:config", "adrcsm_controller('create', cfg): cfg must be a struct");
  s = prhs[1];
  cfg.c1 = field_number(s, "c1", NAN);
  cfg.b0 = field_number(s, "b0", 1.0);
  cfg.u_max = field_number(s, "u_max", INFINITY);
  cfg.sampled_safe = field_number(s, "sampled_safe", 0.0) != 0.0;
  cfg.law = read_part(mxGetField(s, 0, "law"), "law", law_params, &cfg.law_param_count, law_text,
                      law_key, sizeof law_key);
  cfg.law_params = law_params;
  cfg.observer = read_part(mxGetField(s, 0, "observer"), "observer", obs_params,
                           &cfg.observer_param_count, obs_text, obs_key, sizeof obs_key);
  cfg.observer_params = obs_params;
  for (slot = 0; slot < SLOTS && live[slot]; ++slot) continue;
  if (slot == SLOTS) mexErrMsgIdAndTxt("adrcsm:full", "%d controllers exist; destroy one", SLOTS);
  live[slot] = adrcsm_controller_init(storage[slot], sizeof storage[slot], &cfg, err, sizeof err);
  if (!live[slot]) mexErrMsgIdAndTxt("adrcsm:config", "%s", err);
  plhs[0] = mxCreateDoubleScalar((double)(slot + 1));
}

void mexFunction(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  char cmd[16];
  int slot;
  if (nrhs < 1 || !mxIsChar(prhs[0]) || mxGetString(prhs[0], cmd, sizeof cmd) != 0)
    mexErrMsgIdAndTxt("adrcsm:usage",
                      "adrcsm_controller(CMD, ...): CMD is 'create', 'update', 'reset', "
                      "'faults', 'state' or 'destroy'");
  if (strcmp(cmd, "create") == 0) {
    create(nlhs, plhs, nrhs, prhs);
    return;
  }
  slot = handle_of(nrhs, prhs);
  if (strcmp(cmd, "update") == 0) {
    const double* r;
    const double* m;
    size_t nm;
    if (nrhs != 5 || !mxIsDouble(prhs[2]) || mxGetNumberOfElements(prhs[2]) != 3 ||
        !mxIsDouble(prhs[3]) || (nm = mxGetNumberOfElements(prhs[3])) < 2 || nm > 3 ||
        !mxIsDouble(prhs[4]) || mxGetNumberOfElements(prhs[4]) != 1)
      mexErrMsgIdAndTxt("adrcsm:usage",
                        "adrcsm_controller('update', h, [xd xd_dot xd_ddot], [y y_dot], T)");
    r = mxGetPr(prhs[2]);
    m = mxGetPr(prhs[3]);
    plhs[0] = mxCreateDoubleScalar(adrcsm_controller_update(
        live[slot], r[0], r[1], r[2], m[0], m[1], nm == 3 ? m[2] : NAN, mxGetScalar(prhs[4])));
  } else if (strcmp(cmd, "reset") == 0) {
    adrcsm_controller_reset(live[slot]);
  } else if (strcmp(cmd, "faults") == 0) {
    plhs[0] = mxCreateDoubleScalar((double)adrcsm_controller_faults(live[slot]));
  } else if (strcmp(cmd, "state") == 0) {
    static const char* names[] = {"e1", "e2", "s", "e3_hat", "u_unsaturated", "u"};
    const adrcsm_state st = adrcsm_controller_state(live[slot]);
    const double v[] = {st.e1, st.e2, st.s, st.e3_hat, st.u_unsaturated, st.u};
    int i;
    plhs[0] = mxCreateStructMatrix(1, 1, 6, names);
    for (i = 0; i < 6; ++i) mxSetFieldByNumber(plhs[0], 0, i, mxCreateDoubleScalar(v[i]));
  } else if (strcmp(cmd, "destroy") == 0) {
    adrcsm_controller_destroy(live[slot]);
    live[slot] = NULL;
  } else {
    mexErrMsgIdAndTxt("adrcsm:usage", "unknown command '%s'", cmd);
  }
}

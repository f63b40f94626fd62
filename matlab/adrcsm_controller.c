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
 *   k = adrcsm_controller('laws')       the law keys, a cell row (adrcsm_law_key)
 *   k = adrcsm_controller('observers')  the observer keys (adrcsm_observer_key)
 *
 * Errors are MATLAB errors with the C API's message (the C++ core's text for a value out
 * of range). A field of cfg other than those above is an error that lists them; a sparse or
 * complex number and a char array of more than one row are errors naming the argument or
 * field (the MEX API would read them as something else). Up to SLOTS controllers live in a
 * static table; nothing is allocated. A handle names its slot and the slot's generation (the
 * count of creates in it), so a destroyed controller's handle is refused, never taken for
 * the controller created next in its slot. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "adrcsm/adrcsm.h"
#include "mex.h"

#define SLOTS 256
#define MAX_PARAMS 16

static double storage[SLOTS][ADRCSM_CONTROLLER_STORAGE / sizeof(double)];
static adrcsm_controller* live[SLOTS];
/* Creates in each slot so far: the controller in slot i has handle
 * (generation[i] - 1) * SLOTS + i + 1, exact in a double. */
static double generation[SLOTS];

static const char* const cfg_fields[] = {"c1", "b0", "u_max", "sampled_safe", "law", "observer"};
#define CFG_FIELDS (sizeof cfg_fields / sizeof cfg_fields[0])

/* Refuses what the MEX API would read as another value: a sparse array (its data are the
 * nonzeros alone), a complex number (the real part) and a char array of more than one row
 * (read column by column). `what` names the argument or field. */
static void check_plain(const mxArray* a, const char* id, const char* what) {
  if (mxIsSparse(a)) mexErrMsgIdAndTxt(id, "%s must be a full array, not sparse", what);
  if (mxIsComplex(a)) mexErrMsgIdAndTxt(id, "%s must be real, not complex", what);
  if (mxIsChar(a) && (mxGetNumberOfDimensions(a) > 2 || mxGetM(a) > 1))
    mexErrMsgIdAndTxt(id, "%s must be a text of one row, not a char array of %d rows", what,
                      (int)mxGetM(a));
}

static double field_number(const mxArray* s, const char* name, double fallback) {
  const mxArray* f = mxGetField(s, 0, name);
  char what[64];
  if (!f) return fallback;
  snprintf(what, sizeof what, "cfg.%s", name);
  check_plain(f, "adrcsm:config", what);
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
  char where[160];
  type = mxGetField(s, 0, "type");
  snprintf(where, sizeof where, "cfg.%s.type", what);
  if (type) check_plain(type, "adrcsm:config", where);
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
    snprintf(where, sizeof where, "cfg.%s.%s", what, name);
    if (v) check_plain(v, "adrcsm:config", where);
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

/* The slot of the live controller prhs[1] names. A handle of a slot's earlier generation is
 * a destroyed controller's; one of no generation yet was never given out. */
static int handle_of(int nrhs, const mxArray* prhs[]) {
  double h, k, gen;
  int slot;
  if (nrhs < 2 || !mxIsDouble(prhs[1]) || mxGetNumberOfElements(prhs[1]) != 1)
    mexErrMsgIdAndTxt("adrcsm:handle", "the second argument must be a controller handle");
  check_plain(prhs[1], "adrcsm:handle", "the controller handle");
  h = mxGetScalar(prhs[1]);
  if (!(h >= 1.0 && h <= 9007199254740992.0) || h != floor(h))
    mexErrMsgIdAndTxt("adrcsm:handle", "no controller with handle %g", h);
  k = h - 1.0;
  gen = floor(k / SLOTS) + 1.0;
  slot = (int)(k - (gen - 1.0) * SLOTS);
  if (gen > generation[slot]) mexErrMsgIdAndTxt("adrcsm:handle", "no controller with handle %g", h);
  if (gen < generation[slot] || !live[slot])
    mexErrMsgIdAndTxt("adrcsm:handle", "the controller with handle %g was destroyed", h);
  return slot;
}

/* Refuses a field of cfg that is not one of cfg_fields, with their names. */
static void check_cfg_fields(const mxArray* s) {
  int i;
  size_t k;
  for (i = 0; i < mxGetNumberOfFields(s); ++i) {
    const char* name = mxGetFieldNameByNumber(s, i);
    char list[128] = "";
    for (k = 0; k < CFG_FIELDS && strcmp(name, cfg_fields[k]) != 0; ++k) continue;
    if (k < CFG_FIELDS) continue;
    for (k = 0; k < CFG_FIELDS; ++k) {
      if (k > 0) strcat(list, ", ");
      strcat(list, cfg_fields[k]);
    }
    mexErrMsgIdAndTxt("adrcsm:config", "cfg: no field '%s'; its fields are: %s", name, list);
  }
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
  check_cfg_fields(s);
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
  generation[slot] += 1.0;
  plhs[0] = mxCreateDoubleScalar((generation[slot] - 1.0) * SLOTS + (double)(slot + 1));
}

/* A 1 x N cell of the keys key(0), key(1), ... */
static mxArray* keys(const char* (*key)(size_t)) {
  size_t n = 0, i;
  mxArray* out;
  while (key(n)) ++n;
  out = mxCreateCellMatrix(1, n);
  for (i = 0; i < n; ++i) mxSetCell(out, i, mxCreateString(key(i)));
  return out;
}

void mexFunction(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  char cmd[16];
  int slot;
  if (nrhs >= 1) check_plain(prhs[0], "adrcsm:usage", "CMD");
  if (nrhs < 1 || !mxIsChar(prhs[0]) || mxGetString(prhs[0], cmd, sizeof cmd) != 0)
    mexErrMsgIdAndTxt("adrcsm:usage",
                      "adrcsm_controller(CMD, ...): CMD is 'create', 'update', 'reset', "
                      "'faults', 'state', 'destroy', 'laws' or 'observers'");
  if (strcmp(cmd, "create") == 0) {
    create(nlhs, plhs, nrhs, prhs);
    return;
  }
  if (strcmp(cmd, "laws") == 0 || strcmp(cmd, "observers") == 0) {
    plhs[0] = keys(cmd[0] == 'l' ? adrcsm_law_key : adrcsm_observer_key);
    return;
  }
  slot = handle_of(nrhs, prhs);
  if (strcmp(cmd, "update") == 0) {
    const double* r;
    const double* m;
    size_t nm;
    if (nrhs == 5) {
      check_plain(prhs[2], "adrcsm:usage", "the reference [xd xd_dot xd_ddot]");
      check_plain(prhs[3], "adrcsm:usage", "the measurement [y y_dot]");
      check_plain(prhs[4], "adrcsm:usage", "T");
    }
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

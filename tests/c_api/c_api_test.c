/* The C API from C99 (compiled with -std=c99 -Wall -Wextra -Werror -pedantic):
 *
 *   c_api_test TRACE_DIR
 *
 * 1. Parameter errors come back as text, with the C++ core's wording, and nothing is built.
 * 2. A loop written here around the paper's nominal plant (x1' = x2, x2' = sin(x1) + x2 + b u,
 *    classic RK4, the command held over T) with each controller of tests/c_api/nominal.toml
 *    gives the trace the simulator wrote for it (TRACE_DIR/trace-NAME.csv, from adrcsm run)
 *    bit for bit: u, e3_hat and x1 at every sample.
 * 3. Storage init did not fill (zeroed, garbage, NULL, destroyed, or a failed init's) is
 *    refused by every call and left as it was; a byte copy of a controller is the same one.
 * Prints one line a failure; exits 1 if any. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adrcsm/adrcsm.h"

static int failures = 0;

#define CHECK(cond, ...)                                     \
  do {                                                       \
    if (!(cond)) {                                           \
      ++failures;                                            \
      printf("FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond); \
      printf(__VA_ARGS__);                                   \
      printf("\n");                                          \
    }                                                        \
  } while (0)

#define N 2000 /* samples of a loop */
#define T 1e-3 /* its sample time [s] */

/* double-aligned storage for one controller */
static double storage[ADRCSM_CONTROLLER_STORAGE / sizeof(double)];

/* The defaults with c1 = 10, the law and the observer by their keys and parameters. */
static adrcsm_config config_of(const char* law, const adrcsm_param* lp, size_t nl, const char* obs,
                               const adrcsm_param* op, size_t no) {
  adrcsm_config cfg = adrcsm_config_default();
  cfg.c1 = 10.0;
  cfg.law = law;
  cfg.law_params = lp;
  cfg.law_param_count = nl;
  cfg.observer = obs;
  cfg.observer_params = op;
  cfg.observer_param_count = no;
  return cfg;
}

static adrcsm_controller* build(const char* law, const adrcsm_param* lp, size_t nl, const char* obs,
                                const adrcsm_param* op, size_t no, char* err, size_t err_len) {
  const adrcsm_config cfg = config_of(law, lp, nl, obs, op, no);
  return adrcsm_controller_init(storage, sizeof storage, &cfg, err, err_len);
}

static void expect_error(adrcsm_controller* ctl, const char* err, const char* expected) {
  CHECK(ctl == NULL, "built a controller; expected \"%s\"", expected);
  CHECK(strcmp(err, expected) == 0, "got \"%s\"\n     expected \"%s\"", err, expected);
}

/* "PREFIX k0, k1, ..." of the keys key(0), key(1), ... into out. */
static void keys_text(const char* prefix, const char* (*key)(size_t), char* out, size_t len) {
  size_t i;
  snprintf(out, len, "%s", prefix);
  for (i = 0; key(i); ++i)
    snprintf(out + strlen(out), len - strlen(out), "%s%s", i ? ", " : "", key(i));
}

/* Every law the library lists builds with its defaults, and so does every observer, given
 * the one parameter it requires where the error of a build without it names one ("OWNER:
 * NAME is required", the bandwidth of RESO and LESO, USDE's k): the lists name what init
 * takes. */
static void every_listed_key_builds(void) {
  char err[256], required[64];
  size_t i;
  CHECK(adrcsm_law_key(0) && adrcsm_observer_key(0), "no law or no observer listed");
  for (i = 0; adrcsm_law_key(i); ++i)
    CHECK(build(adrcsm_law_key(i), NULL, 0, "none", NULL, 0, err, sizeof err) != NULL, "law %s: %s",
          adrcsm_law_key(i), err);
  for (i = 0; adrcsm_observer_key(i); ++i) {
    const char* key = adrcsm_observer_key(i);
    adrcsm_param p[1] = {{required, 0.5, NULL}};
    const char* tail;
    const char* name;
    if (build("brl", NULL, 0, key, NULL, 0, err, sizeof err) != NULL) continue;
    tail = strstr(err, " is required");
    CHECK(tail != NULL, "observer %s without parameters: %s", key, err);
    for (name = tail; name > err && name[-1] != ' '; --name) {
    }
    CHECK((size_t)(tail - name) < sizeof required, "observer %s: %s", key, err);
    memcpy(required, name, (size_t)(tail - name));
    required[tail - name] = '\0';
    CHECK(build("brl", NULL, 0, key, p, 1, err, sizeof err) != NULL, "observer %s with %s: %s", key,
          required, err);
  }
  CHECK(adrcsm_law_key((size_t)-1) == NULL && adrcsm_observer_key((size_t)-1) == NULL,
        "a key past the end");
}

static void errors(void) {
  char err[256];
  char laws[256], observers[256];
  const adrcsm_param brl_bad[] = {{"epsilon", 30.0, NULL}, {"a", -1.0, NULL}};
  const adrcsm_param reso[] = {{"omega0", 10.0, NULL}};
  const adrcsm_param unknown[] = {{"eps", 30.0, NULL}};
  const adrcsm_param twice[] = {{"a", 1.0, NULL}, {"a", 2.0, NULL}};
  const adrcsm_param method[] = {{"omega0", 10.0, NULL}, {"method", 0.0, "rk4"}};
  const adrcsm_param as_text[] = {{"omega0", 0.0, "10"}};
  const adrcsm_param kappa_alone[] = {{"kappa", 50.0, NULL}};
  const adrcsm_param implicit[] = {{"discretization", 0.0, "implicit"}};
  const adrcsm_param bad_kappa[] = {{"kappa", -1.0, NULL}};
  const adrcsm_param safe_as_param[] = {{"sampled_safe", 1.0, NULL}};
  const adrcsm_param layer_alone[] = {{"layer", 0.01, NULL}};
  adrcsm_config cfg = adrcsm_config_default();
  char small[16];

  expect_error(build("brl", brl_bad, 2, "reso", reso, 1, err, sizeof err), err,
               "BRL: a = -1 is outside the allowed range (0, inf)");
  expect_error(build("brl", unknown, 1, "reso", reso, 1, err, sizeof err), err,
               "BRL: no parameter 'eps'; its parameters are: epsilon, a; its sampled form's: "
               "kappa, layer, discretization");
  /* The sampled form's parameters: kappa and layer want the cap, the cap not the implicit
   * step; a bad value gets the core's text. */
  expect_error(build("brl", kappa_alone, 1, "reso", reso, 1, err, sizeof err), err,
               "BRL: kappa belongs to the sampled-safe cap: set sampled_safe with it");
  cfg.c1 = 10.0;
  cfg.law = "brl";
  cfg.law_params = implicit;
  cfg.law_param_count = 1;
  cfg.sampled_safe = 1;
  cfg.observer = "none";
  expect_error(adrcsm_controller_init(storage, sizeof storage, &cfg, err, sizeof err), err,
               "BRL: choose one: sampled_safe (the cap) or discretization = implicit, which "
               "never crosses the surface by itself");
  cfg.law_params = safe_as_param;
  expect_error(adrcsm_controller_init(storage, sizeof storage, &cfg, err, sizeof err), err,
               "BRL: sampled_safe is the config's (adrcsm_config.sampled_safe), not a law "
               "parameter");
  cfg.law_params = layer_alone;
  cfg.sampled_safe = 0;
  expect_error(adrcsm_controller_init(storage, sizeof storage, &cfg, err, sizeof err), err,
               "BRL: layer belongs to the sampled-safe cap: set sampled_safe with it");
  cfg.sampled_safe = 1;
  cfg.law_params = bad_kappa;
  expect_error(adrcsm_controller_init(storage, sizeof storage, &cfg, err, sizeof err), err,
               "sampled law: kappa = -1 is outside the allowed range (0, inf]");
  cfg = adrcsm_config_default();
  expect_error(build("brl", twice, 2, "reso", reso, 1, err, sizeof err), err,
               "BRL: a is given twice");
  expect_error(build("brl", NULL, 0, "reso", NULL, 0, err, sizeof err), err,
               "RESO: omega0 is required");
  expect_error(build("brl", NULL, 0, "reso", method, 2, err, sizeof err), err,
               "RESO: method = 'rk4' is not one of 'euler', 'zoh'");
  expect_error(build("brl", NULL, 0, "reso", as_text, 1, err, sizeof err), err,
               "RESO: omega0 is a number: give it as value, with text NULL");
  keys_text("no law 'blr'; the laws are: ", adrcsm_law_key, laws, sizeof laws);
  expect_error(build("blr", NULL, 0, "reso", reso, 1, err, sizeof err), err, laws);
  keys_text("no observer 'rso'; the observers are: ", adrcsm_observer_key, observers,
            sizeof observers);
  expect_error(build("brl", NULL, 0, "rso", reso, 1, err, sizeof err), err, observers);
  /* c1 not set: the config's NaN is outside (0, inf). */
  cfg.law = "crl";
  cfg.observer = "none";
  expect_error(adrcsm_controller_init(storage, sizeof storage, &cfg, err, sizeof err), err,
               "controller: c1 = nan is outside the allowed range (0, inf)");
  cfg.c1 = 10.0;
  CHECK(adrcsm_controller_init(storage, 8, &cfg, err, sizeof err) == NULL, "built in 8 bytes");
  CHECK(strstr(err, "storage of 8 bytes") != NULL, "%s", err);
  CHECK(
      adrcsm_controller_init((char*)storage + 1, sizeof storage - 8, &cfg, err, sizeof err) == NULL,
      "built in misaligned storage");
  CHECK(strstr(err, "not aligned") != NULL, "%s", err);
  /* No message buffer, or one of 0 bytes: the error is only the NULL. */
  CHECK(adrcsm_controller_init(storage, 8, &cfg, NULL, 0) == NULL, "NULL err");
  err[0] = 'x';
  CHECK(adrcsm_controller_init(storage, 8, &cfg, err, 0) == NULL && err[0] == 'x', "err_len 0");
  /* A message longer than the buffer is cut and terminated. */
  CHECK(adrcsm_controller_init(storage, 8, &cfg, small, sizeof small) == NULL, "%s", small);
  CHECK(strlen(small) == sizeof small - 1, "%s", small);
}

/* Every call on ctl, which is no controller: update NaN, state NaN, faults the C API's bit,
 * reset and clear_faults and destroy nothing (the bytes of `bytes` are unchanged). */
static void expect_refused(adrcsm_controller* ctl, const char* what) {
  static unsigned char before[ADRCSM_CONTROLLER_STORAGE];
  const size_t bytes = ctl ? sizeof before : 0;
  adrcsm_state st;
  if (ctl) memcpy(before, ctl, bytes);
  CHECK(isnan(adrcsm_controller_update(ctl, 0.0, 1.0, 0.0, 0.2, -0.1, NAN, T)), "%s: update", what);
  CHECK(adrcsm_controller_faults(ctl) == ADRCSM_FAULT_NOT_INITIALIZED, "%s: faults %u", what,
        adrcsm_controller_faults(ctl));
  st = adrcsm_controller_state(ctl);
  CHECK(isnan(st.e1) && isnan(st.e2) && isnan(st.s) && isnan(st.e3_hat) &&
            isnan(st.u_unsaturated) && isnan(st.u),
        "%s: state u = %g", what, st.u);
  adrcsm_controller_reset(ctl);
  adrcsm_controller_clear_faults(ctl);
  adrcsm_controller_destroy(ctl);
  CHECK(adrcsm_controller_faults(ctl) == ADRCSM_FAULT_NOT_INITIALIZED, "%s: faults after reset",
        what);
  CHECK(!ctl || memcmp(before, ctl, bytes) == 0, "%s: the storage was written", what);
}

static void not_initialized(void) {
  static double other[ADRCSM_CONTROLLER_STORAGE / sizeof(double)];
  const adrcsm_param brl[] = {{"epsilon", 30.0, NULL}, {"a", 0.5, NULL}};
  const adrcsm_param reso[] = {{"omega0", 10.0, NULL}};
  const adrcsm_param bad[] = {{"a", -1.0, NULL}};
  char err[256];
  adrcsm_controller* ctl;
  double u;
  memset(storage, 0, sizeof storage);
  expect_refused((adrcsm_controller*)storage, "zeroed storage");
  memset(storage, 0xa5, sizeof storage);
  expect_refused((adrcsm_controller*)storage, "garbage storage");
  expect_refused(NULL, "NULL");
  /* A controller works; destroyed, it is refused. */
  ctl = build("brl", brl, 2, "reso", reso, 1, err, sizeof err);
  CHECK(ctl != NULL, "%s", err);
  if (!ctl) return;
  u = adrcsm_controller_update(ctl, 0.0, 1.0, 0.0, 0.2, -0.1, NAN, T);
  CHECK(!isnan(u) && adrcsm_controller_faults(ctl) == 0, "live: u %g, faults %u", u,
        adrcsm_controller_faults(ctl));
  /* A copy of its bytes is the same controller: the next command equals the original's. */
  memcpy(other, storage, sizeof other);
  u = adrcsm_controller_update(ctl, 0.1, 1.0, 0.0, 0.25, -0.05, NAN, T);
  CHECK(
      adrcsm_controller_update((adrcsm_controller*)other, 0.1, 1.0, 0.0, 0.25, -0.05, NAN, T) == u,
      "the copy gives another command than the original's %g", u);
  adrcsm_controller_destroy((adrcsm_controller*)other);
  adrcsm_controller_destroy(ctl);
  expect_refused(ctl, "destroyed");
  expect_refused((adrcsm_controller*)other, "a destroyed copy");
  /* A failed init over a live controller leaves no controller behind. */
  ctl = build("brl", brl, 2, "reso", reso, 1, err, sizeof err);
  CHECK(ctl != NULL, "%s", err);
  CHECK(build("brl", bad, 1, "reso", reso, 1, err, sizeof err) == NULL, "built with a = -1");
  expect_refused((adrcsm_controller*)storage, "storage of a failed init");
}

/* --- The nominal plant, in the order the simulator evaluates it ------------------------ */

static void rate(double x1, double x2, double bu, double* d1, double* d2) {
  *d1 = x2 + 0.0;
  *d2 = (sin(x1) + x2) + bu;
}

static void rk4(double* x1, double* x2, double u, double b, double h) {
  const double bu = b * u;
  double k1a, k1b, k2a, k2b, k3a, k3b, k4a, k4b;
  rate(*x1, *x2, bu, &k1a, &k1b);
  rate(*x1 + 0.5 * h * k1a, *x2 + 0.5 * h * k1b, bu, &k2a, &k2b);
  rate(*x1 + 0.5 * h * k2a, *x2 + 0.5 * h * k2b, bu, &k3a, &k3b);
  rate(*x1 + h * k3a, *x2 + h * k3b, bu, &k4a, &k4b);
  *x1 += h / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
  *x2 += h / 6.0 * (k1b + 2.0 * k2b + 2.0 * k3b + k4b);
}

/* Reads column `name` of a trace CSV into out (at most n values); returns the count. */
static long read_column(const char* path, const char* name, double* out, long n) {
  static char line[4096];
  FILE* f = fopen(path, "r");
  long count = 0;
  int col = -1, i = 0;
  char* tok;
  if (!f) return -1;
  if (!fgets(line, sizeof line, f)) {
    fclose(f);
    return -1;
  }
  for (tok = strtok(line, ",\n"); tok; tok = strtok(NULL, ",\n"), ++i)
    if (strcmp(tok, name) == 0) col = i;
  while (col >= 0 && count < n && fgets(line, sizeof line, f)) {
    for (i = 0, tok = strtok(line, ",\n"); tok && i < col; tok = strtok(NULL, ",\n")) ++i;
    if (tok) out[count++] = strtod(tok, NULL);
  }
  fclose(f);
  return count;
}

static void loop(const char* dir, const char* name, const char* law, const adrcsm_param* lp,
                 size_t nl, const char* obs, const adrcsm_param* op, size_t no, double b0,
                 double u_max, int sampled_safe) {
  static double u[N], e3_hat[N], x1s[N], file_u[N], file_e3_hat[N], file_x1[N];
  char path[1024], err[256];
  adrcsm_config cfg = config_of(law, lp, nl, obs, op, no);
  adrcsm_controller* ctl;
  double x1 = 0.2, x2 = -0.1;
  long k, bad = 0;
  cfg.b0 = b0;
  cfg.u_max = u_max;
  cfg.sampled_safe = sampled_safe;
  ctl = adrcsm_controller_init(storage, sizeof storage, &cfg, err, sizeof err);
  CHECK(ctl != NULL, "%s: %s", name, err);
  if (!ctl) return;
  for (k = 0; k < N; ++k) {
    const double t = (double)k * T;
    u[k] = adrcsm_controller_update(ctl, sin(t), cos(t), -sin(t), x1, x2 + 0.0, NAN, T);
    e3_hat[k] = adrcsm_controller_state(ctl).e3_hat;
    x1s[k] = x1;
    rk4(&x1, &x2, u[k], 1.0, T);
  }
  CHECK(adrcsm_controller_faults(ctl) == 0, "%s: faults %u", name, adrcsm_controller_faults(ctl));
  if (u_max < INFINITY) {
    double peak = 0.0;
    for (k = 0; k < N; ++k) peak = fabs(u[k]) > peak ? fabs(u[k]) : peak;
    CHECK(peak == u_max, "%s: the saturation was not reached (peak |u| %.17g)", name, peak);
  }
  snprintf(path, sizeof path, "%s/trace-%s.csv", dir, name);
  CHECK(read_column(path, "u", file_u, N) == N, "%s: column u", path);
  CHECK(read_column(path, "e3_hat", file_e3_hat, N) == N, "%s: column e3_hat", path);
  CHECK(read_column(path, "x1", file_x1, N) == N, "%s: column x1", path);
  for (k = 0; k < N && bad < 3; ++k) {
    if (memcmp(&u[k], &file_u[k], sizeof(double)) != 0 ||
        memcmp(&e3_hat[k], &file_e3_hat[k], sizeof(double)) != 0 ||
        memcmp(&x1s[k], &file_x1[k], sizeof(double)) != 0) {
      ++bad;
      CHECK(0, "%s, sample %ld: u %.17g / %.17g, e3_hat %.17g / %.17g, x1 %.17g / %.17g", name, k,
            u[k], file_u[k], e3_hat[k], file_e3_hat[k], x1s[k], file_x1[k]);
    }
  }
  /* reset() starts over: the first command again. */
  adrcsm_controller_reset(ctl);
  CHECK(adrcsm_controller_update(ctl, 0.0, 1.0, 0.0, 0.2, -0.1, NAN, T) == u[0], "%s reset", name);
  /* A bad measurement holds the command and sets its fault bit. */
  CHECK(adrcsm_controller_update(ctl, 0.0, 1.0, 0.0, NAN, 0.0, NAN, T) == u[0], "%s hold", name);
  CHECK(adrcsm_controller_faults(ctl) == ADRCSM_FAULT_MEASUREMENT, "%s faults %u", name,
        adrcsm_controller_faults(ctl));
  adrcsm_controller_clear_faults(ctl);
  CHECK(adrcsm_controller_faults(ctl) == 0, "%s clear", name);
  adrcsm_controller_destroy(ctl);
}

int main(int argc, char** argv) {
  const adrcsm_param brl[] = {{"epsilon", 30.0, NULL}, {"a", 0.5, NULL}};
  const adrcsm_param reso[] = {{"omega0", 10.0, NULL}};
  const adrcsm_param usde[] = {{"k", 0.05, NULL}, {"method", 0.0, "zoh"}};
  const adrcsm_param crl[] = {{"epsilon", 20.0, NULL}};
  const adrcsm_param leso[] = {{"omega0", 30.0, NULL}};
  const adrcsm_param slope[] = {
      {"epsilon", 30.0, NULL}, {"a", 0.5, NULL}, {"kappa", 40.0, NULL}, {"layer", 0.01, NULL}};
  const adrcsm_param layer[] = {{"layer", 0.01, NULL}, {"epsilon", 30.0, NULL}, {"a", 0.5, NULL}};
  const adrcsm_param kappa[] = {{"epsilon", 30.0, NULL}, {"a", 0.5, NULL}, {"kappa", 40.0, NULL}};
  const adrcsm_param implicit[] = {
      {"epsilon", 30.0, NULL}, {"alpha", 0.5, NULL}, {"discretization", 0.0, "implicit"}};
  if (argc != 2) {
    fprintf(stderr, "usage: c_api_test TRACE_DIR\n");
    return 2;
  }
  errors();
  every_listed_key_builds();
  not_initialized();
  loop(argv[1], "BRL-RESO", "brl", brl, 2, "reso", reso, 1, 1.0, INFINITY, 0);
  loop(argv[1], "BRL-SAFE-USDE-ZOH", "brl", brl, 2, "usde", usde, 2, 1.0, 8.0, 1);
  loop(argv[1], "CRL-LESO", "crl", crl, 1, "leso", leso, 1, 1.2, INFINITY, 0);
  loop(argv[1], "BRL-SLOPE", "brl", slope, 4, "reso", reso, 1, 1.0, INFINITY, 1);
  loop(argv[1], "BRL-LAYER", "brl", layer, 3, "reso", reso, 1, 1.0, INFINITY, 1);
  loop(argv[1], "BRL-KAPPA", "brl", kappa, 3, "reso", reso, 1, 1.0, INFINITY, 1);
  loop(argv[1], "PRL-IMPLICIT", "prl", implicit, 3, "reso", reso, 1, 1.0, INFINITY, 0);
  printf("%s\n", failures ? "FAILED" : "ok");
  return failures ? 1 : 0;
}

/* A C program of another project builds a controller through find_package(adrcsm)'s
 * adrcsm::c and runs one sample. */
#include <adrcsm/adrcsm.h>
#include <math.h>
#include <stdio.h>

int main(void) {
  static double storage[ADRCSM_CONTROLLER_STORAGE / sizeof(double)];
  const adrcsm_param brl[] = {{"epsilon", 30.0, NULL}, {"a", 0.5, NULL}};
  const adrcsm_param reso[] = {{"omega0", 10.0, NULL}};
  adrcsm_config cfg = adrcsm_config_default();
  adrcsm_controller* ctl;
  char err[200];
  double u;
  cfg.c1 = 10.0;
  cfg.law = "brl";
  cfg.law_params = brl;
  cfg.law_param_count = 2;
  cfg.observer = "reso";
  cfg.observer_params = reso;
  cfg.observer_param_count = 1;
  ctl = adrcsm_controller_init(storage, sizeof storage, &cfg, err, sizeof err);
  if (!ctl) {
    printf("%s\n", err);
    return 1;
  }
  u = adrcsm_controller_update(ctl, 0.0, 1.0, 0.0, 0.0, 0.0, NAN, 1e-3);
  printf("u = %.17g\n", u);
  return isfinite(u) && u > 0.0 ? 0 : 1;
}

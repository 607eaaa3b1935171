/* Control descriptions owned by models. See wagner/control.h. */
#include "wagner/control.h"

#include <stdlib.h>
#include <string.h>

wg_control *wg_control_new(int n, int ninput, int noutput, wg_err *err) {
  if (n < 1) {
    wg_err_set(err, WG_EARG, "a control description needs n >= 1 coordinates, got %d", n);
    return NULL;
  }
  if (ninput < 1 || ninput > WG_CONTROL_MAX || noutput < 1 || noutput > WG_CONTROL_MAX) {
    wg_err_set(err, WG_EARG, "a control description needs 1 to %d inputs and outputs, got %d and %d",
               WG_CONTROL_MAX, ninput, noutput);
    return NULL;
  }
  wg_control *c = calloc(1, sizeof *c);
  if (c == NULL) {
    wg_err_set(err, WG_ENOMEM, "out of memory creating a control description");
    return NULL;
  }
  c->n = n;
  c->ninput = ninput;
  c->noutput = noutput;
  c->Qc = wg_mat_new(n, ninput, WG_REAL, err);
  c->Ly = c->Qc ? wg_mat_new(noutput, n, WG_REAL, err) : NULL;
  c->Lu = c->Ly ? wg_mat_new(noutput, ninput, WG_REAL, err) : NULL;
  if (c->Lu == NULL) {
    wg_control_free(c);
    return NULL;
  }
  return c;
}

void wg_control_free(wg_control *c) {
  if (c == NULL) return;
  wg_mat_free(c->Qc);
  wg_mat_free(c->Ly);
  wg_mat_free(c->Lu);
  free(c);
}

static int name_index(const char names[][WG_CONTROL_NAMELEN], int count, const char *name) {
  if (name == NULL) return -1;
  for (int i = 0; i < count; i++)
    if (strcmp(names[i], name) == 0) return i;
  return -1;
}

int wg_control_input_index(const wg_control *c, const char *name) {
  return c != NULL ? name_index(c->input_name, c->ninput, name) : -1;
}

int wg_control_output_index(const wg_control *c, const char *name) {
  return c != NULL ? name_index(c->output_name, c->noutput, name) : -1;
}

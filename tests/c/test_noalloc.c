/* "No allocation in the vector-field hot path" (issue 4): the composed system's f, its
 * Jacobian and switching functions, and a stepper's advance (stages, error control, events,
 * dense output, restarts) allocate nothing once the stepper exists; nor do the ROM load
 * solvers' steps (issue 7: Leishman-Beddoes, Wagner, a trained NARX network). Checked by wrapping malloc,
 * calloc and realloc at link time (-Wl,--wrap, tests/CMakeLists.txt) and counting the calls
 * made while `counting` is set. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wagner/deriv.h"
#include "wagner/lb.h"
#include "wagner/nl.h"
#include "wagner/ode.h"
#include "wagner/rom.h"
#include "wagner/section.h"
#include "wg_lee.h"
#include "wg_test.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t m, size_t n);
void *__real_realloc(void *p, size_t n);
static int counting = 0;
static long nalloc = 0;
void *__wrap_malloc(size_t n) {
  if (counting) nalloc++;
  return __real_malloc(n);
}
void *__wrap_calloc(size_t m, size_t n) {
  if (counting) nalloc++;
  return __real_calloc(m, n);
}
void *__wrap_realloc(void *p, size_t n) {
  if (counting) nalloc++;
  return __real_realloc(p, n);
}

static void need(wg_status st, const wg_err *err, const char *what) {
  if (st != WG_OK) {
    fprintf(stderr, "%s failed: %s\n", what, err->msg);
    exit(1);
  }
}

int main(void) {
  wg_err err;
  wg_model *m = wg_test_lee_model(&err);
  need(m ? WG_OK : err.status, &err, "section");
  wg_nl *cub = wg_test_cubic_alpha(80.0, &err), *fp = wg_nl_new(WG_NL_FREEPLAY, 2, &err);
  need(cub && fp ? WG_OK : err.status, &err, "elements");
  fp->a[0] = 1.0, fp->K = 1.0, fp->delta = 0.02, fp->relative = 1;
  const wg_nl *el[2] = {cub, fp};
  wg_system *s = wg_system_model(m, 2, el, 10.0, 1.0, 0.0, &err);
  need(s ? WG_OK : err.status, &err, "compose");
  double x[8] = {0.05, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, dx[8], J[64], g[2];

  counting = 1;
  for (int k = 0; k < 1000; k++) {
    x[2] = 1e-3 * k;
    need(wg_system_f(s, 0.0, x, dx, &err), &err, "f");
    need(wg_system_sw(s, 0.0, x, g, &err), &err, "sw");
  }
  for (int k = 0; k < 100; k++) need(wg_system_jac(s, 0.0, x, J, &err), &err, "jac");
  counting = 0;
  WG_CHECK_INT(nalloc, 0);
  fprintf(stderr, "  f, switching functions, Jacobian: %ld allocations\n", nalloc);

  /* the core's derivative family (wagner/deriv.h): after the first directional derivative
   * has sized s->dwork, no call allocates */
  {
    double D[64], D2[64], Jfd[64], v[8] = {1.0, -0.5, 0.2, 0.1, 0.0, 0.0, 0.0, 0.0};
    need(wg_deriv_dirjac(s, x, v, 1.0, D, &err), &err, "dirjac (sizing)");
    need(wg_system_jac(s, 0.0, x, J, &err), &err, "jac");
    nalloc = 0;
    counting = 1;
    for (int k = 0; k < 20; k++) {
      need(wg_deriv_jac_fd(s, 0.0, x, NULL, Jfd, &err), &err, "jac_fd");
      need(wg_deriv_jac_fd4(s, 0.0, x, Jfd, &err), &err, "jac_fd4");
      need(wg_deriv_dirjac(s, x, v, 1.0, D, &err), &err, "dirjac");
      need(wg_deriv_dir2jac(s, x, v, J, 1.0, D2, &err), &err, "dir2jac");
      need(wg_system_jac_fd(s, 0.0, x, D, &err), &err, "wg_system_jac_fd");
    }
    /* dJ/dp in an element's parameter (a model field or U would rebuild the model's own
     * matrices, which is the model's business, not the derivatives') */
    int ik3 = wg_system_param_index(s, "poly.k3");
    WG_CHECK(ik3 >= 0);
    for (int k = 0; k < 20 && ik3 >= 0; k++) need(wg_deriv_jac_p(s, ik3, x, D, &err), &err, "jac_p");
    counting = 0;
    fprintf(stderr, "  derivative family (fd, fd4, D_v J, D_v^2 J, dJ/dp): %ld allocations\n",
            nalloc);
    WG_CHECK_INT(nalloc, 0);
    /* and the fourth-order differences agree with the analytic Jacobian */
    need(wg_deriv_jac_fd4(s, 0.0, x, Jfd, &err), &err, "jac_fd4");
    double worst = 0.0, scale = 0.0;
    for (int q = 0; q < 64; q++) {
      worst = fmax(worst, fabs(Jfd[q] - J[q]));
      scale = fmax(scale, fabs(J[q]));
    }
    WG_CHECK(worst <= 1e-8 * scale);
  }

  /* every method, with the freeplay's events on (DOPRI5, DOP853 and RK4 stop on them) */
  for (int meth = 0; meth < WG_ODE_METHOD_COUNT; meth++) {
    wg_ode_opts o;
    wg_ode_opts_default(&o);
    o.method = (wg_ode_method)meth;
    o.rtol = 1e-8, o.atol = 1e-10, o.h = 1e-2;
    wg_ode *ode = wg_ode_new(s, &o, &err);
    need(ode ? WG_OK : err.status, &err, "wg_ode_new");
    need(wg_ode_init(ode, 0.0, x, &err), &err, "init");
    /* the first advance may size lazily-grown state (CVODE's first call); count the second */
    need(wg_ode_advance(ode, 10.0, NULL, &err), &err, "advance");
    nalloc = 0;
    counting = 1;
    need(wg_ode_advance(ode, 200.0, NULL, &err), &err, "advance");
    counting = 0;
    const wg_ode_stats *st = wg_ode_get_stats(ode);
    fprintf(stderr, "  %-12s %6ld steps, %4ld events: %ld allocations\n",
            wg_ode_method_name((wg_ode_method)meth), st->steps, st->events, nalloc);
    WG_CHECK_INT(nalloc, 0);
    WG_CHECK(st->events > 0);
    wg_ode_free(ode);
  }
  /* load-solver steps: Leishman-Beddoes, Wagner and a NARX network */
  {
    wg_lb_params lp;
    need(wg_lb_params_naca0012(0.3, &lp, &err), &err, "naca0012");
    wg_loads_lb *lbs = NULL;
    wg_loads llb, lwg, lnx;
    need(wg_loads_lb_new(&lbs, &llb, &lp, -0.5, 0.2, 0.5, &err), &err, "lb loads");
    wg_loads_wagner wl;
    need(wg_loads_wagner_init(&wl, &lwg, -0.5, 0.165, 0.0455, 0.335, 0.3, 0.5, &err), &err, "wagner loads");
    /* a small network on a synthetic record */
    enum { N = 200 };
    double ud[2 * N], yd[2 * N];
    for (int k = 0; k < N; k++) {
      ud[k] = 0.1 * sin(0.2 * k), ud[N + k] = 0.05 * cos(0.13 * k);
      yd[k] = 2 * ud[k] + ud[N + k], yd[N + k] = ud[k] * ud[N + k];
    }
    wg_mat U, Y;
    wg_mat_init(&U, N, 2, WG_REAL, ud);
    wg_mat_init(&Y, N, 2, WG_REAL, yd);
    const wg_mat *Us[1] = {&U}, *Ys[1] = {&Y};
    wg_rbf_opts ro;
    wg_rbf_opts_default(&ro);
    ro.sigma = 2.0;
    wg_narx *nx = NULL;
    need(wg_narx_train(&nx, 1, Us, Ys, 2, 2, 0.5, 1, 0, &ro, &err), &err, "narx");
    wg_narx_run *run = NULL;
    need(wg_narx_run_new(nx, &run, &lnx, &err), &err, "narx run");
    wg_loads *all[3] = {&llb, &lwg, &lnx};
    const char *names[3] = {"lb", "wagner", "narx"};
    for (int i = 0; i < 3; i++) {
      double q0[2] = {0.0, 0.0}, f[2];
      need(all[i]->reset(all[i]->ctx, q0, &err), &err, "reset");
      nalloc = 0;
      counting = 1;
      for (int k = 0; k < 2000; k++) {
        double q[2] = {0.02 * sin(0.05 * k), 0.2 * sin(0.1 * k)};
        double qd[2] = {0.001 * cos(0.05 * k), 0.02 * cos(0.1 * k)};
        all[i]->step(all[i]->ctx, q, qd, f, &err);
      }
      counting = 0;
      fprintf(stderr, "  loads %-8s 2000 steps: %ld allocations\n", names[i], nalloc);
      WG_CHECK_INT(nalloc, 0);
    }
    wg_narx_run_free(run);
    wg_narx_free(nx);
    wg_loads_lb_free(lbs);
  }
  wg_system_free(s);
  wg_nl_free(cub);
  wg_nl_free(fp);
  wg_model_free(m);
  return wg_test_report("test_noalloc");
}

/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: correlating a design's budget with an identified test (include/kcsteer/identify.h).
 *
 * Variables are the relative changes x_i = d_i / row_i of the model's non-zero rows, so
 * the least-change objective sum x_i^2 treats a 10 % change of a large row and of a small
 * one alike. The constraints (deg/g, so Ipopt's tolerance is a fraction of a deg/g) are
 * sum_front row_i x_i = Df_test - Df_model and sum_rear row_i x_i = Dr_test - Dr_model,
 * or, without a sideslip channel, sum_front row x - sum_rear row x = K_test - K_model. The
 * problem is a least-norm one with a closed form (d_i = row_i^2 c / sum row_j^2 per
 * constraint), which the tests check; it goes through kcs_optim_nlp_run() as optimise does
 * so that bounds or design-level variables can be added on the same path.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/identify.h>
#include <kcsteer/optim.h>

#include "../base/base.h"

#define DEG_PER_G (57.29577951308232 * 9.80665)

typedef struct corr_ctx {
    size_t n, m;
    double coef[2][KCS_CORRELATION_MAX_ROWS]; /* constraint j: sum coef[j][i] x_i, deg/g */
} corr_ctx;

static int cb_f(const double *x, double *obj, void *payload)
{
    const corr_ctx *c = payload;
    double s = 0;
    for (size_t i = 0; i < c->n; i++)
        s += x[i] * x[i];
    *obj = s;
    return KCS_OK;
}

static int cb_grad(const double *x, double *grad, void *payload)
{
    const corr_ctx *c = payload;
    for (size_t i = 0; i < c->n; i++)
        grad[i] = 2.0 * x[i];
    return KCS_OK;
}

static int cb_g(const double *x, double *gx, void *payload)
{
    const corr_ctx *c = payload;
    for (size_t j = 0; j < c->m; j++) {
        double s = 0;
        for (size_t i = 0; i < c->n; i++)
            s += c->coef[j][i] * x[i];
        gx[j] = s;
    }
    return KCS_OK;
}

static int cb_jac(const double *x, double *jac, void *payload)
{
    (void)x;
    const corr_ctx *c = payload;
    for (size_t j = 0; j < c->m; j++)
        for (size_t i = 0; i < c->n; i++)
            jac[j * c->n + i] = c->coef[j][i];
    return KCS_OK;
}

static int by_change(const void *pa, const void *pb)
{
    const kcs_correlation_row *a = pa, *b = pb;
    double ra = fabs(a->change_rad_per_mps2 / a->model_rad_per_mps2);
    double rb = fabs(b->change_rad_per_mps2 / b->model_rad_per_mps2);
    return (ra < rb) - (ra > rb);
}

int kcs_identify_correlate(kcs_correlation *out, const kcs_budget *model,
                           const kcs_identify_result *test, kcs_error *err)
{
    kcs_srcloc none = {NULL, 0, 0};
    memset(out, 0, sizeof *out);
    out->solver_status = "not run";
    out->uses_sideslip = test->has_sideslip && isfinite(test->dr_rad_per_mps2.value);
    out->k_model = model->k_rad_per_mps2;
    out->df_model = model->df_rad_per_mps2;
    out->dr_model = model->dr_rad_per_mps2;
    out->k_test = test->k_rad_per_mps2.value;
    out->df_test = out->uses_sideslip ? test->df_rad_per_mps2.value : (double)NAN;
    out->dr_test = out->uses_sideslip ? test->dr_rad_per_mps2.value : (double)NAN;
    corr_ctx c;
    memset(&c, 0, sizeof c);
    c.m = out->uses_sideslip ? 2 : 1;
    int have[2] = {0, 0};
    for (int axle = 0; axle < 2; axle++)
        for (int row = 0; row < KCS_ROW_COUNT; row++) {
            double v = axle ? model->rear[row] : model->front[row];
            if (v == 0.0 || !isfinite(v))
                continue;
            kcs_correlation_row *cr = &out->rows[c.n];
            cr->rear = axle;
            cr->row = (kcs_budget_row)row;
            cr->model_rad_per_mps2 = v;
            double coef = v * DEG_PER_G;
            if (out->uses_sideslip)
                c.coef[axle][c.n] = coef;
            else
                c.coef[0][c.n] = axle ? -coef : coef;
            have[axle] = 1;
            c.n++;
        }
    double target[2];
    if (out->uses_sideslip) {
        target[0] = (out->df_test - out->df_model) * DEG_PER_G;
        target[1] = (out->dr_test - out->dr_model) * DEG_PER_G;
    } else {
        target[0] = (out->k_test - out->k_model) * DEG_PER_G;
    }
    if (c.n == 0 || (out->uses_sideslip && (!have[0] || !have[1])))
        return kcs_error_set(err, KCS_EINFEASIBLE, none,
                             "the model's budget has no non-zero row on the %s axle to move",
                             !have[0] ? "front" : "rear");
    double lo[KCS_CORRELATION_MAX_ROWS], hi[KCS_CORRELATION_MAX_ROWS], x0[KCS_CORRELATION_MAX_ROWS];
    for (size_t i = 0; i < c.n; i++) {
        lo[i] = -1e3;
        hi[i] = 1e3;
        x0[i] = 0.0;
    }
    /* The row shifts x: equality constraints g(x) = target, loose bounds. */
    kcs_optim_nlp nlp = {
        .n = c.n, .m = c.m, .x_lower = lo, .x_upper = hi, .x_start = x0,
        .g_lower = target, .g_upper = target, .payload = &c,
        .cb = {.f = cb_f, .g = cb_g, .grad_f = cb_grad, .jac_g = cb_jac},
    };
    kcs_optim_options oo = KCS_OPTIM_OPTIONS_INIT;
    oo.scale_bounds = 0;
    oo.tol = 1e-10;
    kcs_optim_result res = KCS_OPTIM_RESULT_INIT;
    int rc = kcs_optim_nlp_run(&res, &nlp, &oo, err);
    out->solver_status = res.backend_status_name;
    if (rc == KCS_OK) {
        out->n = c.n;
        out->objective = res.objective;
        for (size_t i = 0; i < c.n; i++)
            out->rows[i].change_rad_per_mps2 = res.x[i] * out->rows[i].model_rad_per_mps2;
        qsort(out->rows, c.n, sizeof out->rows[0], by_change);
    }
    kcs_optim_result_dispose(&res);
    return rc;
}

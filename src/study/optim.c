/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the optimiser layer's parts that do not call Ipopt (include/kcsteer/optim.h):
 * argument checks, the result's lifetime, the finite-difference stencils and the reading
 * of the derivative checker's report. optim_ipopt.c is the only file that includes
 * IpStdCInterface.h.
 */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/optim.h>

#include "../base/base.h"
#include "optim_priv.h"

static const kcs_srcloc nowhere;

/* The stencil of variable i. side 0: central where it fits, else one-sided into the
 * side with more room; side +1 / -1: one-sided in that direction (the retry when a
 * point of the first choice could not be evaluated). k = 0 when there is no room. */
void kcs_optim__stencil(stencil *s, double xi, double lb, double ub, double typ, int side)
{
    double h = cbrt(DBL_EPSILON) * fmax(fabs(xi), typ);
    s->c0 = 0.0;
    s->k = 0;
    if (side == 0 && xi + h <= ub && xi - h >= lb) {
        const double hp = (xi + h) - xi, hm = xi - (xi - h);
        s->k = 2;
        s->d[0] = hp;
        s->d[1] = -hm;
        s->c[0] = 1.0 / (hp + hm);
        s->c[1] = -1.0 / (hp + hm);
        return;
    }
    /* One-sided; shrink when the room is short. */
    const double room_up = ub - xi, room_dn = xi - lb;
    const double sign = side ? side : room_up >= room_dn ? 1.0 : -1.0;
    const double room = sign > 0 ? room_up : room_dn;
    if (!(room > 0))
        return; /* fixed variable (or no room on the side asked for): no derivative */
    if (2.0 * h > room)
        h = 0.5 * room;
    const double d1 = (xi + sign * h) - xi, d2 = (xi + 2.0 * sign * h) - xi;
    if (d1 == 0.0 || d2 == d1)
        return;
    s->k = 2;
    s->d[0] = d1;
    s->d[1] = d2;
    s->c0 = -(d1 + d2) / (d1 * d2);
    s->c[0] = d2 / (d1 * (d2 - d1));
    s->c[1] = -d1 / (d2 * (d2 - d1));
}

/*
 * Ipopt 3.11 (IpTNLPAdapter.cpp, CheckDerivatives) ends its report with one of
 *     "No errors detected by derivative checker."         (J_SUMMARY)
 *     "Derivative checker detected %d error(s)."           (J_WARNING)
 * and prints each flagged entry as a line starting with '*' (J_WARNING). Checked on
 * 3.11.9 with an output file at print level J_WARNING (4). Returns the count, or -1
 * when neither line is found. The report goes to the messenger @p m.
 */
int kcs_optim__derivative_report(const char *path, const kcs_messenger *m)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return -1;
    char line[512];
    int errors = -1, in_report = 0;
    while (fgets(line, sizeof line, fp)) {
        int k;
        if (strstr(line, "Starting derivative checker"))
            in_report = 1;
        if (in_report && line[0] != '\n')
            kcs_message(m, "%s", line);
        if (strstr(line, "No errors detected by derivative checker.")) {
            errors = 0;
            in_report = 0;
        } else if (sscanf(line, " Derivative checker detected %d error", &k) == 1) {
            errors = k;
            in_report = 0;
        }
    }
    fclose(fp);
    return errors;
}

int kcs_optim__check_problem(const kcs_optim_nlp *nlp, kcs_error *err)
{
    if (!nlp)
        return kcs_error_set(err, KCS_EINVAL, nowhere, "invalid argument: 'nlp'");
    if (nlp->n < 1 || nlp->n > INT_MAX)
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "the number of variables must be in 1..%d, got %zu", INT_MAX, nlp->n);
    if (nlp->m > INT_MAX || (nlp->m > 0 && nlp->n > (size_t)INT_MAX / nlp->m))
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "%zu constraints x %zu variables is too large a dense Jacobian",
                             nlp->m, nlp->n);
    if (!nlp->x_lower || !nlp->x_upper || !nlp->x_start)
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "x_lower, x_upper and x_start are required");
    if (!nlp->cb.f)
        return kcs_error_set(err, KCS_EINVAL, nowhere, "the objective callback f is required");
    if (nlp->m > 0 && (!nlp->cb.g || !nlp->g_lower || !nlp->g_upper))
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "%zu constraints need g, g_lower and g_upper", nlp->m);
    for (size_t i = 0; i < nlp->n; i++) {
        const double l = nlp->x_lower[i], u = nlp->x_upper[i];
        if (isnan(l) || isnan(u) || l > u || l == HUGE_VAL || u == -HUGE_VAL)
            return kcs_error_set(err, KCS_EINVAL, nowhere,
                                 "variable %zu has invalid bounds [%g, %g]", i, l, u);
        if (!isfinite(nlp->x_start[i]))
            return kcs_error_set(err, KCS_EINVAL, nowhere,
                                 "variable %zu has a non-finite start value %g", i,
                                 nlp->x_start[i]);
        if (nlp->x_scale && !(isfinite(nlp->x_scale[i]) && nlp->x_scale[i] > 0))
            return kcs_error_set(err, KCS_EINVAL, nowhere,
                                 "variable %zu: scale must be finite and > 0, got %g", i,
                                 nlp->x_scale[i]);
        if (nlp->x_typical && !(isfinite(nlp->x_typical[i]) && nlp->x_typical[i] > 0))
            return kcs_error_set(err, KCS_EINVAL, nowhere,
                                 "variable %zu: typical magnitude must be finite and > 0, got %g",
                                 i, nlp->x_typical[i]);
    }
    for (size_t j = 0; j < nlp->m; j++) {
        const double l = nlp->g_lower[j], u = nlp->g_upper[j];
        if (isnan(l) || isnan(u) || l > u || l == HUGE_VAL || u == -HUGE_VAL)
            return kcs_error_set(err, KCS_EINVAL, nowhere,
                                 "constraint %zu has invalid bounds [%g, %g]", j, l, u);
    }
    return KCS_OK;
}

int kcs_optim__check_options(const kcs_optim_options *o, kcs_error *err)
{
    if (o->version != KCS_OPTIM_OPTIONS_VERSION)
        return kcs_error_set(err, KCS_EINVAL, nowhere,
                             "options version %d is not supported (expected %d)", o->version,
                             KCS_OPTIM_OPTIONS_VERSION);
    if (!(isfinite(o->tol) && o->tol > 0))
        return kcs_error_set(err, KCS_EINVAL, nowhere, "tol must be finite and > 0, got %g",
                             o->tol);
    if (o->max_iter < 0)
        return kcs_error_set(err, KCS_EINVAL, nowhere, "max_iter must be >= 0, got %d",
                             o->max_iter);
    return KCS_OK;
}

void kcs_optim_result_init(kcs_optim_result *r)
{
    const kcs_optim_result empty = KCS_OPTIM_RESULT_INIT;
    *r = empty;
}

void kcs_optim_result_dispose(kcs_optim_result *r)
{
    if (!r)
        return;
    free(r->x);
    free(r->g);
    free(r->mult_g);
    free(r->mult_x_lower);
    free(r->mult_x_upper);
    free(r->history);
    kcs_optim_result_init(r);
}


/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: valve-curve knots as free parameters (kcs_vehicle_valve_field()). A parameter
 * is a pressure increment of one interval (monotone for increments >= 0) or the rise of an
 * interval above the previous interval's slope (monotone and convex for rises >= 0). The
 * pressures are linear in the parameters, p = A theta, so setting one parameter adds
 * (new - old) times column k of A to the pressures: the others keep their values whatever
 * the order in which they are set.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include <kcsteer/curve.h>
#include <kcsteer/design.h>

#include "../base/base.h"
#include "design_priv.h"

static kcs_curve *curve_of(kcs_vehicle *v, int curve)
{
    kcs_steering *s = &v->steering;
    if (curve < 0)
        return s->valve_family_n ? NULL : s->valve_curve.n >= 2 ? &s->valve_curve : NULL;
    return (size_t)curve < s->valve_family_n && s->valve_family[curve].n >= 2 ? &s->valve_family[curve]
                                                                             : NULL;
}

const kcs_curve *kcs_vehicle_valve_curve(const kcs_vehicle *v, int curve)
{
    return v ? curve_of((kcs_vehicle *)v, curve) : NULL;
}

int kcs_vehicle_valve_field(kcs_field_ref *out, const kcs_vehicle *v, int curve, size_t knot,
                            int kind, kcs_error *err)
{
    if (!out || !v || (kind != KCS_FIELD_VALVE_INCREMENT && kind != KCS_FIELD_VALVE_CONVEX))
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "no valve-curve field given");
    const kcs_steering *s = &v->steering;
    if (curve < 0 && s->valve_family_n)
        return kcs_error_set(err, KCS_EINVAL, NOLOC,
                             "the design gives steering.valve_curves, not steering.valve_curve");
    if (curve >= 0 && (size_t)curve >= s->valve_family_n)
        return s->valve_family_n
                   ? kcs_error_set(err, KCS_EINVAL, NOLOC,
                                   "steering.valve_curves[%d] does not exist: the design has %zu "
                                   "valve curves, [0] to [%zu]", curve, s->valve_family_n,
                                   s->valve_family_n - 1)
                   : kcs_error_set(err, KCS_EINVAL, NOLOC,
                                   "steering.valve_curves[%d] does not exist: the design gives no "
                                   "steering.valve_curves", curve);
    const kcs_curve *c = kcs_vehicle_valve_curve(v, curve);
    if (!c)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "the design has no %s",
                             curve < 0 ? "steering.valve_curve" : "valve curve there");
    if (knot < 1 || knot >= c->n)
        return kcs_error_set(err, KCS_EINVAL, NOLOC, "knot %zu of a %zu-point valve curve does not "
                             "exist (1 to %zu)", knot, c->n, c->n - 1);
    /* The offset is the curve's: what reads the steering (spec_eval.c) sees it there. */
    const size_t off = curve < 0 ? offsetof(kcs_vehicle, steering.valve_curve)
                                 : offsetof(kcs_vehicle, steering.valve_family) + (size_t)curve * sizeof(kcs_curve);
    *out = (kcs_field_ref){curve < 0 ? "steering.valve_curve.pressure" : "steering.valve_curves.pressure",
                           off, "Pa", "MPa", 1e6, 0.0, HUGE_VAL, 0, 0, ">= 0", kind, curve, knot};
    return KCS_OK;
}

/* dp[j]/dtheta[k] of the field's shape. */
static double column(const kcs_curve *c, int kind, size_t k, size_t j)
{
    if (j < k)
        return 0.0;
    if (kind == KCS_FIELD_VALVE_INCREMENT)
        return 1.0;
    /* s[m] = sum_{i <= m} theta[i]/h[i], p[j] = sum_{m <= j} h[m] s[m]. */
    double a = 0.0;
    for (size_t m = k; m <= j; m++)
        a += (c->x[m] - c->x[m - 1]) / (c->x[k] - c->x[k - 1]);
    return a;
}

double kcs_design__valve_get(const kcs_vehicle *v, const kcs_field_ref *f)
{
    const kcs_curve *c = kcs_vehicle_valve_curve(v, f->curve);
    if (!c || f->knot < 1 || f->knot >= c->n)
        return (double)NAN;
    const size_t k = f->knot;
    const double dk = c->y[k] - c->y[k - 1];
    if (f->kind == KCS_FIELD_VALVE_INCREMENT || k == 1)
        return dk;
    const double hk = c->x[k] - c->x[k - 1], hp = c->x[k - 1] - c->x[k - 2];
    return dk - (c->y[k - 1] - c->y[k - 2]) * hk / hp;
}

void kcs_design__valve_set(kcs_vehicle *v, const kcs_field_ref *f, double si)
{
    kcs_curve *c = curve_of(v, f->curve);
    if (!c || f->knot < 1 || f->knot >= c->n)
        return;
    const double delta = si - kcs_design__valve_get(v, f);
    for (size_t j = f->knot; j < c->n; j++)
        c->y[j] += delta * column(c, f->kind, f->knot, j);
    kcs_curve_prepare_odd(c);
}

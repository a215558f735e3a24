/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the constant-ax sweep (docs/traction.md). The per-wheel model of sweep.c with
 * the traction model of the budget: wheel loads shifted by m ax h / (2 L), each axle's
 * lateral characteristic scaled by its friction-ellipse factor g_i (camber thrust keeps
 * its static value), Fx_f delta at the front axle shared between the axle tyre forces by
 * the yaw balance, and each wheel's Fx_i/2 acting on the patch moved Fy_w / k_lat.
 */
#include <math.h>
#include <string.h>

#include <kcsteer/traction.h>

#include "../base/base.h"
#include "sweep_priv.h"

int kcs_sweep__ax_setup(sweep_ax *s, const kcs_vehicle *v, double ax, kcs_error *err)
{
    memset(s, 0, sizeof *s);
    s->g[0] = s->g[1] = 1.0;
    s->kappa_hold = -1.0;
    if (ax == 0.0)
        return KCS_OK;
    kcs_traction_state ts;
    int rc = kcs_traction_state_compute(&ts, v, ax, err);
    if (rc)
        return rc;
    const double L = v->a_m + v->b_m, m = v->mass_kg, g = KCS_G_MPS2;
    const double w0[2] = {m * g * v->b_m / L, m * g * v->a_m / L};
    const double pf = v->front.pneumatic_trail_m, pr = v->rear.pneumatic_trail_m;
    const kcs_axle *axes[2] = {&v->front, &v->rear};
    s->ax = ax;
    for (int i = 0; i < 2; i++) {
        s->g[i] = ts.ellipse[i];
        s->dfz[i] = 0.5 * (ts.load_n[i] - w0[i]);
        const double klat = axes[i]->tyre_lateral_stiffness_n_per_m;
        s->dmz[i] = klat > 0.0 ? 0.5 * ts.fx_n[i] / klat : 0.0;
    }
    s->fxf = ts.fx_n[0];
    s->kf = (L + pr) / (L + pr - pf);
    s->kr = pf / (L + pr - pf);
    s->arm = pf + v->steering.caster_trail_m;
    return KCS_OK;
}

void kcs_sweep__ax_forces(double out[2], const sweep_ax *s, double delta)
{
    out[0] = -s->kf * s->fxf * delta;
    out[1] = s->kr * s->fxf * delta;
}

double kcs_sweep__ax_rack_force(const sweep_ax *s, double yf)
{
    /* Both front wheels' moments dmz yf/2 on the rack, as a force at the trail arm. */
    return s->arm > 0.0 ? yf + s->dmz[0] * yf / s->arm : yf;
}

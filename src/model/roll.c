/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: roll stiffness from springs and anti-roll bars, roll gradient with the
 * gravity term, and per-wheel lateral load transfer (docs/physics.md 5.2, after kktse's
 * simplified lateral load transfer analysis: total mass treated as sprung, unsprung
 * mass and tyre vertical compliance neglected).
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <kcsteer/roll.h>

#include "../base/base.h"

/* The key behind an axle's roll stiffness: the anti-roll bar, the springs or the value. */
static const char *stiffness_key(const kcs_vehicle *v, int front)
{
    const kcs_axle *ax = front ? &v->front : &v->rear;
    if (ax->anti_roll_bar.diameter_m > 0.0)
        return front ? "front.anti_roll_bar.diameter" : "rear.anti_roll_bar.diameter";
    if (ax->spring_rate_n_per_m > 0.0)
        return front ? "front.spring_rate" : "rear.spring_rate";
    return front ? "front.roll_stiffness" : "rear.roll_stiffness";
}

/* Results that are not finite come from values far outside any vehicle: name the key. */
static int finite_or_blame(const kcs_roll_props *p, const kcs_vehicle *v, kcs_error *err)
{
    const kcs_roll_axle *ax[2] = {&p->front, &p->rear};
    for (int i = 0; i < 2; i++) {
        const char *name = i ? "rear" : "front";
        if (!isfinite(ax[i]->stiffness_nm_per_rad)) {
            kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                          "the %s roll stiffness is not a finite number (a value far outside the "
                          "range of road vehicles)", name);
            kcs_error_key(err, NULL, stiffness_key(v, !i), NULL);
            return KCS_ERANGE;
        }
    }
    if (!isfinite(p->gradient_rad_per_mps2)) {
        kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                      "the roll gradient is not a finite number (a value far outside the range "
                      "of road vehicles)");
        kcs_error_key(err, NULL, p->gradient_given ? "roll.gradient" : "vehicle.cg_height", NULL);
        return KCS_ERANGE;
    }
    for (int i = 0; i < 2; i++) {
        if (!isfinite(ax[i]->load_transfer_n_per_mps2)) {
            const char *name = i ? "rear" : "front";
            const kcs_axle *a = i ? &v->rear : &v->front;
            kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                          "the %s load transfer is not a finite number (a value far outside the "
                          "range of road vehicles)", name);
            kcs_error_key(err, name, isfinite(ax[i]->geometric_transfer_n_per_mps2) &&
                                         isfinite(a->roll_centre_height_m / a->track_m)
                                     ? "vehicle.cg_height" : "roll_centre_height", "track");
            return KCS_ERANGE;
        }
    }
    return KCS_OK;
}

/* kcs_roll_compute() writes every field but the transfers it splits only with a CG
 * height and a track, and the padding after gradient_given: those it zeroes, as a memset
 * of the whole would (a rep stos: a quarter of the roll solve's time in the budget
 * benchmark). A new field must be written or zeroed there: the size below is the reminder. */
_Static_assert(sizeof(kcs_roll_props) == 8 * (2 * 7 + 5 + 1 + 2),
               "a new kcs_roll_props field: write it or zero it in kcs_roll_compute()");

int kcs_roll_compute(kcs_roll_props *out, const kcs_vehicle *v, kcs_error *err)
{
    out->front.geometric_transfer_n_per_mps2 = out->front.elastic_transfer_n_per_mps2 = 0.0;
    out->rear.geometric_transfer_n_per_mps2 = out->rear.elastic_transfer_n_per_mps2 = 0.0;
    memset(&out->gradient_given, 0, offsetof(kcs_roll_props, gradient_derived_rad_per_mps2) -
                                        offsetof(kcs_roll_props, gradient_given));
    const double L = v->a_m + v->b_m, m = v->mass_kg;
    const double mf = m * v->b_m / L, mr = m * v->a_m / L;
    double kf = kcs_roll_axle_stiffness(&v->front, &out->front.spring_stiffness_nm_per_rad,
                                        &out->front.bar_stiffness_nm_per_rad);
    double kr = kcs_roll_axle_stiffness(&v->rear, &out->rear.spring_stiffness_nm_per_rad,
                                        &out->rear.bar_stiffness_nm_per_rad);
    out->front.stiffness_nm_per_rad = kf;
    out->rear.stiffness_nm_per_rad = kr;
    out->front.static_wheel_load_n = 0.5 * mf * KCS_G_MPS2;
    out->rear.static_wheel_load_n = 0.5 * mr * KCS_G_MPS2;
    const int known = kf > 0.0 && kr > 0.0;
    out->total_stiffness_nm_per_rad = known ? kf + kr : 0.0;
    out->stiffness_distribution_front =
        known ? kf / (kf + kr)
              : (v->roll.stiffness_distribution_front >= 0.0 ? v->roll.stiffness_distribution_front : 0.5);
    out->roll_axis_height_m = (v->b_m * v->front.roll_centre_height_m + v->a_m * v->rear.roll_centre_height_m) / L;
    out->roll_arm_m = v->cg_height_m > 0.0 ? v->cg_height_m - out->roll_axis_height_m : 0.0;
    const double mh1 = m * out->roll_arm_m;
    out->gradient_derived_rad_per_mps2 = (double)NAN;
    if (known && v->cg_height_m > 0.0) {
        double denom = kf + kr - mh1 * KCS_G_MPS2;
        out->gradient_given = v->roll.gradient_rad_per_mps2 >= 0.0;
        if (!(denom > 0.0) && !out->gradient_given) {
            if (!isfinite(denom))
                kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                              "the roll gradient cannot be computed: the roll stiffness or the "
                              "gravity roll moment is not a finite number (a value far outside "
                              "the range of road vehicles)");
            else
                kcs_error_set(err, KCS_ERANGE, (kcs_srcloc){0},
                              "total roll stiffness (%.1f N*m/deg) does not exceed the gravity "
                              "roll moment m g h1 (%.1f N*m/deg): the body would roll over",
                              (kf + kr) / KCS_DEG_PER_RAD, mh1 * KCS_G_MPS2 / KCS_DEG_PER_RAD);
            kcs_error_key(err, NULL, "vehicle.cg_height", stiffness_key(v, kf <= kr));
            /* What the solve did not reach is 0, as it always was. */
            out->gradient_rad_per_mps2 = out->lltd_front = 0.0;
            out->front.load_transfer_n_per_mps2 = out->rear.load_transfer_n_per_mps2 = 0.0;
            return KCS_ERANGE;
        }
        /* A given gradient stands; the derived one exists only with a positive margin. */
        out->gradient_derived_rad_per_mps2 = denom > 0.0 ? mh1 / denom : (double)NAN;
    }
    out->gradient_given = v->roll.gradient_rad_per_mps2 >= 0.0;
    out->gradient_rad_per_mps2 =
        out->gradient_given ? v->roll.gradient_rad_per_mps2
                            : (isfinite(out->gradient_derived_rad_per_mps2) ? out->gradient_derived_rad_per_mps2 : 0.0);
    if (v->cg_height_m > 0.0) {
        const double moment = mh1 * (1.0 + KCS_G_MPS2 * out->gradient_rad_per_mps2);
        const double rsd = out->stiffness_distribution_front;
        if (v->front.track_m > 0.0) {
            out->front.geometric_transfer_n_per_mps2 = mf * v->front.roll_centre_height_m / v->front.track_m;
            out->front.elastic_transfer_n_per_mps2 = rsd * moment / v->front.track_m;
        }
        if (v->rear.track_m > 0.0) {
            out->rear.geometric_transfer_n_per_mps2 = mr * v->rear.roll_centre_height_m / v->rear.track_m;
            out->rear.elastic_transfer_n_per_mps2 = (1.0 - rsd) * moment / v->rear.track_m;
        }
    }
    out->front.load_transfer_n_per_mps2 =
        out->front.geometric_transfer_n_per_mps2 + out->front.elastic_transfer_n_per_mps2;
    out->rear.load_transfer_n_per_mps2 =
        out->rear.geometric_transfer_n_per_mps2 + out->rear.elastic_transfer_n_per_mps2;
    const double total = out->front.load_transfer_n_per_mps2 + out->rear.load_transfer_n_per_mps2;
    out->lltd_front = total != 0.0 ? out->front.load_transfer_n_per_mps2 / total : (double)NAN;
    return finite_or_blame(out, v, err);
}

/* Does the roll solve of @p v fail (into @p e)? Only asked when the loader's rules let
 * the gradient be derived. */
static int rolls_over(const kcs_vehicle *v, kcs_error *e)
{
    const int geometry_ok = v->a_m > 0.0 && v->b_m > 0.0 && v->mass_kg > 0.0;
    if (!(kcs_roll_axle_stiffness(&v->front, NULL, NULL) > 0.0 &&
          kcs_roll_axle_stiffness(&v->rear, NULL, NULL) > 0.0 && v->roll.gradient_rad_per_mps2 < 0.0 &&
          v->cg_height_m > 0.0 && geometry_ok))
        return 0;
    kcs_roll_props rp;
    return kcs_roll_compute(&rp, v, e) != KCS_OK;
}

int kcs_vehicle_validate(const kcs_vehicle *v, kcs_diag_list *diags)
{
    int rc = kcs_vehicle_check_rules(v, diags);
    kcs_error e;
    if (rc == KCS_OK && rolls_over(v, &e))
        rc = kcs_diag_add(diags, e.code, (kcs_srcloc){0}, "%s", e.message);
    return rc;
}

int kcs_design_check_analysable(const kcs_design *d, kcs_diag_list *diags)
{
    kcs_error e;
    if (!rolls_over(kcs_design_vehicle(d), &e))
        return KCS_OK;
    /* At front.roll_stiffness (or the front mapping when it is not given), with no note:
     * the key the user changes first, as `check` always reported it. */
    kcs_error at;
    memset(&at, 0, sizeof at);
    snprintf(at.key[0], sizeof at.key[0], "front.roll_stiffness");
    kcs_design_locate_error(d, &at);
    return kcs_diag_add(diags, e.code, at.where, "%s", e.message);
}

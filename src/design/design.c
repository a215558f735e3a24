/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the design object — loading, accessors, geometry resolution and the
 * cross-field rules of docs/design-format.md (which values need which others).
 */
#include <errno.h>
#include <inttypes.h>
#include <sys/stat.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/fileio.h>
#include <kcsteer/units.h>

#include "../base/base.h"
#include "design_priv.h"

void kcs_vehicle__defaults(kcs_vehicle *v)
{
    memset(v, 0, sizeof *v);
    v->roll.gradient_rad_per_mps2 = -1.0;
    v->roll.stiffness_distribution_front = -1.0;
}

double kcs_vehicle_wheelbase(const kcs_vehicle *v)
{
    return v->a_m + v->b_m;
}

/* Here, not in the model, because the loader's rules need it. */
double kcs_roll_axle_stiffness(const kcs_axle *ax, double *spring_part, double *bar_part)
{
    double ks = 0.0, kb = 0.0;
    const double t = ax->track_m;
    if (ax->spring_rate_n_per_m > 0.0) {
        double mr = ax->spring_motion_ratio > 0.0 ? ax->spring_motion_ratio : 1.0;
        ks = 0.5 * ax->spring_rate_n_per_m * mr * mr * t * t;
    }
    const kcs_anti_roll_bar *b = &ax->anti_roll_bar;
    if (b->diameter_m > 0.0 && b->length_m > 0.0 && b->lever_arm_m > 0.0) {
        double D = b->diameter_m, d = b->inner_diameter_m;
        double J = 3.14159265358979323846 * (D * D * D * D - d * d * d * d) / 32.0;
        double G = b->shear_modulus_pa > 0.0 ? b->shear_modulus_pa : 79.3e9;
        double mr = b->motion_ratio > 0.0 ? b->motion_ratio : 1.0;
        double twist_per_travel = mr / b->lever_arm_m; /* rad of bar twist per m of wheel travel */
        kb = G * J / b->length_m * twist_per_travel * twist_per_travel * t * t;
    }
    if (spring_part)
        *spring_part = ks;
    if (bar_part)
        *bar_part = kb;
    if (ks > 0.0 || kb > 0.0)
        return ks + kb;
    return ax->roll_stiffness_nm_per_rad;
}

static kcs_srcloc loc_of(const kcs_design *d, const char *path)
{
    if (!d)
        return (kcs_srcloc){0};
    size_t i = kcs_schema__find(path, strlen(path));
    if (i != (size_t)-1 && d->loc[i].line)
        return kcs_schema[i].kind == SK_MAP ? d->key_loc[i] : d->loc[i];
    /* Fall back to the nearest enclosing mapping that was given. */
    char buf[128];
    snprintf(buf, sizeof buf, "%s", path);
    char *dot;
    while ((dot = strrchr(buf, '.')) != NULL) {
        *dot = '\0';
        i = kcs_schema__find(buf, strlen(buf));
        if (i != (size_t)-1 && d->loc[i].line)
            return d->key_loc[i];
    }
    return d->root_loc;
}

static int given(const kcs_design *d, const char *path)
{
    size_t i = kcs_schema__find(path, strlen(path));
    return d && i != (size_t)-1 && d->loc[i].line != 0;
}

/* Given but rejected: the loader already reported it, so rules that use it stay silent. */
static int rejected(const kcs_design *d, const char *path)
{
    size_t i = kcs_schema__find(path, strlen(path));
    return d && i != (size_t)-1 && d->rejected[i];
}

/* A rule's prerequisite is met by a usable value or by a key that was given at all. */
#define HAVE(cond, path) ((cond) || given(d, path))

/* a, b and wheelbase: any two determine the third. */
static void resolve_geometry(kcs_design *d, kcs_diag_list *diags)
{
    int ga = given(d, "vehicle.cg_to_front_axle"), gb = given(d, "vehicle.cg_to_rear_axle");
    int gl = given(d, "vehicle.wheelbase");
    if (!given(d, "vehicle") || rejected(d, "vehicle.cg_to_front_axle") ||
        rejected(d, "vehicle.cg_to_rear_axle") || rejected(d, "vehicle.wheelbase"))
        return;
    double L = d->wheelbase_m;
    if (ga + gb + gl < 2) {
        kcs_diag_add(diags, KCS_ESCHEMA, loc_of(d, "vehicle"),
                     "vehicle: give two of cg_to_front_axle, cg_to_rear_axle and wheelbase");
        return;
    }
    if (ga && gb && gl) {
        double sum = d->v.a_m + d->v.b_m;
        if (fabs(sum - L) > 0.0005)
            kcs_diag_add(diags, KCS_ERANGE, loc_of(d, "vehicle.wheelbase"),
                         "vehicle.wheelbase (%g m) differs from cg_to_front_axle + cg_to_rear_axle "
                         "(%g m) by more than 0.5 mm",
                         L, sum);
        return;
    }
    if (!gl)
        return; /* a and b given: nothing to derive */
    /* The wheelbase and one of a and b: the other is the rest. */
    double *given_m = ga ? &d->v.a_m : &d->v.b_m, *rest_m = ga ? &d->v.b_m : &d->v.a_m;
    const char *key = ga ? "vehicle.cg_to_front_axle" : "vehicle.cg_to_rear_axle";
    if (!(*given_m < L))
        kcs_diag_add(diags, KCS_ERANGE, loc_of(d, key), "%s (%g m) must be less than the wheelbase (%g m)",
                     key, *given_m, L);
    else
        *rest_m = L - *given_m;
}

#define NEED(cond, at, ...)                                                                        \
    do {                                                                                           \
        if (!(cond))                                                                               \
            kcs_diag_add(diags, KCS_ESCHEMA, loc_of(d, at), __VA_ARGS__);                          \
    } while (0)

static void validate_axle(const kcs_vehicle *v, const kcs_axle *ax, const char *name, double W,
                          const kcs_design *d, kcs_diag_list *diags)
{
    char p[128], q[128];
    snprintf(p, sizeof p, "%s.axle_cornering_stiffness", name);
    snprintf(q, sizeof q, "%s.tyre.cornering_stiffness", name);
    /* A key that was given but rejected still counts as given: no cascade of findings. */
    int has_axle = ax->axle_cornering_stiffness_n_per_rad > 0.0 || given(d, p);
    int has_tyre = ax->stiffness_model != KCS_STIFFNESS_AXLE || given(d, q) ||
                   (d && d->tyre_file[strcmp(name, "rear") == 0]); /* reported there */
    if (has_axle && has_tyre)
        kcs_diag_add(diags, KCS_ESCHEMA, loc_of(d, q),
                     "%s: give either axle_cornering_stiffness or tyre.cornering_stiffness, not both",
                     name);
    else if (!has_axle && !has_tyre && (!d || given(d, name)))
        kcs_diag_add(diags, KCS_ESCHEMA, loc_of(d, name),
                     "%s: missing cornering stiffness: give axle_cornering_stiffness or "
                     "tyre.cornering_stiffness",
                     name);
    /* With a file, a missing or rejected c1 has been reported already. */
    if (ax->stiffness_model == KCS_STIFFNESS_COEFF && W > 0.0 &&
        (!d || (ax->cornering_c1_per_rad > 0.0 && !rejected(d, q)))) {
        double fz = 0.5 * W;
        double c = ax->cornering_c1_per_rad * fz + ax->cornering_c2_per_rad_n * fz * fz;
        if (!(c > 0.0))
            kcs_diag_add(diags, KCS_ERANGE, loc_of(d, q),
                         "%s: C(Fz) = c1 Fz + c2 Fz^2 is not positive at the static tyre load "
                         "(Fz = %.1f N)",
                         q, fz);
        if (ax->cornering_c2_per_rad_n != 0.0) {
            snprintf(p, sizeof p, "%s.tyre.cornering_stiffness.c2", name);
            snprintf(q, sizeof q, "%s.track", name);
            NEED(HAVE(v->cg_height_m > 0.0, "vehicle.cg_height"), p,
                 "%s needs vehicle.cg_height (load transfer)", p);
            NEED(HAVE(ax->track_m > 0.0, q), p, "%s needs %s.track (load transfer)", p, name);
        }
    }
    /* Terms that need camber stiffness or pneumatic trail to mean anything. */
    static const char *camber_terms[] = {"roll_camber", "lateral_force_camber",
                                         "aligning_torque_camber"};
    const double camber_vals[] = {ax->roll_camber, ax->lateral_force_camber_rad_per_n,
                                  ax->aligning_torque_camber_rad_per_nm};
    snprintf(q, sizeof q, "%s.tyre.camber_stiffness", name);
    for (int i = 0; i < 3; i++) {
        snprintf(p, sizeof p, "%s.%s", name, camber_terms[i]);
        NEED(camber_vals[i] == 0.0 || HAVE(ax->camber_model != KCS_CAMBER_NONE, q), p,
             "%s needs %s.tyre.camber_stiffness (camber thrust)", p, name);
    }
    static const char *trail_terms[] = {"aligning_torque_steer", "aligning_torque_camber"};
    const double trail_vals[] = {ax->aligning_torque_steer_rad_per_nm,
                                 ax->aligning_torque_camber_rad_per_nm};
    snprintf(q, sizeof q, "%s.tyre.pneumatic_trail", name);
    for (int i = 0; i < 2; i++) {
        snprintf(p, sizeof p, "%s.%s", name, trail_terms[i]);
        NEED(trail_vals[i] == 0.0 || HAVE(ax->pneumatic_trail_m > 0.0, q), p,
             "%s needs %s.tyre.pneumatic_trail (the aligning torque)", p, name);
    }
    int rolls = ax->roll_steer != 0.0 || ax->roll_camber != 0.0;
    int roll_known = HAVE(v->roll.gradient_rad_per_mps2 >= 0.0, "roll.gradient") ||
                     rejected(d, "front.roll_stiffness") || rejected(d, "rear.roll_stiffness") ||
                     (kcs_roll_axle_stiffness(&v->front, NULL, NULL) > 0.0 &&
                      kcs_roll_axle_stiffness(&v->rear, NULL, NULL) > 0.0 && v->cg_height_m > 0.0);
    snprintf(p, sizeof p, "%s.%s", name, ax->roll_steer != 0.0 ? "roll_steer" : "roll_camber");
    NEED(!rolls || roll_known, p,
         "%s needs roll.gradient, or front and rear roll_stiffness with vehicle.cg_height", p);
}

/* Scale of a schema default unit, to print SI values back in the file's units. */
static double unit_scale(const char *unit)
{
    kcs_unit u;
    if (!unit || !unit[0] || kcs_unit_parse(&u, unit, strlen(unit), NULL, NULL))
        return 1.0;
    return u.scale;
}

/* A curve's shape: at least 2 points, from (0, 0), x strictly increasing; y non-decreasing
 * and non-negative (valve curves, @p valve) or monotone (K&C tables). Names are the
 * schema paths of the x and y lists; @p xn/@p yn their short names. */
static void check_curve(const kcs_curve *c, const kcs_design *d, const char *table,
                        const char *xpath, const char *ypath, kcs_srcloc at_x, kcs_srcloc at_y,
                        int valve, double relief, kcs_diag_list *diags)
{
    size_t ix = kcs_schema__find(xpath, strlen(xpath)), iy = kcs_schema__find(ypath, strlen(ypath));
    const char *xu = ix != (size_t)-1 ? kcs_schema[ix].unit : "", *yu = iy != (size_t)-1 ? kcs_schema[iy].unit : "";
    const double xs = unit_scale(xu), ys = unit_scale(yu);
    (void)d;
    /* Shown names: the table's own name (with an item index for a family) and the column. */
    char xn[96], yn[96];
    snprintf(xn, sizeof xn, "%s.%s", table, strrchr(xpath, '.') + 1);
    snprintf(yn, sizeof yn, "%s.%s", table, strrchr(ypath, '.') + 1);
    if (c->n < 2) {
        kcs_diag_add(diags, KCS_ERANGE, at_x, "%s needs at least 2 points (got %zu)", table, c->n);
        return;
    }
    if (c->x[0] != 0.0 || c->y[0] != 0.0)
        kcs_diag_add(diags, KCS_ERANGE, at_x, "%s must start at 0 %s and 0 %s (got %g %s, %g %s)",
                     table, xu, yu, c->x[0] / xs, xu, c->y[0] / ys, yu);
    for (size_t i = 1; i < c->n; i++) {
        if (!(c->x[i] > c->x[i - 1])) {
            kcs_diag_add(diags, KCS_ERANGE, at_x,
                         "%s must be strictly increasing (point %zu: %g %s after %g %s)", xn,
                         i + 1, c->x[i] / xs, xu, c->x[i - 1] / xs, xu);
            break;
        }
    }
    int up = 0, down = 0;
    for (size_t i = 1; i < c->n; i++) {
        up |= c->y[i] > c->y[i - 1];
        down |= c->y[i] < c->y[i - 1];
        if (valve ? down : (up && down)) {
            if (valve)
                kcs_diag_add(diags, KCS_ERANGE, at_y, "%s must not decrease (point %zu: %g %s after %g %s)",
                             yn, i + 1, c->y[i] / ys, yu, c->y[i - 1] / ys, yu);
            else
                kcs_diag_add(diags, KCS_ERANGE, at_y,
                             "%s must be monotone (point %zu reverses the trend: %g %s after %g %s)",
                             yn, i + 1, c->y[i] / ys, yu, c->y[i - 1] / ys, yu);
            break;
        }
    }
    if (valve && relief > 0.0 && c->y[c->n - 1] > relief * (1.0 + 1e-12))
        kcs_diag_add(diags, KCS_ERANGE, at_y,
                     "%s reaches %g %s, above steering.relief_pressure (%g %s)", yn,
                     c->y[c->n - 1] / ys, yu, relief / ys, yu);
}

/* The list children of a table mapping, e.g. front.roll_steer.{roll, steer}. */
typedef struct table_ref {
    const char *table;   ///< "front.roll_steer"
    size_t x[2], y;      ///< schema indices: x alternatives (torque/angle), y
    kcs_curve *curve;
    int valve;
} table_ref;

static size_t find_tables(table_ref *out, size_t cap, kcs_vehicle *v)
{
    size_t n = 0;
    for (size_t i = 0; i < kcs_schema_count && n < cap; i++) {
        const schema_node *t = &kcs_schema[i];
        if (t->kind != SK_TABLE && strcmp(t->path, "steering.valve_curve") != 0)
            continue;
        table_ref r = {t->path, {(size_t)-1, (size_t)-1}, (size_t)-1, NULL, t->kind != SK_TABLE};
        size_t pl = strlen(t->path);
        for (size_t k = 0; k < kcs_schema_count; k++) {
            const schema_node *c = &kcs_schema[k];
            if (strncmp(c->path, t->path, pl) != 0 || c->path[pl] != '.' || strchr(c->path + pl + 1, '.'))
                continue;
            if (c->kind == SK_LIST_X)
                r.x[r.x[0] == (size_t)-1 ? 0 : 1] = k;
            else if (c->kind == SK_LIST_Y) {
                r.y = k;
                r.curve = (kcs_curve *)(void *)((char *)v + c->offset);
            }
        }
        if (r.curve)
            out[n++] = r;
    }
    return n;
}

/* After loading: pair up the x and y lists of every table, convert valve angles to torque,
 * prepare the interpolants. Lists that are missing or were rejected are already reported. */
static void finish_tables(kcs_design *d, kcs_diag_list *diags)
{
    table_ref t[16];
    size_t n = find_tables(t, 16, &d->v);
    kcs_steering *s = &d->v.steering;
    for (size_t i = 0; i < n; i++) {
        size_t x0 = t[i].x[0], x1 = t[i].x[1], y = t[i].y;
        int g0 = d->loc[x0].line != 0, g1 = x1 != (size_t)-1 && d->loc[x1].line != 0;
        int gy = d->loc[y].line != 0;
        if (!g0 && !g1 && !gy)
            continue;
        if (g0 && g1) {
            kcs_diag_add(diags, KCS_ESCHEMA, d->key_loc[x1], "%s: give %s or %s, not both", t[i].table,
                         strrchr(kcs_schema[x0].path, '.') + 1, strrchr(kcs_schema[x1].path, '.') + 1);
            continue;
        }
        size_t x = g1 ? x1 : x0;
        if (!g0 && !g1) {
            kcs_diag_add(diags, KCS_ESCHEMA, loc_of(d, t[i].table), "missing key '%s' in '%s'",
                         strrchr(kcs_schema[x0].path, '.') + 1, t[i].table);
            continue;
        }
        if (!gy || d->rejected[x] || d->rejected[y])
            continue;
        if (d->list_n[x] != d->list_n[y]) {
            kcs_diag_add(diags, KCS_ESCHEMA, d->loc[y], "%s: %s has %zu points but %s has %zu",
                         t[i].table, strrchr(kcs_schema[x].path, '.') + 1, d->list_n[x],
                         strrchr(kcs_schema[y].path, '.') + 1, d->list_n[y]);
            continue;
        }
        kcs_curve *c = t[i].curve;
        c->n = d->list_n[x];
        if (strcmp(kcs_schema[x].path, "steering.valve_curve.angle") == 0) {
            /* Without a torsion bar the angle cannot become a torque; the steering rules
             * report the missing torsion_bar_stiffness. */
            if (!(s->torsion_bar_stiffness_nm_per_rad > 0.0)) {
                c->n = 0;
                continue;
            }
            for (size_t k = 0; k < c->n; k++)
                c->x[k] *= s->torsion_bar_stiffness_nm_per_rad;
        }
        check_curve(c, d, t[i].table, kcs_schema[x].path, kcs_schema[y].path, d->loc[x], d->loc[y],
                    t[i].valve, s->relief_pressure_pa, diags);
        if (t[i].valve)
            kcs_curve_prepare_odd(c); /* convex at the centre: curve.h */
        else
            kcs_curve_prepare(c);
    }
    /* The speed-indexed family. */
    for (size_t k = 0; k < d->items; k++) {
        kcs_curve *c = &s->valve_family[k];
        if (d->item_bad[k])
            continue;
        if (d->item_nx[k] != d->item_ny[k]) {
            kcs_diag_add(diags, KCS_ESCHEMA, d->item_y_loc[k],
                         "steering.valve_curves[%zu]: %s has %zu points but pressure has %zu", k,
                         d->item_angle[k] ? "angle" : "torque", d->item_nx[k], d->item_ny[k]);
            d->item_bad[k] = 1;
            continue;
        }
        c->n = d->item_nx[k];
        if (d->item_angle[k]) {
            if (!(s->torsion_bar_stiffness_nm_per_rad > 0.0)) {
                d->item_bad[k] = 1;
                continue;
            }
            for (size_t q = 0; q < c->n; q++)
                c->x[q] *= s->torsion_bar_stiffness_nm_per_rad;
        }
        char tname[64];
        snprintf(tname, sizeof tname, "steering.valve_curves[%zu]", k);
        check_curve(c, d, tname, d->item_angle[k] ? "steering.valve_curves.angle" : "steering.valve_curves.torque",
                    "steering.valve_curves.pressure", d->item_x_loc[k], d->item_y_loc[k], 1,
                    s->relief_pressure_pa, diags);
        kcs_curve_prepare_odd(c);
        if (k && !d->item_bad[k - 1] && !(s->valve_family_speed_mps[k] > s->valve_family_speed_mps[k - 1]))
            kcs_diag_add(diags, KCS_ERANGE, d->item_loc[k],
                         "steering.valve_curves: speeds must increase (item %zu: %g km/h after %g km/h)",
                         k, s->valve_family_speed_mps[k] * 3.6, s->valve_family_speed_mps[k - 1] * 3.6);
    }
    s->valve_family_n = d->items;
}

/* Cross-field rules of the steering system, roll stiffness sources and tyre options. */
static void validate_systems(const kcs_vehicle *v, const kcs_design *d, kcs_diag_list *diags)
{
    const kcs_steering *s = &v->steering;
    int assisted = s->valve_curve.n > 0 || s->valve_family_n > 0 || given(d, "steering.valve_curve") ||
                   given(d, "steering.valve_curves");
    const char *V = given(d, "steering.valve_curves") ? "steering.valve_curves" : "steering.valve_curve";
    if (given(d, "steering.valve_curve") && given(d, "steering.valve_curves"))
        kcs_diag_add(diags, KCS_ESCHEMA, loc_of(d, "steering.valve_curves"),
                     "give steering.valve_curve or steering.valve_curves, not both");
    if (assisted) {
        NEED(HAVE(s->rack_piston_area_m2 > 0.0, "steering.rack_piston_area"), V,
             "%s needs steering.rack_piston_area", V);
        NEED(HAVE(s->rack_gain_m_per_rad > 0.0, "steering.rack_c_factor"), V,
             "%s needs steering.rack_c_factor", V);
        NEED(HAVE(s->torsion_bar_stiffness_nm_per_rad > 0.0, "steering.torsion_bar_stiffness"), V,
             "%s needs steering.torsion_bar_stiffness", V);
    }
    if (!d) {
        /* Without a file the tables have not been checked by finish_tables(). */
        const kcs_curve *cs[] = {&s->valve_curve};
        if (cs[0]->n)
            check_curve(cs[0], d, "steering.valve_curve", "steering.valve_curve.torque",
                        "steering.valve_curve.pressure", (kcs_srcloc){0}, (kcs_srcloc){0}, 1,
                        s->relief_pressure_pa, diags);
    }
    /* Ratio: given, or from the steering arm and the rack gain; both must agree. */
    if (s->ratio > 0.0 && s->steering_arm_m > 0.0 && s->rack_gain_m_per_rad > 0.0) {
        double derived = s->steering_arm_m / s->rack_gain_m_per_rad;
        if (fabs(derived - s->ratio) > 0.01 * s->ratio)
            kcs_diag_add(diags, KCS_ERANGE, loc_of(d, "steering.steering_arm"),
                         "steering.ratio (%g) differs by more than 1 %% from steering_arm / rack "
                         "gain (%g)",
                         s->ratio, derived);
    }
    /* A derived ratio obeys the given one's range: outside it, compliance steer = twist / ratio
     * and every steering-wheel quantity lose their meaning. */
    if (!(s->ratio > 0.0) && s->steering_arm_m > 0.0 && s->rack_gain_m_per_rad > 0.0) {
        double derived = s->steering_arm_m / s->rack_gain_m_per_rad;
        if (!(derived >= KCS_RATIO_MIN && derived <= KCS_RATIO_MAX))
            kcs_diag_add(diags, KCS_ERANGE, loc_of(d, "steering.rack_c_factor"),
                         "steering.steering_arm / rack_c_factor gives a steering ratio of %.4g; "
                         "the ratio must be %g to %g (steering-wheel angle per road-wheel angle)",
                         derived, KCS_RATIO_MIN, KCS_RATIO_MAX);
    }
    NEED(!(s->steering_arm_m > 0.0) || HAVE(s->rack_gain_m_per_rad > 0.0, "steering.rack_c_factor"),
         "steering.steering_arm", "steering.steering_arm needs steering.rack_c_factor");
    static const char *axn[2] = {"front", "rear"};
    const kcs_axle *ax[2] = {&v->front, &v->rear};
    char p[128], q[128];
    for (int i = 0; i < 2; i++) {
        int springs = ax[i]->spring_rate_n_per_m > 0.0 || ax[i]->anti_roll_bar.diameter_m > 0.0;
        snprintf(p, sizeof p, "%s.roll_stiffness", axn[i]);
        snprintf(q, sizeof q, "%s.%s", axn[i], ax[i]->spring_rate_n_per_m > 0.0 ? "spring_rate" : "anti_roll_bar");
        if (springs && HAVE(ax[i]->roll_stiffness_nm_per_rad > 0.0, p))
            kcs_diag_add(diags, KCS_ESCHEMA, loc_of(d, q),
                         "%s: give roll_stiffness or springs and anti-roll bar, not both", axn[i]);
        if (ax[i]->anti_roll_bar.diameter_m > 0.0 &&
            !(ax[i]->anti_roll_bar.inner_diameter_m < ax[i]->anti_roll_bar.diameter_m)) {
            snprintf(q, sizeof q, "%s.anti_roll_bar.inner_diameter", axn[i]);
            kcs_diag_add(diags, KCS_ERANGE, loc_of(d, q), "%s (%g mm) must be less than the diameter (%g mm)",
                         q, ax[i]->anti_roll_bar.inner_diameter_m * 1e3, ax[i]->anti_roll_bar.diameter_m * 1e3);
        }
        snprintf(q, sizeof q, "%s.anti_roll_bar", axn[i]);
        snprintf(p, sizeof p, "%s.track", axn[i]);
        NEED(!(ax[i]->anti_roll_bar.diameter_m > 0.0) || HAVE(ax[i]->track_m > 0.0, p), q,
             "%s needs %s", q, p);
        snprintf(q, sizeof q, "%s.spring_rate", axn[i]);
        snprintf(p, sizeof p, "%s.track", axn[i]);
        NEED(!(ax[i]->spring_rate_n_per_m > 0.0) || HAVE(ax[i]->track_m > 0.0, p), q, "%s needs %s", q, p);
    }
    /* The AWD split is the only split a layout leaves open. */
    const kcs_drive *dr = &v->drive;
    NEED(dr->layout != KCS_DRIVE_AWD || HAVE(dr->front_torque_share > 0.0, "drive.front_torque_share"),
         "drive.layout", "drive.layout AWD needs drive.front_torque_share");
    if (dr->front_torque_share > 0.0 && dr->layout != KCS_DRIVE_AWD &&
        dr->layout != KCS_DRIVE_NONE) /* a missing layout is reported already */
        kcs_diag_add(diags, KCS_ESCHEMA, loc_of(d, "drive.front_torque_share"),
                     "drive.front_torque_share is for layout AWD only (FWD drives the front "
                     "axle alone, RWD the rear)");
    NEED(!(dr->shaft_length_left_m > 0.0) || dr->layout == KCS_DRIVE_FWD ||
         dr->layout == KCS_DRIVE_AWD || dr->layout == KCS_DRIVE_NONE,
         "drive.driveshaft", "drive.driveshaft is for a driven front axle (layout FWD or AWD)");
}

static int validate_into(const kcs_vehicle *v, const kcs_design *d, kcs_diag_list *diags);

/* Without a file the loader has not checked the per-key ranges: check every numeric field
 * that is set (0 is "not given" for the strictly positive ones, -1 "derive" for the roll
 * markers). */
static void validate_ranges(const kcs_vehicle *v, kcs_diag_list *diags)
{
    for (size_t i = 0; i < kcs_schema_count; i++) {
        const schema_node *s = &kcs_schema[i];
        if ((s->kind != SK_NUMBER && s->kind != SK_STIFFNESS && s->kind != SK_CAMBER) ||
            strcmp(s->path, "vehicle.wheelbase") == 0)
            continue;
        double x = *(const double *)(const void *)((const char *)v + s->offset);
        int essential = strncmp(s->path, "vehicle.", 8) == 0 && strcmp(s->path, "vehicle.cg_height");
        /* 0 is "not given" throughout kcs_vehicle, -1 "derive" for the roll markers. */
        int marker = (x == 0.0 && !essential) || (x == -1.0 && strncmp(s->path, "roll.", 5) == 0);
        if (marker)
            continue;
        int bad = !isfinite(x) || (s->lo_open ? !(x > s->lo) : !(x >= s->lo)) ||
                  (s->hi_open ? !(x < s->hi) : !(x <= s->hi));
        if (bad)
            kcs_diag_add(diags, KCS_ERANGE, (kcs_srcloc){0}, "%s must be %s (got %g %s)", s->path,
                         s->range_text, x, s->si_unit);
    }
}

int kcs_design__validate(const kcs_vehicle *v, const kcs_design *d, kcs_diag_list *diags)
{
    kcs_diag_list *mine = malloc(sizeof *mine);
    if (!mine)
        return kcs_diag_add(diags, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    kcs_diag_init(mine);
    int rc = validate_into(v, d, mine);
    kcs_diag_merge(diags, mine);
    kcs_diag_dispose(mine);
    free(mine);
    return rc;
}

static int validate_into(const kcs_vehicle *v, const kcs_design *d, kcs_diag_list *diags)
{
    if (!d)
        validate_ranges(v, diags);
    double L = v->a_m + v->b_m;
    double W = v->mass_kg * KCS_G_MPS2;
    int geometry_ok = v->a_m > 0.0 && v->b_m > 0.0 && v->mass_kg > 0.0;
    validate_axle(v, &v->front, "front", geometry_ok ? W * v->b_m / L : 0.0, d, diags);
    validate_axle(v, &v->rear, "rear", geometry_ok ? W * v->a_m / L : 0.0, d, diags);

    /* Roll stiffness: on both axles or on neither, given or from springs and bars. */
    const double kfv = kcs_roll_axle_stiffness(&v->front, NULL, NULL);
    const double krv = kcs_roll_axle_stiffness(&v->rear, NULL, NULL);
    int kf = HAVE(kfv > 0.0, "front.roll_stiffness") || given(d, "front.spring_rate") ||
             given(d, "front.anti_roll_bar");
    int kr = HAVE(krv > 0.0, "rear.roll_stiffness") || given(d, "rear.spring_rate") ||
             given(d, "rear.anti_roll_bar");
    if (kf != kr) {
        const char *ax = kf ? "front" : "rear", *other = kf ? "rear" : "front";
        char key[64];
        snprintf(key, sizeof key, "%s.%s", ax,
                 given(d, kf ? "front.roll_stiffness" : "rear.roll_stiffness") || !d ? "roll_stiffness"
                 : given(d, kf ? "front.spring_rate" : "rear.spring_rate")         ? "spring_rate"
                                                                                     : "anti_roll_bar");
        kcs_diag_add(diags, KCS_ESCHEMA, loc_of(d, key),
                     "%s needs %s.roll_stiffness too (or %s springs and anti-roll bar)", key, other,
                     other);
    }
    if (kf && kr && HAVE(v->roll.stiffness_distribution_front >= 0.0, "roll.stiffness_distribution_front"))
        kcs_diag_add(diags, KCS_ESCHEMA, loc_of(d, "roll.stiffness_distribution_front"),
                     "give roll.stiffness_distribution_front or front and rear roll_stiffness, "
                     "not both");
    const kcs_steering *s = &v->steering;
    NEED(s->torsion_bar_stiffness_nm_per_rad == 0.0 || HAVE(s->ratio > 0.0, "steering.ratio") ||
             (s->steering_arm_m > 0.0 && s->rack_gain_m_per_rad > 0.0),
         "steering.torsion_bar_stiffness",
         "steering.torsion_bar_stiffness needs steering.ratio (or steering_arm and rack_c_factor)");
    validate_systems(v, d, diags);
    return kcs_diag_status(diags);
}

int kcs_vehicle_check_rules(const kcs_vehicle *v, kcs_diag_list *diags)
{
    return kcs_design__validate(v, NULL, diags);
}

static kcs_design *design_alloc(const char *name)
{
    kcs_design *d = calloc(1, sizeof *d);
    if (!d)
        return NULL;
    d->path = strdup(name ? name : "<input>");
    if (!d->path) {
        free(d);
        return NULL;
    }
    kcs_vehicle__defaults(&d->v);
    return d;
}

void kcs_design_free(kcs_design *d)
{
    if (!d)
        return;
    free(d->path);
    free(d->name);
    free(d->description);
    for (int i = 0; i < 2; i++) {
        free(d->tyre_file[i]);
        free(d->tyre_path[i]);
        kcs_tyre_mf_free(d->tyre_mf[i]);
    }
    kcs_diag_dispose(d->tyre_warn);
    free(d->tyre_warn);
    free(d);
}

/* Defaults that depend on what was given: the magic formula is on when its mapping is. */
static void finish_defaults(kcs_vehicle *v, const kcs_design *d)
{
    kcs_axle *ax[2] = {&v->front, &v->rear};
    static const char *mf[2] = {"front.tyre.magic_formula", "rear.tyre.magic_formula"};
    for (int i = 0; i < 2; i++) {
        if (given(d, mf[i]) && ax[i]->magic_formula.peak_friction > 0.0) {
            ax[i]->magic_formula.enabled = 1;
            if (!(ax[i]->magic_formula.shape > 0.0))
                ax[i]->magic_formula.shape = 1.3;
        }
        if (ax[i]->anti_roll_bar.diameter_m > 0.0) {
            if (!(ax[i]->anti_roll_bar.motion_ratio > 0.0))
                ax[i]->anti_roll_bar.motion_ratio = 1.0;
            if (!(ax[i]->anti_roll_bar.shear_modulus_pa > 0.0))
                ax[i]->anti_roll_bar.shear_modulus_pa = 79.3e9;
        }
        if (ax[i]->spring_rate_n_per_m > 0.0 && !(ax[i]->spring_motion_ratio > 0.0))
            ax[i]->spring_motion_ratio = 1.0;
    }
}

/* Load into @p diags, which starts empty: its first finding is this load's status. */
static int parse_into(kcs_design **out, const char *buf, size_t len, const char *name,
                      kcs_diag_list *diags)
{
    kcs_design *d = design_alloc(name);
    if (!d)
        return kcs_diag_add(diags, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    int rc = kcs_design__load_yaml(d, buf, len, diags);
    if (rc == KCS_ESYNTAX || rc == KCS_ENOMEM || d->root_loc.line == 0) {
        kcs_design_free(d); /* the findings own their file names */
        return rc ? rc : KCS_ESCHEMA;
    }
    finish_tables(d, diags);
    finish_defaults(&d->v, d);
    resolve_geometry(d, diags);
    kcs_design__tyre_files(d, diags);
    kcs_design__validate(&d->v, d, diags);
    if (diags->count || diags->dropped) {
        kcs_diag_sort(diags, 0);
        rc = diags->count ? diags->items[0].code : KCS_ESCHEMA;
        kcs_design_free(d); /* the findings own their file names */
        return rc;
    }
    *out = d;
    return KCS_OK;
}

int kcs_design_parse(kcs_design **out, const char *buf, size_t len, const char *name,
                     kcs_diag_list *diags)
{
    *out = NULL;
    kcs_diag_list *mine = malloc(sizeof *mine);
    if (!mine)
        return kcs_diag_add(diags, KCS_ENOMEM, (kcs_srcloc){0}, "out of memory");
    kcs_diag_init(mine);
    int rc = parse_into(out, buf, len, name, mine);
    kcs_diag_merge(diags, mine);
    kcs_diag_dispose(mine);
    free(mine);
    return rc;
}

int kcs_design_load_file(kcs_design **out, const char *path, kcs_diag_list *diags)
{
    *out = NULL;
    FILE *f;
    kcs_error open_err;
    if (kcs_fileio_open_input(&f, path, &open_err) != KCS_OK)
        return kcs_diag_add(diags, open_err.code, open_err.where, "%s", open_err.message);
    /* A huge file is refused without being read; a pipe is read to one byte past the limit. */
    const size_t limit = kcs_design__max_bytes() + 1;
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && (uintmax_t)st.st_size >= limit) {
        fclose(f);
        return kcs_diag_add(diags, KCS_ESCHEMA, (kcs_srcloc){path, 0, 0},
                            "file is too large for a design (%ju bytes; at most %zu)",
                            (uintmax_t)st.st_size, limit - 1);
    }
    char *buf = NULL;
    size_t len = 0;
    int rc = kcs_fileio__read_all(&buf, &len, f, limit);
    if (rc == KCS_ENOMEM)
        kcs_diag_add(diags, KCS_ENOMEM, (kcs_srcloc){path, 0, 0}, "out of memory");
    else if (rc == KCS_EIO)
        kcs_diag_add(diags, KCS_EIO, (kcs_srcloc){path, 0, 0}, "cannot read: %s", strerror(errno));
    fclose(f);
    if (rc == KCS_OK)
        rc = kcs_design_parse(out, buf, len, path, diags);
    free(buf);
    return rc;
}

const kcs_vehicle *kcs_design_vehicle(const kcs_design *d)
{
    return &d->v;
}

const char *kcs_design_name(const kcs_design *d)
{
    return d->name ? d->name : d->path;
}

const char *kcs_design_path(const kcs_design *d)
{
    return d->path;
}

/* A key the analyses named: only an exact schema path counts (the array may hold anything
 * when a caller filled the record by hand). */
static int named_key(const char *key, size_t size)
{
    size_t n = strnlen(key, size);
    return n > 0 && n < size && kcs_schema__find(key, n) != (size_t)-1;
}

void kcs_design_locate_error(const kcs_design *d, kcs_error *err)
{
    if (!d || !err || err->where.line)
        return;
    if (named_key(err->key[0], sizeof err->key[0]))
        err->where = loc_of(d, err->key[0]);
    err->where.file = d->path;
    if (!err->note[0] && named_key(err->key[1], sizeof err->key[1]) && given(d, err->key[1]))
        kcs_error_note(err, (kcs_srcloc){d->path, loc_of(d, err->key[1]).line,
                                         loc_of(d, err->key[1]).column},
                       "%s is here", err->key[1]);
}

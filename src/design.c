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

#include "design_priv.h"
#include "error_priv.h"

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
    if (ga && gl) {
        if (!(d->v.a_m < L))
            kcs_diag_add(diags, KCS_ERANGE, loc_of(d, "vehicle.cg_to_front_axle"),
                         "vehicle.cg_to_front_axle (%g m) must be less than the wheelbase (%g m)",
                         d->v.a_m, L);
        else
            d->v.b_m = L - d->v.a_m;
    } else if (gb && gl) {
        if (!(d->v.b_m < L))
            kcs_diag_add(diags, KCS_ERANGE, loc_of(d, "vehicle.cg_to_rear_axle"),
                         "vehicle.cg_to_rear_axle (%g m) must be less than the wheelbase (%g m)",
                         d->v.b_m, L);
        else
            d->v.a_m = L - d->v.b_m;
    }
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
    int has_tyre = ax->stiffness_model != KCS_STIFFNESS_AXLE || given(d, q);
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
                     (v->front.roll_stiffness_nm_per_rad > 0.0 &&
                      v->rear.roll_stiffness_nm_per_rad > 0.0 && v->cg_height_m > 0.0);
    snprintf(p, sizeof p, "%s.%s", name, ax->roll_steer != 0.0 ? "roll_steer" : "roll_camber");
    NEED(!rolls || roll_known, p,
         "%s needs roll.gradient, or front and rear roll_stiffness with vehicle.cg_height", p);
}

static void validate_curve(const kcs_vehicle *v, const kcs_design *d, kcs_diag_list *diags)
{
    const kcs_steering *s = &v->steering;
    const kcs_curve *c = &s->valve_curve;
    const char *T = "steering.valve_curve.torque", *P = "steering.valve_curve.pressure";
    /* A list that is missing or was rejected has been reported; nothing to compare it with. */
    if (d && given(d, "steering.valve_curve") &&
        (!given(d, T) || !given(d, P) || rejected(d, T) || rejected(d, P)))
        return;
    if (d && d->curve_nx != d->curve_ny) {
        kcs_diag_add(diags, KCS_ESCHEMA, loc_of(d, P),
                     "steering.valve_curve: torque has %zu points but pressure has %zu", d->curve_nx,
                     d->curve_ny);
        return;
    }
    if (c->n == 0)
        return;
    if (c->n < 2) {
        kcs_diag_add(diags, KCS_ERANGE, loc_of(d, T),
                     "steering.valve_curve needs at least 2 points (got %zu)", c->n);
        return;
    }
    if (c->x[0] != 0.0 || c->y[0] != 0.0)
        kcs_diag_add(diags, KCS_ERANGE, loc_of(d, T),
                     "steering.valve_curve must start at 0 N*m and 0 MPa (got %g N*m, %g MPa)",
                     c->x[0], c->y[0] * 1e-6);
    for (size_t i = 1; i < c->n; i++) {
        if (!(c->x[i] > c->x[i - 1])) {
            kcs_diag_add(diags, KCS_ERANGE, loc_of(d, T),
                         "%s must be strictly increasing (point %zu: %g N*m after %g N*m)", T,
                         i + 1, c->x[i], c->x[i - 1]);
            break;
        }
    }
    for (size_t i = 1; i < c->n; i++) {
        if (!(c->y[i] >= c->y[i - 1])) {
            kcs_diag_add(diags, KCS_ERANGE, loc_of(d, P),
                         "%s must not decrease (point %zu: %g MPa after %g MPa)", P, i + 1,
                         c->y[i] * 1e-6, c->y[i - 1] * 1e-6);
            break;
        }
    }
    const char *V = "steering.valve_curve";
    NEED(HAVE(s->rack_piston_area_m2 > 0.0, "steering.rack_piston_area"), V,
         "%s needs steering.rack_piston_area", V);
    NEED(HAVE(s->rack_gain_m_per_rad > 0.0, "steering.rack_c_factor"), V,
         "%s needs steering.rack_c_factor", V);
    NEED(HAVE(s->torsion_bar_stiffness_nm_per_rad > 0.0, "steering.torsion_bar_stiffness"), V,
         "%s needs steering.torsion_bar_stiffness", V);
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
        int marker = (x == 0.0 && s->lo == 0.0 && s->lo_open && !essential) ||
                     (x == -1.0 && strncmp(s->path, "roll.", 5) == 0);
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

    int kf = HAVE(v->front.roll_stiffness_nm_per_rad > 0.0, "front.roll_stiffness");
    int kr = HAVE(v->rear.roll_stiffness_nm_per_rad > 0.0, "rear.roll_stiffness");
    if (kf != kr)
        kcs_diag_add(diags, KCS_ESCHEMA,
                     loc_of(d, kf ? "front.roll_stiffness" : "rear.roll_stiffness"),
                     "%s needs %s too", kf ? "front.roll_stiffness" : "rear.roll_stiffness",
                     kf ? "rear.roll_stiffness" : "front.roll_stiffness");
    if (kf && kr && HAVE(v->roll.stiffness_distribution_front >= 0.0, "roll.stiffness_distribution_front"))
        kcs_diag_add(diags, KCS_ESCHEMA, loc_of(d, "roll.stiffness_distribution_front"),
                     "give roll.stiffness_distribution_front or front and rear roll_stiffness, "
                     "not both");
    if (v->front.roll_stiffness_nm_per_rad > 0.0 && v->rear.roll_stiffness_nm_per_rad > 0.0 &&
        v->roll.gradient_rad_per_mps2 < 0.0 && v->cg_height_m > 0.0 && geometry_ok) {
        double hra = (v->b_m * v->front.roll_centre_height_m + v->a_m * v->rear.roll_centre_height_m) / L;
        double h1 = v->cg_height_m - hra;
        double kphi = v->front.roll_stiffness_nm_per_rad + v->rear.roll_stiffness_nm_per_rad;
        if (!(kphi > W * h1))
            kcs_diag_add(diags, KCS_ERANGE, loc_of(d, "front.roll_stiffness"),
                         "total roll stiffness (%.1f N*m/deg) does not exceed the gravity roll "
                         "moment m g h1 (%.1f N*m/deg): the body would roll over",
                         kphi / KCS_DEG_PER_RAD, W * h1 / KCS_DEG_PER_RAD);
    }
    const kcs_steering *s = &v->steering;
    NEED(s->torsion_bar_stiffness_nm_per_rad == 0.0 || HAVE(s->ratio > 0.0, "steering.ratio"),
         "steering.torsion_bar_stiffness", "steering.torsion_bar_stiffness needs steering.ratio");
    validate_curve(v, d, diags);
    return kcs_diag_status(diags);
}

int kcs_vehicle_validate(const kcs_vehicle *v, kcs_diag_list *diags)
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
    free(d);
}

/* Order this load's findings by position in the file (stable: equal positions keep the
 * order they were found in), so they read top to bottom like a compiler's. */
static void sort_findings(kcs_diag_list *diags, size_t from)
{
    for (size_t i = from + 1; i < diags->count; i++) {
        kcs_error e = diags->items[i];
        size_t j = i;
        while (j > from && (diags->items[j - 1].where.line > e.where.line ||
                            (diags->items[j - 1].where.line == e.where.line &&
                             diags->items[j - 1].where.column > e.where.column))) {
            diags->items[j] = diags->items[j - 1];
            j--;
        }
        diags->items[j] = e;
    }
}

/* Free a design that failed to load. Its findings borrowed the design's copy of the
 * path; point them at the caller's name, which outlives this call. */
static void design_discard(kcs_design *d, const char *name, kcs_diag_list *diags)
{
    for (size_t i = 0; i < diags->count; i++) {
        if (diags->items[i].where.file == d->path)
            diags->items[i].where.file = name ? name : "<input>";
        if (diags->items[i].note_where.file == d->path)
            diags->items[i].note_where.file = name ? name : "<input>";
    }
    kcs_design_free(d);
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
        design_discard(d, name, diags);
        return rc ? rc : KCS_ESCHEMA;
    }
    d->v.steering.valve_curve.n = d->curve_nx == d->curve_ny ? d->curve_nx : 0;
    if (d->v.steering.valve_curve.n >= 2)
        kcs_curve_prepare(&d->v.steering.valve_curve);
    resolve_geometry(d, diags);
    kcs_design__validate(&d->v, d, diags);
    if (diags->count || diags->dropped) {
        sort_findings(diags, 0);
        rc = diags->count ? diags->items[0].code : KCS_ESCHEMA;
        design_discard(d, name, diags);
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
    free(mine);
    return rc;
}

int kcs_design_load_file(kcs_design **out, const char *path, kcs_diag_list *diags)
{
    *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f)
        return kcs_diag_add(diags, KCS_EIO, (kcs_srcloc){path, 0, 0}, "cannot open: %s",
                            strerror(errno));
    /* A huge file is refused without being read; a pipe is read to one byte past the limit. */
    const size_t limit = kcs_design__max_bytes() + 1;
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && (uintmax_t)st.st_size >= limit) {
        fclose(f);
        return kcs_diag_add(diags, KCS_ESCHEMA, (kcs_srcloc){path, 0, 0},
                            "file is too large for a design (%ju bytes; at most %zu)",
                            (uintmax_t)st.st_size, limit - 1);
    }
    size_t cap = 1 << 16, len = 0;
    char *buf = malloc(cap);
    int rc = KCS_OK;
    while (buf && len < limit) {
        size_t want = cap - len < limit - len ? cap - len : limit - len;
        size_t got = fread(buf + len, 1, want, f);
        len += got;
        if (got == 0)
            break;
        if (len == cap && len < limit) {
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
            cap *= 2;
        }
    }
    if (!buf)
        rc = kcs_diag_add(diags, KCS_ENOMEM, (kcs_srcloc){path, 0, 0}, "out of memory");
    else if (ferror(f))
        rc = kcs_diag_add(diags, KCS_EIO, (kcs_srcloc){path, 0, 0}, "cannot read: %s",
                          strerror(errno));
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

/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: a design's tyre.property_file. The Magic Formula file is read once, at load,
 * and sets the axle's tyre model at its static wheel load Fz0 (docs/tyre-mf.md):
 *
 *   cornering stiffness C(Fz) = c1 Fz + c2 Fz^2 with C(Fz0) = |Kya(Fz0)| and
 *     c2 = C''(Fz0)/2 (<= 0), so the budget's tyre row is exact at the wheel load and the
 *     load-transfer row follows the file's curvature (c2 = 0 without cg_height and track);
 *   camber stiffness = Kyg(Fz0) in kcsteer's sign;
 *   pneumatic trail = -dMz/dFy at zero slip and camber (the aligning stiffness over the
 *     cornering stiffness, residual moment included);
 *   the saturating tyre: mu(Fz) = |mu_y| (1 + (PDY2/PDY1) dfz) exactly, shape PCY1 LCY,
 *     curvature (PEY1 + PEY2 dfz0) LEY (both slip directions alike).
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "design_priv.h"
#include "../base/base.h"

static const char *const axle_name[2] = {"front", "rear"};

static kcs_srcloc node_loc(const kcs_design *d, const char *path)
{
    size_t i = kcs_schema__find(path, strlen(path));
    return i == (size_t)-1 ? (kcs_srcloc){d->path, 0, 0} : d->loc[i];
}

static int node_given(const kcs_design *d, const char *path)
{
    size_t i = kcs_schema__find(path, strlen(path));
    return i != (size_t)-1 && d->loc[i].line != 0;
}

/* The file's path: as written when absolute, else beside the design file. */
static char *resolve(const kcs_design *d, const char *file)
{
    const char *slash = d->path ? strrchr(d->path, '/') : NULL;
    size_t dir = file[0] == '/' || !slash ? 0 : (size_t)(slash - d->path) + 1;
    char *p = malloc(dir + strlen(file) + 1);
    if (p) {
        memcpy(p, d->path, dir);
        strcpy(p + dir, file);
    }
    return p;
}

/* The file's findings as one error at the property_file key (the tyre file's own
 * locations are in the message: the design's findings must not point into it). */
static void report_file(const kcs_design *d, const char *key, const kcs_diag_list *tir,
                        kcs_diag_list *diags)
{
    const kcs_srcloc at = node_loc(d, key);
    char buf[512];
    for (size_t i = 0; i < tir->count; i++) {
        const kcs_error *e = &tir->items[i];
        if (e->where.line)
            snprintf(buf, sizeof buf, "%s:%zu:%zu: %s", e->where.file, e->where.line,
                     e->where.column, e->message);
        else
            snprintf(buf, sizeof buf, "%s: %s", e->where.file, e->message);
        kcs_diag_add(diags, e->code == KCS_ENOMEM ? KCS_ENOMEM : KCS_ESCHEMA, at, "%s: %s", key,
                     buf);
    }
}

/* Keys the file replaces: giving both is ambiguous. */
static int conflicts(const kcs_design *d, int i, const char *key, kcs_diag_list *diags)
{
    static const char *const replaced[] = {"axle_cornering_stiffness", "tyre.cornering_stiffness",
                                           "tyre.camber_stiffness", "tyre.pneumatic_trail",
                                           "tyre.magic_formula"};
    int n = 0;
    char path[96];
    for (size_t k = 0; k < sizeof replaced / sizeof replaced[0]; k++) {
        snprintf(path, sizeof path, "%s.%s", axle_name[i], replaced[k]);
        if (node_given(d, path)) {
            kcs_diag_add(diags, KCS_ESCHEMA, node_loc(d, path),
                         "%s: give either %s or %s, not both (the property file gives it)",
                         path, key, path);
            n++;
        }
    }
    return n;
}

static void apply(kcs_vehicle *v, kcs_axle *ax, const kcs_tyre_mf *t, double fz0)
{
    /* C''(Fz0) from the analytic slope at Fz0 +- h. */
    const double h = 1e-3 * fz0;
    double d0, dp, dm;
    const double c = kcs_tyre_mf_cornering_stiffness(t, fz0, 0.0, &d0);
    kcs_tyre_mf_cornering_stiffness(t, fz0 + h, 0.0, &dp);
    kcs_tyre_mf_cornering_stiffness(t, fz0 - h, 0.0, &dm);
    double c2 = 0.5 * (dp - dm) / (2.0 * h);
    if (!(c2 < 0.0) || !(v->cg_height_m > 0.0) || !(ax->track_m > 0.0))
        c2 = 0.0;
    ax->stiffness_model = KCS_STIFFNESS_COEFF;
    ax->cornering_c2_per_rad_n = c2;
    ax->cornering_c1_per_rad = (c - c2 * fz0 * fz0) / fz0;
    ax->camber_model = KCS_CAMBER_TYRE;
    ax->camber_stiffness_n_per_rad = kcs_tyre_mf_camber_stiffness(t, fz0);
    ax->tyre_mf = t;
    const double a = 1e-4;
    const double dfy = kcs_tyre_mf_fy(t, fz0, a, 0.0) - kcs_tyre_mf_fy(t, fz0, -a, 0.0);
    const double dmz = kcs_tyre_mf_mz(t, fz0, a, 0.0, NULL, NULL) -
                       kcs_tyre_mf_mz(t, fz0, -a, 0.0, NULL, NULL);
    ax->pneumatic_trail_m = dfy != 0.0 ? -dmz / dfy : 0.0;
    double shape, curv, sens;
    const double fzn = kcs_tyre_mf_lateral_shape(t, fz0, &shape, &curv, &sens);
    const double mu = kcs_tyre_mf_peak_mu(t, fzn);
    /* The saturating model's range (1 < C < 2, E <= 1): outside it the tyre stays linear. */
    if (shape > 1.0 && shape < 2.0 && curv <= 1.0 && mu > 0.0 && fabs(sens) <= 1.0) {
        ax->magic_formula.enabled = 1;
        ax->magic_formula.peak_friction = mu;
        ax->magic_formula.friction_load_sensitivity = sens;
        ax->magic_formula.nominal_load_n = fzn;
        ax->magic_formula.shape = shape;
        ax->magic_formula.curvature = curv;
    }
}

void kcs_design__tyre_files(kcs_design *d, kcs_diag_list *diags)
{
    kcs_axle *axes[2] = {&d->v.front, &d->v.rear};
    const double L = d->v.a_m + d->v.b_m;
    for (int i = 0; i < 2; i++) {
        if (!d->tyre_file[i])
            continue;
        char key[64];
        snprintf(key, sizeof key, "%s.tyre.property_file", axle_name[i]);
        if (conflicts(d, i, key, diags))
            continue;
        char *path = resolve(d, d->tyre_file[i]);
        kcs_diag_list *tir = malloc(sizeof *tir);
        if (!path || !tir) {
            free(path);
            free(tir);
            kcs_diag_add(diags, KCS_ENOMEM, node_loc(d, key), "out of memory");
            continue;
        }
        kcs_diag_init(tir);
        if (!d->tyre_warn && (d->tyre_warn = malloc(sizeof *d->tyre_warn)) != NULL)
            kcs_diag_init(d->tyre_warn);
        /* The warnings are located in the file by its path, kept in tyre_path[i] below; a
         * file both axles read warns once. */
        const int again = i == 1 && d->tyre_path[0] && strcmp(d->tyre_path[0], path) == 0;
        if (kcs_tyre_mf_load(&d->tyre_mf[i], path, tir, again ? NULL : d->tyre_warn) != KCS_OK)
            report_file(d, key, tir, diags);
        kcs_diag_dispose(tir);
        free(tir);
        free(d->tyre_path[i]);
        d->tyre_path[i] = path;
        if (!d->tyre_mf[i] || !(d->v.mass_kg > 0.0) || !(L > 0.0))
            continue; /* the mass or geometry finding has been reported */
        const double share = i == 0 ? d->v.b_m / L : d->v.a_m / L;
        apply(&d->v, axes[i], d->tyre_mf[i], 0.5 * d->v.mass_kg * share * KCS_G_MPS2);
    }
}

const char *kcs_design_tyre_file(const kcs_design *d, int rear)
{
    return d ? d->tyre_file[rear ? 1 : 0] : NULL;
}

const char *kcs_design_tyre_path(const kcs_design *d, int rear)
{
    return d ? d->tyre_path[rear ? 1 : 0] : NULL;
}

const kcs_tyre_mf *kcs_design_tyre_mf(const kcs_design *d, int rear)
{
    return d ? d->tyre_mf[rear ? 1 : 0] : NULL;
}

/* ------------------------------------------------------------------------------------------ */
/* Writing the file back (design_write.c). */

int kcs_design__tyre_kept(const kcs_design *d, const kcs_vehicle *v, int i)
{
    if (!d || !d->tyre_file[i] || !d->tyre_mf[i])
        return 0;
    const kcs_axle *a = i ? &v->rear : &v->front, *b = i ? &d->v.rear : &d->v.front;
    /* Everything apply() set, unchanged: the file still gives this model. */
    return a->tyre_mf == b->tyre_mf && a->stiffness_model == b->stiffness_model &&
           a->cornering_c1_per_rad == b->cornering_c1_per_rad &&
           a->cornering_c2_per_rad_n == b->cornering_c2_per_rad_n &&
           a->camber_model == b->camber_model &&
           a->camber_stiffness_n_per_rad == b->camber_stiffness_n_per_rad &&
           a->pneumatic_trail_m == b->pneumatic_trail_m &&
           memcmp(&a->magic_formula, &b->magic_formula, sizeof a->magic_formula) == 0;
}

/* The folder of @p file, resolved (NULL when it does not exist). */
static char *real_dir(const char *file)
{
    const char *slash = strrchr(file, '/');
    if (!slash)
        return realpath(".", NULL);
    if (slash == file)
        return realpath("/", NULL);
    char *dir = strndup(file, (size_t)(slash - file));
    char *r = dir ? realpath(dir, NULL) : NULL;
    free(dir);
    return r;
}

/* @p to relative to folder @p from, both absolute and resolved. */
static char *relative(const char *from, const char *to)
{
    size_t common = 0, k = 0;
    for (; from[k] && from[k] == to[k]; k++)
        if (from[k] == '/')
            common = k;
    if (!from[k] && (to[k] == '/' || !to[k]))
        common = k; /* from is a folder above to */
    size_t ups = 0;
    for (const char *p = from + common; *p; p++)
        ups += p[0] == '/' && p[1] != '\0';
    const char *rest = to + common + (to[common] == '/');
    char *out = malloc(3 * ups + strlen(rest) + 1);
    if (out) {
        out[0] = '\0';
        for (size_t u = 0; u < ups; u++)
            strcat(out, "../");
        strcat(out, rest);
    }
    return out;
}

/* The text of file name @p given (found at @p found when the design was read from
 * @p design_file) for a design written to @p target: as given beside the design; else
 * relative to the target's folder, absolute for a stream or a device (it could be read
 * from anywhere), as found when the file is gone. */
static char *path_text(const char *given, const char *found, const char *design_file,
                       const char *target)
{
    if (given[0] == '/')
        return strdup(given);
    struct stat st;
    char *to_dir = target && (stat(target, &st) != 0 || S_ISREG(st.st_mode)) ? real_dir(target) : NULL;
    char *from_dir = design_file ? real_dir(design_file) : NULL;
    char *file = NULL, *out;
    if (to_dir && from_dir && strcmp(from_dir, to_dir) == 0)
        out = strdup(given); /* beside the design: it reads the same, found or not */
    else if (!(file = realpath(found, NULL)))
        out = strdup(found); /* gone since the load: as it was found then */
    else
        out = to_dir ? relative(to_dir, file) : strdup(file);
    free(file);
    free(to_dir);
    free(from_dir);
    return out;
}

char *kcs_design__rebased_path(const char *given, const char *design_file, const char *target)
{
    if (given[0] == '/' || !target)
        return strdup(given);
    char *from_dir = real_dir(design_file ? design_file : "./x");
    if (!from_dir)
        return NULL;
    size_t n = strlen(from_dir) + strlen(given) + 2;
    char *found = malloc(n), *out = NULL;
    if (found) {
        snprintf(found, n, "%s/%s", from_dir, given);
        out = path_text(given, found, design_file, target);
    }
    free(found);
    free(from_dir);
    return out;
}

char *kcs_design__tyre_file_text(const kcs_design *d, int i, const char *target)
{
    return path_text(d->tyre_file[i], d->tyre_path[i], d->path, target);
}

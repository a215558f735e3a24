/* SPDX-License-Identifier: MIT */
/* kcsteer test harness implementation (TAP version 13 subset). */
#include <dirent.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kcstest.h"

static int case_failed;
/* Checks made so far: with KCST_COUNT_CHECKS set, each case's count is noted, so a
 * refactoring of the tests can show it kept every check. */
static unsigned long n_checks;

void kcst_note(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("# ", stdout);
    vprintf(fmt, ap);
    fputc('\n', stdout);
    va_end(ap);
}

void kcst_check(int ok, const char *file, int line, const char *what)
{
    n_checks++;
    if (!ok) {
        case_failed = 1;
        printf("# %s:%d: check failed: %s\n", file, line, what);
    }
}

void kcst_check_rel(double got, double want, double epsrel, const char *file, int line,
                    const char *what)
{
    n_checks++;
    int ok;
    if (isnan(want))
        ok = isnan(got);
    else if (isinf(want))
        ok = got == want;
    else
        ok = isfinite(got) && fabs(got - want) <= epsrel * fabs(want);
    if (!ok) {
        case_failed = 1;
        printf("# %s:%d: %s = %.17g, want %.17g (epsrel %g)\n", file, line, what, got, want,
               epsrel);
    }
}

void kcst_check_abs(double got, double want, double epsabs, const char *file, int line,
                    const char *what)
{
    n_checks++;
    int ok = isfinite(got) && fabs(got - want) <= epsabs;
    if (!ok) {
        case_failed = 1;
        printf("# %s:%d: %s = %.17g, want %.17g (epsabs %g)\n", file, line, what, got, want,
               epsabs);
    }
}

void kcst_check_status(int got, int want, const kcs_error *err, const char *file, int line,
                       const char *what)
{
    n_checks++;
    if (got != want) {
        char buf[1024] = "";
        if (err && got != KCS_OK)
            kcs_error_format(err, buf, sizeof buf);
        case_failed = 1;
        printf("# %s:%d: %s returned %d (%s), want %d: %s\n", file, line, what, got,
               kcs_strerror(got), want, buf);
    }
}

void kcst_check_str(const char *got, const char *want, const char *file, int line,
                    const char *what)
{
    n_checks++;
    if (!got || strcmp(got, want) != 0) {
        case_failed = 1;
        printf("# %s:%d: %s =\n#   \"%s\"\n# want\n#   \"%s\"\n", file, line, what,
               got ? got : "(null)", want);
    }
}

int kcst_run(const kcst_case *cases)
{
    size_t n = 0;
    while (cases[n].name)
        n++;
    printf("1..%zu\n", n);
    const int count = getenv("KCST_COUNT_CHECKS") != NULL;
    for (size_t i = 0; i < n; i++) {
        case_failed = 0;
        n_checks = 0;
        cases[i].fn();
        if (count)
            printf("# %lu checks\n", n_checks);
        printf("%s %zu - %s\n", case_failed ? "not ok" : "ok", i + 1, cases[i].name);
        fflush(stdout);
    }
    return 0;
}

void kcst_show_diags(const kcs_diag_list *dl)
{
    for (size_t i = 0; i < dl->count; i++) {
        char buf[1024];
        kcs_error_format(&dl->items[i], buf, sizeof buf);
        for (char *c = buf; *c; c++)
            if (*c == '\n')
                *c = '|';
        kcst_note("  finding %zu: %s", i, buf);
    }
    if (dl->dropped)
        kcst_note("  (%zu dropped)", dl->dropped);
}

/* The path of @p rel under the source root, in @p buf. */
static const char *source_path(char *buf, size_t size, const char *rel)
{
    const char *root = getenv("KCS_SOURCE_ROOT");
    snprintf(buf, size, "%s/%s", root ? root : "../..", rel);
    return buf;
}

int kcst_source_path(char *buf, size_t size, const char *rel)
{
    const char *root = getenv("KCS_SOURCE_ROOT");
    if (!root) {
        kcst_note("KCS_SOURCE_ROOT is not set: skipped");
        return 0;
    }
    snprintf(buf, size, "%s/%s", root, rel);
    return 1;
}

/* 1 when @p rc is KCS_OK; else notes the file that did not load. */
static int loaded(int rc, const char *path)
{
    if (rc != KCS_OK)
        kcst_note("cannot load %s", path);
    return rc == KCS_OK;
}

kcs_design *kcst_load_design(const char *rel)
{
    char path[1024];
    kcs_design *d = NULL;
    loaded(kcs_design_load_file(&d, source_path(path, sizeof path, rel), NULL), path);
    return d;
}

kcs_spec *kcst_load_spec(const char *rel)
{
    char path[1024];
    kcs_spec *s = NULL;
    loaded(kcs_spec_load_file(&s, source_path(path, sizeof path, rel), NULL), path);
    return s;
}

kcs_design *kcst_design_checked(const char *rel, const char *file, int line)
{
    char path[2048];
    if (!kcst_source_path(path, sizeof path, rel))
        return NULL;
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    kcs_design *d = NULL;
    int rc = kcs_design_load_file(&d, path, &dl);
    kcst_check_status(rc, KCS_OK, dl.count ? &dl.items[0] : NULL, file, line, rel);
    if (rc != KCS_OK)
        kcst_show_diags(&dl);
    kcs_diag_dispose(&dl);
    return rc == KCS_OK ? d : NULL;
}

kcs_design *kcst_design_parsed(const char *yaml, const char *name, const char *file, int line)
{
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    kcs_design *d = NULL;
    int rc = kcs_design_parse(&d, yaml, strlen(yaml), name, &dl);
    kcst_check_status(rc, KCS_OK, dl.count ? &dl.items[0] : NULL, file, line, name);
    if (rc != KCS_OK)
        kcst_show_diags(&dl);
    kcs_diag_dispose(&dl);
    return rc == KCS_OK ? d : NULL;
}

size_t kcst_each_listed(const char *const *rels, size_t n, kcst_design_fn fn, void *ctx)
{
    size_t done = 0;
    for (size_t i = 0; i < n; i++) {
        kcs_design *d = kcst_design_checked(rels[i], __FILE__, __LINE__);
        if (d) {
            const char *slash = strrchr(rels[i], '/');
            fn(d, rels[i], slash ? slash + 1 : rels[i], ctx);
            kcs_design_free(d);
            done++;
        }
    }
    return done;
}

kcs_spec *kcst_spec_parsed(const char *yaml, const char *rel, const char *file, int line)
{
    char path[2048];
    kcs_diag_list dl;
    kcs_diag_init(&dl);
    kcs_spec *s = NULL;
    int rc = kcs_spec_parse(&s, yaml, strlen(yaml), source_path(path, sizeof path, rel), &dl);
    kcst_check_status(rc, KCS_OK, dl.count ? &dl.items[0] : NULL, file, line, rel);
    if (rc != KCS_OK)
        kcst_show_diags(&dl);
    kcs_diag_dispose(&dl);
    return rc == KCS_OK ? s : NULL;
}

/* 1 for a name that ends in ".yaml" after at least one character. */
static int is_yaml(const struct dirent *de)
{
    size_t len = strlen(de->d_name);
    return len > 5 && strcmp(de->d_name + len - 5, ".yaml") == 0;
}

size_t kcst_each_design(kcst_design_fn fn, void *ctx)
{
    char dir[1024];
    if (!kcst_source_path(dir, sizeof dir, "designs"))
        return 0;
    struct dirent **names = NULL;
    int n = scandir(dir, &names, is_yaml, alphasort);
    CHECK(n >= 0);
    size_t done = 0;
    for (int i = 0; i < n; i++) {
        char rel[512], path[2048];
        snprintf(rel, sizeof rel, "designs/%s", names[i]->d_name);
        snprintf(path, sizeof path, "%s/%s", dir, names[i]->d_name);
        kcs_design *d = kcst_design_checked(rel, __FILE__, __LINE__);
        if (d) {
            fn(d, path, names[i]->d_name, ctx);
            kcs_design_free(d);
            done++;
        }
        free(names[i]);
    }
    free(names);
    return done;
}

#define KCST_PI 3.14159265358979323846
#define DEG (KCST_PI / 180.0)
#define KCST_G 9.80665

kcs_vehicle kcst_chassis(const double mass_kg, const double yaw_inertia_kgm2, const double a_m,
                         const double b_m, const double cg_height_m)
{
    kcs_vehicle v;
    memset(&v, 0, sizeof v);
    v.mass_kg = mass_kg;
    v.yaw_inertia_kgm2 = yaw_inertia_kgm2;
    v.a_m = a_m;
    v.b_m = b_m;
    v.cg_height_m = cg_height_m;
    v.roll.gradient_rad_per_mps2 = -1.0; /* derive from the roll stiffnesses */
    v.roll.stiffness_distribution_front = -1.0;
    return v;
}

/* An axle of the sedan, from engineering units: roll stiffness in N*m/deg, c1 in 1/deg, c2
 * in 1/(deg N), compliances in deg/kN and deg/(100 N*m). */
static kcs_axle sedan_axle(const double track_m, const double rc_m, const double roll_nm_deg,
                           const double c1, const double c2, const double trail_m,
                           const double roll_steer, const double roll_camber, const double lfs,
                           const double lfc, const double ats, const double atc)
{
    kcs_axle a;
    memset(&a, 0, sizeof a);
    a.track_m = track_m;
    a.roll_centre_height_m = rc_m;
    a.roll_stiffness_nm_per_rad = roll_nm_deg / DEG;
    a.stiffness_model = KCS_STIFFNESS_COEFF;
    a.cornering_c1_per_rad = c1 / DEG;
    a.cornering_c2_per_rad_n = c2 / DEG;
    a.pneumatic_trail_m = trail_m;
    a.roll_steer = roll_steer;
    a.roll_camber = roll_camber;
    a.lateral_force_steer_rad_per_n = lfs * DEG / 1000.0;
    a.lateral_force_camber_rad_per_n = lfc * DEG / 1000.0;
    a.aligning_torque_steer_rad_per_nm = ats * DEG / 100.0;
    a.aligning_torque_camber_rad_per_nm = atc * DEG / 100.0;
    return a;
}

void kcst_sedan_valve(kcs_curve *c)
{
    static const double t[] = {0, 1, 2, 3, 4, 5, 6};
    static const double p[] = {0, 0.05, 0.3, 1.0, 2.6, 5.4, 8.6};
    c->n = 7;
    for (int i = 0; i < 7; i++) {
        c->x[i] = t[i];
        c->y[i] = p[i] * 1e6;
    }
}

/* The sedan: "high-entropy" values (so a swapped or dropped term shows), set in SI as the
 * loader would; the unit tests' hand derivations use these numbers. */
kcs_vehicle kcst_sedan(void)
{
    kcs_vehicle v = kcst_chassis(1587.3, 2611.9, 1.0731, 1.6842, 0.5437);
    v.front = sedan_axle(1.5619, 0.0713, 1323.7, 0.2713, -1.137e-5, 0.0271, 0.0417, 0.8312,
                         0.0337, 0.2417, 0.2683, 0.0471);
    v.front.camber_model = KCS_CAMBER_COEFF;
    v.front.camber_coefficient_per_rad = 0.0117 / DEG;
    v.rear = sedan_axle(1.5583, 0.1137, 781.3, 0.2789, -1.213e-5, 0.0243, -0.0483, 0.6117,
                        -0.0231, 0.1913, 0.0817, 0.0291);
    v.rear.camber_model = KCS_CAMBER_TYRE;
    v.rear.camber_stiffness_n_per_rad = 43.7 / DEG;
    kcs_steering *s = &v.steering;
    s->ratio = 15.37;
    s->caster_trail_m = 0.0213;
    s->torsion_bar_stiffness_nm_per_rad = 1.513 / DEG;
    s->rack_gain_m_per_rad = 0.0487 / (2.0 * KCST_PI);
    s->rack_piston_area_m2 = 797e-6;
    kcst_sedan_valve(&s->valve_curve);
    kcs_curve_prepare(&s->valve_curve);
    return v;
}

/* A plain vehicle: axle stiffnesses, no trails, no K&C, rigid steering; roll given. */
kcs_vehicle kcst_plain(void)
{
    kcs_vehicle v = kcst_chassis(1493.7, 2417.3, 1.1273, 1.5819, 0.5317);
    v.roll.gradient_rad_per_mps2 = 3.71 * DEG / KCST_G;
    v.roll.stiffness_distribution_front = 0.6137;
    v.front.track_m = 1.5531;
    v.rear.track_m = 1.5467;
    v.front.roll_centre_height_m = 0.0617;
    v.rear.roll_centre_height_m = 0.1043;
    v.front.stiffness_model = KCS_STIFFNESS_AXLE;
    v.rear.stiffness_model = KCS_STIFFNESS_AXLE;
    v.front.axle_cornering_stiffness_n_per_rad = 101300.0;
    v.rear.axle_cornering_stiffness_n_per_rad = 93700.0;
    v.steering.ratio = 15.7;
    return v;
}

/* Magic Formula with C(Fz) = c1 Fz and load-independent mu: both wheels have the same B,
 * peak at the same slip, so the axle gives exactly mu (Fz_outer + Fz_inner) = mu m_i g. */
kcs_vehicle kcst_mf_plain(double mu_f, double mu_r)
{
    kcs_vehicle v = kcst_plain();
    v.cg_height_m = 0.43;
    v.front.stiffness_model = v.rear.stiffness_model = KCS_STIFFNESS_COEFF;
    v.front.cornering_c1_per_rad = 0.2391 / DEG;
    v.rear.cornering_c1_per_rad = 0.2573 / DEG;
    kcs_magic_formula mf = {1, mu_f, 0.0, 0.0, 1.37, -0.31};
    v.front.magic_formula = mf;
    mf.peak_friction = mu_r;
    mf.shape = 1.29;
    mf.curvature = 0.27;
    v.rear.magic_formula = mf;
    return v;
}

kcs_vehicle kcst_buick(void)
{
    kcs_vehicle v = kcst_chassis(2045.0, 5428.0, 1.488, 1.712, 0.0);
    v.roll.gradient_rad_per_mps2 = 0.0;
    v.roll.stiffness_distribution_front = 0.5;
    v.front.stiffness_model = KCS_STIFFNESS_AXLE;
    v.front.axle_cornering_stiffness_n_per_rad = 77850.0;
    v.rear.stiffness_model = KCS_STIFFNESS_AXLE;
    v.rear.axle_cornering_stiffness_n_per_rad = 76510.0;
    return v;
}

void kcst_reconciled(kcs_budget *b, kcs_reconcile *rc, const kcs_vehicle *v, double ay,
                     double radius_m, const char *file, int line)
{
    kcs_error e;
    kcst_check_status(kcs_budget_compute(b, v, ay, &e), KCS_OK, &e, file, line,
                      "kcs_budget_compute");
    kcst_check_status(kcs_reconcile_budget(rc, v, b, radius_m, &e), KCS_OK, &e, file, line,
                      "kcs_reconcile_budget");
}

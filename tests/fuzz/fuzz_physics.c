/* SPDX-License-Identifier: MIT */
/*
 * kcsteer fuzz target: the physics on valid designs with mutated numbers. The input picks a
 * bundled design (designs/sedan-nonlinear.yaml: Magic Formula tyres, K&C tables, a valve
 * family; or designs/sedan.yaml: linear tyres, one valve curve) and rewrites some of its
 * numbers in the YAML text: each mutation is 4 bytes (which number, how, a parameter) and
 * optionally 8 more (a raw double). The text is loaded as `kcsteer check` loads it; a
 * design that passes runs budget (with its reconciliation), sweep, steering and oncentre
 * (with the weave) through the library, as the commands do.
 *
 * Invariants (a broken one aborts, so libFuzzer keeps the input):
 *  - an analysis that succeeds gives finite values in the quantities that always exist
 *    (budget rows and K, sweep points, steering curves, the quasi-static on-centre metrics
 *    and the weave samples): an abort in steering and oncentre; in budget and sweep,
 *    printed once per kind unless KCS_FUZZ_PHYSICS_STRICT=1 (see finite());
 *  - an analysis that fails says why (a message) and, with KCS_FUZZ_PHYSICS_LOCATED=1, says
 *    where: a line in the design (the project's rule: a design that cannot be analysed
 *    because of its values is reported at the responsible key). Without it an unlocated
 *    failure is printed once per distinct message and the run goes on, so that the target
 *    can run in CI before every analysis locates its errors;
 *  - no crash, no sanitizer finding, no hang (tools/fuzz.sh: a 60 s hang guard per input; the work itself is bounded by counts).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/kcsteer.h>

#define FUZZ_TARGET "fuzz_physics"
#include "fuzz.h"

#ifndef SOURCE_ROOT
#define SOURCE_ROOT "."
#endif
#define NAME "fuzz.yaml"
#define MAX_TOKENS 512
#define MAX_MUTATIONS 8
#define TEXT_MAX 16384

typedef struct base {
    char text[TEXT_MAX];   ///< the design with comments blanked out
    size_t len;
    size_t tok_at[MAX_TOKENS], tok_len[MAX_TOKENS];
    size_t ntok;
} base;

static base bases[2];
static int loaded;

static int is_num_char(char c)
{
    return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '-' || c == '+';
}

/* Comments blanked (so numbers in them are not tokens); numbers that stand alone as a YAML
 * value or list item, not the digits inside a unit (1/deg, m^2, kg*m^2). */
static void load_base(base *b, const char *rel)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", SOURCE_ROOT, rel);
    FILE *f = fopen(path, "rb");
    require(f != NULL, "the base design opens (SOURCE_ROOT)");
    b->len = fread(b->text, 1, TEXT_MAX - 1, f);
    require(!ferror(f) && b->len < TEXT_MAX - 1, "the base design fits");
    fclose(f);
    b->text[b->len] = '\0';
    int comment = 0;
    for (size_t i = 0; i < b->len; i++) {
        char c = b->text[i];
        if (c == '\n')
            comment = 0;
        else if (c == '#' && (i == 0 || b->text[i - 1] == ' ' || b->text[i - 1] == '\n'))
            comment = 1;
        if (comment)
            b->text[i] = ' ';
    }
    b->ntok = 0;
    for (size_t i = 0; i < b->len && b->ntok < MAX_TOKENS;) {
        char prev = i ? b->text[i - 1] : '\n';
        char c = b->text[i];
        int start = ((c >= '0' && c <= '9') || c == '-') && strchr(" [,{\n", prev) != NULL;
        if (!start) {
            i++;
            continue;
        }
        size_t j = i + 1;
        while (j < b->len && is_num_char(b->text[j]))
            j++;
        char end = j < b->len ? b->text[j] : '\n';
        char *stop;
        char tmp[64];
        size_t n = j - i < sizeof tmp - 1 ? j - i : sizeof tmp - 1;
        memcpy(tmp, b->text + i, n);
        tmp[n] = '\0';
        strtod(tmp, &stop);
        if (strchr(" ],}\n", end) && *stop == '\0' && stop != tmp) {
            b->tok_at[b->ntok] = i;
            b->tok_len[b->ntok] = j - i;
            b->ntok++;
        }
        i = j;
    }
    require(b->ntok > 20, "the base design has numbers");
}

/* The values a mutation writes: the edges of the double range and of physical sense. */
static const double special[] = {0.0,   -0.0,  1e-300, -1e-300, 1e300, -1e300, 1.0,   -1.0,
                                 1e-9,  -1e-9, 1e9,    -1e9,    0.5,   2.0,    1e-3,  1e3,
                                 1e-6,  1e6,   0.999,  1.001,   100.0, -100.0, 5e-324, 1.7e308};
static const double factor[] = {0.0, -1.0, 1e-6, 1e-3, 0.1, 0.5, 0.9, 0.99, 1.01, 1.1, 2.0, 10.0,
                                1e3, 1e6, -0.5, 1e-12};

static double mutate_value(double old, unsigned how, unsigned par, const uint8_t **p, size_t *left)
{
    switch (how % 4) {
    case 0:
        return special[par % (sizeof special / sizeof special[0])];
    case 1:
        return old * factor[par % (sizeof factor / sizeof factor[0])];
    case 2: { /* a raw double, when the input has the bytes and it is finite */
        double x;
        if (*left < sizeof x)
            return old;
        memcpy(&x, *p, sizeof x);
        *p += sizeof x;
        *left -= sizeof x;
        return isfinite(x) ? x : old;
    }
    default: /* a small step: old (1 + k/256), k in -128..127 */
        return old * (1.0 + ((double)(int)(par & 0xff) - 128.0) / 256.0);
    }
}

static const char *stage;
static int stage_strict;

static int strict_all(void)
{
    const char *s = getenv("KCS_FUZZ_PHYSICS_STRICT");
    return s && strcmp(s, "1") == 0;
}

/* Messages of unlocated failures already printed (report mode). */
static char seen[64][96];
static size_t nseen;

static void failed(const char *what, int rc, const kcs_error *e)
{
    require(rc < 0, "a failure is a negative status");
    require(e->message[0] != '\0', "a failure has a message");
    require(memchr(e->message, '\0', sizeof e->message) != NULL, "message is NUL-terminated");
    if (e->where.line > 0)
        return;
    const char *strict = getenv("KCS_FUZZ_PHYSICS_LOCATED");
    if ((strict && strcmp(strict, "1") == 0) || strict_all()) {
        fprintf(stderr, "fuzz_physics: %s failed without a location: %s\n", what, e->message);
        abort();
    }
    /* The message up to its first digit or '(' : one entry per kind of failure. */
    char key[96];
    size_t n = 0;
    n = (size_t)snprintf(key, sizeof key, "%s: ", what);
    for (const char *m = e->message; *m && n + 1 < sizeof key; m++) {
        if ((*m >= '0' && *m <= '9') || *m == '(' || *m == '-')
            break;
        key[n++] = *m;
    }
    key[n] = '\0';
    for (size_t i = 0; i < nseen; i++)
        if (strcmp(seen[i], key) == 0)
            return;
    if (nseen < sizeof seen / sizeof seen[0])
        memcpy(seen[nseen++], key, sizeof key);
    fprintf(stderr, "fuzz_physics: unlocated failure (%s): %s\n", what, e->message);
}

/*
 * A non-finite value in a successful analysis aborts in steering and oncentre. In budget and
 * sweep (whose non-finite finds are not fixed yet) it is printed once per kind and the run
 * goes on, unless KCS_FUZZ_PHYSICS_STRICT=1, which also makes unlocated failures abort.
 */
/* Finite in SI and in any unit it is printed in (deg/g is 562 x rad/(m/s^2), mm 1000 x m):
 * a value within 1e4 of overflow prints as inf. */
static void finite(double x, const char *what)
{
    if (isfinite(x * 1e4))
        return;
    if (stage_strict || strict_all()) {
        fprintf(stderr, "fuzz_physics: invariant broken: %s: %s is finite on success (x 1e4: %g)\n",
                stage, what, x * 1e4);
        abort();
    }
    char key[96];
    snprintf(key, sizeof key, "%s: out of range: %s", stage, what);
    for (size_t i = 0; i < nseen; i++)
        if (strcmp(seen[i], key) == 0)
            return;
    if (nseen < sizeof seen / sizeof seen[0])
        memcpy(seen[nseen++], key, sizeof key);
    fprintf(stderr, "fuzz_physics: %s: a success where %s is not finite (x 1e4: %g)\n", stage,
            what, x * 1e4);
}

#define FINITE(x, what) finite((x), what)

static void run_budget(const kcs_vehicle *v)
{
    kcs_budget b;
    kcs_reconcile r;
    kcs_error e;
    memset(&e, 0, sizeof e);
    int rc = kcs_budget_compute_at(&b, v, 0.0, KCS_REFERENCE_SPEED_MPS, &e);
    if (rc == KCS_OK)
        rc = kcs_reconcile_budget(&r, v, &b, 100.0, &e);
    if (rc != KCS_OK) {
        failed("budget", rc, &e);
        return;
    }
    for (int i = 0; i < KCS_ROW_COUNT; i++) {
        FINITE(b.front[i], "a front budget row");
        FINITE(b.rear[i], "a rear budget row");
    }
    FINITE(b.df_rad_per_mps2, "Df");
    FINITE(b.dr_rad_per_mps2, "Dr");
    FINITE(b.k_rad_per_mps2, "K");
    FINITE(b.static_margin, "the static margin");
    FINITE(r.k_numeric_rad_per_mps2, "the reconciliation's K");
    FINITE(r.residual, "the reconciliation residual");
}

static void run_sweep(const kcs_vehicle *v)
{
    static kcs_sweep_point pts[400];
    kcs_sweep_options o = KCS_SWEEP_OPTIONS_INIT;
    kcs_sweep_summary s;
    kcs_error e;
    memset(&e, 0, sizeof e);
    int rc = kcs_sweep_compute(pts, sizeof pts / sizeof pts[0], &s, v, &o, &e);
    if (rc != KCS_OK) {
        failed("sweep", rc, &e);
        return;
    }
    require(s.n_points <= sizeof pts / sizeof pts[0], "the sweep stays in its buffer");
    for (size_t i = 0; i < s.n_points; i++) {
        const kcs_sweep_point *p = &pts[i];
        FINITE(p->ay_mps2, "a sweep ay");
        FINITE(p->speed_mps, "a sweep speed");
        FINITE(p->steer_rad, "a sweep steer");
        FINITE(p->sideslip_rad, "a sweep sideslip");
        FINITE(p->k_rad_per_mps2, "a sweep K");
        FINITE(p->k_tangent_rad_per_mps2, "a sweep K tangent");
        FINITE(p->k_secant_rad_per_mps2, "a sweep K secant");
        FINITE(p->residual, "a sweep residual");
        for (int r = 0; r < KCS_ROW_COUNT; r++) {
            FINITE(p->front[r], "a sweep front row");
            FINITE(p->rear[r], "a sweep rear row");
        }
    }
}

/* 1 when @p rc is KCS_OK, else the failure @p e of @p what checked (failed()) and 0. */
static int succeeded(int rc, const char *what, const kcs_error *e)
{
    if (rc != KCS_OK)
        failed(what, rc, e);
    return rc == KCS_OK;
}

static void check_steering(const kcs_steering_curves *res)
{
    const kcs_steering_curve_summary *c = kcs_steering_curves_summary(res);
    size_t n_ay, n_valve, n_parking;
    const kcs_steering_ay *ay = kcs_steering_curves_ay(res, &n_ay);
    const kcs_valve_sample *valve = kcs_steering_curves_valve(res, &n_valve);
    const kcs_parking_point *parking = kcs_steering_curves_parking(res, &n_parking);
    FINITE(c->torque_gradient_0g_nm_per_mps2, "the 0 g torque gradient");
    FINITE(c->torque_gradient_01g_nm_per_mps2, "the 0.1 g torque gradient");
    for (size_t i = 0; i < n_ay; i++) {
        const kcs_steering_ay *a = &ay[i];
        FINITE(a->point.steering_wheel_torque_nm, "a steering-wheel torque");
        FINITE(a->point.assist_pressure_pa, "an assist pressure");
        FINITE(a->steering_wheel_angle_rad, "a steering-wheel angle");
        FINITE(a->understeer_rad_per_mps2, "a steering understeer");
    }
    for (size_t i = 0; i < n_valve; i++)
        FINITE(valve[i].assist_pressure_pa, "a valve-curve pressure");
    for (size_t i = 0; i < n_parking; i++)
        FINITE(parking[i].steering_wheel_torque_nm, "a parking torque");
}

static void check_oncentre(const kcs_oncentre_result *res)
{
    const kcs_oncentre_summary *r = kcs_oncentre_result_summary(res);
    size_t n;
    const kcs_oncentre_sample *loop = kcs_oncentre_result_loop(res, &n);
    const kcs_oncentre_metrics *q = &r->quasi_static;
    FINITE(q->sensitivity_0g_mps2_per_rad, "the 0 g sensitivity");
    FINITE(q->torque_gradient_0g_nm_per_mps2, "the on-centre torque gradient");
    FINITE(q->steering_stiffness_nm_per_rad, "the steering stiffness");
    FINITE(q->yaw_gain_per_s, "the yaw-rate gain");
    FINITE(r->swa_amplitude_rad, "the weave amplitude");
    require(n <= KCS_ONCENTRE_SAMPLES_MAX, "the loop stays in its buffer");
    for (size_t i = 0; i < n; i++) {
        FINITE(loop[i].lateral_acceleration_mps2, "a weave ay");
        FINITE(loop[i].steering_wheel_torque_nm, "a weave torque");
    }
}

/* The two strict analyses (a non-finite value on success aborts): steering, then on-centre. */
static void run_strict(const kcs_vehicle *v)
{
    kcs_steering_curves *sc = kcs_steering_curves_new();
    kcs_oncentre_result *oc = kcs_oncentre_result_new();
    require(sc != NULL && oc != NULL, "the results are allocated");
    kcs_error e;
    memset(&e, 0, sizeof e);
    stage = "steering", stage_strict = 1;
    if (succeeded(kcs_steering_curves_compute(sc, v, NULL, &e), "steering", &e))
        check_steering(sc);
    memset(&e, 0, sizeof e);
    stage = "oncentre", stage_strict = 1;
    if (succeeded(kcs_oncentre_compute(oc, v, NULL, &e), "oncentre", &e))
        check_oncentre(oc);
    kcs_oncentre_result_free(oc);
    kcs_steering_curves_free(sc);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!loaded) {
        load_base(&bases[0], "designs/sedan-nonlinear.yaml");
        load_base(&bases[1], "designs/sedan.yaml");
        loaded = 1;
    }
    if (size < 1)
        return 0;
    const base *b = &bases[data[0] & 1];
    const uint8_t *p = data + 1;
    size_t left = size - 1;
    /* Up to MAX_MUTATIONS (token, new value) pairs, applied in token order. */
    size_t tok[MAX_MUTATIONS];
    double val[MAX_MUTATIONS];
    size_t nm = 0;
    while (left >= 4 && nm < MAX_MUTATIONS) {
        size_t t = ((size_t)p[0] | (size_t)p[1] << 8) % b->ntok;
        unsigned how = p[2], par = p[3];
        p += 4;
        left -= 4;
        char tmp[64];
        memcpy(tmp, b->text + b->tok_at[t], b->tok_len[t]);
        tmp[b->tok_len[t]] = '\0';
        double x = mutate_value(strtod(tmp, NULL), how, par, &p, &left);
        size_t k = 0;
        while (k < nm && tok[k] != t)
            k++;
        tok[k] = t;
        val[k] = x;
        if (k == nm)
            nm++;
    }
    static char text[TEXT_MAX + MAX_MUTATIONS * 32];
    size_t n = 0, from = 0;
    for (size_t t = 0; t < b->ntok; t++) {
        size_t k = 0;
        while (k < nm && tok[k] != t)
            k++;
        if (k == nm)
            continue;
        memcpy(text + n, b->text + from, b->tok_at[t] - from);
        n += b->tok_at[t] - from;
        n += (size_t)snprintf(text + n, 32, "%.17g", val[k]);
        from = b->tok_at[t] + b->tok_len[t];
    }
    memcpy(text + n, b->text + from, b->len - from);
    n += b->len - from;

    kcs_diag_list diags;
    kcs_diag_init(&diags);
    kcs_design *d = NULL;
    const int debug = getenv("KCS_FUZZ_PHYSICS_DEBUG") != NULL; /* show the design and its fate */
    if (debug)
        fprintf(stderr, "%.*s\n", (int)n, text);
    if (kcs_design_parse(&d, text, n, NAME, &diags) != KCS_OK) {
        require(d == NULL && diags.count > 0, "a rejected design has a finding");
        if (debug)
            fprintf(stderr, "fuzz_physics: check refuses it: %s\n", diags.items[0].message);
        kcs_diag_dispose(&diags);
        return 0; /* `check` refuses it: the loader's own fuzzer covers its messages */
    }
    kcs_diag_dispose(&diags);
    const kcs_vehicle *v = kcs_design_vehicle(d);
    stage = "budget", stage_strict = 0;
    run_budget(v);
    stage = "sweep", stage_strict = 0;
    run_sweep(v);
    run_strict(v);
    kcs_design_free(d);
    return 0;
}

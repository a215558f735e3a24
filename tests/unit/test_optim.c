/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the generic Ipopt layer (src/study/optim_ipopt.c) on standard problems:
 * HS071 (Hock & Schittkowski no. 71, the Ipopt example) with exact and with
 * finite-difference derivatives, Rosenbrock, a bounded quadratic with its optimum
 * on a corner, an infeasible problem, failing callbacks, the derivative checker and
 * a stray ipopt.opt. Ipopt under ASan is about 10x slower, so the number of solves
 * stays small.
 */
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <kcsteer/kcsteer.h>

#include "hs071.h"
#include "kcstest.h"

/* ---- HS071 (tests/harness/hs071.h) ----------------------------------------------- */
static const double hs_fstar = 17.0140172891563;
static const double hs_xstar[4] = {1.0, 4.742999637, 3.821149984, 1.379408291};

/* Deliberately wrong in one entry: df/dx2 doubled. */
static int hs_grad_wrong(const double *x, double *d, void *payload)
{
    hs_grad(x, d, payload);
    d[1] *= 2.0;
    return KCS_OK;
}

/* Optimum, bounds, history and KKT stationarity of an HS071 result. */
static void check_hs071(const kcs_optim_result *r, double xtol)
{
    CHECK(r->backend_status == 0);
    CHECK_STR(r->backend_status_name, "Solve_Succeeded");
    CHECK(!r->acceptable_only);
    /* Ipopt relaxes every bound by bound_relax_factor = 1e-8 (relative), so g1 may
     * undershoot 25 by about 2.5e-7 and f undershoots f* by about 1e-8. */
    CHECK_REL(r->objective, hs_fstar, 2e-8);
    for (int i = 0; i < 4; i++) {
        CHECK_ABS(r->x[i], hs_xstar[i], xtol);
        CHECK(r->x[i] >= hs_lb[i] && r->x[i] <= hs_ub[i]);
    }
    CHECK(r->g[0] >= 25.0 * (1.0 - 2e-8));
    CHECK_ABS(r->g[1], 40.0, 1e-7);
    /* x1 sits on its lower bound: z_L1 > 0, and stationarity
     * grad f + J^T lambda - z_L + z_U = 0 holds in every component. */
    CHECK(r->mult_x_lower[0] > 0.5);
    double d[4], j[8];
    hs_grad(r->x, d, NULL);
    hs_jac(r->x, j, NULL);
    for (int i = 0; i < 4; i++) {
        const double s = d[i] + j[i] * r->mult_g[0] + j[4 + i] * r->mult_g[1]
                         - r->mult_x_lower[i] + r->mult_x_upper[i];
        CHECK_ABS(s, 0.0, 1e-6);
    }
    CHECK(r->iterations > 0);
    CHECK(r->history_len == r->iterations + 1);
    if (r->history_len == r->iterations + 1) {
        CHECK_REL(r->history[r->iterations].objective, r->objective, 1e-12);
        CHECK(r->history[r->iterations].infeasibility < 1e-7);
        CHECK(r->history[0].infeasibility > 1.0); /* the start violates g2 = 40 by 12 */
    }
    kcst_note("%zu iterations, f = %.15g, 25 - g1 = %.3g, %zu f / %zu g evaluations, %s",
              r->iterations, r->objective, 25.0 - r->g[0], r->f_evals, r->g_evals,
              r->backend_status_name);
}

static void test_hs071_exact(void)
{
    const kcs_optim_nlp p = hs071(1);
    kcs_optim_result r = KCS_OPTIM_RESULT_INIT;
    kcs_error err;
    CHECK_OK(kcs_optim_nlp_run(&r, &p, NULL, &err), &err);
    CHECK(r.status == KCS_OK);
    if (r.x)
        check_hs071(&r, 1e-7);
    CHECK(r.derivative_errors == -1);
    CHECK(r.eval_failures == 0);
    kcs_optim_result_dispose(&r);
    kcs_optim_result_dispose(&r); /* twice is safe */
    CHECK(r.x == NULL && r.history == NULL);
}

static void test_hs071_fd(void)
{
    const kcs_optim_nlp p = hs071(0);
    kcs_optim_result r = KCS_OPTIM_RESULT_INIT;
    kcs_error err;
    CHECK_OK(kcs_optim_nlp_run(&r, &p, NULL, &err), &err);
    if (r.x)
        check_hs071(&r, 1e-6);
    /* 8 objective calls per gradient (central, or 2 one-sided + f(x) cached). */
    CHECK(r.f_evals > 8 * r.iterations);
    kcs_optim_result_dispose(&r);
}

/* ---- Rosenbrock ---------------------------------------------------------------- */
static int rb_f(const double *x, double *obj, void *payload)
{
    (void)payload;
    const double a = x[1] - x[0] * x[0], b = 1.0 - x[0];
    *obj = 100.0 * a * a + b * b;
    return KCS_OK;
}

static int rb_grad(const double *x, double *d, void *payload)
{
    (void)payload;
    const double a = x[1] - x[0] * x[0];
    d[0] = -400.0 * a * x[0] - 2.0 * (1.0 - x[0]);
    d[1] = 200.0 * a;
    return KCS_OK;
}

static const double rb_lb[2] = {-HUGE_VAL, -HUGE_VAL}, rb_ub[2] = {HUGE_VAL, HUGE_VAL};
static const double rb_x0[2] = {-1.2, 1.0};

static kcs_optim_nlp rosenbrock(void)
{
    return box_nlp(2, rb_lb, rb_ub, rb_x0, rb_f, rb_grad);
}

static void test_rosenbrock(void)
{
    const kcs_optim_nlp p = rosenbrock();
    kcs_optim_result r = KCS_OPTIM_RESULT_INIT;
    kcs_error err;
    CHECK_OK(kcs_optim_nlp_run(&r, &p, NULL, &err), &err);
    if (r.x) {
        CHECK_ABS(r.x[0], 1.0, 1e-6);
        CHECK_ABS(r.x[1], 1.0, 1e-6);
        CHECK_ABS(r.objective, 0.0, 1e-12);
        CHECK(r.m == 0 && r.history_len == r.iterations + 1);
        kcst_note("%zu iterations, f = %.3g, %s", r.iterations, r.objective,
                  r.backend_status_name);
    }
    kcs_optim_result_dispose(&r);
}

/* A messenger as the kcsteer command's: each message to stderr. */
static void to_stderr(void *cookie, const char *text)
{
    (void)cookie;
    fputs(text, stderr);
}

/* A messenger that keeps the messages. */
typedef struct captured {
    char text[4096];
    int calls;
} captured;

static void capture(void *cookie, const char *text)
{
    captured *c = cookie;
    c->calls++;
    strncat(c->text, text, sizeof c->text - strlen(c->text) - 1);
}

/* kcs_optim_nlp_run() with stderr sent to a new file made from the template @p path; the
 * file stays open in *@p fd (for the caller to read and close) and on disk at @p path. */
static int run_to_file(kcs_optim_result *r, int *fd, char *path, const kcs_optim_nlp *p,
                       const kcs_optim_options *o, kcs_error *err)
{
    *fd = mkstemp(path);
    CHECK(*fd >= 0);
    fflush(stderr);
    const int saved = dup(2);
    dup2(*fd, 2);
    const int rc = kcs_optim_nlp_run(r, p, o, err);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    return rc;
}

/* Max-iteration stop: not a success, the last iterate kept for diagnosis; the progress
 * lines (one per iteration, 0..max_iter) go to the messenger, here to stderr. */
static void test_max_iter_and_progress(void)
{
    const kcs_optim_nlp p = rosenbrock();
    kcs_optim_options o = KCS_OPTIM_OPTIONS_INIT;
    o.max_iter = 3;
    o.progress = 1;
    o.message = (kcs_messenger){to_stderr, NULL};
    char path[] = "optim-progress-XXXXXX";
    kcs_optim_result r = KCS_OPTIM_RESULT_INIT;
    kcs_error err;
    int fd;
    const int rc = run_to_file(&r, &fd, path, &p, &o, &err);
    close(fd);
    CHECK_STATUS(rc, KCS_ENOCONVERGE, &err);
    CHECK(r.status == KCS_ENOCONVERGE);
    CHECK(r.backend_status == -1);
    CHECK_STR(r.backend_status_name, "Maximum_Iterations_Exceeded");
    CHECK(err.backend_status == -1);
    CHECK(strstr(err.message, "Maximum_Iterations_Exceeded") != NULL);
    CHECK(r.iterations == 3 && r.history_len == 4);
    CHECK(r.x != NULL);
    FILE *fp = fopen(path, "r");
    int lines = 0;
    char line[256];
    while (fp && fgets(line, sizeof line, fp))
        if (strncmp(line, "ipopt: iter", 11) == 0)
            lines++;
    if (fp)
        fclose(fp);
    unlink(path);
    CHECK(lines == 4);
    kcs_optim_result_dispose(&r);
}

/* The library does not print: without a messenger stderr stays empty; with one, each
 * iteration is one message "ipopt: iter %4d ..." (0..max_iter), nothing else. */
static void test_messenger(void)
{
    const kcs_optim_nlp p = rosenbrock();
    kcs_optim_options o = KCS_OPTIM_OPTIONS_INIT;
    o.max_iter = 3;
    o.progress = 1;
    char path[] = "optim-quiet-XXXXXX";
    kcs_optim_result r = KCS_OPTIM_RESULT_INIT;
    kcs_error err;
    int fd;
    int rc = run_to_file(&r, &fd, path, &p, &o, &err);
    CHECK(lseek(fd, 0, SEEK_END) == 0);
    close(fd);
    unlink(path);
    CHECK_STATUS(rc, KCS_ENOCONVERGE, &err);
    kcs_optim_result_dispose(&r);
    static captured cap;
    memset(&cap, 0, sizeof cap);
    o.message = (kcs_messenger){capture, &cap};
    rc = kcs_optim_nlp_run(&r, &p, &o, &err);
    CHECK_STATUS(rc, KCS_ENOCONVERGE, &err);
    CHECK(cap.calls == 4);
    const char *q = cap.text;
    for (int k = 0; k < 4 && q; k++) {
        char head[32];
        snprintf(head, sizeof head, "ipopt: iter %4d", k);
        CHECK(strncmp(q, head, strlen(head)) == 0);
        CHECK(strstr(q, "  objective ") != NULL);
        q = strchr(q, '\n');
        q = q ? q + 1 : NULL;
    }
    CHECK(q && *q == '\0');
    kcs_optim_result_dispose(&r);
}

/* ---- bounded quadratic: the optimum is the corner (u1, l2) ---------------------- */
static const double bq_c1 = 3.217, bq_c2 = -1.613, bq_k2 = 2.5;
static const double bq_lb[2] = {0.371, -0.917}, bq_ub[2] = {2.153, 1.489};
static const double bq_x0[2] = {1.1, 0.4};

static int bq_f(const double *x, double *obj, void *payload)
{
    (void)payload;
    *obj = (x[0] - bq_c1) * (x[0] - bq_c1) + bq_k2 * (x[1] - bq_c2) * (x[1] - bq_c2);
    return KCS_OK;
}

static int bq_grad(const double *x, double *d, void *payload)
{
    (void)payload;
    d[0] = 2.0 * (x[0] - bq_c1);
    d[1] = 2.0 * bq_k2 * (x[1] - bq_c2);
    return KCS_OK;
}

static void bq_run(int scale)
{
    kcs_optim_nlp p = box_nlp(2, bq_lb, bq_ub, bq_x0, bq_f, bq_grad);
    kcs_optim_options o = KCS_OPTIM_OPTIONS_INIT;
    o.scale_bounds = scale;
    kcs_optim_result r = KCS_OPTIM_RESULT_INIT;
    kcs_error err;
    CHECK_OK(kcs_optim_nlp_run(&r, &p, &o, &err), &err);
    if (r.x) {
        CHECK(r.x[0] <= bq_ub[0] && r.x[0] >= bq_lb[0]);
        CHECK(r.x[1] <= bq_ub[1] && r.x[1] >= bq_lb[1]);
        CHECK_ABS(r.x[0], bq_ub[0], 1e-7);
        CHECK_ABS(r.x[1], bq_lb[1], 1e-7);
        /* Ipopt's signs: grad f - z_L + z_U = 0 with z >= 0. At (u1, l2) the
         * gradient is (2 (u1 - c1), 2 k2 (l2 - c2)) = (-2.128, 3.48). */
        CHECK_REL(r.mult_x_upper[0], -2.0 * (bq_ub[0] - bq_c1), 1e-6);
        CHECK_REL(r.mult_x_lower[1], 2.0 * bq_k2 * (bq_lb[1] - bq_c2), 1e-6);
        CHECK(r.mult_x_upper[0] > 0 && r.mult_x_lower[1] > 0);
        CHECK_ABS(r.mult_x_lower[0], 0.0, 1e-6);
        CHECK_ABS(r.mult_x_upper[1], 0.0, 1e-6);
        kcst_note("scale_bounds %d: %zu iterations, z_U1 = %.9g, z_L2 = %.9g", scale,
                  r.iterations, r.mult_x_upper[0], r.mult_x_lower[1]);
    }
    kcs_optim_result_dispose(&r);
}

static void test_bounded_quadratic(void)
{
    bq_run(1);
    bq_run(0);
}

/* ---- infeasible: x1 + x2 >= 3 with 0 <= x <= 1 ---------------------------------- */
static int inf_f(const double *x, double *obj, void *payload)
{
    (void)payload;
    *obj = (x[0] - 0.283) * (x[0] - 0.283) + (x[1] - 0.617) * (x[1] - 0.617);
    return KCS_OK;
}

static int inf_g(const double *x, double *g, void *payload)
{
    (void)payload;
    g[0] = x[0] + x[1];
    return KCS_OK;
}

static void test_infeasible(void)
{
    static const double lb[2] = {0, 0}, ub[2] = {1, 1}, x0[2] = {0.5, 0.5};
    static const double gl[1] = {3}, gu[1] = {HUGE_VAL};
    kcs_optim_nlp p = box_nlp(2, lb, ub, x0, inf_f, NULL);
    p.m = 1;
    p.g_lower = gl;
    p.g_upper = gu;
    p.cb.g = inf_g;
    kcs_optim_result r = KCS_OPTIM_RESULT_INIT;
    kcs_error err;
    const int rc = kcs_optim_nlp_run(&r, &p, NULL, &err);
    kcst_note("infeasible: rc %d, %s (%d) after %zu iterations", rc, r.backend_status_name,
              r.backend_status, r.iterations);
    CHECK_STATUS(rc, KCS_EINFEASIBLE, &err);
    CHECK_STR(r.backend_status_name, "Infeasible_Problem_Detected");
    CHECK(err.code == KCS_EINFEASIBLE && err.backend_status == 2);
    /* The last iterate minimises the violation: the corner (1, 1), g = 2. */
    if (r.x && r.g) {
        CHECK_ABS(r.x[0], 1.0, 1e-4);
        CHECK_ABS(r.x[1], 1.0, 1e-4);
        CHECK_ABS(r.g[0], 2.0, 1e-4);
    }
    kcs_optim_result_dispose(&r);
}

static void one_line(char *s)
{
    for (; *s; s++)
        if (*s == '\n')
            *s = '|';
}

/* ---- failing callbacks ---------------------------------------------------------- */
static int nan_f(const double *x, double *obj, void *payload)
{
    (void)x;
    (void)payload;
    *obj = nan("");
    return KCS_OK;
}

static int range_f(const double *x, double *obj, void *payload)
{
    (void)payload;
    *obj = x[0];
    return KCS_ERANGE;
}

static void test_nan_callback(void)
{
    kcs_optim_nlp p = rosenbrock();
    p.cb.f = nan_f;
    kcs_optim_result r = KCS_OPTIM_RESULT_INIT;
    kcs_error err;
    const int rc = kcs_optim_nlp_run(&r, &p, NULL, &err);
    char buf[512];
    kcs_error_format(&err, buf, sizeof buf);
    one_line(buf);
    kcst_note("NaN objective: rc %d, %s: %s", rc, r.backend_status_name, buf);
    CHECK_STATUS(rc, KCS_ENUMERIC, &err);
    CHECK(strstr(err.message, "objective callback returned a non-finite value") != NULL);
    CHECK(strstr(err.note, "at x = (-1.2, 1)") != NULL);
    CHECK(r.x == NULL && r.history == NULL); /* not a result */
    CHECK(r.eval_failures >= 1);

    /* A callback's own error code comes back unchanged. */
    p.cb.f = range_f;
    const int rc2 = kcs_optim_nlp_run(&r, &p, NULL, &err);
    kcs_error_format(&err, buf, sizeof buf);
    one_line(buf);
    kcst_note("failing objective: rc %d, %s: %s", rc2, r.backend_status_name, buf);
    CHECK_STATUS(rc2, KCS_ERANGE, &err);
    CHECK(strstr(err.message, "objective callback failed with status -6") != NULL);
    CHECK(r.x == NULL);
    kcs_optim_result_dispose(&r);
}

/* NaN only beyond x = 2: the first quasi-Newton step lands there and Ipopt backs off. */
static int wall_f(const double *x, double *obj, void *payload)
{
    (void)payload;
    *obj = x[0] > 2.0 ? nan("") : (x[0] - 1.9) * (x[0] - 1.9);
    return KCS_OK;
}

static int wall_grad(const double *x, double *d, void *payload)
{
    (void)payload;
    d[0] = 2.0 * (x[0] - 1.9);
    return KCS_OK;
}

/* Minimise the one-variable @p f (gradient @p g, or NULL) from @p x0 with no bounds into
 * @p r, which must succeed; noted under @p label. */
static void run_free_1d(kcs_optim_result *r, double x0, int (*f)(const double *, double *, void *),
                        int (*g)(const double *, double *, void *), const char *label)
{
    static const double lb[1] = {-HUGE_VAL}, ub[1] = {HUGE_VAL};
    const double start[1] = {x0};
    const kcs_optim_nlp p = box_nlp(1, lb, ub, start, f, g);
    kcs_error err;
    CHECK_OK(kcs_optim_nlp_run(r, &p, NULL, &err), &err);
    kcst_note("%s: %zu failed evaluations, %zu iterations", label, r->eval_failures,
              r->iterations);
}

static void test_nan_recovered(void)
{
    kcs_optim_result r = KCS_OPTIM_RESULT_INIT;
    run_free_1d(&r, -3.7, wall_f, wall_grad, "recovered");
    if (r.x)
        CHECK_ABS(r.x[0], 1.9, 1e-7);
    kcs_optim_result_dispose(&r);
}

/* ---- a finite-difference point past the edge of the domain --------------------- *
 * f = (x - 0.999998)^2, defined only for x <= 1 (NaN past it). Near the optimum the
 * central step h = cbrt(DBL_EPSILON) |x| ~ 6.1e-6 reaches past 1, so the gradient must
 * come from the one-sided stencil on the left, which is exact for a quadratic. */
static int edge_f(const double *x, double *obj, void *payload)
{
    (void)payload;
    *obj = x[0] <= 1.0 ? (x[0] - 0.999998) * (x[0] - 0.999998) : nan("");
    return KCS_OK;
}

static void test_fd_edge(void)
{
    kcs_optim_result r = KCS_OPTIM_RESULT_INIT;
    run_free_1d(&r, -0.37, edge_f, NULL, "edge");
    CHECK(r.eval_failures > 0); /* the central step did cross the edge */
    if (r.x)
        CHECK_ABS(r.x[0], 0.999998, 1e-8);
    kcs_optim_result_dispose(&r);
}

/* ---- caller scales (x_scale) ----------------------------------------------------- *
 * min ((x - 38434.5) / 1e4)^2 in [1e4, 1e15] from x = 53000: with the bounds mapped to
 * [0, 1] the start is y = 4.3e-11, and Ipopt's bound push (0.01) moves it to x = 1e13
 * (f = 1e18) before the first iteration. With a scale of 5.3e4 the start stays where
 * it is: f = ((53000 - 38434.5) / 1e4)^2 = 2.12154 at iteration 0. */
static int wide_f(const double *x, double *obj, void *payload)
{
    (void)payload;
    const double d = (x[0] - 38434.5) / 1e4;
    *obj = d * d;
    return KCS_OK;
}

static void test_x_scale(void)
{
    static const double lb[1] = {1e4}, ub[1] = {1e15}, x0[1] = {53000.0}, sc[1] = {5.3e4};
    kcs_optim_nlp p = box_nlp(1, lb, ub, x0, wide_f, NULL);
    p.x_typical = x0;
    p.x_scale = sc;
    kcs_optim_result r = KCS_OPTIM_RESULT_INIT;
    kcs_error err;
    CHECK_OK(kcs_optim_nlp_run(&r, &p, NULL, &err), &err);
    kcst_note("x_scale: %zu iterations, x = %.9g", r.iterations, r.x ? r.x[0] : 0.0);
    if (r.x)
        CHECK_ABS(r.x[0], 38434.5, 1e-2);
    CHECK(r.history_len > 0);
    if (r.history_len > 0)
        CHECK_REL(r.history[0].objective, 1.4565500 * 1.4565500, 1e-9);
    static const double bad[1] = {0.0};
    p.x_scale = bad;
    CHECK_STATUS(kcs_optim_nlp_run(&r, &p, NULL, &err), KCS_EINVAL, &err);
    CHECK_STR(err.message, "variable 0: scale must be finite and > 0, got 0");
    kcs_optim_result_dispose(&r);
}

/* ---- derivative checker --------------------------------------------------------- */
static void test_derivative_checker(void)
{
    kcs_optim_nlp p = hs071(1);
    kcs_optim_options o = KCS_OPTIM_OPTIONS_INIT;
    o.derivative_test = 1;
    o.max_iter = 0; /* the check runs before the first iteration */
    kcs_optim_result r = KCS_OPTIM_RESULT_INIT;
    kcs_error err;
    int rc = kcs_optim_nlp_run(&r, &p, &o, &err);
    CHECK_STATUS(rc, KCS_ENOCONVERGE, &err);
    CHECK(r.derivative_errors == 0);

    p.cb.grad_f = hs_grad_wrong;
    rc = kcs_optim_nlp_run(&r, &p, &o, &err);
    CHECK_STATUS(rc, KCS_ENOCONVERGE, &err);
    kcst_note("wrong gradient: %d error(s) detected", r.derivative_errors);
    CHECK(r.derivative_errors == 1);
    kcs_optim_result_dispose(&r);
}

/* ---- a stray ./ipopt.opt is ignored, and nothing goes to stdout ------------------ */
static void test_ipopt_opt_ignored(void)
{
    const kcs_optim_nlp p = hs071(1);
    kcs_optim_result base = KCS_OPTIM_RESULT_INIT, r = KCS_OPTIM_RESULT_INIT;
    kcs_error err;
    CHECK_OK(kcs_optim_nlp_run(&base, &p, NULL, &err), &err);

    char dir[] = "optim-opt-XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char cwd[4096];
    CHECK(getcwd(cwd, sizeof cwd) != NULL);
    CHECK(chdir(dir) == 0);
    FILE *fp = fopen("ipopt.opt", "w");
    CHECK(fp != NULL);
    if (fp) {
        fputs("print_level 12\nmax_iter 1\ntol 1e-2\n", fp);
        fclose(fp);
    }
    fflush(stdout);
    const int out_fd = open("stdout.txt", O_WRONLY | O_CREAT | O_TRUNC, 0600);
    const int saved = dup(1);
    dup2(out_fd, 1);
    const int rc = kcs_optim_nlp_run(&r, &p, NULL, &err);
    fflush(stdout);
    dup2(saved, 1);
    close(saved);
    close(out_fd);
    struct stat st;
    CHECK(stat("stdout.txt", &st) == 0 && st.st_size == 0);
    kcst_note("stdout during the solve: %lld bytes", (long long)st.st_size);
    unlink("stdout.txt");
    unlink("ipopt.opt");
    CHECK(chdir(cwd) == 0);
    rmdir(dir);

    CHECK_OK(rc, &err);
    CHECK(r.iterations == base.iterations);
    if (r.x && base.x) {
        CHECK(r.objective == base.objective);
        for (int i = 0; i < 4; i++)
            CHECK(r.x[i] == base.x[i]);
    }
    kcs_optim_result_dispose(&r);
    kcs_optim_result_dispose(&base);
}

/* ---- argument errors (no solve) ------------------------------------------------- */
static void test_invalid(void)
{
    kcs_optim_nlp p = hs071(1);
    kcs_optim_result r;
    kcs_optim_result_init(&r);
    kcs_error err;
    p.n = 0;
    CHECK_STATUS(kcs_optim_nlp_run(&r, &p, NULL, &err), KCS_EINVAL, &err);
    CHECK(r.backend_status == KCS_OPTIM_BACKEND_NONE && r.x == NULL);

    static const double bad_ub[4] = {5, 5, 0.5, 5};
    p = hs071(1);
    p.x_upper = bad_ub;
    CHECK_STATUS(kcs_optim_nlp_run(&r, &p, NULL, &err), KCS_EINVAL, &err);
    CHECK_STR(err.message, "variable 2 has invalid bounds [1, 0.5]");

    p = hs071(1);
    p.cb.g = NULL;
    CHECK_STATUS(kcs_optim_nlp_run(&r, &p, NULL, &err), KCS_EINVAL, &err);

    p = hs071(1);
    kcs_optim_options o = KCS_OPTIM_OPTIONS_INIT;
    o.version = 0;
    CHECK_STATUS(kcs_optim_nlp_run(&r, &p, &o, &err), KCS_EINVAL, &err);
    o = (kcs_optim_options)KCS_OPTIM_OPTIONS_INIT;
    o.tol = -1e-8;
    CHECK_STATUS(kcs_optim_nlp_run(&r, &p, &o, &err), KCS_EINVAL, &err);
    CHECK_STR(err.message, "tol must be finite and > 0, got -1e-08");
    kcs_optim_result_dispose(&r);
}

int main(void)
{
    static const kcst_case cases[] = {
        {"hs071 with exact derivatives", test_hs071_exact},
        {"hs071 with finite differences", test_hs071_fd},
        {"rosenbrock", test_rosenbrock},
        {"max_iter stop and progress lines", test_max_iter_and_progress},
        {"no messenger: silent; a messenger: one message per iteration", test_messenger},
        {"bounded quadratic: corner optimum, bound multipliers", test_bounded_quadratic},
        {"infeasible constraints", test_infeasible},
        {"NaN or failing callback is an error", test_nan_callback},
        {"NaN in a line search is recovered", test_nan_recovered},
        {"finite differences at the edge of the domain", test_fd_edge},
        {"caller scales over bounds 1e4..1e15", test_x_scale},
        {"derivative checker", test_derivative_checker},
        {"stray ipopt.opt is ignored", test_ipopt_opt_ignored},
        {"invalid arguments", test_invalid},
        {NULL, NULL},
    };
    return kcst_run(cases);
}

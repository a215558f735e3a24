/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: fitting K, the steering-wheel angle gradient, Dr and Df to a vehicle test read by
 * identify.c (method in include/kcsteer/identify.h, docs/identify.md).
 *
 * Filter: a 2nd-order Butterworth low-pass (bilinear, pre-warped) run forward and backward,
 * so zero phase and 4th-order attenuation, on every channel, with odd-reflection padding of
 * three filter time constants at each end. Samples within 1/cutoff of either end are not
 * used. Quasi-steady: speed >= 1 m/s, |ay_measured - U r| <= 0.1 |U r| + 0.02 g (the 10 %
 * admits a body-fixed accelerometer's roll error, about 5 % at 3 deg/g), and the held
 * quantity within its band: speed within 3 % of the median (constant speed), steering-wheel
 * angle within 3 % + 0.5 deg of the median (constant steer), path curvature r/U within 5 %
 * of the median |r/U| for |U r| >= 0.05 g (constant radius).
 *
 * Interval: OLS slope standard error times sqrt(tau), tau = 1 + 2 sum rho_k over the lags
 * before the residuals' autocorrelation first drops to <= 0 (the filter makes neighbouring
 * samples dependent; truncating there omits the negative lobes, so tau errs high), with
 * Student's t on n/tau - 2 degrees of freedom.
 *
 * Linear range: the residuals of the K fit over every quasi-steady sample, in 0.02 g bins of
 * |A| on each side (>= 5 samples a bin): the fit departs at the centre of the first bin whose
 * mean residual exceeds 10 % of |K A| plus three standard errors of the bin mean.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>

#include "../base/base.h"
#include "identify_priv.h"

#define G KCS_G_MPS2
#define KCS_PI 3.14159265358979323846
#define MIN_FIT_POINTS 10
#define MIN_SPREAD (0.02 * G)
#define BIN (0.02 * G)

static kcs_srcloc at(const char *file, size_t line, size_t col)
{
    kcs_srcloc w = {file, line, col};
    return w;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(const double *v, size_t n, double *scratch)
{
    memcpy(scratch, v, n * sizeof *v);
    qsort(scratch, n, sizeof *scratch, cmp_double);
    return n % 2 ? scratch[n / 2] : 0.5 * (scratch[n / 2 - 1] + scratch[n / 2]);
}

/* Zero-phase low-pass of x[n] into y[n] (may alias), scratch of n + 2 pad doubles. */
static void filtfilt(double *y, const double *x, size_t n, double fc, double fs, double *w,
                     size_t pad)
{
    const double k = tan(KCS_PI * fc / fs), k2 = k * k, r2 = sqrt(2.0);
    const double norm = 1.0 / (1.0 + r2 * k + k2);
    const double b0 = k2 * norm, b1 = 2.0 * b0, b2 = b0;
    const double a1 = 2.0 * (k2 - 1.0) * norm, a2 = (1.0 - r2 * k + k2) * norm;
    size_t m = n + 2 * pad;
    for (size_t i = 0; i < pad; i++) {
        w[pad - 1 - i] = 2.0 * x[0] - x[i + 1 < n ? i + 1 : n - 1];
        w[pad + n + i] = 2.0 * x[n - 1] - x[n >= i + 2 ? n - 2 - i : 0];
    }
    memcpy(w + pad, x, n * sizeof *x);
    for (int pass = 0; pass < 2; pass++) {
        double x1 = w[0], x2 = w[0], y1 = w[0], y2 = w[0];
        for (size_t i = 0; i < m; i++) {
            double xi = w[i];
            double yi = b0 * xi + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
            x2 = x1;
            x1 = xi;
            y2 = y1;
            y1 = yi;
            w[i] = yi;
        }
        for (size_t i = 0; i < m / 2; i++) { /* reverse for the backward pass */
            double tmp = w[i];
            w[i] = w[m - 1 - i];
            w[m - 1 - i] = tmp;
        }
    }
    memmove(y, w + pad, n * sizeof *y);
}

typedef struct line_fit {
    double slope, intercept, ci95, rms, tau;
} line_fit;

/* y = slope x + intercept over the samples idx[m]; the interval as the file header says. */
static void fit_line(line_fit *f, const double *x, const double *y, const size_t *idx, size_t m,
                     double *res, int autocorr)
{
    double sx = 0, sy = 0;
    for (size_t j = 0; j < m; j++) {
        sx += x[idx[j]];
        sy += y[idx[j]];
    }
    double mx = sx / (double)m, my = sy / (double)m, sxx = 0, sxy = 0;
    for (size_t j = 0; j < m; j++) {
        double dx = x[idx[j]] - mx;
        sxx += dx * dx;
        sxy += dx * (y[idx[j]] - my);
    }
    f->slope = sxy / sxx;
    f->intercept = my - f->slope * mx;
    double sse = 0;
    for (size_t j = 0; j < m; j++) {
        res[j] = y[idx[j]] - (f->slope * x[idx[j]] + f->intercept);
        sse += res[j] * res[j];
    }
    f->rms = sqrt(sse / (double)m);
    double tau = 1.0;
    for (size_t lag = 1; autocorr && lag < m / 2 && sse > 0.0; lag++) {
        double c = 0;
        for (size_t j = lag; j < m; j++)
            c += res[j] * res[j - lag];
        double rho = c / sse;
        if (rho <= 0.0)
            break;
        tau += 2.0 * rho;
    }
    f->tau = tau;
    double dof = (double)m / tau - 2.0;
    if (dof < 1.0)
        dof = 1.0;
    double se = sqrt(sse / ((double)m - 2.0) / sxx * tau);
    f->ci95 = gsl_cdf_tdist_Pinv(0.975, dof) * se;
}

/* The |A| where the fit departs on one side (sign s), NaN when it does not within the data. */
static double departure(const double *a, const double *res, size_t m, double k, double s,
                        double rms, double tau)
{
    double amax = 0;
    for (size_t j = 0; j < m; j++)
        if (s * a[j] > amax)
            amax = s * a[j];
    size_t nbins = (size_t)(amax / BIN) + 1;
    for (size_t b = 0; b < nbins; b++) {
        double lo = (double)b * BIN, hi = lo + BIN, sum = 0;
        size_t cnt = 0;
        for (size_t j = 0; j < m; j++)
            if (s * a[j] >= lo && s * a[j] < hi) {
                sum += res[j];
                cnt++;
            }
        if (cnt < 5)
            continue;
        double mid = lo + 0.5 * BIN;
        if (fabs(sum / (double)cnt) > 0.1 * fabs(k) * mid + 3.0 * rms * sqrt(tau / (double)cnt))
            return mid;
    }
    return (double)NAN;
}

typedef struct work {
    const double *raw[KCS_CH_COUNT];
    double *f[KCS_CH_COUNT], *a, *y, *res, *scratch, *ar, *yr;
    size_t *qs, *fit;
} work;

static int resolve(kcs_identify_result *out, const kcs_test_data *t,
                   const kcs_identify_options *o, const char *file, kcs_error *err)
{
    out->method = o->method != KCS_TEST_METHOD_UNKNOWN ? o->method : t->method;
    out->wheelbase_m = isfinite(t->wheelbase_m) ? t->wheelbase_m : o->wheelbase_m;
    out->cg_to_rear_axle_m = isfinite(t->cg_to_rear_axle_m) ? t->cg_to_rear_axle_m
                                                             : o->cg_to_rear_axle_m;
    out->steering_ratio = isfinite(t->steering_ratio) ? t->steering_ratio : o->steering_ratio;
    out->has_sideslip = t->column[KCS_CH_SIDESLIP] >= 0;
    kcs_srcloc top = at(file, 1, 1);
    if (out->method == KCS_TEST_METHOD_UNKNOWN)
        return kcs_error_set(err, KCS_ESCHEMA, top,
                             "no test method: add '# method: constant_radius', "
                             "'constant_speed' or 'constant_steer' (or give --method)");
    if (!isfinite(out->wheelbase_m))
        return kcs_error_set(err, KCS_ESCHEMA, top,
                             "no wheelbase: add '# wheelbase: 2.78 m' (or give --design)");
    if (!isfinite(out->steering_ratio) && out->method != KCS_TEST_CONSTANT_STEER)
        return kcs_error_set(err, KCS_ESCHEMA, top,
                             "no steering ratio: add '# steering_ratio: 15.2' (or give --design)");
    if (out->has_sideslip && !isfinite(out->cg_to_rear_axle_m))
        return kcs_error_set(err, KCS_ESCHEMA, top,
                             "no cg_to_rear_axle for the sideslip: add '# cg_to_rear_axle: "
                             "1.65 m' (or give --design)");
    if (t->n < 2 * MIN_FIT_POINTS)
        return kcs_error_set(err, KCS_ERANGE, at(file, t->header_line, 1),
                             "%zu data rows: at least %d needed", t->n, 2 * MIN_FIT_POINTS);
    return KCS_OK;
}

/* Sample rate from the median step; every step within 5 % of it. */
static int sample_rate(double *fs, const kcs_test_data *t, const kcs_identify_options *o,
                       double *scratch, const char *file, kcs_error *err)
{
    const double *tm = t->x[KCS_CH_TIME];
    for (size_t i = 1; i < t->n; i++)
        scratch[i - 1] = tm[i] - tm[i - 1];
    double dt = median(scratch, t->n - 1, scratch + t->n);
    for (size_t i = 1; i < t->n; i++) {
        double d = tm[i] - tm[i - 1];
        if (fabs(d - dt) > 0.05 * dt)
            return kcs_error_set(err, KCS_ERANGE, at(file, t->line[i], 1),
                                 "uneven sampling: a %g s step where the file's step is %g s "
                                 "(resample to a constant rate)", d, dt);
    }
    *fs = 1.0 / dt;
    if (!(o->cutoff_hz > 0.0) || o->cutoff_hz >= 0.4 * *fs)
        return kcs_error_set(err, KCS_ERANGE, at(file, t->header_line, 1),
                             "sample rate %g Hz is too low for the %g Hz low-pass (above %g Hz "
                             "needed)", *fs, o->cutoff_hz, 2.5 * o->cutoff_hz);
    return KCS_OK;
}

static int quasi_steady(const kcs_identify_result *r, const work *w, size_t n, double fs,
                        size_t i, double held_med)
{
    const double u = w->f[KCS_CH_SPEED][i], a = w->a[i];
    size_t edge = (size_t)ceil(fs / r->cutoff_hz);
    if (i < edge || i + edge >= n || !(u >= 1.0))
        return 0;
    if (fabs(w->f[KCS_CH_LAT_ACC][i] - a) > 0.1 * fabs(a) + 0.02 * G)
        return 0;
    switch (r->method) {
    case KCS_TEST_CONSTANT_SPEED:
        return fabs(u - held_med) <= 0.03 * held_med;
    case KCS_TEST_CONSTANT_STEER:
        return fabs(w->f[KCS_CH_SWA][i] - held_med) <=
               0.03 * fabs(held_med) + 0.5 * (1.0 / KCS_DEG_PER_RAD);
    default: {
        if (fabs(a) < 0.05 * G)
            return 1;
        double rho = fabs(w->f[KCS_CH_YAW_RATE][i] / u);
        return fabs(rho - held_med) <= 0.05 * held_med;
    }
    }
}

static double held_median(const kcs_identify_result *r, const work *w, size_t n)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        const double u = w->f[KCS_CH_SPEED][i];
        if (r->method == KCS_TEST_CONSTANT_SPEED)
            w->res[m++] = u;
        else if (r->method == KCS_TEST_CONSTANT_STEER)
            w->res[m++] = w->f[KCS_CH_SWA][i];
        else if (u >= 1.0 && fabs(w->a[i]) >= 0.05 * G)
            w->res[m++] = fabs(w->f[KCS_CH_YAW_RATE][i] / u);
    }
    return m ? median(w->res, m, w->scratch) : (double)NAN;
}

/* The white-noise interval: the same fit on the unfiltered samples, plain OLS. */
static double raw_ci(const work *w, const double *yraw, size_t nf)
{
    line_fit f = {0, 0, 0, 0, 0};
    fit_line(&f, w->ar, yraw, w->fit, nf, w->scratch, 0);
    return f.ci95;
}

static void fit_all(kcs_identify_result *r, const work *w, size_t nq, size_t nf)
{
    const double *u = w->f[KCS_CH_SPEED], *yaw = w->f[KCS_CH_YAW_RATE];
    const double *swa = w->f[KCS_CH_SWA], L = r->wheelbase_m, N = r->steering_ratio;
    const int use_swa = isfinite(N);
    for (size_t j = 0; j < nq; j++) {
        size_t i = w->qs[j];
        w->y[i] = (use_swa ? swa[i] / N : 0.0) - L * yaw[i] / u[i];
    }
    const double *ur = w->raw[KCS_CH_SPEED], *yawr = w->raw[KCS_CH_YAW_RATE];
    for (size_t j = 0; j < nf; j++) {
        size_t i = w->fit[j];
        double ui = ur[i] > 0.5 ? ur[i] : u[i]; /* a raw dropout: the filtered speed */
        w->ar[i] = ui * yawr[i];
        w->yr[i] = (use_swa ? w->raw[KCS_CH_SWA][i] / N : 0.0) - L * yawr[i] / ui;
    }
    line_fit k = {0, 0, 0, 0, 0};
    fit_line(&k, w->a, w->y, w->fit, nf, w->res, 1);
    k.ci95 = fmax(k.ci95, raw_ci(w, w->yr, nf));
    r->k_rad_per_mps2.value = k.slope;
    r->k_rad_per_mps2.ci95 = k.ci95;
    r->residual_rms_rad = k.rms;
    r->autocorrelation_time = k.tau;
    /* linear range over every quasi-steady sample, residuals from the window's line */
    double *aq = w->scratch, *rq = w->scratch + nq;
    for (size_t j = 0; j < nq; j++) {
        size_t i = w->qs[j];
        aq[j] = w->a[i];
        rq[j] = w->y[i] - (k.slope * w->a[i] + k.intercept);
    }
    double dl = departure(aq, rq, nq, k.slope, 1.0, k.rms, k.tau);
    double dr = departure(aq, rq, nq, k.slope, -1.0, k.rms, k.tau);
    r->linear_range_mps2 = isnan(dl) ? dr : isnan(dr) ? dl : fmin(dl, dr);
    if (r->method != KCS_TEST_CONSTANT_STEER) {
        line_fit s = {0, 0, 0, 0, 0};
        fit_line(&s, w->a, swa, w->fit, nf, w->res, 1);
        s.ci95 = fmax(s.ci95, raw_ci(w, w->raw[KCS_CH_SWA], nf));
        r->swa_gradient_rad_per_mps2.value = s.slope;
        r->swa_gradient_rad_per_mps2.ci95 = s.ci95;
        if (r->method == KCS_TEST_CONSTANT_SPEED && s.slope != 0.0)
            r->steering_sensitivity_per_rad = 1.0 / (s.slope * G);
    }
    if (r->has_sideslip) {
        const double *beta = w->f[KCS_CH_SIDESLIP];
        for (size_t j = 0; j < nq; j++) {
            size_t i = w->qs[j];
            w->y[i] = beta[i] - (r->cg_to_rear_axle_m + r->sensor_ahead_m) * yaw[i] / u[i];
        }
        for (size_t j = 0; j < nf; j++) {
            size_t i = w->fit[j];
            w->yr[i] = w->raw[KCS_CH_SIDESLIP][i] - (r->cg_to_rear_axle_m + r->sensor_ahead_m) *
                                                         yawr[i] / (ur[i] > 0.5 ? ur[i] : u[i]);
        }
        line_fit d = {0, 0, 0, 0, 0};
        fit_line(&d, w->a, w->y, w->fit, nf, w->res, 1);
        d.ci95 = fmax(d.ci95, raw_ci(w, w->yr, nf));
        r->dr_rad_per_mps2.value = -d.slope;
        r->dr_rad_per_mps2.ci95 = d.ci95;
        r->df_rad_per_mps2.value = k.slope - d.slope;
        r->df_rad_per_mps2.ci95 = hypot(k.ci95, d.ci95);
    }
}

int kcs_identify__fit(kcs_identify_result *out, const kcs_test_data *t,
                      const kcs_identify_options *o, const char *file, kcs_error *err)
{
    kcs_identify_result r;
    memset(&r, 0, sizeof r);
    r.cutoff_hz = o->cutoff_hz;
    r.window_mps2 = o->window_mps2;
    r.rows = t->n;
    r.sensor_ahead_m = t->sensor_ahead_m;
    kcs_fit_value none = {(double)NAN, (double)NAN};
    r.swa_gradient_rad_per_mps2 = r.dr_rad_per_mps2 = r.df_rad_per_mps2 = none;
    r.steering_sensitivity_per_rad = (double)NAN;
    int rc = resolve(&r, t, o, file, err);
    if (rc != KCS_OK)
        return rc;
    const size_t n = t->n;
    size_t pad = 0;
    work w;
    memset(&w, 0, sizeof w);
    int ok = 1;
    for (int ch = 0; ch < KCS_CH_COUNT; ch++)
        ok &= (w.f[ch] = malloc(n * sizeof(double))) != NULL;
    w.a = malloc(n * sizeof(double));
    w.y = malloc(n * sizeof(double));
    w.res = malloc(n * sizeof(double));
    w.qs = malloc(n * sizeof(size_t));
    w.fit = malloc(n * sizeof(size_t));
    w.ar = malloc(n * sizeof(double));
    w.yr = malloc(n * sizeof(double));
    for (int ch = 0; ch < KCS_CH_COUNT; ch++)
        w.raw[ch] = t->x[ch];
    double fs = 0;
    if (ok && w.a && w.y && w.res && w.qs && w.fit && w.ar && w.yr) {
        w.scratch = malloc(2 * n * sizeof(double));
        if (w.scratch && (rc = sample_rate(&fs, t, o, w.scratch, file, err)) == KCS_OK) {
            pad = (size_t)ceil(3.0 * fs / o->cutoff_hz);
            if (pad > n - 1)
                pad = n - 1;
            free(w.scratch);
            w.scratch = malloc((n + 2 * pad) * sizeof(double) + 2 * n * sizeof(double));
        }
    }
    if (rc == KCS_OK && !w.scratch)
        rc = kcs_error_set(err, KCS_ENOMEM, at(file, 0, 0), "out of memory");
    if (rc != KCS_OK)
        goto out;
    r.sample_rate_hz = fs;
    for (int ch = 0; ch < KCS_CH_COUNT; ch++)
        filtfilt(w.f[ch], t->x[ch], n, o->cutoff_hz, fs, w.scratch, pad);
    for (size_t i = 0; i < n; i++) {
        w.a[i] = w.f[KCS_CH_SPEED][i] * w.f[KCS_CH_YAW_RATE][i];
        double s = fabs(t->x[KCS_CH_SWA][i]);
        if (s > r.max_swa_rad)
            r.max_swa_rad = s;
    }
    double held = held_median(&r, &w, n);
    size_t nq = 0, nf = 0;
    double amin = HUGE_VAL, amax = -HUGE_VAL, usum = 0;
    for (size_t i = 0; i < n; i++) {
        if (!quasi_steady(&r, &w, n, fs, i, held))
            continue;
        w.qs[nq++] = i;
        if (fabs(w.a[i]) > r.ay_max_mps2)
            r.ay_max_mps2 = fabs(w.a[i]);
        if (fabs(w.a[i]) <= o->window_mps2) {
            w.fit[nf++] = i;
            amin = fmin(amin, w.a[i]);
            amax = fmax(amax, w.a[i]);
            usum += w.f[KCS_CH_SPEED][i];
        }
    }
    r.quasi_steady = nq;
    r.fitted = nf;
    if (nf < MIN_FIT_POINTS || amax - amin < MIN_SPREAD) {
        rc = kcs_error_set(err, KCS_ERANGE, at(file, t->header_line, t->column_col[KCS_CH_LAT_ACC]),
                           "too few quasi-steady samples in the fit window |ay| <= %.3g g: %zu "
                           "of %zu rows, spanning %.3g g (at least %d spanning %.2g g needed)",
                           o->window_mps2 / G, nf, n, nf ? (amax - amin) / G : 0.0,
                           MIN_FIT_POINTS, MIN_SPREAD / G);
        goto out;
    }
    r.speed_mean_mps = usum / (double)nf;
    fit_all(&r, &w, nq, nf);
    *out = r;
out:
    for (int ch = 0; ch < KCS_CH_COUNT; ch++)
        free(w.f[ch]);
    free(w.a);
    free(w.y);
    free(w.res);
    free(w.qs);
    free(w.fit);
    free(w.ar);
    free(w.yr);
    free(w.scratch);
    return rc;
}

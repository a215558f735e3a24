/* SPDX-License-Identifier: MIT */
/* kcsteer explore: the writers — the rows, the header and the partial trailer, and the
 * statistics as text and JSON (docs/explore.md). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "explore_priv.h"


static const double pcts[] = {0.01, 0.05, 0.50, 0.95, 0.99};
static const char *pct_names[] = {"P1", "P5", "P50", "P95", "P99"};

/* The shortest decimal that reads back to v (-0 as 0); nothing when v is not finite. */
static char *put_num(char *p, double v)
{
    return p + kcs_format_double(p, v == 0.0 ? 0.0 : v);
}

/* The decimal digits of @p k (printf is a tenth of the row's time). */
static char *put_index(char *p, uint64_t k)
{
    char t[24];
    int n = 0;
    do {
        t[n++] = (char)('0' + k % 10);
        k /= 10;
    } while (k);
    while (n)
        *p++ = t[--n];
    return p;
}

/* Writes sample k's row to @p buf (at most ROW_MAX bytes); returns its length. */
size_t explore_format_row(const ctx *c, char *buf, uint64_t k, const double *x, const double *val)
{
    char *p = buf;
    int all = 1;
    if (c->json) {
        p += sprintf(p, "{\"sample\":%llu", (unsigned long long)k);
        for (size_t i = 0; i < c->n; i++) {
            p += sprintf(p, ",\"%s\":", c->names[0][i]);
            p = put_num(p, x[i] / c->spec->free[i].field.default_scale);
        }
        for (size_t j = 0; j < c->m; j++) {
            p += sprintf(p, ",\"%s\":", c->names[1][j]);
            if (isfinite(val[j]))
                p = put_num(p, val[j]);
            else
                p += sprintf(p, "null");
        }
        for (size_t j = 0; j < c->m; j++) {
            int met = kcs_explore_margin(&c->spec->targets[j], val[j]) >= 0.0;
            all &= met;
            p += sprintf(p, ",\"%s\":%s", c->names[2][j], met ? "true" : "false");
        }
        p += sprintf(p, ",\"met_all\":%s}\n", all ? "true" : "false");
        return (size_t)(p - buf);
    }
    p = put_index(p, k);
    for (size_t i = 0; i < c->n; i++) {
        *p++ = ',';
        p = put_num(p, x[i] / c->spec->free[i].field.default_scale);
    }
    for (size_t j = 0; j < c->m; j++) {
        *p++ = ',';
        p = put_num(p, val[j]);
    }
    for (size_t j = 0; j < c->m; j++) {
        int met = kcs_explore_margin(&c->spec->targets[j], val[j]) >= 0.0;
        all &= met;
        *p++ = ',';
        *p++ = met ? '1' : '0';
    }
    *p++ = ',';
    *p++ = all ? '1' : '0';
    *p++ = '\n';
    return (size_t)(p - buf);
}

const char *explore_method_name(kcs_explore_method m)
{
    static const char *names[] = {"grid", "sobol", "lhs", "montecarlo"};
    return names[m];
}

void explore_write_summary_json(FILE *f, const ctx *c, const summary *s, uint64_t done, int partial)
{
    json j;
    json_open(&j, f);
    json_kv_str(&j, "spec", c->spec->path);
    json_kv_str(&j, "method", explore_method_name(c->plan.method));
    if (c->plan.method == KCS_EXPLORE_MONTECARLO)
        json_kv_str(&j, "distribution", c->plan.dist == KCS_EXPLORE_NORMAL ? "normal" : "uniform");
    json_key(&j, "seed");
    json_int(&j, (long)c->plan.seed);
    json_key(&j, "samples");
    json_int(&j, (long)c->plan.n_samples);
    json_key(&j, "done");
    json_int(&j, (long)done);
    json_kv_bool(&j, "partial", partial);
    if (c->plan.levels) {
        json_key(&j, "levels");
        json_int(&j, (long)c->plan.levels);
    }
    json_kv_num(&j, "probability_all", done ? (double)s->met_all / (double)done : (double)NAN);
    json_kv_begin_array(&j, "targets");
    for (size_t t = 0; t < c->m; t++) {
        const kcs_explore_stat *st = s->stat[t];
        const kcs_explore_summary *sm = kcs_explore_stat_summary(st);
        const kcs_spec_target *tg = &c->spec->targets[t];
        json_begin_object(&j);
        json_kv_str(&j, "metric", c->names[1][t]);
        json_kv_str(&j, "unit", tg->metric->unit);
        json_kv_str(&j, "conditions", tg->conditions); /* as written; "" = none */
        json_kv_num(&j, "min_wanted", tg->min);
        json_kv_num(&j, "max_wanted", tg->max);
        json_kv_num(&j, "probability", done ? (double)s->met[t] / (double)done : (double)NAN);
        json_key(&j, "count");
        json_int(&j, (long)sm->n);
        json_key(&j, "non_finite");
        json_int(&j, (long)sm->n_nan);
        json_kv_num(&j, "min", sm->min);
        json_kv_num(&j, "max", sm->max);
        json_kv_num(&j, "mean", sm->n ? sm->mean : (double)NAN);
        json_kv_num(&j, "stddev", kcs_explore_stat_stddev(st));
        for (size_t p = 0; p < 5; p++)
            json_kv_num(&j, pct_names[p], kcs_explore_stat_quantile(st, pcts[p]));
        json_kv_num(&j, "percentile_resolution", (sm->hi - sm->lo) / (double)(sm->bins * KCS_EXPLORE_FINE));
        json_kv_begin_object(&j, "histogram");
        json_kv_num(&j, "lo", sm->lo);
        json_kv_num(&j, "hi", sm->hi);
        json_key(&j, "below");
        json_int(&j, (long)sm->below);
        json_key(&j, "above");
        json_int(&j, (long)sm->above);
        json_kv_begin_array(&j, "counts");
        for (unsigned b = 0; b < sm->bins; b++)
            json_int(&j, (long)kcs_explore_stat_bin(st, b));
        json_end_array(&j);
        json_end_object(&j);
        json_kv_begin_object(&j, "worst");
        if (done) {
            double x[KCS_SPEC_MAX_FREE];
            kcs_explore_samples(&c->plan, s->worst_index[t], 1, x, NULL);
            json_key(&j, "sample");
            json_int(&j, (long)s->worst_index[t]);
            json_kv_num(&j, "value", s->worst_value[t]);
            json_kv_num(&j, "margin", s->worst_margin[t]);
            json_kv_begin_object(&j, "params");
            for (size_t i = 0; i < c->n; i++)
                json_kv_num(&j, c->names[0][i], x[i] / c->spec->free[i].field.default_scale);
            json_end_object(&j);
        }
        json_end_object(&j);
        json_end_object(&j);
    }
    json_close(&j, "]}");
}

void explore_write_summary_text(FILE *f, const ctx *c, const summary *s, uint64_t done, int partial)
{
    fprintf(f, "explore %s: %s, %llu of %llu samples%s\n", c->spec->name, explore_method_name(c->plan.method),
            (unsigned long long)done, (unsigned long long)c->plan.n_samples, partial ? " (PARTIAL)" : "");
    if (c->plan.levels)
        fprintf(f, "grid: %u levels per parameter\n", c->plan.levels);
    fprintf(f, "%-40s %-20s %11s %11s %11s %11s %11s %11s %9s\n", "metric", "at", "min", "P5", "P50", "P95",
            "max", "stddev", "P(met)");
    int none = 0;
    for (size_t t = 0; t < c->m; t++) {
        const kcs_explore_stat *st = s->stat[t];
        const kcs_explore_summary *sm = kcs_explore_stat_summary(st);
        const double v[6] = {sm->min, kcs_explore_stat_quantile(st, 0.05),
                             kcs_explore_stat_quantile(st, 0.5), kcs_explore_stat_quantile(st, 0.95),
                             sm->max, kcs_explore_stat_stddev(st)};
        /* Where the target is evaluated, as the optimise table and the report show it. */
        const char *at = c->spec->targets[t].conditions;
        fprintf(f, "%-40s %-20s", c->names[1][t], at[0] ? at : "-");
        for (int q = 0; q < 6; q++) {
            /* No sample gave a finite value: say none, never nan or inf. */
            if (isfinite(v[q]) && isfinite(sm->min))
                fprintf(f, " %11.*g", q == 5 ? 4 : 5, v[q]);
            else
                fprintf(f, " %11s", "none"), none = 1;
        }
        if (done)
            fprintf(f, " %9.4f\n", (double)s->met[t] / (double)done);
        else
            fprintf(f, " %9s\n", "none");
    }
    if (done)
        fprintf(f, "all targets met: %.4f\n", (double)s->met_all / (double)done);
    else
        fprintf(f, "all targets met: none (no sample was run)\n");
    if (none)
        fprintf(f, "none: no sample gave a finite value (the metric does not exist for these designs, or they "
                   "could not be analysed)\n");
}

/* out_open(), and whether the output is written in place (standard output, a device or a
 * FIFO: kcsteer/fileio.h), where what was written stays when the run fails. */
int explore_open_output(out_stream *o, int *direct, const char *path)
{
    int r = out_open(o, path);
    *direct = r == 0 && (o->to_stdout || o->fo.tmp == NULL);
    return r;
}


/* Does the regular file @p path end with the partial marker of an interrupted run (its
 * last line, see write_trailer)? Anything else (a FIFO, a device) is not read. */
int explore_was_partial(const char *path)
{
    struct stat st;
    if (stat(path, &st) != 0 || !S_ISREG(st.st_mode))
        return 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    char tail[512];
    size_t n = 0;
    if (fseek(f, st.st_size > (off_t)sizeof tail - 1 ? st.st_size - (off_t)sizeof tail + 1 : 0, SEEK_SET) == 0)
        n = fread(tail, 1, sizeof tail - 1, f);
    fclose(f);
    while (n > 0 && tail[n - 1] == '\n')
        n--;
    tail[n] = '\0';
    char *last = strrchr(tail, '\n');
    last = last ? last + 1 : tail;
    return strncmp(last, "# PARTIAL", 9) == 0 || strstr(last, "\"partial\":true") != NULL;
}

/* The first line(s): CSV column names, or the JSON lines' header object. */
void explore_write_header(FILE *f, const ctx *c)
{
    if (c->json) {
        fprintf(f, "{\"explore\":{\"method\":\"%s\",\"samples\":%llu}}\n", explore_method_name(c->plan.method),
                (unsigned long long)c->plan.n_samples);
        return;
    }
    fputs("sample", f);
    for (size_t i = 0; i < c->n; i++) {
        fputc(',', f);
        csv_str(f, c->names[0][i]);
    }
    for (size_t k = 0; k < 2; k++)
        for (size_t t = 0; t < c->m; t++) {
            fputc(',', f);
            csv_str(f, c->names[k + 1][t]);
        }
    fputs(",met_all\n", f);
}

/* The last line of an output that stops before the last sample: rows are streamed as they
 * are merged, so the marker can only come at the end. */
void explore_write_trailer(FILE *f, const ctx *c, uint64_t done, const char *why)
{
    if (c->json)
        fprintf(f, "{\"explore\":{\"method\":\"%s\",\"samples\":%llu,\"done\":%llu,\"partial\":true,"
                   "\"reason\":\"%s\"}}\n",
                explore_method_name(c->plan.method), (unsigned long long)c->plan.n_samples, (unsigned long long)done, why);
    else
        fprintf(f, "# PARTIAL: %s after %llu of %llu samples\n", why, (unsigned long long)done,
                (unsigned long long)c->plan.n_samples);
}


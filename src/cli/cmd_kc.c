/* SPDX-License-Identifier: MIT */
/* kcsteer kc: the standard gradient table of a K&C rig file (docs/kc-data.md). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char help[] =
    "usage: kcsteer kc DATA.csv [--format text|json|csv] [--design-snippet] [-o FILE]\n"
    "\n"
    "Read a K&C rig file (docs/kc-data.md: one test per file or a `test` column, channels\n"
    "named with their units, `#` comments) and print the standard gradient table in the\n"
    "units rig reports use: bump steer and camber deg/m, roll steer % (and deg/deg), roll\n"
    "camber %, lateral-force steer and camber deg/kN, lateral compliance mm/kN,\n"
    "aligning-torque steer and camber deg/100Nm; left and right wheels and the axle mean.\n"
    "Each gradient is a least-squares line over a window around the design position\n"
    "(+-20 mm, +-1 deg, +-1 kN, +-100 N*m), up and down strokes fitted apart and averaged,\n"
    "with the RMS fit residual and the hysteresis (up - down at the design position).\n"
    "Values are in kcsteer's convention (steer out of the turn, camber to the ground\n"
    "leaning out; docs/conventions.md) except bump, which stays toe-in and camber top-out\n"
    "per jounce as the rig reports it.\n"
    "\n"
    "--design-snippet prints the design lines ({from: ..., test: ..., channel: ...,\n"
    "window: ...}) that take these values into a design instead; the path is the one given\n"
    "here: write it relative to the design file.\n";

typedef struct kc_row {
    const char *axle;      ///< "front", "rear", ""
    size_t test;
    kcs_kc_test kind;
    const char *quantity;  ///< "roll steer"
    const char *key;       ///< design key or NULL
    const char *channel;   ///< "toe"
    kcs_kc_quantity q;
    kcs_kc_source v;
} kc_row;

#define MAX_ROWS 96

typedef struct kc_ctx {
    const char *file;
    const kcs_kcdata *d;
    kc_row rows[MAX_ROWS];
    size_t n;
} kc_ctx;

static const struct { kcs_kc_test kind; kcs_kc_quantity q; const char *quantity, *key, *channel; } defs[] = {
    {KCS_KC_BUMP, KCS_KC_TOE, "bump steer", NULL, "toe"},
    {KCS_KC_BUMP, KCS_KC_CAMBER, "bump camber", NULL, "camber"},
    {KCS_KC_ROLL, KCS_KC_TOE, "roll steer", "roll_steer", "toe"},
    {KCS_KC_ROLL, KCS_KC_CAMBER, "roll camber", "roll_camber", "camber"},
    {KCS_KC_LATERAL_PARALLEL, KCS_KC_TOE, "lateral-force steer", "lateral_force_steer", "toe"},
    {KCS_KC_LATERAL_PARALLEL, KCS_KC_CAMBER, "lateral-force camber", "lateral_force_camber", "camber"},
    {KCS_KC_LATERAL_PARALLEL, KCS_KC_LATERAL_DISP, "lateral compliance", NULL, "lateral_displacement"},
    {KCS_KC_LATERAL_OPPOSED, KCS_KC_TOE, "lateral-force steer", "lateral_force_steer", "toe"},
    {KCS_KC_LATERAL_OPPOSED, KCS_KC_CAMBER, "lateral-force camber", "lateral_force_camber", "camber"},
    {KCS_KC_LATERAL_OPPOSED, KCS_KC_LATERAL_DISP, "lateral compliance", NULL, "lateral_displacement"},
    {KCS_KC_ALIGNING_PARALLEL, KCS_KC_TOE, "aligning-torque steer", "aligning_torque_steer", "toe"},
    {KCS_KC_ALIGNING_PARALLEL, KCS_KC_CAMBER, "aligning-torque camber", "aligning_torque_camber", "camber"},
    {KCS_KC_ALIGNING_OPPOSED, KCS_KC_TOE, "aligning-torque steer", "aligning_torque_steer", "toe"},
    {KCS_KC_ALIGNING_OPPOSED, KCS_KC_CAMBER, "aligning-torque camber", "aligning_torque_camber", "camber"},
};

/* The window as a design would write it, in the input's usual unit. */
static void window_text(char *buf, size_t size, kcs_kc_test kind, double w)
{
    switch (kind) {
    case KCS_KC_BUMP: snprintf(buf, size, "%g mm", w * 1e3); break;
    case KCS_KC_ROLL: snprintf(buf, size, "%g deg", w * KCS_DEG_PER_RAD); break;
    case KCS_KC_LATERAL_PARALLEL:
    case KCS_KC_LATERAL_OPPOSED: snprintf(buf, size, "%g kN", w * 1e-3); break;
    default: snprintf(buf, size, "%g N*m", w); break;
    }
}

static double residual_shown(const kc_row *r, double si, const char **unit)
{
    *unit = r->q == KCS_KC_LATERAL_DISP ? "mm" : "deg";
    return si * (r->q == KCS_KC_LATERAL_DISP ? 1e3 : KCS_DEG_PER_RAD);
}

/* Fill the table; returns EXIT_OK or EXIT_INPUT (printed). */
static int compute(kc_ctx *c)
{
    static const char *const axles[] = {"front", "rear", ""};
    for (size_t t = 0; t < kcs_kcdata_test_count(c->d); t++) {
        kcs_kc_test kind = kcs_kcdata_test_kind(c->d, t);
        for (size_t a = 0; a < 3; a++)
            for (size_t k = 0; k < sizeof defs / sizeof defs[0]; k++) {
                if (defs[k].kind != kind)
                    continue;
                char col[96];
                snprintf(col, sizeof col, "%s%s%s_left", axles[a], axles[a][0] ? "_" : "",
                         defs[k].channel);
                if (!kcs_kcdata_has_channel(c->d, col) || c->n == MAX_ROWS)
                    continue;
                kc_row *r = &c->rows[c->n];
                memset(r, 0, sizeof *r);
                r->axle = axles[a];
                r->test = t;
                r->kind = kind;
                r->quantity = defs[k].quantity;
                r->key = defs[k].key;
                r->channel = defs[k].channel;
                r->q = defs[k].q;
                kcs_error e;
                if (kcs_kc_value(&r->v, c->d, t, axles[a], defs[k].channel,
                                 kcs_kc_default_window(kind), &e)) {
                    cli_print_error(&e);
                    return EXIT_INPUT;
                }
                c->n++;
            }
    }
    return EXIT_OK;
}

static void write_text(FILE *f, const void *p)
{
    const kc_ctx *c = p;
    size_t nt = kcs_kcdata_test_count(c->d);
    fprintf(f, "K&C gradients: %s (%zu test%s, %zu rows)\n", c->file, nt, nt == 1 ? "" : "s",
            kcs_kcdata_row_count(c->d));
    fputs("kcsteer convention: steer out of the turn, camber to the ground leaning out, per wheel\n"
          "(bump: rig convention, toe-in and camber top-out per jounce)\n\n", f);
    fprintf(f, "%-18s %-6s %-23s %10s %10s %10s %-10s %-10s %6s %16s %14s\n", "test", "axle",
            "quantity", "left", "right", "axle", "unit", "window", "points", "residual (RMS)",
            "hysteresis");
    for (size_t i = 0; i < c->n; i++) {
        const kc_row *r = &c->rows[i];
        const char *u, *ru = "";
        double l = kcs_kc_display(r->v.value_left, r->kind, r->q, &u);
        double rr = kcs_kc_display(r->v.value_right, r->kind, r->q, &u);
        double m = kcs_kc_display(r->v.value, r->kind, r->q, &u);
        char w[32], res[32], hy[32];
        window_text(w, sizeof w, r->kind, r->v.window);
        double rs = residual_shown(r, r->v.residual, &ru);
        snprintf(res, sizeof res, "%.3g %s", rs, ru);
        double hs = residual_shown(r, r->v.hysteresis, &ru);
        if (isnan(hs))
            snprintf(hy, sizeof hy, "one stroke");
        else
            snprintf(hy, sizeof hy, "%.3g %s", hs, ru);
        fprintf(f, "%-18s %-6s %-23s %10.4g %10.4g %10.4g %-10s +-%-8s %6zu %16s %14s\n",
                r->v.test, r->axle[0] ? r->axle : "-", r->quantity, l, rr, m, u, w, r->v.points,
                res, hy);
        if (r->kind == KCS_KC_ROLL)
            fprintf(f, "%-18s %-6s %-23s %10.4g %10.4g %10.4g %s\n", "", "", "", r->v.value_left,
                    r->v.value_right, r->v.value, "deg/deg");
    }
}

static void write_json(FILE *f, const void *p)
{
    const kc_ctx *c = p;
    json j;
    json_open(&j, f);
    json_kv_str(&j, "file", c->file);
    json_kv_begin_array(&j, "gradients");
    for (size_t i = 0; i < c->n; i++) {
        const kc_row *r = &c->rows[i];
        const char *u, *ru = "";
        json_begin_object(&j);
        json_kv_str(&j, "test", r->v.test);
        json_kv_str(&j, "test_kind", kcs_kc_test_name(r->kind));
        json_kv_str(&j, "axle", r->axle);
        json_kv_str(&j, "quantity", r->quantity);
        json_kv_str_or_null(&j, "design_key", r->key);
        json_kv_str(&j, "channel", r->channel);
        json_kv_num(&j, "left", kcs_kc_display(r->v.value_left, r->kind, r->q, &u));
        json_kv_num(&j, "right", kcs_kc_display(r->v.value_right, r->kind, r->q, &u));
        json_kv_num(&j, "axle_value", kcs_kc_display(r->v.value, r->kind, r->q, &u));
        json_kv_str(&j, "unit", u);
        json_kv_num(&j, "value_si", r->v.value);
        char w[32];
        window_text(w, sizeof w, r->kind, r->v.window);
        json_kv_str(&j, "window", w);
        json_kv_num(&j, "window_si", r->v.window);
        json_key(&j, "points");
        json_int(&j, (long)r->v.points);
        json_kv_num(&j, "residual", residual_shown(r, r->v.residual, &ru));
        json_kv_num(&j, "hysteresis", residual_shown(r, r->v.hysteresis, &ru));
        json_kv_str(&j, "residual_unit", ru);
        json_end_object(&j);
    }
    json_close(&j, "]}");
}

static void write_csv(FILE *f, const void *p)
{
    const kc_ctx *c = p;
    fputs("test,axle,quantity,design_key,left,right,axle_value,unit,window,points,residual,"
          "hysteresis,residual_unit\n", f);
    for (size_t i = 0; i < c->n; i++) {
        const kc_row *r = &c->rows[i];
        const char *u, *ru = "";
        char w[32];
        window_text(w, sizeof w, r->kind, r->v.window);
        fprintf(f, "%s,%s,%s,%s,", r->v.test, r->axle, r->quantity, r->key ? r->key : "");
        csv_num(f, kcs_kc_display(r->v.value_left, r->kind, r->q, &u));
        fputc(',', f);
        csv_num(f, kcs_kc_display(r->v.value_right, r->kind, r->q, &u));
        fputc(',', f);
        csv_num(f, kcs_kc_display(r->v.value, r->kind, r->q, &u));
        fprintf(f, ",%s,%s,%zu,", u, w, r->v.points);
        csv_num(f, residual_shown(r, r->v.residual, &ru));
        fputc(',', f);
        csv_num(f, residual_shown(r, r->v.hysteresis, &ru));
        fprintf(f, ",%s\n", ru);
    }
}

/* The design lines: one per design key and axle; a parallel test wins over an opposed one
 * (the design keys are parallel-load-case values). */
static void write_snippet(FILE *f, const void *p)
{
    const kc_ctx *c = p;
    fprintf(f, "# K&C from %s (kcsteer kc); write the path relative to the design file\n",
            c->file);
    static const char *const axles[] = {"front", "rear", ""};
    for (size_t a = 0; a < 3; a++) {
        int header = 0;
        for (size_t i = 0; i < c->n; i++) {
            const kc_row *r = &c->rows[i];
            if (!r->key || strcmp(r->axle, axles[a]) != 0)
                continue;
            int shadowed = 0;
            for (size_t k = 0; k < c->n; k++)
                if (k != i && c->rows[k].key && strcmp(c->rows[k].key, r->key) == 0 &&
                    strcmp(c->rows[k].axle, r->axle) == 0 &&
                    (k < i || (r->kind == KCS_KC_LATERAL_OPPOSED ||
                               r->kind == KCS_KC_ALIGNING_OPPOSED)))
                    shadowed = 1;
            if (shadowed)
                continue;
            if (!header) {
                fprintf(f, "%s:\n", axles[a][0] ? axles[a] : "front  # or rear: the file has no axle prefix");
                header = 1;
            }
            const char *u;
            char w[32];
            window_text(w, sizeof w, r->kind, r->v.window);
            double v = kcs_kc_display(r->v.value, r->kind, r->q, &u);
            fprintf(f, "  %s: {from: %s, test: %s, channel: %s, window: %s}  # %.4g %s\n", r->key,
                    c->file, r->v.test, r->channel, w, v, u);
        }
    }
}

int cmd_kc(int argc, char **argv)
{
    common_opts c = {FMT_TEXT, NULL, NULL};
    int snippet = 0;
    const cli_opt opts[] = {{.name = "design-snippet", .kind = CLI_FLAG, .dest = &snippet}, {0}};
    int parsed = cli_parse_design("kc", argc, argv, opts, help, &c);
    if (parsed >= 0)
        return parsed;
    if (snippet && c.format != FMT_TEXT) {
        cli_usage_error("kc", "--design-snippet prints YAML: it takes no --format");
        return EXIT_USAGE;
    }
    cli_note_input(c.file, "input data");
    if (c.output && cli_check_output(c.output))
        return EXIT_IO;
    static kc_ctx ctx;
    kcs_kcdata *d;
    kcs_error e;
    if (kcs_kcdata_load_file(&d, c.file, &e)) {
        cli_print_error(&e);
        return e.code == KCS_EIO ? EXIT_INPUT : cli_exit_for(e.code);
    }
    ctx.file = c.file;
    ctx.d = d;
    ctx.n = 0;
    int status = compute(&ctx);
    if (status == EXIT_OK) {
        out_writer w = snippet ? write_snippet
                       : c.format == FMT_JSON ? write_json
                       : c.format == FMT_CSV  ? write_csv
                                              : write_text;
        status = out_write(c.output, w, &ctx);
    }
    kcs_kcdata_free(d);
    return status;
}

/* SPDX-License-Identifier: MIT */
/*
 * kcsteer internal: a report's sections, shared by report.c (the entry points, the
 * summary and conventions), report_vehicle.c (the analyses of one vehicle) and
 * report_spec.c (what a spec report adds: outcome, targets, parameters, history,
 * design space).
 */
#ifndef KCS_REPORT_SECTION_PRIV_H
#define KCS_REPORT_SECTION_PRIV_H

#include <stdio.h>

#include <kcsteer/budget.h>
#include <kcsteer/design.h>
#include <kcsteer/report.h>
#include <kcsteer/spec.h>
#include <kcsteer/steering.h>
#include <kcsteer/target.h>

#include "report_priv.h"

#define DEG KCS_DEG_PER_RAD
#define G KCS_G_MPS2
#define DEG_PER_G (KCS_DEG_PER_RAD * KCS_G_MPS2) /* rad/(m/s^2) -> deg/g */
#define KMH 3.6

typedef struct rep {
    rdoc doc;
    const kcs_report_options *opt;
    kcs_error *err;
    /* The designs a curve chart overlays on the report's own (--compare, or a spec's
     * baseline under its optimised design): 0 for the report's design alone. */
    size_t n_over;
    const kcs_vehicle *over[KCS_REPORT_MAX_COMPARE];
    const char *name[KCS_REPORT_MAX_COMPARE + 1]; ///< legend names; [0] the report's design
} rep;

/* Design @p j of a curve chart: 0 the report's @p v, then the overlaid ones. */
static inline const kcs_vehicle *rep_design(const rep *r, const kcs_vehicle *v, size_t j)
{
    return j ? r->over[j - 1] : v;
}

/* A series label: @p what alone for a design alone; with overlays the design's name, and
 * @p what after it when given ("sedan: 60 km/h"). */
static inline const char *rep_label(char *buf, size_t size, const rep *r, size_t j,
                                    const char *what)
{
    if (!r->n_over)
        return what;
    if (what)
        snprintf(buf, size, "%s: %s", r->name[j], what);
    else
        snprintf(buf, size, "%s", r->name[j]);
    return buf;
}

static inline void progress(rep *r, const char *what)
{
    if (r->opt->progress && !rdoc_stopped(&r->doc))
        kcs_message(&r->opt->message, "kcsteer report: %s\n", what);
}

static inline void note_error(rep *r, const char *what, const kcs_error *e)
{
    rdoc_callout(&r->doc, "note", "%s could not be computed: %s", what, e->message);
}

/* The heading of a section that needs the steering ratio; 1 (and @p note in its place)
 * when the design gives none. */
static inline int steering_section(rep *r, const kcs_vehicle *v, const char *id, const char *title,
                                   const char *note)
{
    rdoc_heading(&r->doc, 2, id, "%s", title);
    if (kcs_steering_ratio(&v->steering) > 0.0)
        return 0;
    rdoc_callout(&r->doc, "note", "%s", note);
    return 1;
}

#define N_(a) (sizeof(a) / sizeof((a)[0]))

/* A design value in its file unit: "2045 kg". */
static inline void field_text(char *buf, size_t size, const kcs_field_ref *f, double si)
{
    char num[32];
    rfmt(num, sizeof num, si / f->default_scale, 5);
    snprintf(buf, size, "%s%s%s", num, f->default_unit[0] ? " " : "", f->default_unit);
}

/* report_vehicle.c. The budget section fills @p out and returns 1 when it could be
 * computed (else 0: the dynamics, which need it, are left out). */
int kcs_report__budget(rep *r, const kcs_vehicle *v, kcs_budget *out);
void kcs_report__sweep(rep *r, const kcs_vehicle *v);
void kcs_report__steering(rep *r, const kcs_vehicle *v);
/* 1: neither column nor rack friction (the friction branches and loops collapse). */
int kcs_report__frictionless(const kcs_vehicle *v);
void kcs_report__dynamics(rep *r, const kcs_vehicle *v, const kcs_budget *b);
void kcs_report__oncentre(rep *r, const kcs_vehicle *v);

/* report_front.c: the key figures of @p n designs, one column each headed @p names. */
void kcs_report__key_figures(rep *r, size_t n, const kcs_vehicle *const *v,
                             const char *const *names);

/* report_spec.c */
void kcs_report__outcome(rep *r, const kcs_spec *s, const kcs_target_result *res);
void kcs_report__parameters(rep *r, const kcs_spec *s, const kcs_target_result *res);
void kcs_report__targets(rep *r, const kcs_spec *s, const kcs_target_result *res);
void kcs_report__history(rep *r, const kcs_target_result *res);
void kcs_report__valve(rep *r, const kcs_spec *s, const kcs_target_result *res);
void kcs_report__front(rep *r, const kcs_spec *s, const kcs_target_result *res);
void kcs_report__explore(rep *r, const kcs_spec *s);

#endif

/* SPDX-License-Identifier: MIT */
/* kcsteer test harness: TAP output, relative/absolute float checks, a case table. */
#ifndef KCSTEST_H
#define KCSTEST_H

#include <stddef.h>
#include <string.h>

#include <kcsteer/budget.h>
#include <kcsteer/design.h>
#include <kcsteer/reconcile.h>
#include <kcsteer/error.h>
#include <kcsteer/spec.h>

typedef void (*kcst_fn)(void);
typedef struct kcst_case {
    const char *name;
    kcst_fn fn;
} kcst_case;

/** Run the null-terminated @p cases as TAP; returns the process exit status (always 0 so
 *  meson reads failures from the TAP stream). */
int kcst_run(const kcst_case *cases);

/* Each check records a failure (with file:line and the values) in the current case. */
void kcst_check(int ok, const char *file, int line, const char *what);
void kcst_check_rel(double got, double want, double epsrel, const char *file, int line,
                    const char *what);
void kcst_check_abs(double got, double want, double epsabs, const char *file, int line,
                    const char *what);
void kcst_check_status(int got, int want, const kcs_error *err, const char *file, int line,
                       const char *what);
void kcst_check_str(const char *got, const char *want, const char *file, int line,
                    const char *what);
/** Print a TAP diagnostic line ("# ..."). */
void kcst_note(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/** Print the findings of @p dl as TAP comments, one line each (newlines as '|'). */
void kcst_show_diags(const kcs_diag_list *dl);

/** @p rel under $KCS_SOURCE_ROOT into @p buf: 1, or 0 (noted: the case is skipped) when the
 *  variable is not set. */
int kcst_source_path(char *buf, size_t size, const char *rel);
/** Load a bundled file by its path from the source root ($KCS_SOURCE_ROOT, else ../..);
 *  NULL (noted) on failure. Free with kcs_design_free() / kcs_spec_free(). */
kcs_design *kcst_load_design(const char *rel);
/** A vehicle with only its mass, yaw inertia, axle distances and CG height set (SI); the
 *  roll gradient and distribution are -1 (derived from the roll stiffnesses), all else 0. */
kcs_vehicle kcst_chassis(double mass_kg, double yaw_inertia_kgm2, double a_m, double b_m,
                         double cg_height_m);
/** The 1949 Buick of the handling acceptance tables, the 2-DOF parameters only. */
kcs_vehicle kcst_buick(void);
kcs_spec *kcst_load_spec(const char *rel);
/** What kcst_each_design() passes on: the design's full path and its file name. */
typedef void (*kcst_design_fn)(kcs_design *d, const char *path, const char *name, void *ctx);
/** Load @p rel under $KCS_SOURCE_ROOT with one check that it loads (its findings noted, the
 *  check reported at @p file:@p line): the design, or NULL (noted) when it does not load or
 *  the variable is not set (the case is skipped). Use through LOAD_DESIGN(). */
kcs_design *kcst_design_checked(const char *rel, const char *file, int line);
#define LOAD_DESIGN(rel) kcst_design_checked((rel), __FILE__, __LINE__)
/** Parse the design text @p yaml under the name @p name with one check that it loads (its
 *  findings noted): the design, or NULL. Use through PARSE_DESIGN(). */
kcs_design *kcst_design_parsed(const char *yaml, const char *name, const char *file, int line);
#define PARSE_DESIGN(yaml, name) kcst_design_parsed((yaml), (name), __FILE__, __LINE__)
/** For each of the @p n files @p rels (paths under the source root): one check that it loads
 *  (as kcst_design_checked()), then @p fn on the design, which is freed after (@p path is
 *  the name in @p rels). The number of designs passed to @p fn. */
size_t kcst_each_listed(const char *const *rels, size_t n, kcst_design_fn fn, void *ctx);
#define KCST_EACH_LISTED(rels, fn, ctx) \
    kcst_each_listed((rels), sizeof(rels) / sizeof(rels)[0], (fn), (ctx))
/** Parse @p yaml as if it were the file @p rel under the source root (so that relative
 *  design paths resolve from there), with one check that it parses (its findings noted):
 *  the spec, or NULL. Use through PARSE_SPEC(). */
kcs_spec *kcst_spec_parsed(const char *yaml, const char *rel, const char *file, int line);
#define PARSE_SPEC(yaml, rel) kcst_spec_parsed((yaml), (rel), __FILE__, __LINE__)
/** Every bundled designs/\*.yaml in name order: one check that the folder opens, one that
 *  each file loads (as kcst_design_checked()), then @p fn on each design that loaded, which
 *  is freed after. The number of designs passed to @p fn; 0 (noted) without
 *  $KCS_SOURCE_ROOT. */
size_t kcst_each_design(kcst_design_fn fn, void *ctx);
/** The sedan of the budget, sweep, steering and metric tests: every K&C term, load-sensitive
 *  tyres (front camber by coefficient, rear per tyre), assisted steering with a 7-point
 *  valve curve (0..6 N*m -> 0..8.6 MPa); the roll gradient and distribution derived. */
kcs_vehicle kcst_sedan(void);
/** A plain vehicle: axle stiffnesses (101300 and 93700 N/rad), no trails, no K&C, rigid
 *  steering, ratio 15.7; roll gradient 3.71 deg/g, distribution 0.6137. */
kcs_vehicle kcst_plain(void);
/** kcst_plain() on Magic-Formula tyres, C = c1 Fz and load-independent peak friction
 *  @p mu_f, @p mu_r (so the limit ay is min(mu_f, mu_r) g); CG 0.43 m high. */
kcs_vehicle kcst_mf_plain(double mu_f, double mu_r);
/** The budget of @p v at @p ay (kcs_budget_compute()) and its reconciliation on the radius
 *  @p radius_m (kcs_reconcile_budget()), one check (at @p file:@p line) that each succeeds.
 *  Use through RECONCILED(). */
void kcst_reconciled(kcs_budget *b, kcs_reconcile *rc, const kcs_vehicle *v, double ay,
                     double radius_m, const char *file, int line);
#define RECONCILED(b, rc, v, ay, radius_m) \
    kcst_reconciled((b), (rc), (v), (ay), (radius_m), __FILE__, __LINE__)
/** The sedan's valve curve (0..6 N*m -> 0..8.6 MPa, 7 points) into @p c, not prepared. */
void kcst_sedan_valve(kcs_curve *c);

/** Load a bundled design into @p d and its vehicle into @p v, or end the test case. */
#define LOAD_OR_RETURN(d, v, rel)          \
    kcs_design *d = kcst_load_design(rel); \
    CHECK(d != NULL);                      \
    if (!d)                                \
        return;                            \
    const kcs_vehicle *v = kcs_design_vehicle(d)

#define CHECK(expr) kcst_check(!!(expr), __FILE__, __LINE__, #expr)
#define CHECK_REL(got, want, epsrel) kcst_check_rel((got), (want), (epsrel), __FILE__, __LINE__, #got)
#define CHECK_ABS(got, want, epsabs) kcst_check_abs((got), (want), (epsabs), __FILE__, __LINE__, #got)
#define CHECK_STATUS(expr, want, errp) \
    kcst_check_status((expr), (want), (errp), __FILE__, __LINE__, #expr)
#define CHECK_OK(expr, errp) CHECK_STATUS(expr, KCS_OK, errp)
#define CHECK_STR(got, want) kcst_check_str((got), (want), __FILE__, __LINE__, #got)
/** Value printed in a seed table to @p ulp (e.g. 0.01): |got - printed| <= ulp/2 + slack. */
#define CHECK_PRINTED(got, printed, ulp, slack) \
    kcst_check_abs((got), (printed), 0.5 * (ulp) + (slack), __FILE__, __LINE__, #got)

/* 1 when a finding's file name @p got is the text @p want (a kcs_diag_list owns copies of
 * its file names, so the pointers differ). */
static inline int kcst_same_name(const char *got, const char *want)
{
    return got && want && strcmp(got, want) == 0;
}

#endif

/* SPDX-License-Identifier: MIT */
/* kcsteer CLI: what the explore command's parsing (cmd_explore.c), its run (explore_run.c)
 * and its writers (explore_write.c) share. */
#ifndef KCS_EXPLORE_PRIV_H
#define KCS_EXPLORE_PRIV_H

#include <signal.h>
#include <stdint.h>
#include <stdio.h>

#include "cli.h"


/* Sample indices are written as JSON numbers, which readers hold as doubles: exact to 2^53. */
#define MAX_SAMPLES (UINT64_C(1) << 53)
/* The longest row: 32 parameters and 2 x 32 target columns, names under 128 bytes. */
#define ROW_MAX 32768
/* A block's chunk from a worker: {first sample, samples, row bytes} (3 x 8 bytes), the rows,
 * then per target {met, worst margin, index, value} (4 x 8) and its packed statistics. */
#define BLK_HEAD 24
#define BLK_TARGET 32


/* Set by the SIGINT/SIGTERM handler: the run stops and writes what it has (partial). */
extern volatile sig_atomic_t explore_interrupted;

/* Samples per batch call (explore_evaluate()), and between two checks for a stop. */
#define EXPLORE_CHUNK 64

/* A batch plan for the targets at one speed. */
typedef struct explore_plan {
    kcs_batch *b;
    size_t n_out;
} explore_plan;

struct summary;

typedef struct ctx {
    const kcs_spec *spec;
    kcs_explore_plan plan;
    size_t n, m;
    int json;
    kcs_spec_evaluator *ev; /* each process evaluates on its own copy (fork, MPI rank) */
    int no_rows;            /* --no-rows: statistics only */
    size_t n_bplan;         /* batch plans, one per target speed; 0: the scalar path */
    explore_plan bplan[KCS_SPEC_MAX_TARGETS];
    int bslot[KCS_SPEC_MAX_TARGETS], bcol[KCS_SPEC_MAX_TARGETS]; /* target t: plan, column */
    int bkcol[KCS_SPEC_MAX_TARGETS]; /* a speed target's K column (its value's kind), else -1 */
    char names[3][KCS_SPEC_MAX_FREE + KCS_SPEC_MAX_TARGETS][128]; /* param, metric, met */
    struct summary *blk; /* the statistics of the block being evaluated (each process its own) */
    unsigned group;      /* blocks per pool step (a chunk of about 1 MiB) */
} ctx;

typedef struct summary {
    kcs_explore_stat **stat; /* m of them */
    uint64_t met[KCS_SPEC_MAX_TARGETS], met_all;
    double worst_margin[KCS_SPEC_MAX_TARGETS];
    uint64_t worst_index[KCS_SPEC_MAX_TARGETS];
    double worst_value[KCS_SPEC_MAX_TARGETS];
} summary;

/* Writes sample k's row to @p buf (at most ROW_MAX bytes); returns its length. */
size_t explore_format_row(const ctx *c, char *buf, uint64_t k, const double *x, const double *val);
const char *explore_method_name(kcs_explore_method m);
void explore_write_summary_json(FILE *f, const ctx *c, const summary *s, uint64_t done, int partial);
void explore_write_summary_text(FILE *f, const ctx *c, const summary *s, uint64_t done, int partial);
int explore_open_output(out_stream *o, int *direct, const char *path);
int explore_was_partial(const char *path);
void explore_write_header(FILE *f, const ctx *c);
void explore_write_trailer(FILE *f, const ctx *c, uint64_t done, const char *why);
/* The batch path when every target allows it: 1; else 0 and @p why says what refused it. */
int explore_batch_setup(ctx *c, char *why, size_t size);
void explore_batch_free(ctx *c);
/* The targets of @p count samples (row-major x) into @p val (count x m; NaN where a metric
 * fails or does not exist), by the batch path or kcs_spec_eval(). */
void explore_evaluate(const ctx *c, const double *x, size_t count, double *val);
/* Histogram ranges from the first samples, and c->blk; -1 when out of memory. */
int explore_init_summary(summary *s, ctx *c, unsigned bins);
/* Frees the statistics of @p s (NULL-safe). */
void explore_free_summary(summary *s, const ctx *c);
/* Every sample evaluated (here, forked workers or MPI ranks), the rows and statistics
 * written; the exit status. */
int explore_run_explore(const ctx *c, summary *s, const char *output, const char *summary_path,
                        uint64_t jobs, int progress);

#endif

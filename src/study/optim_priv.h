/* SPDX-License-Identifier: MIT */
/* kcsteer internal: what optim_ipopt.c shares with optim.c (the parts without Ipopt). */
#ifndef KCS_OPTIM_PRIV_H
#define KCS_OPTIM_PRIV_H

#include <kcsteer/message.h>
#include <kcsteer/optim.h>

typedef struct stencil {
    int k;          /* number of perturbed points: 0 (fixed variable), 1..2 */
    double d[2];    /* signed offsets of the perturbed points */
    double c[2];    /* their weights */
    double c0;      /* weight of F(x) */
} stencil;

/** The finite-difference stencil of a variable at @p xi in [lb, ub] (side: 0, +1, -1). */
void kcs_optim__stencil(stencil *s, double xi, double lb, double ub, double typ, int side);

/** The derivative checker's error count from its report at @p path (-1: not found); the
 *  report's lines go to @p m. */
int kcs_optim__derivative_report(const char *path, const kcs_messenger *m);

int kcs_optim__check_problem(const kcs_optim_nlp *nlp, kcs_error *err);
int kcs_optim__check_options(const kcs_optim_options *o, kcs_error *err);

#endif

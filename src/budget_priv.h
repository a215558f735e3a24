/* SPDX-License-Identifier: MIT */
/* kcsteer internal: axle properties shared by the budget and the steady-state solve. */
#ifndef KCS_BUDGET_PRIV_H
#define KCS_BUDGET_PRIV_H

#include <kcsteer/budget.h>

/** One axle at a lateral acceleration A (both tyres). */
typedef struct axle_work {
    double m;      ///< axle mass share, kg
    double F;      ///< axle lateral force per unit ay, kg
    double c0;     ///< cornering stiffness at static load, N/rad
    double ca;     ///< cornering stiffness at A (load transfer), N/rad
    double dca;    ///< dC/dA at A
    double cgam;   ///< camber stiffness, N/rad
    double cg;     ///< cgam / c0
    double lambda; ///< per-wheel load transfer per unit ay, N/(m/s^2)
} axle_work;

int kcs_budget__axle_setup(axle_work *w, const kcs_axle *ax, double m, double F, double lambda,
                           double A, const char *name, kcs_error *err);
void kcs_budget__load_transfer(const kcs_vehicle *v, double kp, double *lf, double *lr);
/** A K&C term: the table (odd-extended) when it has points, else gradient * x; *slope set. */
double kcs_budget__kc(double gradient, const kcs_curve *table, double x, double *slope);

#endif

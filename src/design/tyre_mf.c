/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: the Magic Formula of a .tir property file, steady state, pure and combined slip.
 *
 * Equations: Pacejka, "Tyre and Vehicle Dynamics", 3rd ed. (2012), ch. 4 (equation numbers
 * 4.Ex below) for MF 6.1, as implemented by MFeval (Besselink et al. 2010 forms of the
 * aligning moment); the PAC2002 form (Pacejka 2nd ed.) for MF 5.2, which uses the plain
 * slip angle and gamma scaled by LGAY/LGAZ/LGAX where MF 6.1 uses tan(alpha) and
 * sin(gamma). docs/tyre-mf.md lists every equation with its choices. Turn slip factors
 * (zeta) are 1 and the speed terms of the friction scaling are 0 (steady state, LMUV = 0).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tyre_mf_priv.h"

#define P(n) (t->p[K_##n])

static double sgn(double x)
{
    return (double)((x > 0.0) - (x < 0.0));
}

/* b / a, or 0 when a is 0 (a coefficient set to zero switches its term off). */
static double safe_div(double b, double a)
{
    return a != 0.0 ? b / a : 0.0;
}

/* The magic formula sin(C atan(B x - E (B x - atan(B x)))) with its argument form. */
static double mf_sin(double B, double C, double E, double x)
{
    const double bx = B * x;
    return sin(C * atan(bx - E * (bx - atan(bx))));
}

static double mf_cos(double B, double C, double E, double x)
{
    const double bx = B * x;
    return cos(C * atan(bx - E * (bx - atan(bx))));
}

typedef struct basic {
    double fz0p, dfz, dpi;
    double a, g;            ///< slip argument (alpha, or tan alpha) and camber argument
} basic;

static void basic_vars(basic *b, const kcs_tyre_mf *t, double fz, double alpha, double gamma)
{
    b->fz0p = P(FNOMIN) * P(LFZO);                  /* 4.E1 */
    b->dfz = (fz - b->fz0p) / b->fz0p;              /* 4.E2a */
    b->dpi = 0.0;
    if (t->version == KCS_MF_61) {
        const double p0 = P(NOMPRES), p = t->given[K_INFLPRES] ? P(INFLPRES) : p0;
        b->dpi = p0 > 0.0 ? (p - p0) / p0 : 0.0;    /* 4.E2b */
        b->a = tan(alpha);                          /* 4.E3 */
        b->g = sin(gamma);                          /* 4.E4 */
    } else {
        b->a = alpha;
        b->g = gamma;
    }
}

typedef struct lateral {
    double Cy, Dy, By, Ey, SHy, SVy, Kya, muy, ay;
} lateral;

static double kya_of(const kcs_tyre_mf *t, const basic *b, double fz, double gy, double *dk)
{
    if (t->version == KCS_MF_61) {
        const double den = (P(PKY2) + P(PKY5) * gy * gy) * (1.0 + P(PPY2) * b->dpi);
        const double u = safe_div(fz / b->fz0p, den);
        const double f = P(PKY1) * b->fz0p * (1.0 + P(PPY1) * b->dpi) *
                         (1.0 - P(PKY3) * fabs(gy)) * P(LKY);
        if (dk)
            *dk = f * P(PKY4) * cos(P(PKY4) * atan(u)) / (1.0 + u * u) *
                  safe_div(1.0, b->fz0p * den);
        return f * sin(P(PKY4) * atan(u));           /* 4.E25 */
    }
    const double u = safe_div(fz, P(PKY2) * b->fz0p);
    const double f = P(PKY1) * b->fz0p * (1.0 - P(PKY3) * fabs(gy)) * P(LKY);
    if (dk)
        *dk = f * 2.0 * cos(2.0 * atan(u)) / (1.0 + u * u) * safe_div(1.0, P(PKY2) * b->fz0p);
    return f * sin(2.0 * atan(u));
}

static void lateral_vars(lateral *l, const kcs_tyre_mf *t, const basic *b, double fz)
{
    const double dfz = b->dfz, dpi = b->dpi;
    l->Cy = P(PCY1) * P(LCY);                                           /* 4.E21 */
    double gy, camber_e;
    if (t->version == KCS_MF_61) {
        gy = b->g;
        l->Kya = kya_of(t, b, fz, gy, NULL);
        const double kyg0 = fz * (P(PKY6) + P(PKY7) * dfz) * (1.0 + P(PPY5) * dpi) * P(LKYC);
        const double svyg = fz * (P(PVY3) + P(PVY4) * dfz) * gy * P(LKYC) * P(LMUY); /* 4.E28 */
        l->SHy = (P(PHY1) + P(PHY2) * dfz) * P(LHY) + safe_div(kyg0 * gy - svyg, l->Kya);
        l->SVy = fz * (P(PVY1) + P(PVY2) * dfz) * P(LVY) * P(LMUY) + svyg; /* 4.E29 */
        l->muy = (P(PDY1) + P(PDY2) * dfz) * (1.0 + P(PPY3) * dpi + P(PPY4) * dpi * dpi) *
                 (1.0 - P(PDY3) * gy * gy) * P(LMUY);                   /* 4.E23 */
        camber_e = 1.0 + P(PEY5) * gy * gy;
    } else {
        gy = b->g * P(LGAY);
        l->Kya = kya_of(t, b, fz, gy, NULL);
        l->SHy = (P(PHY1) + P(PHY2) * dfz) * P(LHY) + P(PHY3) * gy;
        l->SVy = fz * ((P(PVY1) + P(PVY2) * dfz) * P(LVY) + (P(PVY3) + P(PVY4) * dfz) * gy) *
                 P(LMUY);
        l->muy = (P(PDY1) + P(PDY2) * dfz) * (1.0 - P(PDY3) * gy * gy) * P(LMUY);
        camber_e = 1.0;
    }
    l->Dy = l->muy * fz;                                                /* 4.E22 */
    l->ay = b->a + l->SHy;                                              /* 4.E20 */
    l->Ey = (P(PEY1) + P(PEY2) * dfz) * (camber_e - (P(PEY3) + P(PEY4) * gy) * sgn(l->ay)) *
            P(LEY);                                                     /* 4.E24 */
    if (l->Ey > 1.0)
        l->Ey = 1.0;
    l->By = safe_div(l->Kya, l->Cy * l->Dy);                            /* 4.E26 */
}

static double fy_of(const lateral *l)
{
    return l->Dy * mf_sin(l->By, l->Cy, l->Ey, l->ay) + l->SVy;        /* 4.E19 */
}

double kcs_tyre_mf_fy(const kcs_tyre_mf *t, double fz, double alpha, double gamma)
{
    basic b;
    lateral l;
    basic_vars(&b, t, fz, alpha, gamma);
    lateral_vars(&l, t, &b, fz);
    return fy_of(&l);
}

double kcs_tyre_mf_mz(const kcs_tyre_mf *t, double fz, double alpha, double gamma,
                      double *trail, double *mzr)
{
    basic b;
    lateral l;
    basic_vars(&b, t, fz, alpha, gamma);
    lateral_vars(&l, t, &b, fz);
    const int v61 = t->version == KCS_MF_61;
    const double dfz = b.dfz, gz = v61 ? b.g : b.g * P(LGAZ), R0 = P(UNLOADED_RADIUS);
    const double cosa = cos(alpha);
    /* Pneumatic trail (4.E33-4.E44). */
    const double SHt = P(QHZ1) + P(QHZ2) * dfz + (P(QHZ3) + P(QHZ4) * dfz) * gz;
    const double at = b.a + SHt;
    const double Bt = (P(QBZ1) + P(QBZ2) * dfz + P(QBZ3) * dfz * dfz) *
                      (1.0 + P(QBZ4) * gz + P(QBZ5) * fabs(gz)) * safe_div(P(LKY), P(LMUY));
    const double Ct = P(QCZ1);
    const double Dt = fz * (R0 / b.fz0p) * (P(QDZ1) + P(QDZ2) * dfz) * (1.0 - P(PPZ1) * b.dpi) *
                      (1.0 + P(QDZ3) * gz + P(QDZ4) * gz * gz) * P(LTR);
    double Et = (P(QEZ1) + P(QEZ2) * dfz + P(QEZ3) * dfz * dfz) *
                (1.0 + (P(QEZ4) + P(QEZ5) * gz) * (2.0 / 3.14159265358979323846) * atan(Bt * Ct * at));
    if (Et > 1.0)
        Et = 1.0;
    double tr = Dt * mf_cos(Bt, Ct, Et, at) * cosa;
    if (v61)
        tr *= P(LFZO); /* MFeval's empirical LFZO factor on t (TNO files) */
    /* Residual moment (4.E45-4.E49). */
    const double ar = b.a + l.SHy + safe_div(l.SVy, l.Kya);
    const double Br = P(QBZ9) * safe_div(P(LKY), P(LMUY)) + P(QBZ10) * l.By * l.Cy;
    double camber;
    if (v61)
        camber = ((P(QDZ8) + P(QDZ9) * dfz) * (1.0 + P(PPZ2) * b.dpi) +
                  (P(QDZ10) + P(QDZ11) * dfz) * fabs(gz)) * gz * P(LKZC);
    else
        camber = (P(QDZ8) + P(QDZ9) * dfz) * gz;
    const double Dr = fz * R0 * ((P(QDZ6) + P(QDZ7) * dfz) * P(LRES) + camber) * P(LMUY) * cosa;
    const double Mzr = Dr * cos(atan(Br * ar)) * cosa;
    /* MF 6.1 multiplies t by the force without camber: camber acts through Mzr. */
    double fy = fy_of(&l);
    if (v61 && gamma != 0.0) {
        basic b0;
        lateral l0;
        basic_vars(&b0, t, fz, alpha, 0.0);
        lateral_vars(&l0, t, &b0, fz);
        fy = fy_of(&l0);
    }
    if (trail)
        *trail = tr;
    if (mzr)
        *mzr = Mzr;
    return -tr * fy + Mzr;
}

typedef struct longitudinal {
    double Cx, Dx, Bx, Ex, SHx, SVx, Kxk, kx;
} longitudinal;

static void longitudinal_vars(longitudinal *x, const kcs_tyre_mf *t, const basic *b, double fz,
                              double kappa, double gamma)
{
    const double dfz = b->dfz, dpi = b->dpi;
    const double gx = t->version == KCS_MF_61 ? gamma : gamma * P(LGAX);
    x->Cx = P(PCX1) * P(LCX);                                           /* 4.E11 */
    const double mux = (P(PDX1) + P(PDX2) * dfz) * (1.0 + P(PPX3) * dpi + P(PPX4) * dpi * dpi) *
                       (1.0 - P(PDX3) * gx * gx) * P(LMUX);             /* 4.E13 */
    x->Dx = mux * fz;                                                   /* 4.E12 */
    x->Kxk = fz * (P(PKX1) + P(PKX2) * dfz) * exp(P(PKX3) * dfz) *
             (1.0 + P(PPX1) * dpi + P(PPX2) * dpi * dpi) * P(LKX);     /* 4.E15 */
    x->Bx = safe_div(x->Kxk, x->Cx * x->Dx);                            /* 4.E16 */
    x->SHx = (P(PHX1) + P(PHX2) * dfz) * P(LHX);                        /* 4.E17 */
    x->SVx = fz * (P(PVX1) + P(PVX2) * dfz) * P(LVX) * P(LMUX);         /* 4.E18 */
    x->kx = kappa + x->SHx;                                             /* 4.E10 */
    x->Ex = (P(PEX1) + P(PEX2) * dfz + P(PEX3) * dfz * dfz) * (1.0 - P(PEX4) * sgn(x->kx)) *
            P(LEX);                                                     /* 4.E14 */
    if (x->Ex > 1.0)
        x->Ex = 1.0;
}

double kcs_tyre_mf_fx(const kcs_tyre_mf *t, double fz, double kappa, double gamma)
{
    basic b;
    longitudinal x;
    basic_vars(&b, t, fz, 0.0, gamma);
    longitudinal_vars(&x, t, &b, fz, kappa, gamma);
    return x.Dx * mf_sin(x.Bx, x.Cx, x.Ex, x.kx) + x.SVx;              /* 4.E9 */
}

double kcs_tyre_mf_gxa(const kcs_tyre_mf *t, double fz, double alpha, double kappa,
                       double gamma)
{
    basic b;
    basic_vars(&b, t, fz, alpha, gamma);
    const double Bxa = (P(RBX1) + P(RBX3) * b.g * b.g) * cos(atan(P(RBX2) * kappa)) * P(LXAL);
    const double Cxa = P(RCX1);
    double Exa = P(REX1) + P(REX2) * b.dfz;
    if (Exa > 1.0)
        Exa = 1.0;
    const double g0 = mf_cos(Bxa, Cxa, Exa, P(RHX1));                   /* 4.E55 */
    return safe_div(mf_cos(Bxa, Cxa, Exa, b.a + P(RHX1)), g0);
}

double kcs_tyre_mf_gyk(const kcs_tyre_mf *t, double fz, double alpha, double kappa,
                       double gamma)
{
    basic b;
    basic_vars(&b, t, fz, alpha, gamma);
    const double Byk = (P(RBY1) + P(RBY4) * b.g * b.g) * cos(atan(P(RBY2) * (b.a - P(RBY3)))) *
                       P(LYKA);                                         /* 4.E62 */
    const double Cyk = P(RCY1);
    double Eyk = P(REY1) + P(REY2) * b.dfz;
    if (Eyk > 1.0)
        Eyk = 1.0;
    const double SHyk = P(RHY1) + P(RHY2) * b.dfz;                      /* 4.E65 */
    return safe_div(mf_cos(Byk, Cyk, Eyk, kappa + SHyk), mf_cos(Byk, Cyk, Eyk, SHyk)); /* 4.E59 */
}

/* u (1 - E) + E atan(u) = phi for u >= 0 (phi >= 0, E <= 1): increasing in u, the root
 * between 0 and phi / (1 - max(E, 0)); tan(phi) at E = 1. Newton kept in the bracket. */
static double mf_arg_root(double E, double phi)
{
    if (E >= 1.0)
        return tan(phi);
    double lo = 0.0, hi = phi / (1.0 - fmax(E, 0.0)), u = phi;
    for (int it = 0; it < 100; it++) {
        const double f = u * (1.0 - E) + E * atan(u) - phi;
        if (f > 0.0)
            hi = u;
        else
            lo = u;
        const double fp = 1.0 - E + E / (1.0 + u * u);
        double un = u - f / fp;
        if (!(un > lo && un < hi))
            un = 0.5 * (lo + hi);
        /* quadratic from the start (f is smooth and increasing): a few ulps is converged */
        if (fabs(un - u) <= 1e-14 * fabs(un) || !(hi > lo))
            return un;
        u = un;
    }
    return u;
}

int kcs_tyre_mf_kappa_of_fx(const kcs_tyre_mf *t, double fz, double fx, double gamma,
                            double *kappa)
{
    basic b;
    longitudinal x;
    basic_vars(&b, t, fz, 0.0, gamma);
    longitudinal_vars(&x, t, &b, fz, 0.0, gamma);
    const double s = safe_div(fx - x.SVx, x.Dx);
    /* the rising branch: C atan(phi) = asin(s), within (-pi/2, pi/2) and C pi/2 */
    const double th = fabs(s) < 1.0 ? asin(s) : (double)NAN;
    if (!(x.Bx > 0.0) || !(x.Cx > 0.0) || !(fabs(th) < fmin(1.0, x.Cx) * 1.57079632679489661923))
        return -1;
    const double phi = tan(th / x.Cx), sg = phi < 0.0 ? -1.0 : 1.0;
    /* E of the side the root is on (4.E14: PEX4 sgn(kx)); kx has the sign of phi */
    longitudinal xs;
    longitudinal_vars(&xs, t, &b, fz, sg - x.SHx, gamma);
    const double u = sg * mf_arg_root(xs.Ex, fabs(phi));
    *kappa = u / x.Bx - x.SHx;
    return 0;
}

/* d mf_cos(B, C, E, x)/dB */
static double mf_cos_db(double B, double C, double E, double x)
{
    const double bx = B * x, phi = bx - E * (bx - atan(bx));
    return -sin(C * atan(phi)) * C / (1.0 + phi * phi) * x * (1.0 - E + E / (1.0 + bx * bx));
}

double kcs_tyre_mf_combined_slope(const kcs_tyre_mf *t, double fz, double kappa, double *pure)
{
    basic b;
    lateral l;
    basic_vars(&b, t, fz, 0.0, 0.0);
    lateral_vars(&l, t, &b, fz);
    /* dFy0/dalpha at alpha = 0 (d tan(alpha)/d alpha = 1 there): 4.E19 differentiated */
    const double bx = l.By * l.ay, phi = bx - l.Ey * (bx - atan(bx));
    const double dfy = l.Dy * cos(l.Cy * atan(phi)) * l.Cy / (1.0 + phi * phi) * l.By *
                       (1.0 - l.Ey + l.Ey / (1.0 + bx * bx));
    /* Gyk (4.E59) and its alpha-slope through Byk (4.E62) at alpha = gamma = 0 */
    const double u = -P(RBY2) * P(RBY3), r = sqrt(1.0 + u * u);
    const double byk = P(RBY1) / r * P(LYKA);
    const double dbyk = -P(RBY1) * P(LYKA) * (u / r) * P(RBY2) / (1.0 + u * u);
    const double Cyk = P(RCY1);
    double Eyk = P(REY1) + P(REY2) * b.dfz;
    if (Eyk > 1.0)
        Eyk = 1.0;
    const double sh = P(RHY1) + P(RHY2) * b.dfz;                        /* 4.E65 */
    const double n = mf_cos(byk, Cyk, Eyk, kappa + sh), d = mf_cos(byk, Cyk, Eyk, sh);
    const double g = safe_div(n, d);
    const double dg = d != 0.0 ? (mf_cos_db(byk, Cyk, Eyk, kappa + sh) * d -
                                  n * mf_cos_db(byk, Cyk, Eyk, sh)) / (d * d) : 0.0;
    /* SVyk (4.E66-67) carries cos(atan(RVY4 alpha)): no slope at alpha = 0 */
    if (pure)
        *pure = fabs(dfy);
    return fabs(g * dfy + fy_of(&l) * dg * dbyk);
}

double kcs_tyre_mf_cornering_stiffness(const kcs_tyre_mf *t, double fz, double gamma,
                                       double *dkdfz)
{
    basic b;
    basic_vars(&b, t, fz, 0.0, gamma);
    const double gy = t->version == KCS_MF_61 ? b.g : b.g * P(LGAY);
    double dk;
    const double k = kya_of(t, &b, fz, gy, &dk);
    if (dkdfz)
        *dkdfz = k < 0.0 ? -dk : dk;
    return fabs(k);
}

double kcs_tyre_mf_camber_stiffness(const kcs_tyre_mf *t, double fz)
{
    basic b;
    basic_vars(&b, t, fz, 0.0, 0.0);
    const double kya = kya_of(t, &b, fz, 0.0, NULL);
    double kyg;
    if (t->version == KCS_MF_61)
        kyg = fz * (P(PKY6) + P(PKY7) * b.dfz) * (1.0 + P(PPY5) * b.dpi) * P(LKYC); /* 4.E30 */
    else
        kyg = (P(PHY3) * kya + fz * (P(PVY3) + P(PVY4) * b.dfz) * P(LMUY)) * P(LGAY);
    return kya < 0.0 ? -kyg : kyg;
}

double kcs_tyre_mf_peak_mu(const kcs_tyre_mf *t, double fz)
{
    basic b;
    lateral l;
    basic_vars(&b, t, fz, 0.0, 0.0);
    lateral_vars(&l, t, &b, fz);
    return fabs(l.muy);
}

double kcs_tyre_mf_peak_mu_x(const kcs_tyre_mf *t, double fz)
{
    basic b;
    longitudinal x;
    basic_vars(&b, t, fz, 0.0, 0.0);
    longitudinal_vars(&x, t, &b, fz, 0.0, 0.0);
    return fabs(x.Dx) / fz;
}

double kcs_tyre_mf_trail0(const kcs_tyre_mf *t, double fz)
{
    basic b;
    basic_vars(&b, t, fz, 0.0, 0.0);
    const double Dt = fz * (P(UNLOADED_RADIUS) / b.fz0p) * (P(QDZ1) + P(QDZ2) * b.dfz) *
                      (1.0 - P(PPZ1) * b.dpi) * P(LTR);
    return t->version == KCS_MF_61 ? Dt * P(LFZO) : Dt;
}

double kcs_tyre_mf_slip_stiffness(const kcs_tyre_mf *t, double fz)
{
    basic b;
    longitudinal x;
    basic_vars(&b, t, fz, 0.0, 0.0);
    longitudinal_vars(&x, t, &b, fz, 0.0, 0.0);
    return x.Kxk;
}

double kcs_tyre_mf_lateral_shape(const kcs_tyre_mf *t, double fz, double *shape,
                                 double *curvature, double *mu_load_sensitivity)
{
    basic b;
    basic_vars(&b, t, fz, 0.0, 0.0);
    *shape = P(PCY1) * P(LCY);
    *curvature = (P(PEY1) + P(PEY2) * b.dfz) * P(LEY);
    *mu_load_sensitivity = safe_div(P(PDY2), P(PDY1));
    return b.fz0p;
}

void kcs_tyre_mf_free(kcs_tyre_mf *t)
{
    free(t);
}

kcs_tyre_mf *kcs_tyre_mf_copy(const kcs_tyre_mf *t)
{
    kcs_tyre_mf *c = malloc(sizeof *c);
    if (c)
        memcpy(c, t, sizeof *c);
    return c;
}

kcs_mf_version kcs_tyre_mf_version(const kcs_tyre_mf *t)
{
    return t->version;
}

int kcs_tyre_mf_fittyp(const kcs_tyre_mf *t)
{
    return t->fittyp;
}

const char *kcs_tyre_mf_side(const kcs_tyre_mf *t)
{
    return t->side;
}

double kcs_tyre_mf_nominal_load(const kcs_tyre_mf *t)
{
    return P(FNOMIN);
}

double kcs_tyre_mf_unloaded_radius(const kcs_tyre_mf *t)
{
    return P(UNLOADED_RADIUS);
}

double kcs_tyre_mf_pressure(const kcs_tyre_mf *t)
{
    return t->given[K_INFLPRES] ? P(INFLPRES) : P(NOMPRES);
}

/* SPDX-License-Identifier: MIT */
/* kcsteer unit tests: the .tir reader and the Magic Formula API (tyre_mf.h). The full
 * equations are checked against an independent implementation in tests/cli/tyre_test.py;
 * here: the API contract, a closed form and symmetries. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

static char *source_path(const char *rel)
{
    const char *root = getenv("KCS_SOURCE_ROOT");
    char *p = malloc(strlen(root ? root : "../..") + strlen(rel) + 2);
    if (p)
        sprintf(p, "%s/%s", root ? root : "../..", rel);
    return p;
}

/* Only PDY1, PCY1, PKY1, PKY2 of the lateral coefficients are non-zero. */
static const char closed[] = "[MODEL]\nFITTYP = 52\n[DIMENSION]\nUNLOADED_RADIUS = 0.3075\n"
                             "[VERTICAL]\nFNOMIN = 3950\n[LONGITUDINAL_COEFFICIENTS]\n"
                             "PCX1 = 1.45\nPDX1 = 1.05\nPKX1 = 19.5\n[LATERAL_COEFFICIENTS]\n"
                             "PCY1 = 1.415\nPDY1 = 0.9375\nPKY1 = -16.25\nPKY2 = 1.725\n"
                             "[ALIGNING_COEFFICIENTS]\nQBZ1 = 0\nQCZ1 = 1.1\nQDZ1 = 0.0925\n";

static kcs_tyre_mf *closed_tyre(void)
{
    FILE *f = fopen("closed-form-unit.tir", "w");
    CHECK(f != NULL);
    if (!f)
        return NULL;
    fputs(closed, f);
    fclose(f);
    kcs_tyre_mf *t = NULL;
    CHECK(kcs_tyre_mf_load(&t, "closed-form-unit.tir", NULL, NULL) == KCS_OK);
    remove("closed-form-unit.tir");
    return t;
}

static void test_closed_form(void)
{
    kcs_tyre_mf *t = closed_tyre();
    if (!t)
        return;
    const double Fz0 = 3950, C = 1.415, mu = 0.9375, PKY1 = -16.25, PKY2 = 1.725;
    const double loads[] = {1725.5, 3950, 6310.25};
    const double slips[] = {-0.21, -0.035, 0.0125, 0.07, 0.33};
    for (size_t i = 0; i < 3; i++) {
        const double fz = loads[i];
        const double kya = PKY1 * Fz0 * sin(2.0 * atan(fz / (PKY2 * Fz0)));
        CHECK_REL(kcs_tyre_mf_cornering_stiffness(t, fz, 0.0, NULL), fabs(kya), 1e-12);
        CHECK_REL(kcs_tyre_mf_peak_mu(t, fz), mu, 1e-12);
        CHECK_REL(kcs_tyre_mf_trail0(t, fz), 0.3075 * 0.0925 * fz / Fz0, 1e-12);
        CHECK_ABS(kcs_tyre_mf_camber_stiffness(t, fz), 0.0, 1e-12);
        const double B = kya / (C * mu * fz);
        for (size_t j = 0; j < 5; j++) {
            const double a = slips[j];
            const double fy = mu * fz * sin(C * atan(B * a));
            CHECK_REL(kcs_tyre_mf_fy(t, fz, a, 0.0), fy, 1e-12);
            double tr, mzr;
            const double mz = kcs_tyre_mf_mz(t, fz, a, 0.0, &tr, &mzr);
            CHECK_REL(tr, 0.3075 * 0.0925 * fz / Fz0 * cos(a), 1e-12);
            CHECK_ABS(mzr, 0.0, 1e-12);
            CHECK_REL(mz, -tr * fy, 1e-12);
        }
    }
    kcs_tyre_mf_free(t);
}

static void test_symmetry(void)
{
    kcs_tyre_mf *t = closed_tyre();
    if (!t)
        return;
    for (double a = 0.01; a < 0.3; a += 0.0725) {
        CHECK_REL(kcs_tyre_mf_fy(t, 4321.0, -a, 0.0), -kcs_tyre_mf_fy(t, 4321.0, a, 0.0), 1e-14);
        CHECK_REL(kcs_tyre_mf_mz(t, 4321.0, -a, 0.0, NULL, NULL),
                  -kcs_tyre_mf_mz(t, 4321.0, a, 0.0, NULL, NULL), 1e-14);
    }
    /* The weights are 1 without the other slip, by their definition (4.E51, 4.E59). */
    CHECK_REL(kcs_tyre_mf_gxa(t, 3000.0, 0.0, 0.07, 0.0), 1.0, 1e-15);
    CHECK_REL(kcs_tyre_mf_gyk(t, 3000.0, 0.05, 0.0, 0.0), 1.0, 1e-15);
    kcs_tyre_mf_free(t);
}

static void test_api(void)
{
    char *p = source_path("data/205-55R16-mf61.tir");
    kcs_tyre_mf *t = NULL;
    kcs_diag_list d, w;
    kcs_diag_init(&d);
    kcs_diag_init(&w);
    CHECK(p && kcs_tyre_mf_load(&t, p, &d, &w) == KCS_OK);
    CHECK(d.count == 0 && w.count == 0);
    kcs_diag_dispose(&d);
    kcs_diag_dispose(&w);
    free(p);
    if (!t)
        return;
    CHECK(kcs_tyre_mf_version(t) == KCS_MF_61);
    CHECK(kcs_tyre_mf_fittyp(t) == 61);
    CHECK_STR(kcs_tyre_mf_side(t), "SYMMETRIC");
    CHECK_REL(kcs_tyre_mf_nominal_load(t), 4000.0, 1e-15);
    CHECK_REL(kcs_tyre_mf_unloaded_radius(t), 0.316, 1e-15);
    CHECK_REL(kcs_tyre_mf_pressure(t), 230000.0, 1e-15);
    kcs_tyre_mf *c = kcs_tyre_mf_copy(t);
    CHECK(c != NULL);
    if (c)
        CHECK(kcs_tyre_mf_fy(c, 3456.0, 0.04, 0.01) == kcs_tyre_mf_fy(t, 3456.0, 0.04, 0.01));
    kcs_tyre_mf_free(c);
    kcs_tyre_mf_free(t);
    kcs_tyre_mf_free(NULL);
    /* A missing file: KCS_EIO, no tyre, one located finding; NULL lists are allowed. */
    t = (kcs_tyre_mf *)&d;
    CHECK(kcs_tyre_mf_load(&t, "no-such-file.tir", &d, NULL) == KCS_EIO);
    CHECK(t == NULL && d.count == 1 && d.items[0].code == KCS_EIO);
    kcs_diag_dispose(&d);
    CHECK(kcs_tyre_mf_load(&t, "no-such-file.tir", NULL, NULL) == KCS_EIO);
    p = source_path("tests/data/bad-tir/missing-mandatory.tir");
    CHECK(p && kcs_tyre_mf_load(&t, p, NULL, NULL) == KCS_ESCHEMA && t == NULL);
    free(p);
}

static void test_design(void)
{
    LOAD_OR_RETURN(d, v, "tests/data/tyre/sedan-mf.yaml");
    CHECK(kcs_design_tyre_mf(d, 0) != NULL && kcs_design_tyre_mf(d, 1) != NULL);
    CHECK_STR(kcs_design_tyre_file(d, 1), "../../../data/205-55R16-mf52.tir");
    CHECK(kcs_tyre_mf_version(kcs_design_tyre_mf(d, 1)) == KCS_MF_52);
    CHECK(v->front.stiffness_model == KCS_STIFFNESS_COEFF && v->front.magic_formula.enabled);
    /* Peak friction at the file's nominal load is PDY1 (x the 6.1 pressure factor, 1 here). */
    CHECK_REL(v->rear.magic_formula.peak_friction, 1.02, 1e-12);
    CHECK_REL(v->rear.magic_formula.friction_load_sensitivity, -0.12 / 1.02, 1e-12);
    CHECK_REL(v->rear.magic_formula.shape, 1.32, 1e-12);
    kcs_design_free(d);
    LOAD_OR_RETURN(e, u, "designs/sedan.yaml");
    CHECK(kcs_design_tyre_mf(e, 0) == NULL && kcs_design_tyre_file(e, 1) == NULL && u);
    kcs_design_free(e);
}

/* kcs_tyre_mf_kappa_of_fx() against the pure Fx0 it inverts, and the combined-slip
 * cornering stiffness against a central difference of Gyk Fy0 written here (Pacejka
 * (4.E58): Fy = Gyk Fy0 + SVyk; SVyk carries cos(atan(RVY4 alpha)), flat at alpha = 0). */
static void test_combined_slip(void)
{
    char *p = source_path("data/205-55R16-mf61.tir");
    kcs_tyre_mf *t = NULL;
    CHECK(p && kcs_tyre_mf_load(&t, p, NULL, NULL) == KCS_OK);
    free(p);
    if (!t)
        return;
    const double loads[] = {2800.0, 4000.0, 5300.0};
    const double shares[] = {-0.6, -0.25, -0.02, 0.03, 0.3, 0.7};
    for (size_t i = 0; i < 3; i++) {
        const double fz = loads[i], mux = kcs_tyre_mf_peak_mu_x(t, fz);
        for (size_t j = 0; j < 6; j++) {
            const double fx = shares[j] * mux * fz;
            double kappa = NAN;
            CHECK(kcs_tyre_mf_kappa_of_fx(t, fz, fx, 0.0, &kappa) == 0);
            CHECK_ABS(kcs_tyre_mf_fx(t, fz, kappa, 0.0), fx, 1e-9 * fz);
            /* on the rising branch: Fx0 still increases there */
            const double h = 1e-6;
            CHECK(kcs_tyre_mf_fx(t, fz, kappa + h, 0.0) > kcs_tyre_mf_fx(t, fz, kappa - h, 0.0));
            CHECK(fabs(kappa) < 0.2);
            double pure = NAN;
            const double comb = kcs_tyre_mf_combined_slope(t, fz, kappa, &pure);
            const double a = 1e-5;
            const double fd = (kcs_tyre_mf_gyk(t, fz, a, kappa, 0.0) * kcs_tyre_mf_fy(t, fz, a, 0.0) -
                               kcs_tyre_mf_gyk(t, fz, -a, kappa, 0.0) * kcs_tyre_mf_fy(t, fz, -a, 0.0)) /
                              (2.0 * a);
            const double fd0 = (kcs_tyre_mf_fy(t, fz, a, 0.0) - kcs_tyre_mf_fy(t, fz, -a, 0.0)) / (2.0 * a);
            CHECK_REL(comb, fabs(fd), 1e-7);
            CHECK_REL(pure, fabs(fd0), 1e-7);
            /* the pure slope at alpha = 0 is within 1 % of |Kya| (the shifts SHy, SVy) */
            CHECK_REL(pure, kcs_tyre_mf_cornering_stiffness(t, fz, 0.0, NULL), 1e-2);
            if (fabs(shares[j]) >= 0.25) /* a real longitudinal force costs stiffness */
                CHECK(comb < pure);
        }
        /* Gyk(kappa = 0) = 1 at every alpha: the combined slope is the pure one */
        double pure = NAN;
        const double c0 = kcs_tyre_mf_combined_slope(t, fz, 0.0, &pure);
        CHECK_REL(c0, pure, 1e-14);
        /* beyond the peak Dx + SVx (SVx is about 1 % of Dx in this file) */
        double kappa = 0.0;
        CHECK(kcs_tyre_mf_kappa_of_fx(t, fz, 1.05 * mux * fz, 0.0, &kappa) == -1);
        CHECK(kcs_tyre_mf_kappa_of_fx(t, fz, -1.05 * mux * fz, 0.0, &kappa) == -1);
    }
    kcs_tyre_mf_free(t);
}

static const kcst_case cases[] = {
    {"closed form: Fy = D sin(C atan(B alpha)), Kya, mu, trail = Dt cos(alpha)", test_closed_form},
    {"odd in slip with no shifts; combined weights 1 at zero slip", test_symmetry},
    {"load, accessors, copy, free; missing and bad files", test_api},
    {"a design's property files: accessors and the model's saturating curve", test_design},
    {"kappa of Fx0; combined-slip cornering stiffness against a finite difference",
     test_combined_slip},
    {NULL, NULL},
};

int main(void)
{
    gsl_set_error_handler_off();
    return kcst_run(cases);
}

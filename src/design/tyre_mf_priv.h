/* SPDX-License-Identifier: MIT */
/* kcsteer internal: the .tir key table and the tyre object (tir.c reads, tyre_mf.c evaluates). */
#ifndef KCS_TYRE_MF_PRIV_H
#define KCS_TYRE_MF_PRIV_H

#include <kcsteer/tyre_mf.h>

/** The sections kcsteer reads keys from; S_OTHER: a known section it skips. */
typedef enum tir_section {
    S_NONE, S_UNITS, S_MODEL, S_DIMENSION, S_OPERATING, S_VERTICAL, S_SCALING,
    S_LONGITUDINAL, S_LATERAL, S_ALIGNING, S_OTHER,
} tir_section;

/** What a key's value is: a string, a number without dimension, or a quantity in the
 *  [UNITS] of the file (converted to SI). */
typedef enum tir_dim {
    D_STRING, D_NONE, D_LENGTH, D_FORCE, D_PRESSURE, D_SPEED,
} tir_dim;

/* X(section, NAME, default, dimension, mandatory): every key kcsteer knows in the sections
 * it reads (docs/tyre-mf.md). Scaling factors default to 1, coefficients to 0, PKY4 to 2
 * (MF 6.1, the MF 5.2 value). */
#define KCS_TIR_KEYS \
    X(S_UNITS, LENGTH, 0.0, D_STRING, 0) \
    X(S_UNITS, FORCE, 0.0, D_STRING, 0) \
    X(S_UNITS, ANGLE, 0.0, D_STRING, 0) \
    X(S_UNITS, MASS, 0.0, D_STRING, 0) \
    X(S_UNITS, TIME, 0.0, D_STRING, 0) \
    X(S_MODEL, FE_METHOD, 0.0, D_STRING, 0) \
    X(S_MODEL, FITTYP, 0.0, D_NONE, 0) \
    X(S_MODEL, HMAX_LOCAL, 0.0, D_NONE, 0) \
    X(S_MODEL, LONGVL, 0.0, D_SPEED, 0) \
    X(S_MODEL, MFSAFE1, 0.0, D_NONE, 0) \
    X(S_MODEL, MFSAFE2, 0.0, D_NONE, 0) \
    X(S_MODEL, MFSAFE3, 0.0, D_NONE, 0) \
    X(S_MODEL, N_TIRE_STATES, 0.0, D_NONE, 0) \
    X(S_MODEL, PROPERTY_FILE_FORMAT, 0.0, D_STRING, 0) \
    X(S_MODEL, ROAD_DIRECTION, 0.0, D_NONE, 0) \
    X(S_MODEL, ROAD_INCREMENT, 0.0, D_NONE, 0) \
    X(S_MODEL, TIME_SWITCH_INTEG, 0.0, D_NONE, 0) \
    X(S_MODEL, TYRESIDE, 0.0, D_STRING, 0) \
    X(S_MODEL, USER_SUB_ID, 0.0, D_NONE, 0) \
    X(S_MODEL, USE_MODE, 0.0, D_NONE, 0) \
    X(S_MODEL, VXLOW, 0.0, D_SPEED, 0) \
    X(S_DIMENSION, ASPECT_RATIO, 0.0, D_NONE, 0) \
    X(S_DIMENSION, RIM_RADIUS, 0.0, D_NONE, 0) \
    X(S_DIMENSION, RIM_WIDTH, 0.0, D_NONE, 0) \
    X(S_DIMENSION, UNLOADED_RADIUS, 0.0, D_LENGTH, 1) \
    X(S_DIMENSION, WIDTH, 0.0, D_NONE, 0) \
    X(S_OPERATING, INFLPRES, 0.0, D_PRESSURE, 0) \
    X(S_OPERATING, NOMPRES, 0.0, D_PRESSURE, 0) \
    X(S_VERTICAL, BOTTOM_OFFST, 0.0, D_NONE, 0) \
    X(S_VERTICAL, BOTTOM_STIFF, 0.0, D_NONE, 0) \
    X(S_VERTICAL, BREFF, 0.0, D_NONE, 0) \
    X(S_VERTICAL, DREFF, 0.0, D_NONE, 0) \
    X(S_VERTICAL, FNOMIN, 0.0, D_FORCE, 1) \
    X(S_VERTICAL, FREFF, 0.0, D_NONE, 0) \
    X(S_VERTICAL, MC_CONTOUR_A, 0.0, D_NONE, 0) \
    X(S_VERTICAL, MC_CONTOUR_B, 0.0, D_NONE, 0) \
    X(S_VERTICAL, PFZ1, 0.0, D_NONE, 0) \
    X(S_VERTICAL, Q_CAM, 0.0, D_NONE, 0) \
    X(S_VERTICAL, Q_FCX, 0.0, D_NONE, 0) \
    X(S_VERTICAL, Q_FCY, 0.0, D_NONE, 0) \
    X(S_VERTICAL, Q_FZ2, 0.0, D_NONE, 0) \
    X(S_VERTICAL, Q_RE0, 0.0, D_NONE, 0) \
    X(S_VERTICAL, Q_V1, 0.0, D_NONE, 0) \
    X(S_VERTICAL, Q_V2, 0.0, D_NONE, 0) \
    X(S_VERTICAL, VERTICAL_DAMPING, 0.0, D_NONE, 0) \
    X(S_VERTICAL, VERTICAL_STIFFNESS, 0.0, D_NONE, 0) \
    X(S_SCALING, LCX, 1.0, D_NONE, 0) \
    X(S_SCALING, LCY, 1.0, D_NONE, 0) \
    X(S_SCALING, LEX, 1.0, D_NONE, 0) \
    X(S_SCALING, LEY, 1.0, D_NONE, 0) \
    X(S_SCALING, LFZO, 1.0, D_NONE, 0) \
    X(S_SCALING, LGAX, 1.0, D_NONE, 0) \
    X(S_SCALING, LGAY, 1.0, D_NONE, 0) \
    X(S_SCALING, LGAZ, 1.0, D_NONE, 0) \
    X(S_SCALING, LGYR, 1.0, D_NONE, 0) \
    X(S_SCALING, LHX, 1.0, D_NONE, 0) \
    X(S_SCALING, LHY, 1.0, D_NONE, 0) \
    X(S_SCALING, LKX, 1.0, D_NONE, 0) \
    X(S_SCALING, LKY, 1.0, D_NONE, 0) \
    X(S_SCALING, LKYC, 1.0, D_NONE, 0) \
    X(S_SCALING, LKZC, 1.0, D_NONE, 0) \
    X(S_SCALING, LMP, 1.0, D_NONE, 0) \
    X(S_SCALING, LMUX, 1.0, D_NONE, 0) \
    X(S_SCALING, LMUY, 1.0, D_NONE, 0) \
    X(S_SCALING, LMX, 1.0, D_NONE, 0) \
    X(S_SCALING, LMY, 1.0, D_NONE, 0) \
    X(S_SCALING, LRES, 1.0, D_NONE, 0) \
    X(S_SCALING, LS, 1.0, D_NONE, 0) \
    X(S_SCALING, LSGAL, 1.0, D_NONE, 0) \
    X(S_SCALING, LSGKP, 1.0, D_NONE, 0) \
    X(S_SCALING, LTR, 1.0, D_NONE, 0) \
    X(S_SCALING, LVMX, 1.0, D_NONE, 0) \
    X(S_SCALING, LVX, 1.0, D_NONE, 0) \
    X(S_SCALING, LVY, 1.0, D_NONE, 0) \
    X(S_SCALING, LVYKA, 1.0, D_NONE, 0) \
    X(S_SCALING, LXAL, 1.0, D_NONE, 0) \
    X(S_SCALING, LYKA, 1.0, D_NONE, 0) \
    X(S_SCALING, LMUV, 0.0, D_NONE, 0) \
    X(S_SCALING, LKXC, 1.0, D_NONE, 0) \
    X(S_SCALING, LEXC, 1.0, D_NONE, 0) \
    X(S_SCALING, LEYC, 1.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PCX1, 0.0, D_NONE, 1) \
    X(S_LONGITUDINAL, PDX1, 0.0, D_NONE, 1) \
    X(S_LONGITUDINAL, PDX2, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PDX3, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PEX1, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PEX2, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PEX3, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PEX4, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PHX1, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PHX2, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PKX1, 0.0, D_NONE, 1) \
    X(S_LONGITUDINAL, PKX2, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PKX3, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PPX1, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PPX2, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PPX3, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PPX4, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PTX1, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PTX2, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PTX3, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PVX1, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, PVX2, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, RBX1, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, RBX2, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, RBX3, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, RCX1, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, REX1, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, REX2, 0.0, D_NONE, 0) \
    X(S_LONGITUDINAL, RHX1, 0.0, D_NONE, 0) \
    X(S_LATERAL, PCY1, 0.0, D_NONE, 1) \
    X(S_LATERAL, PDY1, 0.0, D_NONE, 1) \
    X(S_LATERAL, PDY2, 0.0, D_NONE, 0) \
    X(S_LATERAL, PDY3, 0.0, D_NONE, 0) \
    X(S_LATERAL, PEY1, 0.0, D_NONE, 0) \
    X(S_LATERAL, PEY2, 0.0, D_NONE, 0) \
    X(S_LATERAL, PEY3, 0.0, D_NONE, 0) \
    X(S_LATERAL, PEY4, 0.0, D_NONE, 0) \
    X(S_LATERAL, PEY5, 0.0, D_NONE, 0) \
    X(S_LATERAL, PHY1, 0.0, D_NONE, 0) \
    X(S_LATERAL, PHY2, 0.0, D_NONE, 0) \
    X(S_LATERAL, PHY3, 0.0, D_NONE, 0) \
    X(S_LATERAL, PKY1, 0.0, D_NONE, 1) \
    X(S_LATERAL, PKY2, 0.0, D_NONE, 1) \
    X(S_LATERAL, PKY3, 0.0, D_NONE, 0) \
    X(S_LATERAL, PKY4, 2.0, D_NONE, 0) \
    X(S_LATERAL, PKY5, 0.0, D_NONE, 0) \
    X(S_LATERAL, PKY6, 0.0, D_NONE, 0) \
    X(S_LATERAL, PKY7, 0.0, D_NONE, 0) \
    X(S_LATERAL, PPY1, 0.0, D_NONE, 0) \
    X(S_LATERAL, PPY2, 0.0, D_NONE, 0) \
    X(S_LATERAL, PPY3, 0.0, D_NONE, 0) \
    X(S_LATERAL, PPY4, 0.0, D_NONE, 0) \
    X(S_LATERAL, PPY5, 0.0, D_NONE, 0) \
    X(S_LATERAL, PTY1, 0.0, D_NONE, 0) \
    X(S_LATERAL, PTY2, 0.0, D_NONE, 0) \
    X(S_LATERAL, PVY1, 0.0, D_NONE, 0) \
    X(S_LATERAL, PVY2, 0.0, D_NONE, 0) \
    X(S_LATERAL, PVY3, 0.0, D_NONE, 0) \
    X(S_LATERAL, PVY4, 0.0, D_NONE, 0) \
    X(S_LATERAL, RBY1, 0.0, D_NONE, 0) \
    X(S_LATERAL, RBY2, 0.0, D_NONE, 0) \
    X(S_LATERAL, RBY3, 0.0, D_NONE, 0) \
    X(S_LATERAL, RBY4, 0.0, D_NONE, 0) \
    X(S_LATERAL, RCY1, 0.0, D_NONE, 0) \
    X(S_LATERAL, REY1, 0.0, D_NONE, 0) \
    X(S_LATERAL, REY2, 0.0, D_NONE, 0) \
    X(S_LATERAL, RHY1, 0.0, D_NONE, 0) \
    X(S_LATERAL, RHY2, 0.0, D_NONE, 0) \
    X(S_LATERAL, RVY1, 0.0, D_NONE, 0) \
    X(S_LATERAL, RVY2, 0.0, D_NONE, 0) \
    X(S_LATERAL, RVY3, 0.0, D_NONE, 0) \
    X(S_LATERAL, RVY4, 0.0, D_NONE, 0) \
    X(S_LATERAL, RVY5, 0.0, D_NONE, 0) \
    X(S_LATERAL, RVY6, 0.0, D_NONE, 0) \
    X(S_ALIGNING, MBELT, 0.0, D_NONE, 0) \
    X(S_ALIGNING, PPZ1, 0.0, D_NONE, 0) \
    X(S_ALIGNING, PPZ2, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QBZ1, 0.0, D_NONE, 1) \
    X(S_ALIGNING, QBZ10, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QBZ2, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QBZ3, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QBZ4, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QBZ5, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QBZ6, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QBZ9, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QCZ1, 0.0, D_NONE, 1) \
    X(S_ALIGNING, QDZ1, 0.0, D_NONE, 1) \
    X(S_ALIGNING, QDZ10, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QDZ11, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QDZ2, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QDZ3, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QDZ4, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QDZ6, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QDZ7, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QDZ8, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QDZ9, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QEZ1, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QEZ2, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QEZ3, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QEZ4, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QEZ5, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QHZ1, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QHZ2, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QHZ3, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QHZ4, 0.0, D_NONE, 0) \
    X(S_ALIGNING, QTZ1, 0.0, D_NONE, 0) \
    X(S_ALIGNING, SSZ1, 0.0, D_NONE, 0) \
    X(S_ALIGNING, SSZ2, 0.0, D_NONE, 0) \
    X(S_ALIGNING, SSZ3, 0.0, D_NONE, 0) \
    X(S_ALIGNING, SSZ4, 0.0, D_NONE, 0)

typedef enum tir_key {
#define X(s, n, d, k, m) K_##n,
    KCS_TIR_KEYS
#undef X
    K_COUNT
} tir_key;

struct kcs_tyre_mf {
    kcs_mf_version version;
    int fittyp;                 ///< as given; 0 when absent
    char side[24];              ///< TYRESIDE, upper case
    char format[24];            ///< PROPERTY_FILE_FORMAT, upper case
    double p[K_COUNT];          ///< every key's value in SI (strings: 0)
    unsigned char given[K_COUNT];
};

#endif

/* SPDX-License-Identifier: MIT */
/* kcsteer internal: the design object, the schema table and its side table of locations. */
#ifndef KCS_DESIGN_PRIV_H
#define KCS_DESIGN_PRIV_H

#include <stddef.h>

#include <kcsteer/design.h>

typedef enum schema_kind {
    SK_MAP,        ///< a mapping of known keys
    SK_NUMBER,     ///< a quantity in `unit`, stored as double at `offset`
    SK_STIFFNESS,  ///< cornering stiffness: N/rad value, 1/rad coefficient, or {c1, c2}
    SK_CAMBER,     ///< camber stiffness: N/rad value or 1/rad coefficient
    SK_LIST_X,     ///< list of quantities -> the x column of the kcs_curve at `offset`
    SK_LIST_Y,     ///< list of quantities -> the y column of the kcs_curve at `offset`
    SK_BOOL,       ///< true/false, stored as int at `offset`
    SK_STRING,     ///< name/description, kept in the design
} schema_kind;

typedef struct schema_node {
    const char *path;
    schema_kind kind;
    const char *unit;      ///< default unit of a bare number ("" = dimensionless)
    const char *si_unit;
    size_t offset;         ///< into kcs_vehicle
    double lo, hi;         ///< valid range (SK_NUMBER)
    unsigned char lo_open, hi_open;
    unsigned char required;
    const char *range_text;
    const char *default_text;
    const char *doc;
} schema_node;

extern const schema_node kcs_schema[];
extern const size_t kcs_schema_count;

/** Index of the schema node with @p path, or (size_t)-1. */
size_t kcs_schema__find(const char *path, size_t len);

struct kcs_design {
    char *path;
    char *name;
    char *description;
    kcs_vehicle v;
    kcs_srcloc loc[128];       ///< per schema node: where its value was (line 0 = absent)
    kcs_srcloc key_loc[128];   ///< per schema node: where its key was
    unsigned char rejected[128]; ///< per schema node: given but rejected (no cascade of rules)
    size_t curve_nx, curve_ny; ///< lengths of the valve-curve lists as given
    double wheelbase_m;        ///< as given; 0 = absent (a + b is authoritative)
    kcs_srcloc root_loc;       ///< the top-level mapping
};

/** Largest design file accepted, in bytes. */
size_t kcs_design__max_bytes(void);

/** Walk the YAML in @p buf into @p d (design_yaml.c); schema findings go to @p diags. */
int kcs_design__load_yaml(kcs_design *d, const char *buf, size_t len, kcs_diag_list *diags);

/** Defaults of an empty model (the "not given" markers). */
void kcs_vehicle__defaults(kcs_vehicle *v);

/**
 * Range and cross-field checks; locations from @p d when non-NULL.
 */
int kcs_design__validate(const kcs_vehicle *v, const struct kcs_design *d, kcs_diag_list *diags);

#endif

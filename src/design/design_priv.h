/* SPDX-License-Identifier: MIT */
/* kcsteer internal: the design object, the schema table and its side table of locations. */
#ifndef KCS_DESIGN_PRIV_H
#define KCS_DESIGN_PRIV_H

#include <stddef.h>

#include <kcsteer/design.h>
#include <kcsteer/tyre_mf.h>
#include <kcsteer/kcdata.h>

typedef enum schema_kind {
    SK_MAP,        ///< a mapping of known keys
    SK_NUMBER,     ///< a quantity in `unit`, stored as double at `offset`
    SK_STIFFNESS,  ///< cornering stiffness: N/rad value, 1/rad coefficient, or {c1, c2}
    SK_CAMBER,     ///< camber stiffness: N/rad value or 1/rad coefficient
    SK_LIST_X,     ///< list of quantities -> the x column of the kcs_curve at `offset`
    SK_LIST_Y,     ///< list of quantities -> the y column of the kcs_curve at `offset`
    SK_TABLE,      ///< a K&C gradient (number at `offset`) or a table mapping of two lists
    SK_SEQ,        ///< a list of mappings: the speed-indexed valve curves
    SK_BOOL,       ///< true/false, stored as int at `offset`
    SK_STRING,     ///< name/description, kept in the design
} schema_kind;

/** Upper bound on the schema size (checked by a static assertion in design_schema.c). */
#define KCS_SCHEMA_MAX 192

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
    kcs_srcloc loc[KCS_SCHEMA_MAX];     ///< per schema node: where its value was (line 0 = absent)
    kcs_srcloc key_loc[KCS_SCHEMA_MAX]; ///< per schema node: where its key was
    unsigned char rejected[KCS_SCHEMA_MAX]; ///< per schema node: given but rejected
    size_t list_n[KCS_SCHEMA_MAX];      ///< per list node: points given
    /* Per item of steering.valve_curves: where each list was, its length, rejection. */
    size_t items;                       ///< items given
    kcs_srcloc item_loc[KCS_VALVE_FAMILY_MAX];
    kcs_srcloc item_x_loc[KCS_VALVE_FAMILY_MAX], item_y_loc[KCS_VALVE_FAMILY_MAX];
    size_t item_nx[KCS_VALVE_FAMILY_MAX], item_ny[KCS_VALVE_FAMILY_MAX];
    unsigned char item_bad[KCS_VALVE_FAMILY_MAX];  ///< an item with a rejected value
    unsigned char item_angle[KCS_VALVE_FAMILY_MAX]; ///< the item's x is a valve angle
    double wheelbase_m;        ///< as given; 0 = absent (a + b is authoritative)
    kcs_srcloc root_loc;       ///< the top-level mapping
    char *tyre_file[2];        ///< front, rear tyre.property_file as written; NULL = none
    char *tyre_path[2];        ///< the same, resolved against the design's folder
    kcs_tyre_mf *tyre_mf[2];   ///< the files read (design_tyre.c)
    kcs_diag_list *tyre_warn;  ///< their warnings (unknown sections, keys); NULL = none
    size_t kc_src_n;           ///< K&C values taken from rig files ({from: ...})
    kcs_kc_source kc_src[12];
};

/** A K&C value given as {from: FILE, test:, channel:, window:}; NULL = not given. */
typedef struct kcs_kc_ref {
    const char *from, *test, *channel, *window, *as; /* as: "gradient" (NULL) or "table" */
    kcs_srcloc at, from_at, test_at, channel_at, window_at, as_at;
} kcs_kc_ref;

/**
 * Read the rig file of @p ref (relative to the design), fit it and store the value of
 * schema node @p idx in *@p value (SI) and its provenance in @p d (design_kc.c). Findings go
 * to @p diags, located in the design or, for a problem of the data, in the rig file.
 */
int kcs_design__kc_resolve(kcs_design *d, size_t idx, const kcs_kc_ref *ref, double *value,
                           kcs_diag_list *diags);

/** Largest design file accepted, in bytes. */
size_t kcs_design__max_bytes(void);

/** Walk the YAML in @p buf into @p d (design_yaml.c); schema findings go to @p diags. */
int kcs_design__load_yaml(kcs_design *d, const char *buf, size_t len, kcs_diag_list *diags);

/**
 * Read each axle's tyre.property_file (relative to the design file) and set the axle's
 * tyre model from it at the static wheel load (design_tyre.c); problems go to @p diags
 * at the property_file key.
 */
void kcs_design__tyre_files(kcs_design *d, kcs_diag_list *diags);

/** Whether axle @p i (0 front, 1 rear) of @p v still has what @p d's property file set,
 *  so that writing the file (not its values) gives the identical model. */
int kcs_design__tyre_kept(const kcs_design *d, const kcs_vehicle *v, int i);

/**
 * Axle @p i's property_file text for a design written to @p target (NULL: a stream):
 * as given when absolute or when the target is in the design's folder; else relative to
 * the target's folder; absolute for a stream or a device (docs/design-format.md).
 * malloc'd; NULL when out of memory.
 */
char *kcs_design__tyre_file_text(const kcs_design *d, int i, const char *target);
/* The text of the relative path @p given of @p design_file for a file written to @p target:
 * relative to the target's folder (kept as given when the folders are the same; absolute
 * when the file is gone); an absolute path, or no target, as given. NULL: out of memory. */
char *kcs_design__rebased_path(const char *given, const char *design_file, const char *target);

/** Defaults of an empty model (the "not given" markers). */
void kcs_vehicle__defaults(kcs_vehicle *v);

/**
 * Range and cross-field checks; locations from @p d when non-NULL.
 */
int kcs_design__validate(const kcs_vehicle *v, const struct kcs_design *d, kcs_diag_list *diags);

/** design_valve.c: a valve-curve parameter field (kcs_vehicle_valve_field()). */
double kcs_design__valve_get(const kcs_vehicle *v, const kcs_field_ref *f);
void kcs_design__valve_set(kcs_vehicle *v, const kcs_field_ref *f, double si);

#endif

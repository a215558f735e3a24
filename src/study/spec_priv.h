/* SPDX-License-Identifier: MIT */
/*
 * kcsteer internal: the spec loader's state and helpers, shared by its three files:
 * spec_yaml.c (the document, the base design, the entry points), spec_free.c (the free
 * parameters) and spec_targets.c (the targets).
 */
#ifndef KCS_SPEC_PRIV_H
#define KCS_SPEC_PRIV_H

#include <math.h>
#include <stddef.h>

#include <yaml.h>

#include <kcsteer/spec.h>

#include "../base/base.h"
#include "../base/yaml_doc.h"

#define NO_LIMIT HUGE_VAL

typedef struct spec_loader {
    kcs_spec *s;
    yaml_document_t *doc;
    kcs_diag_list *diags;      ///< the spec's findings
    kcs_diag_list *design;     ///< the base design's findings, placed after `intro`
    kcs_srcloc intro;          ///< where the finding that introduces them is (line 0: none)
    size_t free_seen;          ///< entries of `free` met so far
    int relief[KCS_SPEC_MAX_FREE];        ///< freed valve curves that need a relief constraint
    kcs_srcloc relief_at[KCS_SPEC_MAX_FREE];
    size_t n_relief;
    const char *buf;
    size_t len;
} spec_loader;

static inline kcs_srcloc mark_loc(const spec_loader *ld, yaml_mark_t m)
{
    return kcs_yaml__loc(ld->s->path, m);
}

#define REPORT(ld, code, where, ...) kcs_diag_add((ld)->diags, (code), (where), __VA_ARGS__)

/* A value that starts before its key is an alias of an anchor defined earlier: libyaml's
 * document API keeps only the anchor's position, so findings about it go to the key, with
 * a note at the anchor. */
static inline int aliased(const yaml_node_t *key, const yaml_node_t *val)
{
    return val->start_mark.index < key->start_mark.index;
}

static inline kcs_srcloc value_loc(const spec_loader *ld, const yaml_node_t *key, const yaml_node_t *val)
{
    return mark_loc(ld, aliased(key, val) ? key->start_mark : val->start_mark);
}

#define REPORT_VALUE(ld, code, key, val, ...)                                                      \
    do {                                                                                           \
        size_t n_before_ = (ld)->diags->count;                                                     \
        REPORT(ld, code, value_loc(ld, key, val), __VA_ARGS__);                                    \
        if (aliased(key, val) && (ld)->diags->count > n_before_)                                   \
            kcs_diag_note((ld)->diags, \
                           mark_loc(ld, (val)->start_mark), "the value is the anchor defined here"); \
    } while (0)

/* The helpers of spec_yaml.c. */

/** A text value (`name`, `design`, `metric`, `objective`); NULL when rejected (reported). */
char *kcs_spec__get_text(spec_loader *ld, const char *label, const yaml_node_t *key,
                         const yaml_node_t *val);
/** A quantity in SI with the dimension of @p unit ("" or NULL: dimensionless); *text_out
 *  gets the text as written (caller frees). Returns KCS_OK or the reported code. */
int kcs_spec__get_quantity(spec_loader *ld, const char *label, const yaml_node_t *key,
                           const yaml_node_t *val, const char *unit, double *si, char **text_out);
/** SI value of one @p unit ("" = 1). */
double kcs_spec__unit_scale(const char *unit);
/** The unit part of a quantity's text ("km/h" of "70 km/h"), copied to @p buf; "" when the
 *  number is bare or the unit does not fit. */
void kcs_spec__written_unit(char *buf, size_t size, const char *text);
/** Called for each first occurrence of a text key of a mapping. */
typedef void (*pair_fn)(spec_loader *ld, const char *k, const yaml_node_t *key,
                        const yaml_node_t *val, void *payload);
/** Iterate a mapping's pairs, reporting non-scalar keys and duplicates (with a note at the
 *  first). Calls @p fn for each first occurrence of a text key. */
void kcs_spec__walk_pairs(spec_loader *ld, const char *where, const yaml_node_t *map, pair_fn fn,
                          void *payload);
/** Report an unknown key; returns the index of the suggested key (which is then not also
 *  reported missing), or -1. */
int kcs_spec__unknown_key(spec_loader *ld, const char *k, const yaml_node_t *key,
                          const char *where, const char *const *choices);
/** The index i of @p k in the NULL-ended @p choices, its pair kept in keys[i] and vals[i];
 *  else -1, @p k reported as an unknown key in @p where, and the suggested key, if any,
 *  marked in @p suggested (may be NULL). */
int kcs_spec__key_index(spec_loader *ld, const char *k, const yaml_node_t *key,
                        const yaml_node_t *val, const char *where, const char *const *choices,
                        int *suggested, const yaml_node_t *keys[], const yaml_node_t *vals[]);

/** spec_free.c: one entry `PATH: {min, max[, typical]}` of `free` (a pair_fn). */
void kcs_spec__free_pair(spec_loader *ld, const char *k, const yaml_node_t *key,
                         const yaml_node_t *val, void *payload);
/** spec_valve.c: an entry of `free` that frees a valve curve through a shape; 0 when
 *  @p k is not such an entry (the field rules then take it). */
int kcs_spec__valve_pair(spec_loader *ld, const char *k, const yaml_node_t *key,
                         const yaml_node_t *val);
/** spec_valve.c: the relief constraints of the freed valve curves, after the targets. */
void kcs_spec__valve_relief(spec_loader *ld);
/** spec_front.c: `front: {metrics: [A, B], points: N}`, after the targets. */
void kcs_spec__load_front(spec_loader *ld, const yaml_node_t *key, const yaml_node_t *val);
/** spec_targets.c: item @p k of `targets`. */
void kcs_spec__load_target(spec_loader *ld, size_t k, const yaml_node_t *item);

#endif

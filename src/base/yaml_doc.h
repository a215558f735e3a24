/* SPDX-License-Identifier: MIT */
/*
 * kcsteer internal: the base layer's libyaml front end, shared by the design and spec loaders
 * (design_yaml.c, spec_yaml.c): a guarded parse into a document, syntax errors as located
 * findings, and the node and location helpers. With those two, the only files that
 * include <yaml.h>.
 */
#ifndef KCS_YAML_DOC_H
#define KCS_YAML_DOC_H

#include <stddef.h>

#include <yaml.h>

#include <kcsteer/error.h>

/** One YAML input and how it is guarded. */
typedef struct kcs_yaml_src {
    const char *path;    ///< for locations (borrowed for the call; the findings copy it)
    const char *buf;     ///< the whole file
    size_t len;
    kcs_diag_list *diags;
    const char *what;    ///< "design" or "spec", in messages ("not a design")
    const char *expect;  ///< what the root must be: "a mapping with 'design', ..."
    int max_depth;       ///< deepest nesting of mappings and lists accepted
    int max_anchors;     ///< most anchors accepted
    int report_stop;     ///< 1: an interrupted parse is also a finding "interrupted"
    int empty_is_nothing; ///< kcs_yaml__node_kind() of the root
} kcs_yaml_src;

/** The location (1-based) of a libyaml mark (0-based). */
static inline kcs_srcloc kcs_yaml__loc(const char *path, yaml_mark_t m)
{
    return (kcs_srcloc){path, m.line + 1, m.column + 1};
}

/** "a mapping", "a list", "a plain scalar", "a quoted string"; an empty plain scalar is
 *  "nothing" when @p empty_is_nothing. */
const char *kcs_yaml__node_kind(const yaml_node_t *n, int empty_is_nothing);

/** A NUL-terminated copy of a scalar's value (malloc; NULL when out of memory); *has_nul
 *  is 1 when the value holds a NUL byte (a "\0" escape). */
char *kcs_yaml__scalar_text(const yaml_node_t *n, int *has_nul);

/** 1 when the mapping @p map of @p doc has the scalar key @p name. */
int kcs_yaml__has_key(yaml_document_t *doc, const yaml_node_t *map, const char *name);

/** One pair of a mapping: its nodes and its key's text. */
typedef struct kcs_yaml_pair {
    const yaml_node_t *key, *val;
    char *text;          ///< the key's text (malloc: the caller frees it)
    int has_nul;         ///< the key holds a NUL byte (a "\0" escape)
} kcs_yaml_pair;

/**
 * Read pair @p p of a mapping of @p doc into @p out. A key that is not a scalar ("expected
 * a key name, got ...", in kcs_yaml__node_kind()'s words with @p empty_is_nothing) and out
 * of memory are reported to @p diags, located in @p path.
 *
 * @return 1: use the pair (and free out->text); 0: skip it, nothing reported (a node is
 *         missing); KCS_ESCHEMA: skip it, reported; KCS_ENOMEM: reported, stop the walk
 */
int kcs_yaml__pair(kcs_yaml_pair *out, yaml_document_t *doc, const yaml_node_pair_t *p,
                   const char *path, int empty_is_nothing, kcs_diag_list *diags);

/**
 * Parse @p src into @p doc, whose root is then a mapping: KCS_OK, and the caller deletes
 * @p doc (yaml_document_delete). Else the status, with the findings in src->diags and
 * nothing to delete: a syntax error (libyaml's, located), nesting deeper than max_depth or
 * more than max_anchors (refused by a pass over the events before composing: libyaml's
 * composer is quadratic in both), an empty file, a second document, a root that is not a
 * mapping; KCS_EINTR when the stop flag was set (the input is refused in 16 kB pieces
 * once it is).
 */
int kcs_yaml__load_mapping(yaml_document_t *doc, const kcs_yaml_src *src);

#endif

/* SPDX-License-Identifier: MIT */
/*
 * kcsteer: a spec's `front:` (docs/spec-format.md "Trade-off front"): the two targets whose
 * trade-off front a spec report draws, and its points.
 *
 *   front: {metrics: [parking_effort_Nm, "targets[0]"], points: 20}
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/spec.h>
#include <kcsteer/target_front.h>

#include "spec_priv.h"

static const char *const front_keys[] = {"metrics", "points", NULL};

typedef struct front_state {
    const yaml_node_t *key[2], *val[2];
    int suggested[2];
} front_state;

static void front_key(spec_loader *ld, const char *k, const yaml_node_t *key, const yaml_node_t *val,
                      void *payload)
{
    front_state *f = payload;
    kcs_spec__key_index(ld, k, key, val, "front", front_keys, f->suggested, f->key, f->val);
}

void kcs_spec__load_front(spec_loader *ld, const yaml_node_t *key, const yaml_node_t *val)
{
    kcs_spec *s = ld->s;
    if (val->type != YAML_MAPPING_NODE) {
        REPORT_VALUE(ld, KCS_ESCHEMA, key, val, "front: expected a mapping {metrics, points}, got %s",
                     kcs_yaml__node_kind(val, 1));
        return;
    }
    front_state f = {0};
    kcs_spec__walk_pairs(ld, "front", val, front_key, &f);
    if (!f.key[0] && !f.suggested[0]) {
        REPORT(ld, KCS_ESCHEMA, mark_loc(ld, val->start_mark), "missing required key 'metrics' in 'front'");
        return;
    }
    if (!f.key[0])
        return;
    const yaml_node_t *m = f.val[0];
    if (m->type != YAML_SEQUENCE_NODE || m->data.sequence.items.top - m->data.sequence.items.start != 2) {
        REPORT_VALUE(ld, KCS_ESCHEMA, f.key[0], m, "front.metrics: expected a list of two metrics, got %s",
                     kcs_yaml__node_kind(m, 1));
        return;
    }
    size_t idx[2];
    int ok = 1;
    for (int i = 0; i < 2; i++) {
        const yaml_node_t *item = yaml_document_get_node(ld->doc, m->data.sequence.items.start[i]);
        char *name = item ? kcs_spec__get_text(ld, "front.metrics", item, item) : NULL;
        kcs_error e;
        if (!name) {
            ok = 0;
        } else if (s->n_targets && kcs_target_front_find(&idx[i], s, name, &e) != KCS_OK) {
            REPORT_VALUE(ld, KCS_ESCHEMA, item, item, "front.metrics[%d]: %s", i, e.message);
            ok = 0;
        }
        free(name);
    }
    if (ok && idx[0] == idx[1]) {
        REPORT_VALUE(ld, KCS_ESCHEMA, f.key[0], m, "front.metrics: the two metrics name the same target");
        ok = 0;
    }
    double points = 20.0;
    char *text = NULL;
    if (f.key[1]) {
        if (kcs_spec__get_quantity(ld, "front.points", f.key[1], f.val[1], "", &points, &text))
            ok = 0;
        else if (!(points >= 2.0 && points <= KCS_FRONT_MAX_POINTS) || points != (double)(size_t)points) {
            REPORT_VALUE(ld, KCS_ERANGE, f.key[1], f.val[1], "front.points must be a whole number from 2 "
                         "to %d (got %s)", KCS_FRONT_MAX_POINTS, text);
            ok = 0;
        }
        free(text);
    }
    if (!ok || !s->n_targets)
        return;
    s->front_points = (size_t)points;
    s->front_target[0] = idx[0];
    s->front_target[1] = idx[1];
}

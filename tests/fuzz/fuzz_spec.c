/* SPDX-License-Identifier: MIT */
/* kcsteer fuzz target: arbitrary bytes through the target-spec loader (kcs_spec_parse). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/spec.h>

#define FUZZ_TARGET "fuzz_spec"
#include "fuzz.h"

/* Inside specs/ of the source tree, so `design: ../designs/sedan.yaml` in an input loads. */
#define NAME SOURCE_ROOT "/specs/fuzz-spec.yaml"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    kcs_diag_list *diags = malloc(sizeof *diags);
    if (!diags)
        return 0;
    kcs_diag_init(diags);
    kcs_spec *s = NULL;
    int rc = kcs_spec_parse(&s, (const char *)data, size, NAME, diags);
    require_load(rc, s, diags);
    if (rc == KCS_OK) {
        require(s->base != NULL, "success returns a spec with its design");
        require(s->n_free >= 1 && s->n_free <= KCS_SPEC_MAX_FREE, "free parameter count");
        require(s->n_targets >= 1 && s->n_targets <= KCS_SPEC_MAX_TARGETS, "target count");
        for (size_t i = 0; i < s->n_free; i++)
            require(s->free[i].lower < s->free[i].upper && s->free[i].lower <= s->free[i].base &&
                        s->free[i].base <= s->free[i].upper,
                    "bounds ordered around the base value");
        for (size_t j = 0; j < s->n_targets; j++)
            require(s->targets[j].metric != NULL && s->targets[j].min <= s->targets[j].max,
                    "a target has a metric and an ordered range");
    }
    for (size_t i = 0; i < diags->count; i++) {
        char buf[1024];
        const kcs_error *e = &diags->items[i];
        require(kcs_error_format(e, buf, sizeof buf) >= 0, "kcs_error_format");
        require(e->message[0] != '\0', "a finding has a message");
        require(e->where.file != NULL, "a finding names its file");
    }
    kcs_spec_free(s);
    kcs_diag_dispose(diags);
    free(diags);
    return 0;
}

/* SPDX-License-Identifier: MIT */
/* kcsteer fuzz target: arbitrary bytes through the YAML design loader (kcs_design_parse). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/design.h>
#include <kcsteer/roll.h>

#define FUZZ_TARGET "fuzz_design"
#include "fuzz.h"

#define NAME "fuzz.yaml"

/* A broken invariant is a crash, so that libFuzzer keeps the input. */
static void format_finding(const kcs_error *e)
{
    char buf[1024], tiny[8];
    int n = kcs_error_format(e, buf, sizeof buf);
    require(n >= 0, "kcs_error_format returns a length");
    require((size_t)n >= sizeof buf || strlen(buf) == (size_t)n, "formatted length");
    require(kcs_error_format(e, tiny, sizeof tiny) == n, "the length does not depend on the buffer");
    require(strlen(tiny) < sizeof tiny, "a short buffer is NUL-terminated");
    require(kcs_error_format(e, NULL, 0) == n, "size 0 only measures");
    require(e->message[0] != '\0', "a finding has a message");
    require(memchr(e->message, '\0', sizeof e->message) != NULL, "message is NUL-terminated");
    require(memchr(e->note, '\0', sizeof e->note) != NULL, "note is NUL-terminated");
    /* Every finding of a load names the input: `fuzz.yaml:L:C: error:` or `fuzz.yaml: error:`. */
    require(strncmp(buf, NAME ":", strlen(NAME ":")) == 0, "a finding names the file");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    kcs_diag_list *diags = malloc(sizeof *diags);
    if (!diags)
        return 0;
    kcs_diag_init(diags);
    kcs_design *d = NULL;
    int rc = kcs_design_parse(&d, (const char *)data, size, NAME, diags);
    require_load(rc, d, diags);
    if (rc == KCS_OK) {
        const kcs_vehicle *v = kcs_design_vehicle(d);
        require(kcs_vehicle_validate(v, NULL) == KCS_OK, "a loaded design validates");
        require(kcs_design_name(d) != NULL, "a design has a name");
        require(strcmp(kcs_design_path(d), NAME) == 0, "path is the name given");
        /* Plausibility warnings of a loaded design: located in the file, never fatal. */
        kcs_diag_clear(diags);
        size_t nw = kcs_design_warnings(diags, d);
        require(nw == diags->count + diags->dropped, "the warning count is what was added");
        for (size_t i = 0; i < diags->count; i++) {
            char buf[1024];
            kcs_warning_format(&diags->items[i], buf, sizeof buf);
            require(diags->items[i].where.line > 0, "a warning is located");
            require(strstr(buf, ": warning: ") != NULL, "a warning formats as a warning");
        }
        kcs_diag_clear(diags);
    } else {
        require(rc < 0, "failure is a negative status");
        require(diags->count > 0, "a failure has a stored finding");
        require(diags->items[0].code == rc, "status is the first finding's code");
    }
    for (size_t i = 0; i < diags->count; i++)
        format_finding(&diags->items[i]);
    kcs_design_free(d);
    kcs_diag_dispose(diags);
    free(diags);
    return 0;
}

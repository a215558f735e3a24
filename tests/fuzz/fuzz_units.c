/* SPDX-License-Identifier: MIT */
/* kcsteer fuzz target: arbitrary bytes as a unit expression and as a quantity. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <kcsteer/units.h>

#define FUZZ_TARGET "fuzz_units"
#include "fuzz.h"

static void check_error(const kcs_error *e)
{
    char buf[512];
    int n = kcs_error_format(e, buf, sizeof buf);
    require(n >= 0 && ((size_t)n >= sizeof buf || strlen(buf) == (size_t)n), "formatted length");
    require(e->message[0] != '\0', "a failure has a message");
}

/* Default units of the design schema, and no default at all. */
static const char *const defaults[] = {
    NULL, "1", "kg", "m", "N/rad", "N*m/deg", "deg/kN", "deg/100Nm", "1/(deg*N)", "mm^2", "MPa",
    "deg/g", "kg*m^2", "mm/rev", "1/deg",
};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* kcs_unit_parse takes a length: give it the bytes exactly, not NUL-terminated. */
    kcs_unit u;
    kcs_error err;
    size_t pos = (size_t)-1;
    if (kcs_unit_parse(&u, (const char *)data, size, &pos, &err) == KCS_OK) {
        char dim[64];
        kcs_dim_format(u.dim, dim, sizeof dim);
        require(strlen(dim) < sizeof dim, "kcs_dim_format terminates");
        char tiny[4];
        kcs_dim_format(u.dim, tiny, sizeof tiny);
        require(strlen(tiny) < sizeof tiny, "kcs_dim_format terminates a short buffer");
    } else {
        require(pos <= size, "unit error position inside the text");
        check_error(&err);
    }

    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    const size_t len = strlen(text);
    for (size_t i = 0; i < sizeof defaults / sizeof defaults[0]; i++) {
        double si = 0.0;
        kcs_dim d;
        size_t col = (size_t)-1;
        int rc = i == 0 ? kcs_quantity_parse(&si, &d, text, NULL, &col, &err)
                        : kcs_quantity_parse_as(&si, text, defaults[i], &col, &err);
        if (rc == KCS_OK) {
            require(isfinite(si), "a parsed quantity is finite");
        } else {
            require(rc == KCS_ESCHEMA || rc == KCS_ERANGE, "quantity status");
            require(col <= len, "quantity error column inside the text");
            check_error(&err);
        }
    }
    free(text);
    return 0;
}

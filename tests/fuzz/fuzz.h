/* SPDX-License-Identifier: MIT */
/* kcsteer fuzz targets: the libFuzzer entry point, shared by the fuzzers and replay.c. */
#ifndef KCS_FUZZ_H
#define KCS_FUZZ_H

#include <stddef.h>
#include <stdint.h>

/** Feed one input to the target; always returns 0. A broken invariant aborts. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* A fuzz target defines FUZZ_TARGET (its name in messages) before it includes this. */
#ifdef FUZZ_TARGET
#include <stdio.h>
#include <stdlib.h>

#include <kcsteer/error.h>

/* A broken invariant is printed with the target's name, then aborts (libFuzzer keeps the
 * input that did it). */
static inline void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, FUZZ_TARGET ": invariant broken: %s\n", what);
        abort();
    }
}

/* What a loader gives for any input: at most KCS_DIAG_MAX stored findings; on success its
 * @p result and no finding, on failure no result and at least one finding. */
static inline void require_load(int rc, const void *result, const kcs_diag_list *dl)
{
    require(dl->count <= KCS_DIAG_MAX, "count <= KCS_DIAG_MAX");
    if (rc == KCS_OK) {
        require(result != NULL, "success returns its result");
        require(dl->count == 0 && dl->dropped == 0, "success has no findings");
    } else {
        require(result == NULL, "failure returns no result");
        require(dl->count > 0 || dl->dropped > 0, "a failure has a finding");
    }
}
#endif

#endif /* KCS_FUZZ_H */

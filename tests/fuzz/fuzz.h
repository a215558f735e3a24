/* SPDX-License-Identifier: MIT */
/* kcsteer fuzz targets: the libFuzzer entry point, shared by the fuzzers and replay.c. */
#ifndef KCS_FUZZ_H
#define KCS_FUZZ_H

#include <stddef.h>
#include <stdint.h>

/** Feed one input to the target; always returns 0. A broken invariant aborts. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#endif /* KCS_FUZZ_H */

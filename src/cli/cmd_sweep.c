/* SPDX-License-Identifier: MIT */
/* kcsteer sweep (being written). */
#include <stdio.h>

#include "cli.h"

int cmd_sweep(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "kcsteer sweep: not available yet\n");
    return EXIT_INTERNAL;
}

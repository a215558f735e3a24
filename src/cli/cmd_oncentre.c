/* SPDX-License-Identifier: MIT */
/* kcsteer oncentre (being written). */
#include <stdio.h>

#include "cli.h"

int cmd_oncentre(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "kcsteer oncentre: not available yet\n");
    return EXIT_INTERNAL;
}

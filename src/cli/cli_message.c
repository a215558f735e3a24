/* SPDX-License-Identifier: MIT */
/* kcsteer CLI: the messenger that prints the library's messages to stderr. */
#include <stdio.h>

#include "cli.h"

static void to_stderr(void *cookie, const char *text)
{
    (void)cookie;
    fputs(text, stderr);
}

kcs_messenger cli_messenger(void)
{
    return (kcs_messenger){to_stderr, NULL};
}

/* SPDX-License-Identifier: MIT */
/* kcsteer: CSV fields (kcsteer/csv.h). */
#include <string.h>

#include <kcsteer/csv.h>

void kcs_csv_str(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\"\n")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

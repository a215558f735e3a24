/* SPDX-License-Identifier: MIT */
/* kcsteer unit tests: kcs_csv_str (include/kcsteer/csv.h), the fields as RFC 4180 section 2
 * writes them (rules 6 and 7), the expected bytes written out by hand. */
#include <stdio.h>
#include <string.h>

#include <kcsteer/csv.h>

#include "kcstest.h"

/* What kcs_csv_str writes for @p s, into @p buf. */
static const char *field(char *buf, size_t size, const char *s)
{
    memset(buf, 0, size); /* fmemopen writes no NUL when nothing is written */
    FILE *f = fmemopen(buf, size, "w");
    if (!f)
        return "";
    kcs_csv_str(f, s);
    fclose(f);
    return buf;
}

static void test_fields(void)
{
    char b[128];
    CHECK_STR(field(b, sizeof b, "K (deg/g)"), "K (deg/g)");  /* nothing to quote */
    CHECK_STR(field(b, sizeof b, ""), "");
    CHECK_STR(field(b, sizeof b, "quasi-static, no friction"), "\"quasi-static, no friction\"");
    CHECK_STR(field(b, sizeof b, "the \"sedan\""), "\"the \"\"sedan\"\"\"");
    CHECK_STR(field(b, sizeof b, "two\nlines"), "\"two\nlines\"");
    CHECK_STR(field(b, sizeof b, "\""), "\"\"\"\"");
}

static const kcst_case cases[] = {
    {"csv fields", test_fields},
    {NULL, NULL},
};

int main(void)
{
    return kcst_run(cases);
}

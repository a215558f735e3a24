/* SPDX-License-Identifier: MIT */
/* kcsteer unit tests: kcs_json_quote() and kcs_json_number() into buffers, by hand
 * (tests/json/json_escape.py checks the escaping against Python's json module). */
#include <math.h>
#include <string.h>

#include <kcsteer/json.h>

#include "kcstest.h"

static void test_quote_by_hand(void)
{
    char buf[64];
    /* a"b\ : 1 + 1 + 2 + 1 + 2 + 1 = 8 bytes "a\"b\\" */
    CHECK(kcs_json_quote(buf, sizeof buf, "a\"b\\") == 8);
    CHECK_STR(buf, "\"a\\\"b\\\\\"");
    /* newline and 0x1f: six bytes each */
    CHECK(kcs_json_quote(buf, sizeof buf, "\n\x1f") == 14);
    CHECK_STR(buf, "\"\\u000a\\u001f\"");
    /* two-byte UTF-8 e-acute passed through */
    CHECK(kcs_json_quote(buf, sizeof buf, "caf\xc3\xa9") == 7);
    CHECK_STR(buf, "\"caf\xc3\xa9\"");
    CHECK(kcs_json_quote(buf, sizeof buf, NULL) == 2);
    CHECK_STR(buf, "\"\"");
}

static void test_quote_truncates_as_snprintf(void)
{
    char buf[5];
    memset(buf, 'x', sizeof buf);
    /* "a\"b" needs 6 bytes; 4 fit with the NUL, the length needed is still returned */
    CHECK(kcs_json_quote(buf, sizeof buf, "a\"b") == 6);
    CHECK_STR(buf, "\"a\\\"");
    CHECK(kcs_json_quote(NULL, 0, "abc") == 5);
    char one[1] = {'x'};
    CHECK(kcs_json_quote(one, 1, "abc") == 5);
    CHECK(one[0] == '\0');
}

static void test_number_by_hand(void)
{
    char buf[40];
    CHECK(kcs_json_number(buf, sizeof buf, -0.0, 12) == 1);
    CHECK_STR(buf, "0");
    kcs_json_number(buf, sizeof buf, 2.0 / 3.0, 9);
    CHECK_STR(buf, "0.666666667");
    kcs_json_number(buf, sizeof buf, (double)NAN, 12);
    CHECK_STR(buf, "null");
    kcs_json_number(buf, sizeof buf, -(double)INFINITY, 12);
    CHECK_STR(buf, "null");
}

static const kcst_case cases[] = {
    {"kcs_json_quote: quote, backslash, control characters, UTF-8, NULL", test_quote_by_hand},
    {"kcs_json_quote: truncates and counts as snprintf does", test_quote_truncates_as_snprintf},
    {"kcs_json_number: -0 as 0, digits, non-finite as null", test_number_by_hand},
    {NULL, NULL},
};

int main(void)
{
    return kcst_run(cases);
}

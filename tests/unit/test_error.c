/* SPDX-License-Identifier: MIT */
/* kcsteer unit tests: kcs_edit_distance() and kcs_edit_limit() (error.h), by hand. */
#include <stdint.h>
#include <string.h>

#include <kcsteer/error.h>

#include "kcstest.h"

static void test_levenshtein_by_hand(void)
{
    /* kitten -> sitten (k/s) -> sittin (e/i) -> sitting (+g): 3 */
    CHECK(kcs_edit_distance("kitten", "sitting", 0) == 3);
    CHECK(kcs_edit_distance("", "abc", 0) == 3);
    CHECK(kcs_edit_distance("abc", "", 1) == 3);
    CHECK(kcs_edit_distance("budget", "budget", 0) == 0);
    /* one deletion */
    CHECK(kcs_edit_distance("buget", "budget", 0) == 1);
    /* "eg" -> "ge": two substitutions, or one transposition */
    CHECK(kcs_edit_distance("budegt", "budget", 0) == 2);
    CHECK(kcs_edit_distance("budegt", "budget", 1) == 1);
    /* optimal string alignment, not Damerau: "ca" -> "abc" is 3 (ca -> ac -> abc would
     * edit the transposed pair again) */
    CHECK(kcs_edit_distance("ca", "abc", 1) == 3);
}

static void test_long_strings_are_far(void)
{
    char a[129], b[128];
    memset(a, 'x', 128);
    a[128] = '\0';
    memset(b, 'x', 127);
    b[127] = '\0';
    CHECK(kcs_edit_distance(a, "x", 0) == SIZE_MAX);
    /* 127 bytes is still measured: 126 deletions */
    CHECK(kcs_edit_distance(b, "x", 1) == 126);
}

static void test_limit(void)
{
    CHECK(kcs_edit_limit(0) == 1 && kcs_edit_limit(4) == 1);
    CHECK(kcs_edit_limit(5) == 2 && kcs_edit_limit(8) == 2);
    CHECK(kcs_edit_limit(9) == 3 && kcs_edit_limit(100) == 3);
}

static const kcst_case cases[] = {
    {"kcs_edit_distance: Levenshtein and transpositions by hand", test_levenshtein_by_hand},
    {"kcs_edit_distance: over 127 bytes is SIZE_MAX", test_long_strings_are_far},
    {"kcs_edit_limit: 1, 2, 3 edits by length", test_limit},
    {NULL, NULL},
};

int main(void)
{
    return kcst_run(cases);
}

/* SPDX-License-Identifier: MIT */
/*
 * Test driver of kcsteer/json.h: writes its arguments as JSON strings three ways, for
 * tests/json/json_escape.py to parse with Python's json module. The document is
 *   {"pretty": [ARGS...], "quoted": [ARGS...], "numbers": [...]}  (pretty layout)
 * followed by a second, compact document {"compact": [ARGS...] (rows), "numbers": [...]}.
 * "quoted" is built from kcs_json_quote() strings spliced in by hand.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <kcsteer/json.h>

static const double numbers[] = {0.1, -0.0, 1e300, 123456789012345.0, 1.0 / 3.0};

static void write_numbers(kcs_json *j)
{
    kcs_json_key(j, "numbers");
    kcs_json_begin_array(j);
    for (size_t i = 0; i < sizeof numbers / sizeof numbers[0]; i++)
        kcs_json_num(j, numbers[i]);
    kcs_json_num(j, (double)NAN);
    kcs_json_num(j, (double)INFINITY);
    kcs_json_num(j, -(double)INFINITY);
    kcs_json_end_array(j);
}

int main(int argc, char **argv)
{
    kcs_json j;
    kcs_json_init(&j, stdout, KCS_JSON_PRETTY, 12);
    kcs_json_begin_object(&j);
    kcs_json_key(&j, "pretty");
    kcs_json_begin_array(&j);
    for (int i = 1; i < argc; i++)
        kcs_json_str(&j, argv[i]);
    kcs_json_end_array(&j);
    kcs_json_end_object(&j);
    kcs_json_finish(&j);

    fputs("{\"quoted\": [", stdout);
    for (int i = 1; i < argc; i++) {
        size_t n = kcs_json_quote(NULL, 0, argv[i]);
        char *buf = malloc(n + 1);
        if (!buf || kcs_json_quote(buf, n + 1, argv[i]) != n)
            return 1;
        printf("%s%s", i > 1 ? ", " : "", buf);
        free(buf);
    }
    fputs("]}\n", stdout);

    kcs_json_init(&j, stdout, KCS_JSON_COMPACT, 12);
    kcs_json_begin_object(&j);
    kcs_json_key(&j, "compact");
    kcs_json_begin_array_rows(&j);
    for (int i = 1; i < argc; i++)
        kcs_json_str(&j, argv[i]);
    kcs_json_end_array(&j);
    write_numbers(&j);
    kcs_json_end_object(&j);
    kcs_json_finish(&j);
    return 0;
}

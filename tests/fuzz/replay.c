/* SPDX-License-Identifier: MIT */
/*
 * kcsteer fuzz replay: feed files to a fuzz target's LLVMFuzzerTestOneInput without
 * libFuzzer, so the corpus and regressions run in every build (TAP output).
 * usage: fuzz-replay-TARGET FILE|DIR...   (a directory: each regular file in it, sorted)
 *
 * Each input runs twice: in an exact-size heap copy (ASan and valgrind see a read past its
 * end), and flush against an unreadable page, so that a read past the end crashes in any
 * build, even inside libc, which the sanitizers do not instrument (a units crash found by
 * libFuzzer only when the buffer happened to end a page).
 */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <kcsteer/error.h>

#include "base.h" /* kcs_fileio__read_all */
#include "fuzz.h"

static int tests;
static int failures;

static int read_file(const char *path, unsigned char **out, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    char *buf;
    size_t n;
    int rc = kcs_fileio__read_all(&buf, &n, f, SIZE_MAX - 1);
    fclose(f);
    if (rc != KCS_OK)
        return -1;
    /* An exact-size copy, so that a read past the end is caught by ASan or valgrind. */
    unsigned char *exact = malloc(n ? n : 1);
    if (exact)
        memcpy(exact, buf, n);
    free(buf);
    if (!exact)
        return -1;
    *out = exact;
    *len = n;
    return 0;
}

static void run_before_guard_page(const unsigned char *data, size_t len)
{
    size_t page = (size_t)sysconf(_SC_PAGESIZE);
    size_t span = len ? (len + page - 1) / page * page : page;
    unsigned char *m = mmap(NULL, span + page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS,
                            -1, 0);
    if (m == MAP_FAILED)
        return;
    if (mprotect(m + span, page, PROT_NONE) == 0) {
        unsigned char *p = m + span - len;
        memcpy(p, data, len);
        LLVMFuzzerTestOneInput(p, len);
    }
    munmap(m, span + page);
}

static void replay_file(const char *path)
{
    unsigned char *data;
    size_t len;
    tests++;
    if (read_file(path, &data, &len)) {
        failures++;
        printf("not ok %d - %s # cannot read\n", tests, path);
        return;
    }
    printf("# %s\n", path); /* the last one shown is the culprit of a crash */
    fflush(stdout);
    LLVMFuzzerTestOneInput(data, len);
    run_before_guard_page(data, len);
    free(data);
    printf("ok %d - %s (%zu bytes)\n", tests, path, len);
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void replay_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) {
        tests++;
        failures++;
        printf("not ok %d - %s # cannot open directory\n", tests, dir);
        return;
    }
    char **names = NULL;
    size_t count = 0, cap = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue; /* ., .. and .gitkeep-style files */
        if (count == cap) {
            cap = cap ? cap * 2 : 64;
            char **nn = realloc(names, cap * sizeof *nn);
            if (!nn)
                break;
            names = nn;
        }
        size_t need = strlen(dir) + strlen(e->d_name) + 2;
        names[count] = malloc(need);
        if (!names[count])
            break;
        snprintf(names[count], need, "%s/%s", dir, e->d_name);
        count++;
    }
    closedir(d);
    if (count)
        qsort(names, count, sizeof *names, by_name);
    for (size_t i = 0; i < count; i++) {
        struct stat st;
        if (stat(names[i], &st) == 0 && S_ISREG(st.st_mode))
            replay_file(names[i]);
        free(names[i]);
    }
    free(names);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s FILE|DIR...\n", argv[0]);
        return 2;
    }
    /* The plan goes last: the number of files is known only after the directories are read. */
    for (int i = 1; i < argc; i++) {
        struct stat st;
        if (stat(argv[i], &st) == 0 && S_ISDIR(st.st_mode))
            replay_dir(argv[i]);
        else
            replay_file(argv[i]);
    }
    printf("1..%d\n", tests);
    return failures ? 1 : 0;
}

/* SPDX-License-Identifier: MIT */
/*
 * Unit tests of the input/output policy (src/base/fileio.c): links written through, dangling
 * links and directories refused, descriptors and devices written in place, an output
 * that is an input refused, temporary names within NAME_MAX, FIFOs refused as input.
 * Each case works in its own fresh temporary directory.
 */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <kcsteer/kcsteer.h>

#include "kcstest.h"

static char dir[64];
static char buf[4][400];

static void remove_dir(void)
{
    char cmd[96];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (dir[0] && system(cmd) != 0)
        kcst_note("cannot remove %s", dir);
    dir[0] = '\0';
}

static void fresh_dir(void)
{
    remove_dir();
    snprintf(dir, sizeof dir, "/tmp/kcs-fileio-XXXXXX");
    if (!mkdtemp(dir))
        kcst_note("mkdtemp: %s", strerror(errno));
}

static const char *at(int slot, const char *name)
{
    snprintf(buf[slot], sizeof buf[slot], "%s/%s", dir, name);
    return buf[slot];
}

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

/* The whole content of @p path (static buffer), or "<missing>". */
static const char *content(const char *path)
{
    static char text[256];
    FILE *f = fopen(path, "r");
    if (!f)
        return "<missing>";
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    return text;
}

/* Number of entries in the case's directory, "." and ".." excluded. */
static int entries(void)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "ls -A %s | wc -l", dir);
    FILE *p = popen(cmd, "r");
    int n = -1;
    if (p) {
        if (fscanf(p, "%d", &n) != 1)
            n = -1;
        pclose(p);
    }
    return n;
}

static int write_text(const char *path, const char *text, const kcs_fileio_input *in, size_t n,
                      kcs_error *e)
{
    kcs_fileio_out o;
    int rc = kcs_fileio_open(&o, path, in, n, e);
    if (rc)
        return rc;
    fputs(text, o.f);
    return kcs_fileio_commit(&o, e);
}

static void test_link_written_through(void)
{
    fresh_dir();
    put(at(0, "target.txt"), "keep\n");
    CHECK(symlink("target.txt", at(1, "link.txt")) == 0);
    kcs_error e = {0};
    CHECK_OK(write_text(at(1, "link.txt"), "new\n", NULL, 0, &e), &e);
    struct stat st;
    CHECK(lstat(at(1, "link.txt"), &st) == 0 && S_ISLNK(st.st_mode));
    CHECK_STR(content(at(0, "target.txt")), "new\n");
    CHECK(entries() == 2);
}

static void test_dangling_link_refused(void)
{
    fresh_dir();
    CHECK(symlink("missing.txt", at(1, "link.txt")) == 0);
    kcs_error e = {0};
    CHECK_STATUS(write_text(at(1, "link.txt"), "new\n", NULL, 0, &e), KCS_EIO, &e);
    char want[400];
    snprintf(want, sizeof want,
             "refusing to write '%s/link.txt': it is a symbolic link to '%s/missing.txt', which "
             "does not exist",
             dir, dir);
    CHECK_STR(e.message, want);
    CHECK(entries() == 1);
    CHECK_STR(content(at(0, "missing.txt")), "<missing>");
}

static void test_directory_refused(void)
{
    fresh_dir();
    CHECK(mkdir(at(0, "sub"), 0777) == 0);
    CHECK(symlink("sub", at(1, "link")) == 0);
    kcs_error e = {0};
    CHECK_STATUS(write_text(at(1, "link"), "x", NULL, 0, &e), KCS_EIO, &e);
    char want[400];
    snprintf(want, sizeof want, "cannot write '%s/link': it is a directory", dir);
    CHECK_STR(e.message, want);
    CHECK(entries() == 2);
}

static void test_input_refused(void)
{
    fresh_dir();
    put(at(0, "in.yaml"), "design\n");
    CHECK(symlink("in.yaml", at(1, "alias.yaml")) == 0);
    CHECK(link(at(0, "in.yaml"), at(2, "hard.yaml")) == 0);
    const kcs_fileio_input in[] = {{"other.yaml", "spec"}, {buf[0], "input design"}};
    const char *outs[] = {buf[0], buf[1], buf[2]};
    for (int i = 0; i < 3; i++) {
        kcs_error e = {0};
        CHECK_STATUS(write_text(outs[i], "budget\n", in, 2, &e), KCS_EIO, &e);
        char want[1200];
        snprintf(want, sizeof want, "refusing to write '%s': it is the input design '%s'",
                 outs[i], buf[0]);
        CHECK_STR(e.message, want);
    }
    CHECK_STR(content(buf[0]), "design\n");
    CHECK(entries() == 3);
    /* A directory output that holds an input. */
    kcs_fileio_target t;
    kcs_error e = {0};
    CHECK_OK(kcs_fileio_resolve(&t, dir, KCS_FILEIO_DIR, &e), &e);
    CHECK(t.how == KCS_FILEIO_REPLACE && t.exists && t.is_dir);
    CHECK_STATUS(kcs_fileio_check_inputs(&t, dir, in, 2, &e), KCS_EIO, &e);
    char want[1200];
    snprintf(want, sizeof want, "refusing to write '%s': it contains the input design '%s'", dir,
             buf[0]);
    CHECK_STR(e.message, want);
    kcs_fileio_target_dispose(&t);
}

static void test_descriptors_in_place(void)
{
    kcs_fileio_target t;
    kcs_error e = {0};
    CHECK_OK(kcs_fileio_resolve(&t, "/dev/stdout", KCS_FILEIO_FILE, &e), &e);
    CHECK(t.how == KCS_FILEIO_FD && t.fd == 1 && !t.target);
    kcs_fileio_target_dispose(&t);
    CHECK_OK(kcs_fileio_resolve(&t, "/dev/null", KCS_FILEIO_FILE, &e), &e);
    CHECK(t.how == KCS_FILEIO_IN_PLACE);
    kcs_fileio_target_dispose(&t);
    /* A link to /proc/self/fd/N is that descriptor, whatever it resolves to. */
    fresh_dir();
    put(at(0, "sink.txt"), "old\n");
    int fd = open(buf[0], O_WRONLY | O_TRUNC);
    CHECK(fd >= 0);
    char alias[40];
    snprintf(alias, sizeof alias, "/proc/self/fd/%d", fd);
    CHECK(symlink(alias, at(1, "out")) == 0);
    CHECK_OK(write_text(buf[1], "through fd\n", NULL, 0, &e), &e);
    close(fd);
    struct stat st;
    CHECK(lstat(buf[1], &st) == 0 && S_ISLNK(st.st_mode));
    CHECK_STR(content(buf[0]), "through fd\n");
    /* An empty name is no file. */
    CHECK_STATUS(kcs_fileio_resolve(&t, "", KCS_FILEIO_FILE, &e), KCS_EIO, &e);
    CHECK_STR(e.message, "cannot write '': No such file or directory");
    kcs_fileio_target_dispose(&t);
    /* Nothing is created in /dev. */
    CHECK_STATUS(kcs_fileio_resolve(&t, "/dev/kcs-no-such-file", KCS_FILEIO_FILE, &e), KCS_EIO, &e);
    CHECK_STR(e.message, "refusing to write '/dev/kcs-no-such-file': kcsteer creates no file in "
                         "/dev or /proc");
    kcs_fileio_target_dispose(&t);
}

static void test_temp_name_within_name_max(void)
{
    /* "DIR/" + 250 bytes: the template's last component is exactly NAME_MAX. */
    char target[300] = "/d/";
    memset(target + 3, 'n', 250);
    target[253] = '\0';
    char *tmpl = kcs_fileio_temp_template(target);
    CHECK(tmpl != NULL);
    if (tmpl) {
        const char *base = strrchr(tmpl, '/') + 1;
        CHECK(strlen(base) == NAME_MAX);
        CHECK(strcmp(base + NAME_MAX - 11, ".tmp.XXXXXX") == 0);
        CHECK(strncmp(tmpl, "/d/nnn", 6) == 0);
    }
    free(tmpl);
    /* And writing a 255-byte name works. */
    fresh_dir();
    char name[256];
    memset(name, 'x', 255);
    name[255] = '\0';
    kcs_error e = {0};
    CHECK_OK(write_text(at(0, name), "long\n", NULL, 0, &e), &e);
    CHECK_STR(content(buf[0]), "long\n");
    CHECK(entries() == 1);
}

static void test_fifo_input_refused(void)
{
    fresh_dir();
    CHECK(mkfifo(at(0, "fifo"), 0600) == 0);
    FILE *f = (FILE *)1;
    kcs_error e = {0};
    CHECK_STATUS(kcs_fileio_open_input(&f, buf[0], &e), KCS_EIO, &e);
    CHECK(f == NULL);
    CHECK_STR(e.message, "cannot open: not a regular file (a FIFO)");
    CHECK(e.where.file == buf[0] && e.where.line == 0);
    CHECK_STATUS(kcs_fileio_open_input(&f, dir, &e), KCS_EIO, &e);
    CHECK_STR(e.message, "cannot open: not a regular file (a directory)");
    put(at(1, "in.yaml"), "x: 1\n");
    CHECK_OK(kcs_fileio_open_input(&f, buf[1], &e), &e);
    CHECK(f != NULL);
    if (f)
        fclose(f);
}

static void test_replace_keeps_mode(void)
{
    fresh_dir();
    put(at(0, "out.txt"), "old\n");
    CHECK(chmod(buf[0], 0640) == 0);
    kcs_error e = {0};
    CHECK_OK(write_text(buf[0], "new\n", NULL, 0, &e), &e);
    struct stat st;
    CHECK(stat(buf[0], &st) == 0 && (st.st_mode & 07777) == 0640);
    CHECK_STR(content(buf[0]), "new\n");
    /* /dev/full: the failure is reported at commit, nothing is left behind. */
    kcs_fileio_out o;
    CHECK_OK(kcs_fileio_open(&o, "/dev/full", NULL, 0, &e), &e);
    fputs("x", o.f);
    CHECK_STATUS(kcs_fileio_commit(&o, &e), KCS_EIO, &e);
    CHECK_STR(e.message, "cannot write '/dev/full': No space left on device");
}

/* A file beyond the background sync's step (32 MiB, fileio.c): 72 MiB in 1 MiB blocks,
 * each starting with its number, then a short tail through fprintf. The position stays
 * right (ftell), the commit puts every byte in place and leaves no temporary file; an
 * abandoned one of the same size leaves nothing. */
static void test_large_output_synced(void)
{
    fresh_dir();
    enum { MIB = 1 << 20, BLOCKS = 72 };
    static char block[MIB];
    kcs_error e = {0};
    kcs_fileio_out o;
    CHECK_OK(kcs_fileio_open(&o, at(0, "big.csv"), NULL, 0, &e), &e);
    int wrote = 1;
    for (int i = 0; i < BLOCKS; i++) {
        memset(block, 'a' + i % 26, sizeof block);
        snprintf(block, 16, "%08d", i);
        wrote &= fwrite(block, 1, sizeof block, o.f) == sizeof block;
    }
    CHECK(wrote);
    CHECK(ftell(o.f) == (long)BLOCKS * MIB);
    fprintf(o.f, "tail %d\n", BLOCKS);
    CHECK_OK(kcs_fileio_commit(&o, &e), &e);
    struct stat st;
    CHECK(stat(buf[0], &st) == 0 && st.st_size == (off_t)BLOCKS * MIB + 8);
    FILE *f = fopen(buf[0], "rb");
    int good = f != NULL;
    for (int i = 0; good && i < BLOCKS; i += 23) {
        char head[16], want[16];
        snprintf(want, sizeof want, "%08d", i);
        good = fseek(f, (long)i * MIB, SEEK_SET) == 0 && fread(head, 1, 9, f) == 9 &&
               memcmp(head, want, 9) == 0;
    }
    char tail[16] = {0};
    good = good && fseek(f, (long)BLOCKS * MIB, SEEK_SET) == 0 && fread(tail, 1, 8, f) == 8;
    if (f)
        fclose(f);
    CHECK(good);
    CHECK_STR(tail, "tail 72\n");
    CHECK(entries() == 1);
    CHECK_OK(kcs_fileio_open(&o, at(1, "gone.csv"), NULL, 0, &e), &e);
    for (int i = 0; i < 40; i++)
        fwrite(block, 1, sizeof block, o.f);
    kcs_fileio_abandon(&o);
    CHECK(access(buf[1], F_OK) != 0);
    CHECK(entries() == 1);
}

int main(void)
{
    static const kcst_case cases[] = {
        {"a link is written through: link kept, target written", test_link_written_through},
        {"a dangling link is refused, nothing created", test_dangling_link_refused},
        {"a (link to a) directory is refused for a file", test_directory_refused},
        {"an output that is an input is refused", test_input_refused},
        {"descriptors and devices are written in place", test_descriptors_in_place},
        {"temporary names stay within NAME_MAX", test_temp_name_within_name_max},
        {"a FIFO or directory is refused as input", test_fifo_input_refused},
        {"a replaced file keeps its mode; /dev/full fails cleanly", test_replace_keeps_mode},
        {"a 72 MiB output (synced as it grows) is whole; abandoned, nothing left", test_large_output_synced},
        {NULL, NULL},
    };
    int status = kcst_run(cases);
    remove_dir();
    return status;
}

/* libFuzzer target: one input is a case file, run through the command line
 * (tf_cli_main) as `check`, then, when the case reads, `freq` (tmm and fem),
 * `sweep` over three angles, `compare` at one angle, `shape`, `preload`,
 * `buckling` and `critical --frozen` over two angles, each with small caps
 * (--modes 3, --elements 2, --threads 1) so that one input stays fast.  The case is written to a memory file
 * (memfd_create) and named by its /proc/self/fd path; the commands' stdout
 * and stderr go to memory streams and are thrown away.
 *
 * A finding is a sanitizer report, a crash, a timeout or running out of the
 * memory limit (make fuzz sets -timeout and -rss_limit_mb), and an exit
 * status outside 0..5.  With TF_FUZZ_STRICT=1 in the environment, also exit
 * status 4 (out of memory or internal error) and anything on stdout after a
 * case error (exit 2).
 * Build and run: make fuzz (docs/reliability.md). */
#define _GNU_SOURCE 1 /* memfd_create, open_memstream */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "cli.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int case_fd = -1;
static char case_path[64];
static int strict;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    case_fd = memfd_create("tmfreq-fuzz-case", 0);
    if (case_fd < 0) {
        perror("memfd_create");
        abort();
    }
    snprintf(case_path, sizeof case_path, "/proc/self/fd/%d", case_fd);
    const char *s = getenv("TF_FUZZ_STRICT");
    strict = s && strcmp(s, "1") == 0;
    return 0;
}

/* Replace the memory file's contents by the input. */
static void write_case(const uint8_t *data, size_t size)
{
    if (ftruncate(case_fd, 0) != 0 || lseek(case_fd, 0, SEEK_SET) != 0) abort();
    for (size_t done = 0; done < size;) {
        ssize_t n = write(case_fd, data + done, size - done);
        if (n <= 0) abort();
        done += (size_t)n;
    }
}

/* Run tmfreq with the arguments (NULL-terminated, the case path in place of
 * "CASE"), stdout and stderr to memory; returns the exit status and sets
 * *printed to whether anything went to stdout. */
static int run(const char *const *args, int *printed)
{
    char store[512], *argv[24];
    size_t used = 0;
    int argc = 0;
    for (size_t i = 0; i == 0 || args[i - 1]; i++) {
        const char *s = i == 0 ? "tmfreq" : strcmp(args[i - 1], "CASE") == 0 ? case_path : args[i - 1];
        size_t n = strlen(s) + 1;
        if (argc == 23 || used + n > sizeof store) abort();
        memcpy(store + used, s, n);
        argv[argc++] = store + used;
        used += n;
    }
    argv[argc] = NULL;

    char *obuf = NULL, *ebuf = NULL;
    size_t olen = 0, elen = 0;
    FILE *out = open_memstream(&obuf, &olen), *err = open_memstream(&ebuf, &elen);
    if (!out || !err) abort();
    FILE *save_out = stdout, *save_err = stderr;
    stdout = out;
    stderr = err;
    int rc = tf_cli_main(argc, argv);
    stdout = save_out;
    stderr = save_err;
    fclose(out);
    fclose(err);

    if (rc < 0 || rc > 5) {
        fprintf(stderr, "fuzz_case: %s: exit status %d (not 0..5)\n", args[0], rc);
        abort();
    }
    if (strict && rc == 4) {
        fprintf(stderr, "fuzz_case: %s: exit status 4: %.300s\n", args[0], ebuf ? ebuf : "");
        abort();
    }
    if (strict && rc == 2 && olen > 0) {
        fprintf(stderr, "fuzz_case: %s: case error with output on stdout\n", args[0]);
        abort();
    }
    free(obuf);
    free(ebuf);
    *printed = olen > 0;
    return rc;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const check[] = { "check", "CASE", NULL };
    static const char *const cmds[][20] = {
        { "freq", "CASE", "--modes", "3", NULL },
        { "freq", "CASE", "--modes", "3", "--method", "fem", "--elements", "2", NULL },
        { "freq", "CASE", "--modes", "2", "--angle", "37", "--rpm", "600", NULL },
        { "sweep", "CASE", "--modes", "2", "--from", "0", "--to", "20", "--step", "10", "--threads", "1", NULL },
        { "compare", "CASE", "--modes", "2", "--elements", "2", "--angle", "10", "--threads", "1", NULL },
        { "shape", "CASE", "--mode", "1", NULL },
        { "preload", "CASE", NULL },
        { "buckling", "CASE", "--from", "0", "--to", "10", "--step", "10", NULL },
        { "critical", "CASE", "--rpm", "0:600", "--from", "0", "--to", "10", "--step", "10", "--modes", "2",
          "--frozen", NULL },
    };
    int printed = 0;
    write_case(data, size);
    run(check, &printed);
    if (!printed) return 0; /* the case does not read: the others stop at the same error */
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) run(cmds[i], &printed);
    return 0;
}

/* Allocation failure injection (make failalloc, tests/failalloc.sh).
 *
 * Linked into a test build of tmfreq with -Wl,--wrap=malloc,--wrap=calloc,
 * --wrap=realloc,--wrap=strdup: every call of those functions made by the
 * project's own objects comes here and is counted (1, 2, ...).  Not counted:
 * the allocations inside the shared libraries (GSL, LAPACK, libcsv, libgomp,
 * the C library's own stdio buffers), which --wrap does not reach.
 *
 * Environment:
 *   TF_FAIL_ALLOC=K        the K-th counted call returns NULL (only that one);
 *                          unset or 0: none fails
 *   TF_FAIL_ALLOC_HIT=PATH when the K-th call has failed, PATH is created
 *   TF_FAIL_ALLOC_COUNT=1  at exit, "failalloc: N allocations" on stderr
 */
#define _GNU_SOURCE 1
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t n);
char *__real_strdup(const char *s);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t n);
char *__wrap_strdup(const char *s);

static unsigned long ncall, fail_at;
static int configured;

static void configure(void)
{
    const char *k = getenv("TF_FAIL_ALLOC");
    fail_at = k ? strtoul(k, NULL, 10) : 0;
    configured = 1;
}

/* Count one call; nonzero when it is the one to fail. */
static int should_fail(void)
{
    if (!configured) configure();
    if (++ncall != fail_at || fail_at == 0) return 0;
    const char *hit = getenv("TF_FAIL_ALLOC_HIT");
    if (hit) {
        int fd = open(hit, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) close(fd);
    }
    return 1;
}

void *__wrap_malloc(size_t n)
{
    return should_fail() ? NULL : __real_malloc(n);
}

void *__wrap_calloc(size_t n, size_t size)
{
    return should_fail() ? NULL : __real_calloc(n, size);
}

void *__wrap_realloc(void *p, size_t n)
{
    return should_fail() ? NULL : __real_realloc(p, n);
}

char *__wrap_strdup(const char *s)
{
    return should_fail() ? NULL : __real_strdup(s);
}

__attribute__((destructor)) static void report_count(void)
{
    const char *c = getenv("TF_FAIL_ALLOC_COUNT");
    if (!c || strcmp(c, "1") != 0) return;
    char buf[64];
    int n = snprintf(buf, sizeof buf, "failalloc: %lu allocations\n", ncall);
    if (n > 0 && write(STDERR_FILENO, buf, (size_t)n) < 0) return;
}

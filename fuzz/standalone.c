/*
 * A main() for the fuzz harnesses without libFuzzer: runs the harness once
 * on each file named on the command line (or each file of a directory), so
 * the committed corpora and regression inputs run as ordinary tests with
 * any compiler, under the sanitizer build and under valgrind.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "harness.h"

#define MAX_INPUT (1024 * 1024)

static uint8_t g_in[MAX_INPUT];

static int run_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    size_t n;
    if (f == NULL) {
        fprintf(stderr, "cannot open %s\n", path);
        return 1;
    }
    n = fread(g_in, 1, sizeof g_in, f);
    (void)fclose(f);
    if (LLVMFuzzerTestOneInput(g_in, n) != 0) {
        fprintf(stderr, "%s: harness returned non-zero\n", path);
        return 1;
    }
    return 0;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* Files of dir in name order (deterministic), at most 4096 of them. */
static int run_dir(const char *dir, int *count)
{
    static char names[4096][256];
    static char *order[4096];
    char path[4096 + 256];
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0, i, fails = 0;
    if (d == NULL) {
        fprintf(stderr, "cannot open directory %s\n", dir);
        return 1;
    }
    while ((e = readdir(d)) != NULL && n < 4096) {
        if (e->d_name[0] == '.') {
            continue;
        }
        snprintf(names[n], sizeof names[n], "%s", e->d_name);
        order[n] = names[n];
        n++;
    }
    (void)closedir(d);
    qsort(order, (size_t)n, sizeof order[0], cmp_str);
    for (i = 0; i < n; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, order[i]);
        fails += run_file(path);
        (*count)++;
    }
    return fails;
}

int main(int argc, char **argv)
{
    int i, fails = 0, count = 0;
    struct stat sb;
    for (i = 1; i < argc; i++) {
        if (stat(argv[i], &sb) == 0 && S_ISDIR(sb.st_mode)) {
            fails += run_dir(argv[i], &count);
        } else {
            fails += run_file(argv[i]);
            count++;
        }
    }
    printf("%s: %d inputs, %d failed\n", argv[0], count, fails);
    return fails == 0 && count > 0 ? 0 : 1;
}

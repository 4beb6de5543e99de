/* Regression driver for the fuzz targets in the normal builds (gcc, host and sanitize presets):
 * links a target's LLVMFuzzerTestOneInput without libFuzzer and runs it over files and folders
 * (the checked-in regression inputs of tests/fuzz/regress/<target>/ and the generated seeds),
 * then over built-in edge inputs: empty, one byte, and blocks of 0x00 / 0xFF / a counting
 * pattern up to 4800 bytes. A target signals a broken invariant by abort(); the sanitize preset
 * adds ASan + UBSan. Prints how many inputs ran; exits 1 if a path cannot be read or if no file
 * input ran at all (a regression folder may be empty; the seed corpus is not).
 * Usage: fuzz_<t> PATH...   (PATH: a file or a folder of files) */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { REPLAY_MAX = 1 << 20 };

static int run_file(const char *path, uint8_t *buf)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        perror(path);
        return -1;
    }
    size_t n = fread(buf, 1, REPLAY_MAX, f);
    int err = ferror(f);
    (void)fclose(f);
    if (err != 0) {
        fprintf(stderr, "%s: read error\n", path);
        return -1;
    }
    (void)LLVMFuzzerTestOneInput(buf, n);
    return 1;
}

static int run_path(const char *path, uint8_t *buf)
{
    struct stat st;
    if (stat(path, &st) != 0) {
        perror(path);
        return -1;
    }
    if (!S_ISDIR(st.st_mode)) {
        return run_file(path, buf);
    }
    DIR *d = opendir(path);
    if (d == NULL) {
        perror(path);
        return -1;
    }
    int n = 0;
    const struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.' || strcmp(e->d_name, "README.md") == 0) {
            continue;
        }
        char sub[4096];
        (void)snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
        int r = run_file(sub, buf);
        if (r < 0) {
            (void)closedir(d);
            return -1;
        }
        n += r;
    }
    (void)closedir(d);
    return n;
}

static int run_edges(uint8_t *buf)
{
    static const size_t lens[] = {1, 2, 11, 12, 13, 64, 255, 256, 1024, 4095, 4800};
    int n = 0;
    (void)LLVMFuzzerTestOneInput(buf, 0);
    n++;
    for (size_t i = 0; i < sizeof lens / sizeof lens[0]; i++) {
        for (int pat = 0; pat < 3; pat++) {
            for (size_t k = 0; k < lens[i]; k++) {
                buf[k] = pat == 0 ? 0x00u : (pat == 1 ? 0xFFu : (uint8_t)(k * 37u + 11u));
            }
            (void)LLVMFuzzerTestOneInput(buf, lens[i]);
            n++;
        }
    }
    return n;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s PATH... (files or folders of inputs)\n", argv[0]);
        return 2;
    }
    uint8_t *buf = malloc(REPLAY_MAX);
    if (buf == NULL) {
        return 2;
    }
    int total = 0;
    for (int i = 1; i < argc; i++) {
        int n = run_path(argv[i], buf);
        if (n < 0) {
            free(buf);
            return 1;
        }
        printf("%s: %d input(s)\n", argv[i], n);
        total += n;
    }
    int edges = run_edges(buf);
    free(buf);
    printf("%d file input(s) and %d edge input(s) ran, every invariant held\n", total, edges);
    return total > 0 ? 0 : 1;
}

/*
 * replay_main.c - runs fuzz_roneld.c's LLVMFuzzerTestOneInput() on files
 * named on the command line, without libFuzzer, so that `make fuzz-regress`
 * replays fuzz/regressions/ and fuzz/corpus/ with any compiler that has
 * AddressSanitizer and UBSan (gcc or clang). Exit status 0 when every input
 * ran; a failed oracle aborts.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define REPLAY_MAX_INPUT (1U << 20) /* libFuzzer's -max_len in make fuzz is far below */

int main(int argc, char **argv)
{
    static uint8_t buf[REPLAY_MAX_INPUT];
    int ran = 0;
    for (int i = 1; i < argc; i++) {
        FILE *f = fopen(argv[i], "rb");
        if (f == NULL) {
            fprintf(stderr, "replay: cannot open %s\n", argv[i]);
            return 2;
        }
        size_t n = fread(buf, 1U, sizeof(buf), f);
        fclose(f);
        (void)LLVMFuzzerTestOneInput(buf, n);
        ran++;
    }
    printf("replay: %d inputs ran, no oracle failed\n", ran);
    return 0;
}

/*
 * worst_case.c - the frame driver that tools/embedded/worst_case.py runs under
 * valgrind --tool=callgrind to count the instructions of roneld_process()
 * per frame. Collection is off except around each measured call, and the
 * counts of every measured frame are dumped separately (callgrind client
 * requests), so the script sees the cost of each frame.
 *
 * Usage: worst_case KIND COUNT HEIGHT WIDTH WARMUP MEASURED SEED [RAW]
 *   KIND is a synth_maps.h kind name, or "raw" to read frames of COUNT x
 *   HEIGHT x WIDTH bytes (CHW, uint8) from the file RAW one after another.
 *   WARMUP frames are processed first without counting (e.g. to fill the
 *   lane cache), then MEASURED frames are counted.
 * Prints one line per measured frame: lanes in the cache and lanes seen.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <valgrind/callgrind.h>

#include "roneld.h"
#include "synth_maps.h"

#define WC_ARGS 8

static int wc_next(FILE *raw, uint8_t *maps, size_t len, synth_kind_t kind, uint32_t k, uint32_t h,
                   uint32_t w, uint32_t frame, uint32_t seed)
{
    if (raw != NULL) {
        if (fread(maps, 1U, len, raw) != len) {
            rewind(raw); /* a short sample: loop over it */
            if (fread(maps, 1U, len, raw) != len) {
                return -1;
            }
        }
        return 0;
    }
    synth_frame(maps, k, h, w, kind, frame, seed);
    return 0;
}

int main(int argc, char **argv)
{
    if ((argc != WC_ARGS) && (argc != WC_ARGS + 1)) {
        fprintf(stderr, "usage: %s KIND COUNT HEIGHT WIDTH WARMUP MEASURED SEED [RAW]\n", argv[0]);
        return 2;
    }
    const int is_raw = strcmp(argv[1], "raw") == 0;
    const synth_kind_t kind = is_raw ? SYNTH_DRIVE : synth_kind_parse(argv[1]);
    const uint32_t k = (uint32_t)strtoul(argv[2], NULL, 10);
    const uint32_t h = (uint32_t)strtoul(argv[3], NULL, 10);
    const uint32_t w = (uint32_t)strtoul(argv[4], NULL, 10);
    const uint32_t warmup = (uint32_t)strtoul(argv[5], NULL, 10);
    const uint32_t measured = (uint32_t)strtoul(argv[6], NULL, 10);
    const uint32_t seed = (uint32_t)strtoul(argv[7], NULL, 10);
    if (kind == SYNTH_KIND_COUNT) {
        fprintf(stderr, "worst_case: unknown frame kind '%s'\n", argv[1]);
        return 2;
    }
    if (is_raw && (argc != WC_ARGS + 1)) {
        fprintf(stderr, "worst_case: kind 'raw' needs the RAW file argument\n");
        return 2;
    }
    FILE *raw = is_raw ? fopen(argv[WC_ARGS], "rb") : NULL;
    if (is_raw && (raw == NULL)) {
        fprintf(stderr, "worst_case: cannot open %s\n", argv[WC_ARGS]);
        return 2;
    }
    const size_t len = (size_t)k * h * w;
    uint8_t *maps = malloc(len);
    roneld_tracker_t *tracker = malloc(sizeof(*tracker));
    roneld_result_t *res = malloc(sizeof(*res));
    roneld_config_t cfg;
    if ((maps == NULL) || (tracker == NULL) || (res == NULL)) {
        fprintf(stderr, "worst_case: out of memory\n");
        return 1;
    }
    (void)roneld_config_default(&cfg, RONELD_PRESET_RONELDV2);
    if (roneld_init(tracker, &cfg) != RONELD_OK) {
        fprintf(stderr, "worst_case: roneld_init failed\n");
        return 1;
    }
    for (uint32_t i = 0U; i < warmup + measured; i++) {
        roneld_maps_t m;
        if (wc_next(raw, maps, len, kind, k, h, w, i, seed) != 0) {
            fprintf(stderr, "worst_case: %s holds no whole frame\n", argv[WC_ARGS]);
            return 1;
        }
        (void)roneld_maps_chw(&m, RONELD_DTYPE_U8, maps, k, h, w);
        if (i >= warmup) {
            CALLGRIND_ZERO_STATS;
            CALLGRIND_TOGGLE_COLLECT;
        }
        roneld_status_t st = roneld_process(tracker, &m, res);
        if (i >= warmup) {
            CALLGRIND_TOGGLE_COLLECT;
            CALLGRIND_DUMP_STATS;
        }
        if (st != RONELD_OK) {
            fprintf(stderr, "worst_case: frame %u: %s\n", i, roneld_status_str(st));
            return 1;
        }
        if (i >= warmup) {
            printf("frame %u tracks %u detected %u points", i, res->n_tracked, res->n_detected);
            for (uint32_t j = 0U; j < k; j++) {
                printf(" %u", res->n_points[j]);
            }
            printf("\n");
        }
    }
    if (raw != NULL) {
        fclose(raw);
    }
    free(maps);
    free(tracker);
    free(res);
    return 0;
}

/*
 * golden_gen.c - writes the golden data of the Cortex-M test as C source:
 * synthetic drive frames (synth_maps.c) and what the HOST build of libroneld
 * returns for them under each run of golden_runs (firmware/golden_run.c does
 * the feeding and recording on both sides).
 *
 * Usage: golden_gen OUT.c COUNT HEIGHT WIDTH FRAMES SEED
 * The maps are made here at build time; nothing is copied from a data set.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "golden_run.h"
#include "synth_maps.h"

#define GEN_ARGS           7
#define GEN_BYTES_PER_LINE 40U

/* The runs the target replays: the three presets on U8 CHW, v2 on F32 HWC, and
 * v2 lanes-in with and without slot hints and confidences. */
static const golden_run_t gen_runs[] = {
    {(uint8_t)RONELD_PRESET_RONELDV2, (uint8_t)RONELD_DTYPE_U8, 0U, 0U},
    {(uint8_t)RONELD_PRESET_RONELD, (uint8_t)RONELD_DTYPE_U8, 0U, 0U},
    {(uint8_t)RONELD_PRESET_RONELDV2, (uint8_t)RONELD_DTYPE_F32, 1U, 0U},
    {(uint8_t)RONELD_PRESET_RONELDV2, (uint8_t)RONELD_DTYPE_U8, 0U, 1U},
    {(uint8_t)RONELD_PRESET_RONELDV2, (uint8_t)RONELD_DTYPE_U8, 0U, 2U},
    {(uint8_t)RONELD_PRESET_ROBUST, (uint8_t)RONELD_DTYPE_U8, 0U, 0U},
};
#define GEN_RUNS (sizeof(gen_runs) / sizeof(gen_runs[0]))

static void gen_float(FILE *f, float v)
{
    if (isnan(v)) {
        fputs("__builtin_nanf(\"\")", f);
    } else if (isinf(v)) {
        fputs(v > 0.0f ? "__builtin_inff()" : "-__builtin_inff()", f);
    } else {
        char buf[32];
        (void)snprintf(buf, sizeof(buf), "%.9g", (double)v);
        /* a C float constant needs a point or an exponent before its suffix */
        fprintf(f, "%s%sf", buf, (strpbrk(buf, ".e") == NULL) ? ".0" : "");
    }
}

static void gen_floats(FILE *f, const float *v, uint32_t n)
{
    fputs("{", f);
    for (uint32_t i = 0U; i < n; i++) {
        gen_float(f, v[i]);
        fputs(i + 1U < n ? "," : "", f);
    }
    fputs("}", f);
}

static void gen_lane(FILE *f, const golden_lane_t *l)
{
    const float head[9] = {l->r,        l->theta, l->a,          l->b,     l->top_y,
                           l->bottom_y, l->sigma, l->confidence, l->weight};
    fputs("{", f);
    for (uint32_t i = 0U; i < 9U; i++) {
        gen_float(f, head[i]);
        fputs(",", f);
    }
    fprintf(f, "%uU,%uU,%u,%u,%u,%u,%u,%u,\n", l->track_id, l->frames_tracked, l->present,
            l->is_curve, l->drawn_as_curve, l->seen, l->map_index, l->n_points);
    gen_floats(f, l->px, RONELD_MAX_POINTS);
    fputs(",\n", f);
    gen_floats(f, l->py, RONELD_MAX_POINTS);
    fprintf(f, ",\n%d,%uU,{", l->poly_status, l->poly_count);
    for (uint32_t i = 0U; i < GOLDEN_POLY_POINTS; i++) {
        gen_floats(f, l->poly[i], 2U);
        fputs(i + 1U < GOLDEN_POLY_POINTS ? "," : "", f);
    }
    fprintf(f, "},%d}", l->slot);
}

static void gen_frame(FILE *f, const golden_frame_t *g)
{
    fprintf(f, "{%d,%uU,", g->status, g->frame);
    gen_float(f, g->threshold);
    fprintf(f, ",%u,%u,%u,{\n", g->curve_mode, g->n_detected, g->n_tracked);
    gen_lane(f, &g->lanes[0]);
    fputs(",\n", f);
    gen_lane(f, &g->lanes[1]);
    fprintf(f, "},%uU,{", g->n_lanes);
    for (uint32_t i = 0U; i < g->n_lanes; i++) {
        fputs(i > 0U ? ",\n" : "\n", f);
        gen_lane(f, &g->all_lanes[i]);
    }
    fputs("}}", f);
}

/* Every run over the frames on the host; returns the frames that failed (-1: init failed). */
static int32_t gen_expect(const uint8_t *maps, uint32_t k, uint32_t h, uint32_t w, uint32_t frames,
                          float *scratch, roneld_tracker_t *tracker, roneld_result_t *res,
                          golden_frame_t *expect)
{
    const size_t frame_len = (size_t)k * h * w;
    int32_t failures = 0;
    for (uint32_t r = 0U; r < GEN_RUNS; r++) {
        roneld_config_t cfg;
        (void)roneld_config_default(&cfg, (roneld_preset_t)gen_runs[r].preset);
        if (roneld_init(tracker, &cfg) != RONELD_OK) {
            fprintf(stderr, "golden_gen: roneld_init failed for run %u\n", r);
            return -1;
        }
        for (uint32_t i = 0U; i < frames; i++) {
            roneld_status_t st;
            if (gen_runs[r].lanes_in != 0U) {
                roneld_lane_in_t lanes[RONELD_MAX_INPUT_LANES];
                uint32_t n = 0U;
                golden_feed_lanes(&maps[i * frame_len], &gen_runs[r], k, h, w, lanes, &n);
                st = roneld_process_lanes(tracker, lanes, n, w, h, res);
            } else {
                roneld_maps_t m;
                golden_feed(&maps[i * frame_len], &gen_runs[r], k, h, w, scratch, &m);
                st = roneld_process(tracker, &m, res);
            }
            golden_capture(st, res, &expect[r * frames + i]);
            failures += (st != RONELD_OK) ? 1 : 0;
        }
    }
    return failures;
}

/* The C source of the golden data: sizes, runs, probe statuses, expected frames, maps. */
static void gen_write(FILE *f, const uint8_t *maps, uint32_t k, uint32_t h, uint32_t w,
                      uint32_t frames, float *scratch, roneld_tracker_t *tracker,
                      const golden_frame_t *expect)
{
    const size_t frame_len = (size_t)k * h * w;
    fprintf(f,
            "/* Generated by tools/embedded/golden_gen.c from synthetic frames; do not edit. */\n");
    fprintf(f, "#include \"golden.h\"\n\n");
    fprintf(f, "const uint32_t golden_count = %uU, golden_height = %uU, golden_width = %uU;\n", k,
            h, w);
    fprintf(f, "const uint32_t golden_frames = %uU, golden_run_count = %uU;\n", frames,
            (unsigned)GEN_RUNS);
    fprintf(f, "float golden_scratch[%zuU];\n", frame_len);
    fprintf(f, "const golden_run_t golden_runs[] = {\n");
    for (uint32_t r = 0U; r < GEN_RUNS; r++) {
        fprintf(f, "{%u,%u,%u,%u},\n", gen_runs[r].preset, gen_runs[r].dtype, gen_runs[r].hwc,
                gen_runs[r].lanes_in);
    }
    fprintf(f, "};\nconst golden_probe_t golden_probes[] = {\n");
    for (uint32_t p = 0U; p < (uint32_t)GOLDEN_PROBE_KIND_COUNT; p++) {
        int32_t st = golden_probe(p, tracker, maps, k, h, w, scratch);
        fprintf(f, "{%u,%d},\n", p, st);
    }
    fprintf(f, "};\nconst uint32_t golden_probe_count = %uU;\n", (unsigned)GOLDEN_PROBE_KIND_COUNT);
    fprintf(f, "const golden_frame_t golden_expect[] = {\n");
    for (uint32_t i = 0U; i < GEN_RUNS * frames; i++) {
        gen_frame(f, &expect[i]);
        fputs(",\n", f);
    }
    fprintf(f, "};\nconst uint8_t golden_maps[] = {\n");
    for (size_t i = 0U; i < frame_len * frames; i++) {
        fprintf(f, "%u%s", maps[i], ((i + 1U) % GEN_BYTES_PER_LINE == 0U) ? ",\n" : ",");
    }
    fprintf(f, "};\n");
}

int main(int argc, char **argv)
{
    if (argc != GEN_ARGS) {
        fprintf(stderr, "usage: %s OUT.c COUNT HEIGHT WIDTH FRAMES SEED\n", argv[0]);
        return 2;
    }
    const uint32_t k = (uint32_t)strtoul(argv[2], NULL, 10);
    const uint32_t h = (uint32_t)strtoul(argv[3], NULL, 10);
    const uint32_t w = (uint32_t)strtoul(argv[4], NULL, 10);
    const uint32_t frames = (uint32_t)strtoul(argv[5], NULL, 10);
    const uint32_t seed = (uint32_t)strtoul(argv[6], NULL, 10);
    const size_t frame_len = (size_t)k * h * w;
    if ((k == 0U) || (h == 0U) || (w == 0U) || (frames == 0U)) {
        fprintf(stderr, "golden_gen: COUNT, HEIGHT, WIDTH and FRAMES must be positive\n");
        return 2;
    }
    uint8_t *maps = malloc(frame_len * frames);
    float *scratch = malloc(frame_len * sizeof(float));
    roneld_tracker_t *tracker = malloc(sizeof(*tracker));
    roneld_result_t *res = malloc(sizeof(*res));
    golden_frame_t *expect = calloc(GEN_RUNS * frames, sizeof(*expect));
    FILE *f = fopen(argv[1], "w");
    if ((maps == NULL) || (scratch == NULL) || (tracker == NULL) || (res == NULL) ||
        (expect == NULL) || (f == NULL)) {
        fprintf(stderr, "golden_gen: cannot allocate or open %s\n", argv[1]);
        return 1;
    }
    for (uint32_t i = 0U; i < frames; i++) {
        synth_frame(&maps[i * frame_len], k, h, w, SYNTH_DRIVE, i, seed);
    }
    int32_t failures = gen_expect(maps, k, h, w, frames, scratch, tracker, res, expect);
    if (failures < 0) {
        return 1;
    }
    if (failures != 0) {
        fprintf(stderr, "golden_gen: %d frames failed on the host; golden data would be useless\n",
                failures);
        return 1;
    }
    gen_write(f, maps, k, h, w, frames, scratch, tracker, expect);
    if (fclose(f) != 0) {
        fprintf(stderr, "golden_gen: cannot write %s\n", argv[1]);
        return 1;
    }
    free(maps);
    free(scratch);
    free(tracker);
    free(res);
    free(expect);
    return 0;
}

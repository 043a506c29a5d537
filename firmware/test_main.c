/*
 * test_main.c - the firmware-style test program for the Cortex-M targets.
 *
 * Replays the golden frames (build/golden/golden_data.c, made on the host by
 * tools/embedded/golden_gen.c) through libroneld on the target, run by run,
 * and compares every result with what the host build of the same library
 * returned. Also repeats the bad-argument calls, and measures the stack that
 * roneld_process() and roneld_process_lanes() used (stack painting). Runs
 * with lanes_in feed the same frames as detected lanes. Exit status 0 = all matched.
 *
 * Tolerances (float rounding differs between host and target: another
 * compiler, and newlib's expf/atan2f may differ from glibc's by 1 ulp):
 * integers and flags exactly; pixel quantities within GOLDEN_TOL_PX;
 * angles, slopes and confidences within GOLDEN_TOL_UNIT; weights within
 * GOLDEN_TOL_REL of their size. The largest differences seen are printed.
 */
#include <stdint.h>

#include "golden.h"
#include "golden_run.h"
#include "roneld.h"
#include "roneld_stages.h"
#include "semihost.h"
#include "stack_meter.h"

#define GOLDEN_TOL_PX    0.01f   /* px: 1/3 of the cache's 1/32 px point quantisation */
#define GOLDEN_TOL_UNIT  1.0e-4f /* rad, px/row and [0, 1] confidences */
#define GOLDEN_TOL_REL   1.0e-4f /* relative, for weights */
#define TEST_MAX_REPORTS 20U     /* mismatch lines printed before going quiet */

static roneld_tracker_t test_tracker;
static roneld_result_t test_result;
static uint32_t test_mismatches;
static float test_worst_px, test_worst_unit, test_worst_rel;

static float test_abs(float v)
{
    return (v < 0.0f) ? -v : v;
}

static void test_where(uint32_t run, uint32_t frame, const char *what)
{
    test_mismatches++;
    if (test_mismatches <= TEST_MAX_REPORTS) {
        sh_puts("MISMATCH run ");
        sh_put_int((int32_t)run);
        sh_puts(" frame ");
        sh_put_int((int32_t)frame);
        sh_puts(": ");
        sh_puts(what);
    }
}

static void test_int(uint32_t run, uint32_t frame, const char *what, int32_t got, int32_t want)
{
    if (got != want) {
        test_where(run, frame, what);
        if (test_mismatches <= TEST_MAX_REPORTS) {
            sh_puts(" got ");
            sh_put_int(got);
            sh_puts(" want ");
            sh_put_int(want);
            sh_puts("\n");
        }
    }
}

/* kind 0: px, 1: unit, 2: relative */
static void test_float(uint32_t run, uint32_t frame, const char *what, float got, float want,
                       uint32_t kind)
{
    float diff = test_abs(got - want);
    float tol = GOLDEN_TOL_PX;
    float *worst = &test_worst_px;
    if (kind == 1U) {
        tol = GOLDEN_TOL_UNIT;
        worst = &test_worst_unit;
    } else if (kind == 2U) {
        float size = test_abs(want);
        diff = (size > 1.0f) ? diff / size : diff;
        tol = GOLDEN_TOL_REL;
        worst = &test_worst_rel;
    }
    if (diff > *worst) {
        *worst = diff;
    }
    if (!(diff <= tol)) {
        test_where(run, frame, what);
        if (test_mismatches <= TEST_MAX_REPORTS) {
            sh_puts(" got ");
            sh_put_float(got, 5U);
            sh_puts(" want ");
            sh_put_float(want, 5U);
            sh_puts("\n");
        }
    }
}

static void test_lane(uint32_t run, uint32_t frame, const golden_lane_t *g, const golden_lane_t *w)
{
    test_int(run, frame, "present", g->present, w->present);
    if ((g->present == 0U) || (w->present == 0U)) {
        return;
    }
    test_int(run, frame, "track_id", (int32_t)g->track_id, (int32_t)w->track_id);
    test_int(run, frame, "frames_tracked", (int32_t)g->frames_tracked, (int32_t)w->frames_tracked);
    test_int(run, frame, "is_curve", g->is_curve, w->is_curve);
    test_int(run, frame, "drawn_as_curve", g->drawn_as_curve, w->drawn_as_curve);
    test_int(run, frame, "seen", g->seen, w->seen);
    test_int(run, frame, "map_index", g->map_index, w->map_index);
    test_int(run, frame, "n_points", g->n_points, w->n_points);
    test_int(run, frame, "slot", g->slot, w->slot);
    test_float(run, frame, "r", g->r, w->r, 0U);
    test_float(run, frame, "theta", g->theta, w->theta, 1U);
    test_float(run, frame, "a", g->a, w->a, 1U);
    test_float(run, frame, "b", g->b, w->b, 0U);
    test_float(run, frame, "top_y", g->top_y, w->top_y, 0U);
    test_float(run, frame, "bottom_y", g->bottom_y, w->bottom_y, 0U);
    test_float(run, frame, "sigma", g->sigma, w->sigma, 0U);
    test_float(run, frame, "confidence", g->confidence, w->confidence, 1U);
    test_float(run, frame, "weight", g->weight, w->weight, 2U);
    for (uint32_t i = 0U; (i < w->n_points) && (i < RONELD_MAX_POINTS); i++) {
        test_float(run, frame, "point x", g->px[i], w->px[i], 0U);
        test_float(run, frame, "point y", g->py[i], w->py[i], 0U);
    }
    test_int(run, frame, "polyline status", g->poly_status, w->poly_status);
    test_int(run, frame, "polyline count", (int32_t)g->poly_count, (int32_t)w->poly_count);
    for (uint32_t i = 0U; (i < GOLDEN_POLY_POINTS) && (i < w->poly_count); i++) {
        test_float(run, frame, "polyline x", g->poly[i][0], w->poly[i][0], 0U);
        test_float(run, frame, "polyline y", g->poly[i][1], w->poly[i][1], 0U);
    }
}

static void test_frame(uint32_t run, uint32_t frame, const golden_frame_t *g,
                       const golden_frame_t *w)
{
    test_int(run, frame, "status", g->status, w->status);
    test_int(run, frame, "frame", (int32_t)g->frame, (int32_t)w->frame);
    test_float(run, frame, "threshold", g->threshold, w->threshold, 1U);
    test_int(run, frame, "curve_mode", g->curve_mode, w->curve_mode);
    test_int(run, frame, "n_detected", g->n_detected, w->n_detected);
    test_int(run, frame, "n_tracked", g->n_tracked, w->n_tracked);
    test_lane(run, frame, &g->lanes[0], &w->lanes[0]);
    test_lane(run, frame, &g->lanes[1], &w->lanes[1]);
    test_int(run, frame, "n_lanes", (int32_t)g->n_lanes, (int32_t)w->n_lanes);
    for (uint32_t i = 0U; (i < w->n_lanes) && (i < g->n_lanes); i++) {
        test_lane(run, frame, &g->all_lanes[i], &w->all_lanes[i]);
    }
}

/* Row maximum at every alignment: 1 x 2 x w maps (the threshold pass reads
 * both rows as one 2w-byte segment) at byte offsets 0..7 of a buffer, with
 * the one 255 at every position over a background <= 100, so T == 85 only if
 * the scan saw that byte (the SIMD scan's head, word and tail loops). */
#define TEST_EDGE_OFFSETS 8U
#define TEST_EDGE_MAX_W   40U
static uint8_t test_edge_buf[TEST_EDGE_OFFSETS + 2U * TEST_EDGE_MAX_W];

static uint32_t test_scan_edges(void)
{
    uint32_t cases = 0U;
    for (uint32_t off = 0U; off < TEST_EDGE_OFFSETS; off++) {
        for (uint32_t w = 1U; w <= TEST_EDGE_MAX_W; w++) {
            for (uint32_t j = 0U; j < 2U * w; j++) {
                for (uint32_t i = 0U; i < sizeof(test_edge_buf); i++) {
                    test_edge_buf[i] = (uint8_t)((i * 37U + w * 11U + off) % 101U);
                }
                test_edge_buf[off + j] = 255U;
                roneld_maps_t maps;
                float t = 0.0f;
                float raw = 0.0f;
                roneld_status_t st =
                    roneld_maps_chw(&maps, RONELD_DTYPE_U8, &test_edge_buf[off], 1U, 2U, w);
                if (st == RONELD_OK) {
                    st = roneld_threshold(&maps, &t, &raw);
                }
                if ((st != RONELD_OK) || (raw != 85.0f)) {
                    sh_puts("scan edge: offset ");
                    sh_put_int((int32_t)off);
                    sh_puts(" width ");
                    sh_put_int((int32_t)w);
                    sh_puts(" position ");
                    sh_put_int((int32_t)j);
                    sh_puts(" wrong threshold\n");
                    test_mismatches++;
                }
                cases++;
            }
        }
    }
    return cases;
}

/* Process one frame (maps, or lanes when `lanes` is not NULL) with the stack
 * painted; returns the status, updates *deepest. */
static roneld_status_t test_process(const roneld_maps_t *maps, const roneld_lane_in_t *lanes,
                                    uint32_t n_lanes, uint32_t *deepest) __attribute__((noinline));
static roneld_status_t test_process(const roneld_maps_t *maps, const roneld_lane_in_t *lanes,
                                    uint32_t n_lanes, uint32_t *deepest)
{
    stack_paint();
    const uint32_t sp = stack_pointer();
    roneld_status_t st = (lanes != NULL)
                             ? roneld_process_lanes(&test_tracker, lanes, n_lanes, golden_width,
                                                    golden_height, &test_result)
                             : roneld_process(&test_tracker, maps, &test_result);
    uint32_t used = stack_used_below(sp);
    if (used > *deepest) {
        *deepest = used;
    }
    return st;
}

int main(void)
{
    static golden_frame_t got;
    const size_t frame_len = (size_t)golden_count * golden_height * golden_width;
    uint32_t deepest = 0U;
    uint32_t lanes = 0U;
    for (uint32_t run = 0U; run < golden_run_count; run++) {
        roneld_config_t cfg;
        const golden_run_t *r = &golden_runs[run];
        (void)roneld_config_default(&cfg, (roneld_preset_t)r->preset);
        test_int(run, 0U, "init", (int32_t)roneld_init(&test_tracker, &cfg), (int32_t)RONELD_OK);
        for (uint32_t i = 0U; i < golden_frames; i++) {
            roneld_maps_t maps;
            roneld_lane_in_t in[RONELD_MAX_INPUT_LANES];
            uint32_t n_in = 0U;
            roneld_status_t st;
            if (r->lanes_in != 0U) {
                golden_feed_lanes(&golden_maps[i * frame_len], r, golden_count, golden_height,
                                  golden_width, in, &n_in);
                st = test_process(NULL, in, n_in, &deepest);
            } else {
                golden_feed(&golden_maps[i * frame_len], r, golden_count, golden_height,
                            golden_width, golden_scratch, &maps);
                st = test_process(&maps, NULL, 0U, &deepest);
            }
            golden_capture(st, &test_result, &got);
            test_frame(run, i, &got, &golden_expect[run * golden_frames + i]);
            lanes += (uint32_t)got.lanes[0].present + (uint32_t)got.lanes[1].present;
        }
    }
    for (uint32_t p = 0U; p < golden_probe_count; p++) {
        int32_t st = golden_probe(golden_probes[p].kind, &test_tracker, golden_maps, golden_count,
                                  golden_height, golden_width, golden_scratch);
        test_int(p, 0U, "bad-argument probe status", st, golden_probes[p].status);
    }
    uint32_t edge_cases = test_scan_edges();
    sh_puts("scan edges: ");
    sh_put_int((int32_t)edge_cases);
    sh_puts(" row maxima at offsets 0-7\n");
    sh_puts("golden: ");
    sh_put_int((int32_t)golden_run_count);
    sh_puts(" runs x ");
    sh_put_int((int32_t)golden_frames);
    sh_puts(" frames of ");
    sh_put_int((int32_t)golden_count);
    sh_puts("x");
    sh_put_int((int32_t)golden_height);
    sh_puts("x");
    sh_put_int((int32_t)golden_width);
    sh_puts(", ");
    sh_put_int((int32_t)lanes);
    sh_puts(" lanes, ");
    sh_put_int((int32_t)golden_probe_count);
    sh_puts(" bad-argument probes\nlargest difference: px ");
    sh_put_float(test_worst_px, 6U);
    sh_puts(", rad/unit ");
    sh_put_float(test_worst_unit, 6U);
    sh_puts(", weight (relative) ");
    sh_put_float(test_worst_rel, 6U);
    sh_puts("\nstack used by roneld_process / roneld_process_lanes (measured): ");
    sh_put_int((int32_t)deepest);
    sh_puts(" bytes\nsizeof(roneld_tracker_t) = ");
    sh_put_int((int32_t)sizeof(roneld_tracker_t));
    sh_puts("\n");
    if ((test_mismatches != 0U) || (lanes == 0U)) {
        sh_puts("FAIL: ");
        sh_put_int((int32_t)test_mismatches);
        sh_puts(" mismatches");
        sh_puts((lanes == 0U) ? " and no lane at all\n" : "\n");
        return 1;
    }
    sh_puts("PASS\n");
    return 0;
}

/*
 * roneld_match.c - spec 2.6: the RMS distance between two lane lines over the
 * image rows (closed form), and matching this frame's detections to the
 * tracked lanes: RONELD within W/200, RONELDv2 within k * sigma of the
 * detection; each detection takes its closest candidate, and a tracked lane
 * keeps only the closest of the detections that chose it.
 */
#include "roneld_internal.h"

float roneld_lane_distance_f32(float a1, float b1, float a2, float b2, float height)
{
    /* mean over y in [0, h] of (da*y + db)^2 = da^2 h^2/3 + da db h + db^2 */
    float da = a1 - a2;
    float db = b1 - b2;
    float h = height;
    float m = da * da * h * h / 3.0f + da * db * h + db * db;
    /* a NaN argument gives NaN, never the perfect match 0 */
    return m > 0.0f ? sqrtf(m) : (isnan(m) ? m : 0.0f);
}

/* Each detection's closest tracked lane within the match distance (ties: the
 * lower, older cache index) into det_match / det_dist; -1 for none. */
static void match_closest(roneld_tracker_t *t, float height, float width)
{
    const roneld_config_t *cfg = &t->cfg;
    float ta[RONELD_MAX_TRACKS];
    float tb[RONELD_MAX_TRACKS];
    for (uint32_t j = 0U; j < t->n_tracks; ++j) {
        roneld_track_line(&t->tracks[j], &ta[j], &tb[j]);
    }
    for (uint32_t i = 0U; i < t->n_dets; ++i) {
        const roneld_track_t *d = &t->dets[i];
        float da;
        float db;
        roneld_track_line(d, &da, &db);
        int best = -1;
        float best_d = 0.0f;
        for (uint32_t j = 0U; j < t->n_tracks; ++j) {
            float dist = roneld_lane_distance_f32(da, db, ta[j], tb[j], height);
            int ok = cfg->use_sigma_match ? (dist <= cfg->match_sigma * d->sigma)
                                          : (dist < cfg->match_width_ratio * width);
            /* strict <: ties go to the lower (older) cache index */
            if (ok && (best < 0 || dist < best_d)) {
                best = (int)j;
                best_d = dist;
            }
        }
        t->det_match[i] = (int8_t)best;
        t->det_dist[i] = best_d;
    }
}

/* A tracked lane takes at most one detection: the closest (ties: lower
 * detection index); the others are unmatched and start new tracks. */
static void match_unique(roneld_tracker_t *t)
{
    for (uint32_t i = 0U; i < t->n_dets; ++i) {
        if (t->det_match[i] < 0) {
            continue;
        }
        for (uint32_t k = 0U; k < t->n_dets; ++k) {
            if (k == i || t->det_match[k] != t->det_match[i]) {
                continue;
            }
            int k_wins =
                t->det_dist[k] < t->det_dist[i] || (t->det_dist[k] == t->det_dist[i] && k < i);
            if (k_wins) {
                t->det_match[i] = -1;
                break;
            }
        }
    }
}

void roneld_match_detections(roneld_tracker_t *t, float height, float width)
{
    match_closest(t, height, width);
    match_unique(t);
}

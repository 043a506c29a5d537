/*
 * roneld_cache.c - spec 2.7-2.9: the fixed-capacity lane cache. Per frame:
 * matched tracks take the detection's weight update and (RONELDv2) merge
 * lines; unseen tracks decay; tracks below the weight floor are removed;
 * unmatched detections become new tracks, evicting the lowest-weight track
 * (ties: the oldest) when the cache is full. The cache keeps tracks in
 * creation order, so "lower index" means "older" everywhere.
 */
#include "roneld_internal.h"

/* Frame counter of a track saturates instead of wrapping. */
#define CACHE_FRAMES_MAX 65535U

/* Remove cache slot i, keeping the order of the others. */
static void cache_remove(roneld_tracker_t *t, uint32_t i)
{
    for (uint32_t j = i; j + 1U < t->n_tracks; ++j) {
        t->tracks[j] = t->tracks[j + 1U];
    }
    t->n_tracks = (uint8_t)(t->n_tracks - 1U);
}

/* A detection updates the track it matched: its weight (2.7) and, with
 * merging on, its line and sigma (2.8). */
static void cache_update_matched(roneld_tracker_t *t, roneld_track_t *track,
                                 const roneld_track_t *det, float dist)
{
    const roneld_config_t *cfg = &t->cfg;
    float prev_w = track->weight;
    float w_f = det->weight;
    float r = det->r;
    float theta = det->theta;
    float sigma = det->sigma;
    /* merge gate (docs/ALGORITHM.md 7.5): a match farther than merge_gate sigmas
     * of the detection (the lane moved) keeps the detection's line */
    int gated = cfg->merge_gate > 0.0f && !(dist <= cfg->merge_gate * det->sigma);
    if (cfg->use_merge && !gated) {
        roneld_merge_line(track, det, &r, &theta, &sigma);
    }
    uint32_t id = track->id;
    uint32_t frames = track->frames;
    *track = *det; /* points, curve flag and map are the detection's (spec 2.8) */
    track->r = r;
    track->theta = theta;
    track->sigma = sigma;
    track->id = id;
    track->frames = (uint16_t)(frames < CACHE_FRAMES_MAX ? frames + 1U : frames);
    track->weight = roneld_weight_next_f32_unchecked(cfg, RONELD_WEIGHT_MATCHED, prev_w, w_f);
    track->seen = 1U;
}

/* Slot to evict for a new lane: the lowest weight among the tracks that were
 * in the cache before this frame's insertions (ties: the oldest), or among
 * all when every slot already holds a new lane. */
static uint32_t cache_victim(const roneld_tracker_t *t, uint32_t n_old)
{
    uint32_t lim = n_old > 0U ? n_old : t->n_tracks;
    uint32_t v = 0U;
    for (uint32_t j = 1U; j < lim; ++j) {
        if (t->tracks[j].weight < t->tracks[v].weight) {
            v = j;
        }
    }
    return v;
}

/* 2.7/2.8: matched tracks update, unseen tracks decay. */
static void cache_age(roneld_tracker_t *t)
{
    const roneld_config_t *cfg = &t->cfg;
    int8_t matched_by[RONELD_MAX_TRACKS];
    for (uint32_t j = 0U; j < t->n_tracks; ++j) {
        matched_by[j] = -1;
    }
    for (uint32_t i = 0U; i < t->n_dets; ++i) {
        if (t->det_match[i] >= 0) {
            matched_by[t->det_match[i]] = (int8_t)i;
        }
    }
    for (uint32_t j = 0U; j < t->n_tracks; ++j) {
        roneld_track_t *tr = &t->tracks[j];
        if (matched_by[j] >= 0) {
            cache_update_matched(t, tr, &t->dets[matched_by[j]], t->det_dist[matched_by[j]]);
        } else {
            tr->weight =
                roneld_weight_next_f32_unchecked(cfg, RONELD_WEIGHT_UNSEEN, tr->weight, 0.0f);
            tr->seen = 0U;
            tr->unseen = (uint8_t)(tr->unseen < UINT8_MAX ? tr->unseen + 1U : tr->unseen);
        }
    }
}

/* 2.9: removal below the floor; written so that a NaN or infinite weight
 * (which no comparison with the floor would catch) is removed as well. */
static void cache_drop_weak(roneld_tracker_t *t)
{
    uint32_t j = 0U;
    while (j < t->n_tracks) {
        float w = t->tracks[j].weight;
        if (!(w >= t->cfg.weight_floor) || !(w <= FLT_MAX)) {
            cache_remove(t, j);
        } else {
            ++j;
        }
    }
}

/* 2.9: insertion of the unmatched detections as new lanes, in map order,
 * evicting when full. */
static void cache_insert_new(roneld_tracker_t *t)
{
    const roneld_config_t *cfg = &t->cfg;
    uint32_t n_old = t->n_tracks;
    for (uint32_t i = 0U; i < t->n_dets; ++i) {
        if (t->det_match[i] >= 0) {
            continue;
        }
        if (t->n_tracks >= cfg->cache_capacity) {
            uint32_t v = cache_victim(t, n_old);
            cache_remove(t, v);
            if (n_old > 0U && v < n_old) {
                --n_old;
            }
        }
        roneld_track_t *tr = &t->tracks[t->n_tracks];
        *tr = t->dets[i];
        tr->weight =
            roneld_weight_next_f32_unchecked(cfg, RONELD_WEIGHT_NEW, 0.0f, t->dets[i].weight);
        tr->id = t->next_id;
        t->next_id = t->next_id == UINT32_MAX ? 1U : t->next_id + 1U;
        tr->frames = 1U;
        tr->seen = 1U;
        t->n_tracks = (uint8_t)(t->n_tracks + 1U);
    }
}

void roneld_cache_update(roneld_tracker_t *t)
{
    cache_age(t);
    cache_drop_weak(t);
    cache_insert_new(t);
}

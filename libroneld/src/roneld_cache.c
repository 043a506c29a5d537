/*
 * roneld_cache.c - spec 2.7-2.9: the fixed-capacity lane cache. Per frame:
 * matched tracks take the detection's weight update and (RONELDv2) merge
 * lines; unseen tracks decay; tracks below the weight floor are removed;
 * unmatched detections become new tracks, evicting the lowest-weight track
 * (ties: the oldest) when the cache is full. The cache keeps tracks in
 * creation order, so "lower index" means "older" everywhere.
 * Also the conversion between the working lane and the compact cache form.
 */
#include "roneld_internal.h"

/* Frame counter of a track saturates instead of wrapping. */
#define CACHE_FRAMES_MAX 65535U

void roneld_track_store(roneld_track_t *det, const roneld_work_t *work,
                        const roneld_lane_info_t *info, uint32_t map)
{
    roneld_line_to_hesse_f32(info->a, info->b, &det->r, &det->theta);
    det->sigma = info->sigma;
    det->weight = info->frame_weight;
    det->id = 0U;
    det->frames = 1U;
    det->n = (uint8_t)info->n;
    det->map = (uint8_t)map;
    det->curve = info->curve;
    det->seen = 1U;
    det->unseen = 0U;
    det->reserved_ = 0U;
    for (uint32_t i = 0U; i < info->n; ++i) {
        det->pts[i].x_q4 = roneld_q16(work->x[i], RONELD_Q_POS);
        det->pts[i].y_q4 = roneld_q16(work->y[i], RONELD_Q_POS);
        det->pts[i].conf_q16 = roneld_q16(work->c[i], RONELD_Q_CONF);
        det->pts[i].sigma_q8 = roneld_q16(work->s[i], RONELD_Q_SIGMA);
    }
}

void roneld_track_export(const roneld_track_t *track, roneld_lane_t *lane)
{
    unsigned char *raw = (unsigned char *)lane;
    for (size_t i = 0U; i < sizeof(*lane); ++i) {
        raw[i] = 0U;
    }
    lane->present = 1U;
    lane->r = track->r;
    lane->theta = track->theta;
    roneld_track_line(track, &lane->a, &lane->b);
    lane->sigma = track->sigma;
    lane->weight = track->weight;
    lane->track_id = track->id;
    lane->frames_tracked = track->frames;
    lane->is_curve = track->curve;
    lane->seen = track->seen;
    lane->map_index = track->map;
    lane->n_points = track->n;
    float csum = 0.0f;
    for (uint32_t i = 0U; i < track->n; ++i) {
        roneld_point_t *p = &lane->points[i];
        p->x = roneld_unq16(track->pts[i].x_q4, RONELD_Q_POS);
        p->y = roneld_unq16(track->pts[i].y_q4, RONELD_Q_POS);
        p->confidence = roneld_unq16(track->pts[i].conf_q16, RONELD_Q_CONF);
        p->sigma = roneld_unq16(track->pts[i].sigma_q8, RONELD_Q_SIGMA);
        csum += p->confidence * p->confidence;
    }
    if (track->n > 0U) {
        lane->confidence = sqrtf(csum / (float)track->n);
        lane->top_y = lane->points[0].y;
        lane->bottom_y = lane->points[track->n - 1U].y;
    }
}

/* Remove cache slot i, keeping the order of the others. */
static void cache_remove(roneld_tracker_t *t, uint32_t i)
{
    for (uint32_t j = i; j + 1U < t->n_tracks; ++j) {
        t->tracks[j] = t->tracks[j + 1U];
    }
    t->n_tracks = (uint8_t)(t->n_tracks - 1U);
}

/* Detection i updates the matched track j (weights 2.7, merge 2.8). */
static void cache_update_matched(roneld_tracker_t *t, roneld_track_t *track,
                                 const roneld_track_t *det)
{
    const roneld_config_t *cfg = &t->cfg;
    float prev_w = track->weight;
    float w_f = det->weight;
    float r = det->r;
    float theta = det->theta;
    float sigma = det->sigma;
    if (cfg->use_merge) {
        float z = roneld_merge_zeta_f32(w_f, det->sigma, prev_w, track->sigma);
        r = z * det->r + (1.0f - z) * track->r;
        theta = z * det->theta + (1.0f - z) * track->theta;
        sigma = z * det->sigma + (1.0f - z) * track->sigma;
    }
    uint32_t id = track->id;
    uint32_t frames = track->frames;
    *track = *det; /* points, curve flag and map are the detection's (spec 2.8) */
    track->r = r;
    track->theta = theta;
    track->sigma = sigma;
    track->id = id;
    track->frames = (uint16_t)(frames < CACHE_FRAMES_MAX ? frames + 1U : frames);
    track->weight = roneld_weight_next_internal(cfg, RONELD_WEIGHT_MATCHED, prev_w, w_f);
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

void roneld_cache_update(roneld_tracker_t *t)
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
    /* 2.7/2.8: matched tracks update, unseen tracks decay */
    for (uint32_t j = 0U; j < t->n_tracks; ++j) {
        roneld_track_t *tr = &t->tracks[j];
        if (matched_by[j] >= 0) {
            cache_update_matched(t, tr, &t->dets[matched_by[j]]);
        } else {
            tr->weight = roneld_weight_next_internal(cfg, RONELD_WEIGHT_UNSEEN, tr->weight, 0.0f);
            tr->seen = 0U;
            tr->unseen = (uint8_t)(tr->unseen < UINT8_MAX ? tr->unseen + 1U : tr->unseen);
        }
    }
    /* 2.9: removal below the floor */
    uint32_t j = 0U;
    while (j < t->n_tracks) {
        if (t->tracks[j].weight < cfg->weight_floor) {
            cache_remove(t, j);
        } else {
            ++j;
        }
    }
    /* 2.9: insertion of new lanes, in map order, evicting when full */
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
        tr->weight = roneld_weight_next_internal(cfg, RONELD_WEIGHT_NEW, 0.0f, t->dets[i].weight);
        tr->id = t->next_id;
        t->next_id = t->next_id == UINT32_MAX ? 1U : t->next_id + 1U;
        tr->frames = 1U;
        tr->seen = 1U;
        t->n_tracks = (uint8_t)(t->n_tracks + 1U);
    }
}

/*
 * roneld_track.c - the compact lane of the cache (roneld_track_t): storing a
 * lane just built (spec 2.3-2.5) as a detection, with its points quantised
 * (roneld_qpoint_t), its line x = a*y + b as that line's Hesse form, and
 * exporting a track as a caller-facing roneld_lane_t.
 */
#include <string.h>

#include "roneld_internal.h"

void roneld_track_line(const roneld_track_t *track, float *a, float *b)
{
    roneld_hesse_to_line_f32(track->r, track->theta, a, b);
}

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
    (void)memset(lane, 0, sizeof(*lane)); /* padding too: results compare bytewise */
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

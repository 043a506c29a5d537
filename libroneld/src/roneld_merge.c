/*
 * roneld_merge.c - spec 2.8 (RONELDv2): merging a matched pair. The new track
 * line is the weighted average of the tracked line and the detected line in
 * Hesse form (r, theta), with the detection's share zeta; the track's sigma
 * is merged the same way (a decision of the spec).
 */
#include "roneld_internal.h"

float roneld_merge_zeta_f32(float frame_weight, float sigma, float prev_weight, float prev_sigma)
{
    float num = frame_weight * prev_sigma;
    float den = num + prev_weight * sigma;
    if (!(den > 0.0f)) {
        return 1.0f;
    }
    float z = num / den;
    return z < 0.0f ? 0.0f : (z > 1.0f ? 1.0f : z);
}

void roneld_merge_line(const roneld_track_t *track, const roneld_track_t *det, float *r,
                       float *theta, float *sigma)
{
    float z = roneld_merge_zeta_f32(det->weight, det->sigma, track->weight, track->sigma);
    *r = z * det->r + (1.0f - z) * track->r;
    *theta = z * det->theta + (1.0f - z) * track->theta;
    *sigma = z * det->sigma + (1.0f - z) * track->sigma;
}

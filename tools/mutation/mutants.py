"""The maintained list of mutants that `make mutation` applies, one at a time.

Each mutant is one realistic slip (an operator, a constant, a condition, two swapped terms,
a dropped line) defined by a source snippet and its replacement. A libroneld mutant names no
file: the snippet is looked up in every libroneld/src/*.c and *.h file and must occur exactly
once in exactly one of them (a header's mutant rebuilds the C files that include it), so the
list survives functions moving between files; a Python mutant names its file (the snippet must
occur exactly once there). The runner fails loudly when a snippet is missing or ambiguous:
update the list in the same change that edits the code.

``ci`` marks the bounded subset that `make test` runs (the issue's seven survivors and a
spread over every pipeline step). ``tests`` names the test group a mutant runs against (see
run.py: GROUPS).

When a mutant survives and is equivalent (no input can tell it from the original), say why
in ``equivalent``; docs/TESTING.md lists them.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Mutant:
    id: str
    what: str
    find: str
    replace: str
    file: str | None = None  # None: libroneld/src/*.c or *.h, found by the snippet
    tests: str = "core"
    ci: bool = False
    equivalent: str = ""


C = [
    # ------------------------------------------------------------ 2.1 threshold, 2.2 extraction
    Mutant(
        "E01",
        "threshold T = max / 4 instead of max / 3",
        "uint32_t t = max_value / RONELD_THRESHOLD_DIVISOR;",
        "uint32_t t = max_value / (RONELD_THRESHOLD_DIVISOR + 1U);",
    ),
    Mutant("E02", "8-bit threshold floor 0 instead of 1", "return t < 1U ? 1U : t;", "return t;"),
    Mutant(
        "E03",
        "the row after a block is not skipped",
        "row += block + 1U;",
        "row += block;",
        ci=True,
    ),
    Mutant(
        "E04",
        "block height rounded up (ceil(H / 20))",
        "uint32_t block = maps->height / RONELD_STRIDE_DIVISOR;",
        "uint32_t block = (maps->height + RONELD_STRIDE_DIVISOR - 1U) / RONELD_STRIDE_DIVISOR;",
    ),
    Mutant(
        "E05",
        "block maximum ties go to the lower row",
        "        if (m > best) {",
        "        if (m >= best) {",
    ),
    Mutant(
        "E06",
        "row test > T instead of >= T",
        "if (!(first_max >= scan->threshold_raw)) {",
        "if (!(first_max > scan->threshold_raw)) {",
        ci=True,
    ),
    Mutant(
        "E07",
        "search window +- W/8 instead of +- W/4",
        "float quarter = (float)width / RONELD_WINDOW_DIVISOR;",
        "float quarter = (float)width / (2.0f * RONELD_WINDOW_DIVISOR);",
    ),
    Mutant(
        "E08",
        "float row bound: the floor of 255 v, without stepping up to v (one ulp short)",
        "    while ((float)b / RONELD_U8_MAX_F < v) {\n        ++b;\n    }\n",
        "",
    ),
    Mutant(
        "E09",
        "a block row the bound rules out skips two rows, not the rest of its pair",
        "r = extract_next_pair(r);",
        "r += RONELD_ROWMAX_ROWS;",
    ),
    # ------------------------------------------------------------ 2.1, 2.2 host row maxima
    # (roneld_rowmax.h, inline in the pass and the extraction; its Cortex-M kernels are not
    # built on the host: `make test-m7`'s golden frames on the emulated cores hold them)
    Mutant(
        "H01",
        "four 8-bit maps: the overlapping last step is not read",
        "uint32_t reads = n % RONELD_HOST_U8_STEP != 0U ? steps + 1U : steps;",
        "uint32_t reads = steps;",
    ),
    Mutant(
        "H02",
        "four 8-bit maps: the third map's bytes read from the second map",
        "{p, p + stride, p + 2U * stride, p + 3U * stride};",
        "{p, p + stride, p + stride, p + 3U * stride};",
        ci=True,
    ),
    Mutant(
        "H03",
        "one 8-bit run: the last byte of the overlapping tail step is not compared",
        "        for (uint32_t j = 0U; j < RONELD_HOST_U8_STEP; ++j) {\n"
        "            acc[j] = tail[j] > acc[j] ? tail[j] : acc[j];",
        "        for (uint32_t j = 0U; j + 1U < RONELD_HOST_U8_STEP; ++j) {\n"
        "            acc[j] = tail[j] > acc[j] ? tail[j] : acc[j];",
    ),
    Mutant(
        "H04",
        "four float maps: the steps after the last whole run are not read",
        "        roneld_rowmax_f32_run(q + (size_t)s * RONELD_HOST_F32_STEP, steps - s, mask,"
        " acc[k]);\n",
        "",
    ),
    Mutant(
        "H05",
        "one float run: the overlapping last step is not read",
        "        roneld_rowmax_f32_run(p + (n - RONELD_HOST_F32_STEP), 1U, mask, acc);\n",
        "",
    ),
    # ------------------------------------------------------------ 2.3 lane construction
    Mutant(
        "L01",
        "a 9-point lane can never be a curve (n > 9)",
        "if (n < RONELD_MIN_CURVE) {",
        "if (n <= RONELD_MIN_CURVE) {",
    ),
    Mutant(
        "L02",
        "curve test inverted (r^2 all > r^2 without the top three)",
        "return r2_all < r2_low ? 1U : 0U;",
        "return r2_all > r2_low ? 1U : 0U;",
    ),
    Mutant(
        "L03",
        "outlier removal drops trunc(0.2 n) points, without the + 1",
        "uint32_t drop = (uint32_t)(RONELD_OUTLIER_SHARE * (float)n) + 1U;",
        "uint32_t drop = (uint32_t)(RONELD_OUTLIER_SHARE * (float)n);",
    ),
    Mutant(
        "L04",
        "outlier ties drop the earlier point",
        "            if (d >= worst_d) {",
        "            if (d > worst_d) {",
        ci=True,
    ),
    Mutant(
        "L05",
        "lane confidence = median instead of RMS of the point confidences",
        "float conf = roneld_rms_f32(work->c, n);",
        "float conf = roneld_median_f32(work->c, n);",
    ),
    Mutant(
        "L06",
        "ego factor on the ego-left map only",
        "float psi = (map == cfg->ego_left_map || map == cfg->ego_right_map) ? cfg->ego_psi"
        " : 1.0f;",
        "float psi = (map == cfg->ego_left_map) ? cfg->ego_psi : 1.0f;",
        ci=True,
    ),
    Mutant(
        "L07",
        "frame weight counts the points before outlier removal",
        "info->frame_weight = psi * conf * (float)n;",
        "info->frame_weight = psi * conf * (float)info->n_extracted;",
    ),
    # ------------------------------------------------------------ 2.4 fit
    Mutant(
        "F01",
        "unweighted cross term in the fit",
        "sxy += w[i] * dy * (x[i] - mx);",
        "sxy += dy * (x[i] - mx);",
    ),
    Mutant(
        "F02",
        "r instead of r^2 in the curve test",
        "float q = (cxy * cxy) / (vx * vy);",
        "float q = fabsf(cxy) / sqrtf(vx * vy);",
    ),
    Mutant(
        "F03",
        "r^2 is 0 (not 1) when a variance is 0",
        "        *r2 = 1.0f;\n",
        "        *r2 = 0.0f;\n",
    ),
    Mutant(
        "F04",
        "Hesse angle with the wrong sign",
        "*theta = atan2f(-a, 1.0f);",
        "*theta = atan2f(a, 1.0f);",
    ),
    # ------------------------------------------------------------ 2.5 point variance
    Mutant(
        "V01",
        "search limit W/32 -> H/32",
        "float limit = cfg->search_limit_ratio * (float)maps->width;",
        "float limit = cfg->search_limit_ratio * (float)maps->height;",
        ci=True,
    ),
    Mutant(
        "V02",
        "crossing level 0.5 c_d instead of exp(-1/2) c_d",
        "float level = RONELD_EXP_M_HALF_F * *cd;",
        "float level = 0.5f * *cd;",
    ),
    Mutant(
        "V03",
        "crossing interpolated from the wrong end",
        "float frac = drop > 0.0f ? (prev - level) / drop : 0.0f;",
        "float frac = drop > 0.0f ? (level - v) / drop : 0.0f;",
    ),
    Mutant(
        "V04",
        "distance at the image edge one step too far",
        "            *dist = (float)(t - 1);\n            return 0;",
        "            *dist = (float)t;\n            return 0;",
    ),
    Mutant(
        "V05",
        "distance at the search limit one step short",
        "*dist = (float)w->limit;",
        "*dist = (float)(w->limit - 1);",
    ),
    Mutant(
        "V06",
        "hill-climb not bounded by the search limit",
        "if (move && v > *cd && s <= w->limit && s >= -w->limit) {",
        "if (move && v > *cd) {",
    ),
    Mutant(
        "V07",
        "hill-climb moves on equal samples (plateaus)",
        "if (move && v > *cd && s <= w->limit",
        "if (move && v >= *cd && s <= w->limit",
    ),
    Mutant(
        "V08",
        "sub-pixel offset with the wrong sign",
        "float d = 0.5f * (lm - lp) / curv;",
        "float d = 0.5f * (lp - lm) / curv;",
    ),
    Mutant(
        "V09",
        "point sigma = larger half-width instead of the mean",
        "point->sigma = 0.5f * scale * (d_plus + d_minus);",
        "point->sigma = scale * (d_plus > d_minus ? d_plus : d_minus);",
    ),
    Mutant(
        "V10", "moved point keeps its extracted confidence", "        point->confidence = cd;\n", ""
    ),
    Mutant(
        "V11",
        "median cap on the v2 refit weights dropped",
        "float s = w->s[i] > med ? w->s[i] : med;",
        "float s = w->s[i];",
        ci=True,
    ),
    Mutant(
        "V12",
        "sigma floor 1 px instead of 0.5 px",
        "s = s > RONELD_SIGMA_FLOOR_PX ? s : RONELD_SIGMA_FLOOR_PX;",
        "s = s > 2.0f * RONELD_SIGMA_FLOOR_PX ? s : 2.0f * RONELD_SIGMA_FLOOR_PX;",
    ),
    Mutant(
        "V13",
        "refit weights c / sigma instead of c / sigma^2",
        "wt[i] = w->c[i] / (s * s);",
        "wt[i] = w->c[i] / s;",
    ),
    Mutant(
        "V14",
        "curve normals from the already-moved previous point",
        "float lo_x = i > 0U ? px : w->x[i];\n            float lo_y = i > 0U ? py : w->y[i];",
        "float lo_x = i > 0U ? w->x[i - 1U] : w->x[i];\n"
        "            float lo_y = i > 0U ? w->y[i - 1U] : w->y[i];",
    ),
    Mutant("V15", "points not re-sorted by row after moving", "    lane_sort_rows(w, n);\n", ""),
    Mutant(
        "V16",
        "points move even with point variance off",
        "flags |= cfg->use_variance ? RONELD_WALK_MOVE : 0U;",
        "flags |= RONELD_WALK_MOVE;",
    ),
    Mutant(
        "V17",
        "sigma-weighted refit even with point variance off",
        "    if (!cfg->use_variance) {\n        return;\n    }\n    lane_sort_rows(w, n);",
        "    lane_sort_rows(w, n);",
    ),
    # ------------------------------------------------------------ 2.6 matching
    Mutant(
        "K01",
        "k-sigma with the tracked lane's sigma instead of the detection's",
        "(dist <= cfg->match_sigma * d->sigma)",
        "(dist <= cfg->match_sigma * t->tracks[j].sigma)",
        ci=True,
    ),
    Mutant(
        "K02",
        "k-sigma edge: < instead of <=",
        "(dist <= cfg->match_sigma * d->sigma)",
        "(dist < cfg->match_sigma * d->sigma)",
    ),
    Mutant(
        "K03",
        "RONELD match edge: <= instead of <",
        "(dist < cfg->match_width_ratio * width)",
        "(dist <= cfg->match_width_ratio * width)",
    ),
    Mutant(
        "K04",
        "lane distance with h^2 / 2 instead of h^2 / 3",
        "float m = da * da * h * h / 3.0f + da * db * h + db * db;",
        "float m = da * da * h * h / 2.0f + da * db * h + db * db;",
    ),
    Mutant(
        "K05",
        "closest-track ties go to the newer track",
        "if (ok && (best < 0 || dist < best_d)) {",
        "if (ok && (best < 0 || dist <= best_d)) {",
    ),
    Mutant(
        "K06",
        "a track's detection ties go to the later detection",
        "(t->det_dist[k] == t->det_dist[i] && k < i)",
        "(t->det_dist[k] == t->det_dist[i] && k > i)",
    ),
    Mutant(
        "K07",
        "a tracked lane may take several detections",
        "            if (k_wins) {",
        "            if (k_wins && 0) {",
    ),
    # ------------------------------------------------------------ 2.7 weights, 2.8 merge
    Mutant(
        "W01",
        "EWMA with alpha and 1 - alpha swapped",
        "return cfg->alpha * frame_weight + (1.0f - cfg->alpha) * prev;",
        "return (1.0f - cfg->alpha) * frame_weight + cfg->alpha * prev;",
        ci=True,
    ),
    Mutant(
        "W02",
        "EWMA new lane starts at w_f, not alpha w_f",
        "return cfg->alpha * frame_weight;",
        "return frame_weight;",
    ),
    Mutant(
        "W03",
        "EWMA unseen decay by alpha instead of 1 - alpha",
        "return (1.0f - cfg->alpha) * prev;",
        "return cfg->alpha * prev;",
    ),
    Mutant(
        "W04",
        "linear unseen decay by e^2 instead of e",
        "return prev / RONELD_E_F;",
        "return prev / RONELD_E2_F;",
    ),
    Mutant(
        "W05",
        "linear matched weight = max instead of sum",
        "return prev + frame_weight;",
        "return prev > frame_weight ? prev : frame_weight;",
    ),
    Mutant(
        "W06",
        "merge zeta with the detection's sigma in the numerator",
        "float num = frame_weight * prev_sigma;",
        "float num = frame_weight * sigma;",
    ),
    Mutant(
        "W07",
        "merge: theta not merged",
        "theta = z * det->theta + (1.0f - z) * track->theta;",
        "theta = det->theta;",
    ),
    Mutant(
        "W08",
        "merge: sigma not merged",
        "sigma = z * det->sigma + (1.0f - z) * track->sigma;",
        "sigma = det->sigma;",
    ),
    Mutant(
        "W09",
        "merge: r with zeta and 1 - zeta swapped",
        "r = z * det->r + (1.0f - z) * track->r;",
        "r = (1.0f - z) * det->r + z * track->r;",
    ),
    Mutant(
        "W10",
        "RONELDv2 preset without merging",
        "        cfg->use_merge = 1U;",
        "        cfg->use_merge = 0U;",
    ),
    # ------------------------------------------------------------ 2.9 cache
    Mutant(
        "C01",
        "weight floor: a weight equal to the floor is removed too",
        "if (!(w >= t->cfg.weight_floor) || !(w <= FLT_MAX)) {",
        "if (!(w > t->cfg.weight_floor) || !(w <= FLT_MAX)) {",
    ),
    Mutant(
        "C02",
        "eviction ties go to the newer track",
        "if (t->tracks[j].weight < t->tracks[v].weight) {",
        "if (t->tracks[j].weight <= t->tracks[v].weight) {",
        ci=True,
    ),
    Mutant(
        "C03",
        "eviction may pick a lane inserted this frame",
        "uint32_t lim = n_old > 0U ? n_old : t->n_tracks;",
        "uint32_t lim = t->n_tracks;",
    ),
    Mutant(
        "C04",
        "frames_tracked not counted",
        "track->frames = (uint16_t)(frames < CACHE_FRAMES_MAX ? frames + 1U : frames);",
        "track->frames = (uint16_t)frames;",
    ),
    Mutant("C05", "unseen tracks stay marked seen", "            tr->seen = 0U;\n", ""),
    # ------------------------------------------------------------ 2.10 - 2.12 selection, output
    Mutant(
        "S01",
        "curve-mode hysteresis > 15 instead of >= 15",
        "if (sum >= RONELD_CURVE_ON_SUM) {",
        "if (sum > RONELD_CURVE_ON_SUM) {",
        ci=True,
    ),
    Mutant(
        "S02",
        "curve mode off at < 10 instead of <= 10",
        "} else if (sum <= RONELD_CURVE_OFF_SUM) {",
        "} else if (sum < RONELD_CURVE_OFF_SUM) {",
    ),
    Mutant(
        "S03",
        "ego selection ties go to the newer track",
        "if (best < 0 || w > best_w) {",
        "if (best < 0 || w >= best_w) {",
        ci=True,
    ),
    Mutant(
        "S04",
        "left lean test strict (top x > bottom x)",
        "(curve_mode || top_x >= bottom_x);",
        "(curve_mode || top_x > bottom_x);",
    ),
    Mutant(
        "S05",
        "right lean test kept in curve mode",
        "return x_bottom > centre && (curve_mode || top_x <= bottom_x);",
        "return x_bottom > centre && (top_x <= bottom_x);",
    ),
    Mutant(
        "S06",
        "bottom x at row H instead of H - 1",
        "float x_bottom = a * (height - 1.0f) + b;",
        "float x_bottom = a * height + b;",
    ),
    Mutant(
        "S07",
        "curve history of 9 frames",
        "t->curve_pos = (uint8_t)((t->curve_pos + 1U) % RONELD_CURVE_HISTORY);",
        "t->curve_pos = (uint8_t)((t->curve_pos + 1U) % (RONELD_CURVE_HISTORY - 1U));",
    ),
    # ------------------------------------------------------------ 7 the robust preset's fixes
    Mutant(
        "B01",
        "own top ignored: the shared top always",
        "lane->top_y = t->cfg.use_own_top ? own_top[s] : top;",
        "lane->top_y = top;",
        tests="robust",
    ),
    Mutant(
        "B02",
        "bias correction by 1 - (1 - alpha)^(n + 1)",
        "powf(1.0f - cfg->alpha, (float)tr->frames);",
        "powf(1.0f - cfg->alpha, (float)(tr->frames + 1U));",
        tests="robust",
    ),
    Mutant(
        "B03",
        "bias correction applied to linear weights too",
        "if (!cfg->use_bias_correction || cfg->weighting != (uint8_t)RONELD_WEIGHTING_EWMA) {",
        "if (!cfg->use_bias_correction) {",
        tests="robust",
    ),
    Mutant(
        "B04",
        "coasting limit off by one (drawn while unseen <= N)",
        "return cfg->coast_limit == 0U || tr->unseen < cfg->coast_limit;",
        "return cfg->coast_limit == 0U || tr->unseen <= cfg->coast_limit;",
        tests="robust",
    ),
    Mutant(
        "B05",
        "coasting limit read as seen-only, whatever N",
        "return cfg->coast_limit == 0U || tr->unseen < cfg->coast_limit;",
        "return tr->unseen == 0U;",
        tests="robust",
    ),
    Mutant(
        "B06",
        "merge gate ignored: every match merged",
        "int gated = cfg->merge_gate > 0.0f && !(dist <= cfg->merge_gate * det->sigma);",
        "int gated = 0;",
        tests="robust",
    ),
    Mutant(
        "B07",
        "merge gate in sigmas of the track instead of the detection",
        "int gated = cfg->merge_gate > 0.0f && !(dist <= cfg->merge_gate * det->sigma);",
        "int gated = cfg->merge_gate > 0.0f && !(dist <= cfg->merge_gate * track->sigma);",
        tests="robust",
    ),
    Mutant(
        "B08",
        "lane-absent decision applied to seen lanes too",
        "int coasting = t->tracks[selected].unseen != 0U;",
        "int coasting = 1;",
        tests="robust",
    ),
    Mutant(
        "B09",
        "lane-absent decision off by one (hidden at N points too)",
        "return coasting && side_points < t->cfg.absent_points ? -1 : selected;",
        "return coasting && side_points <= t->cfg.absent_points ? -1 : selected;",
        tests="robust",
    ),
    Mutant(
        "B10",
        "an ego lane not drawn is still listed among every lane",
        "if (result->lanes[s].present) {",
        "if (1) {",
        tests="robust",
    ),
    Mutant(
        "B11",
        "lanes in: a side's ego lane shows no points, whatever it has",
        "side_points[s] = n < RONELD_U8_MAX ? (uint8_t)n : (uint8_t)RONELD_U8_MAX;",
        "side_points[s] = 0U;",
        tests="robust",
    ),
    Mutant(
        "O01",
        "common top row = the lower of the two top points",
        "top = y < top ? y : top;",
        "top = y > top ? y : top;",
    ),
    Mutant(
        "O02",
        "lane_ratio (the horizon) ignored",
        "return height * (1.0f - cfg->lane_ratio);",
        "return height;",
    ),
    Mutant(
        "O03",
        "curve drawing needs more than 10 points",
        "if (t->curve_mode && tr->n >= RONELD_CURVE_DRAW_MIN) {",
        "if (t->curve_mode && tr->n > RONELD_CURVE_DRAW_MIN) {",
    ),
    Mutant(
        "O04",
        "PCHIP interior slope with the two weights swapped",
        "ms[k] = (w1 + w2) / (w1 / del[k - 1U] + w2 / del[k]);",
        "ms[k] = (w1 + w2) / (w2 / del[k - 1U] + w1 / del[k]);",
    ),
    # ------------------------------------------------------------ 5 lanes in
    Mutant(
        "N01",
        "lanes in: the 20 kept points' indices truncated instead of rounded",
        "(k * (n_in - 1U) + (n - 1U) / 2U) / (n - 1U)",
        "(k * (n_in - 1U)) / (n - 1U)",
        tests="lanes",
    ),
    Mutant(
        "N02",
        "lanes in: a 3-point lane is kept (n < 3 ignored instead of n <= 3)",
        "uint32_t n = lanes_in_sample(lane, w);\n    info->n_extracted = n;\n    info->n = 0U;\n"
        "    if (n <= RONELD_MIN_STRAIGHT) {",
        "uint32_t n = lanes_in_sample(lane, w);\n    info->n_extracted = n;\n    info->n = 0U;\n"
        "    if (n < RONELD_MIN_STRAIGHT) {",
        tests="lanes",
    ),
    Mutant(
        "N03",
        "lanes in: scatter sigma without the factor 2",
        "float rms = RONELD_LANES_SIGMA_SCATTER_GAIN * sqrtf(",
        "float rms = sqrtf(",
        tests="lanes",
    ),
    Mutant(
        "N04",
        "lanes in: scatter measured horizontally, not along the normal",
        "sqrtf(ss / ((float)n * (1.0f + a * a)))",
        "sqrtf(ss / (float)n)",
        tests="lanes",
    ),
    Mutant(
        "N05",
        "lanes in: scatter sigma floor W/400 instead of W/200",
        "float floor_px = RONELD_LANES_SIGMA_FLOOR_RATIO * width;",
        "float floor_px = 0.5f * RONELD_LANES_SIGMA_FLOOR_RATIO * width;",
        tests="lanes",
    ),
    Mutant(
        "N06",
        "lanes in: per-point sigmas do not weigh the final fit",
        "        if (cfg->use_variance) {\n"
        "            roneld_lane_sigma_fit_unchecked(w, n, &a, &b);",
        "        if (0) {\n            roneld_lane_sigma_fit_unchecked(w, n, &a, &b);",
        tests="lanes",
    ),
    Mutant(
        "N07",
        "lanes in: a lane hinted as a far lane competes for the centre-line psi",
        "if (slot != RONELD_SLOT_UNKNOWN || d == 0.0f) {",
        "if (d == 0.0f) {",
        tests="lanes",
    ),
    Mutant(
        "N08",
        "lanes in: the lane nearest the centre line takes psi from a hinted ego lane",
        "if (!hinted[s] && (ego[s] < 0 || dist < near_d[s])) {",
        "if (ego[s] < 0 || dist < near_d[s]) {",
        tests="lanes",
    ),
    Mutant(
        "N09",
        "lanes in: the lane nearest the centre line measured at row 0, not the bottom row",
        "float d = a * (height - 1.0f) + b - centre;",
        "float d = b - centre;",
        tests="lanes",
    ),
    Mutant(
        "N10",
        "lanes in: frame weight counts the points before outlier removal",
        "info->frame_weight = info->confidence * (float)n;",
        "info->frame_weight = info->confidence * (float)info->n_extracted;",
        tests="lanes",
    ),
    Mutant(
        "N11",
        "lanes in: lane sigma leaves the last given point sigma out (n - 1)",
        "        sigma = roneld_rms_f32(w->s, n);",
        "        sigma = roneld_rms_f32(w->s, n - 1U);",
        tests="lanes",
    ),
    # ------------------------------------------------------------ 6 every tracked lane out
    Mutant(
        "P01",
        "all lanes: a far lane unseen for one frame is still reported",
        "tr->unseen > RONELD_REPORT_COAST_FRAMES",
        "tr->unseen > RONELD_REPORT_COAST_FRAMES + 1U",
        tests="lanes",
    ),
    Mutant(
        "P02",
        "all lanes: twice the weight share of the heavier ego lane",
        "float min_weight = RONELD_REPORT_WEIGHT_SHARE * lanes_out_ref_weight(t, left, right);",
        "float min_weight = 2.0f * RONELD_REPORT_WEIGHT_SHARE * lanes_out_ref_weight(t, left,"
        " right);",
        tests="lanes",
    ),
    Mutant(
        "P03",
        "all lanes: reference weight the heaviest track when one ego lane is missing",
        "if ((ego_track || (left < 0 && right < 0)) && t->tracks[j].weight > ref) {",
        "if ((ego_track || left < 0 || right < 0) && t->tracks[j].weight > ref) {",
        tests="lanes",
    ),
    Mutant(
        "P04",
        "all lanes: lanes between the ego-left lane and the centre line reported",
        "if (!(xb < lim[RONELD_SIDE_LEFT]) && !(xb > lim[RONELD_SIDE_RIGHT])) {",
        "if (!(xb < t->cfg.center_ratio * width) && !(xb > lim[RONELD_SIDE_RIGHT])) {",
        tests="lanes",
    ),
    Mutant(
        "P05",
        "all lanes: duplicate distance W/40 instead of W/20",
        "< RONELD_REPORT_DUP_RATIO * width) {",
        "< 0.5f * RONELD_REPORT_DUP_RATIO * width) {",
        tests="lanes",
    ),
    Mutant(
        "P06",
        "all lanes: a lane right of the centre line numbered from 0, not +1",
        "i < first_right ? i - first_right : i - first_right + 1",
        "i < first_right ? i - first_right : i - first_right",
        tests="lanes",
    ),
    Mutant(
        "P07",
        "all lanes: a non-ego lane exactly on the centre line counts as right",
        "(picks[i].side == 0 && picks[i].x_bottom > centre)",
        "(picks[i].side == 0 && picks[i].x_bottom >= centre)",
        tests="lanes",
        equivalent="a non-ego lane whose bottom x equals the centre line is never picked: the"
        " between-test excludes the closed interval [ego-left x or centre, ego-right x or"
        " centre], which always contains the centre",
    ),
    Mutant(
        "P08",
        "all lanes: a far lane drawn to its own top point, past the horizon",
        "                lane->top_y = lane->top_y < top ? lane->top_y : top;\n",
        "",
        tests="lanes",
    ),
    Mutant(
        "P09",
        "all lanes: far lanes drawn as curves only with more than 10 points",
        "drawn_as_curve = (t->curve_mode && tr->n >= RONELD_CURVE_DRAW_MIN)",
        "drawn_as_curve = (t->curve_mode && tr->n > RONELD_CURVE_DRAW_MIN)",
        tests="lanes",
    ),
    Mutant(
        "P10",
        "all lanes: the heaviest-first ties go to the newer track",
        "if (best < 0 || tr->weight > t->tracks[best].weight) {",
        "if (best < 0 || tr->weight >= t->tracks[best].weight) {",
        tests="lanes",
    ),
]

PY = [
    # ------------------------------------------------------------ ldw_demo warning rules
    Mutant(
        "R01",
        "line reached only strictly beyond it (dlc < 0)",
        "if inp.dlc <= LINE_REACHED_DLC_M:",
        "if inp.dlc < LINE_REACHED_DLC_M:",
        file="ldw_demo/rules.py",
        tests="ldw",
        ci=True,
    ),
    Mutant(
        "R02",
        "TLC trigger strict (<)",
        "tlc <= self.config.tlc_threshold_s",
        "tlc < self.config.tlc_threshold_s",
        file="ldw_demo/rules.py",
        tests="ldw",
    ),
    Mutant(
        "R03",
        "warning zone edge strict (<)",
        "in_zone = inp.dlc <= earliest_warning_line(inp.rate)",
        "in_zone = inp.dlc < earliest_warning_line(inp.rate)",
        file="ldw_demo/rules.py",
        tests="ldw",
    ),
    Mutant(
        "R04",
        "speed gate without hysteresis",
        "self._gate_open = kmh >= gate - SPEED_GATE_HYSTERESIS_KMH",
        "self._gate_open = kmh >= gate",
        file="ldw_demo/rules.py",
        tests="ldw",
    ),
    Mutant(
        "R05",
        "turn-signal cooldown edge inclusive (<=)",
        "return off is not None and t - off < self.config.turn_signal_cooldown_s",
        "return off is not None and t - off <= self.config.turn_signal_cooldown_s",
        file="ldw_demo/rules.py",
        tests="ldw",
    ),
    Mutant(
        "R06",
        "warning held while departing even past warning_max_s",
        "if age < cfg.warning_min_s or (departing and age < cfg.warning_max_s):",
        "if age < cfg.warning_min_s or departing:",
        file="ldw_demo/rules.py",
        tests="ldw",
    ),
    Mutant(
        "R07",
        "re-arm TLC factor dropped",
        "return inp.tlc is None or inp.tlc >= REARM_TLC_FACTOR * cfg.tlc_threshold_s",
        "return inp.tlc is None or inp.tlc >= cfg.tlc_threshold_s",
        file="ldw_demo/rules.py",
        tests="ldw",
    ),
    Mutant(
        "R08",
        "earliest line: slow-rate branch strict (<)",
        "if rate <= EARLIEST_LINE_SLOW_MAX_RATE:",
        "if rate < EARLIEST_LINE_SLOW_MAX_RATE:",
        file="ldw_demo/rules.py",
        tests="ldw",
        equivalent="at rate 0.5 m/s both branches give 0.75 m (1.5 s x 0.5 m/s): the earliest"
        " warning line is continuous at the edge, so the branch taken there cannot matter",
    ),
    Mutant(
        "R09",
        "unseen timeout edge strict (<)",
        "t - side.last_seen <= cfg.unseen_timeout_s",
        "t - side.last_seen < cfg.unseen_timeout_s",
        file="ldw_demo/rules.py",
        tests="ldw",
    ),
    # ------------------------------------------------------------ pyroneld.metrics
    Mutant(
        "M01",
        "true positive at IoU >= t instead of > t (frame result)",
        "return int(np.count_nonzero(self.matched_iou > threshold))",
        "return int(np.count_nonzero(self.matched_iou >= threshold))",
        file="pyroneld/metrics.py",
        tests="metrics",
        ci=True,
    ),
    Mutant(
        "M02",
        "true positive at IoU >= t instead of > t (accumulated)",
        "np.asarray(self.matched_ious, dtype=np.float64) > threshold",
        "np.asarray(self.matched_ious, dtype=np.float64) >= threshold",
        file="pyroneld/metrics.py",
        tests="metrics",
    ),
    Mutant(
        "M03",
        "line widths truncated instead of rounded",
        "return int(math.floor(value + 0.5))",
        "return int(math.floor(value))",
        file="pyroneld/metrics.py",
        tests="metrics",
    ),
    Mutant(
        "M04",
        "assignment minimises the summed IoU",
        "rows, cols = assign(matrix, maximize=True)",
        "rows, cols = assign(matrix, maximize=False)",
        file="pyroneld/metrics.py",
        tests="metrics",
    ),
    Mutant(
        "M05",
        "an empty ratio is 0 instead of NaN",
        "return numerator / denominator if denominator else math.nan",
        "return numerator / denominator if denominator else 0.0",
        file="pyroneld/metrics.py",
        tests="metrics",
    ),
]

ALL = C + PY

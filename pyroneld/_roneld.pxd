# _roneld.pxd - Cython declarations mirroring libroneld's public headers
# (libroneld/include/roneld.h and roneld_stages.h). Keep in step with them.
from libc.stdint cimport uint8_t, uint16_t, uint32_t, int8_t


cdef extern from "roneld.h" nogil:
    enum:
        RONELD_MAX_MAPS
        RONELD_MAX_WIDTH
        RONELD_MAX_HEIGHT
        RONELD_MAX_POINTS
        RONELD_MAX_TRACKS
        RONELD_NO_MAP
        RONELD_CURVE_HISTORY
        RONELD_MAX_INPUT_LANES
        RONELD_MAX_INPUT_POINTS
        RONELD_MAX_OUTPUT_LANES
        RONELD_MAX_FRAME_SIDE
        RONELD_SLOT_UNKNOWN

    ctypedef enum roneld_status_t:
        RONELD_OK
        RONELD_ERR_NULL
        RONELD_ERR_CONFIG
        RONELD_ERR_MAP_COUNT
        RONELD_ERR_MAP_SIZE
        RONELD_ERR_STRIDE
        RONELD_ERR_DTYPE
        RONELD_ERR_MAP_VALUE
        RONELD_ERR_GEOMETRY
        RONELD_ERR_STATE
        RONELD_ERR_BUFFER
        RONELD_ERR_ARG

    const char *roneld_status_str(roneld_status_t status)

    ctypedef enum roneld_dtype_t:
        RONELD_DTYPE_U8
        RONELD_DTYPE_F32

    ctypedef struct roneld_maps_t:
        const void *data
        size_t length
        roneld_dtype_t dtype
        uint32_t count
        uint32_t height
        uint32_t width
        size_t map_stride
        size_t row_stride
        size_t col_stride
        float scale_x
        float scale_y
        float offset_x
        float offset_y

    float RONELD_MAP_SCALE_MIN
    float RONELD_MAP_SCALE_MAX
    float RONELD_MAP_OFFSET_MAX

    roneld_status_t roneld_maps_chw(roneld_maps_t *maps, roneld_dtype_t dtype, const void *data,
                                    uint32_t count, uint32_t height, uint32_t width)
    roneld_status_t roneld_maps_hwc(roneld_maps_t *maps, roneld_dtype_t dtype, const void *data,
                                    uint32_t count, uint32_t height, uint32_t width)
    roneld_status_t roneld_maps_check(const roneld_maps_t *maps)

    ctypedef enum roneld_preset_t:
        RONELD_PRESET_RONELDV2
        RONELD_PRESET_RONELD
        RONELD_PRESET_ROBUST

    ctypedef enum roneld_weighting_t:
        RONELD_WEIGHTING_EWMA
        RONELD_WEIGHTING_LINEAR

    ctypedef struct roneld_config_t:
        float alpha
        float match_sigma
        float match_width_ratio
        float center_ratio
        float lane_ratio
        float weight_floor
        float ego_psi
        float search_limit_ratio
        float merge_gate
        uint8_t weighting
        uint8_t use_variance
        uint8_t use_subpixel
        uint8_t use_sigma_match
        uint8_t use_merge
        uint8_t ego_left_map
        uint8_t ego_right_map
        uint8_t cache_capacity
        uint8_t use_row_walk
        uint8_t use_own_top
        uint8_t use_bias_correction
        uint8_t coast_limit
        uint8_t absent_points

    roneld_status_t roneld_config_default(roneld_config_t *cfg, roneld_preset_t preset)
    roneld_status_t roneld_config_check(const roneld_config_t *cfg)

    ctypedef struct roneld_point_t:
        float x
        float y
        float confidence
        float sigma

    ctypedef struct roneld_lane_t:
        float r
        float theta
        float a
        float b
        float top_y
        float bottom_y
        float sigma
        float confidence
        float weight
        uint32_t track_id
        uint32_t frames_tracked
        uint8_t present
        uint8_t is_curve
        uint8_t drawn_as_curve
        uint8_t seen
        uint8_t map_index
        uint8_t n_points
        int8_t slot
        roneld_point_t points[RONELD_MAX_POINTS]

    ctypedef enum roneld_side_t:
        RONELD_SIDE_LEFT
        RONELD_SIDE_RIGHT

    ctypedef struct roneld_result_t:
        roneld_lane_t lanes[2]
        uint32_t frame
        float threshold
        uint8_t curve_mode
        uint8_t n_detected
        uint8_t n_tracked
        uint8_t n_points[RONELD_MAX_MAPS]
        uint8_t n_lanes
        roneld_lane_t all_lanes[RONELD_MAX_OUTPUT_LANES]

    ctypedef struct roneld_work_t:
        float x[RONELD_MAX_POINTS]

    ctypedef struct roneld_tracker_t:
        roneld_config_t cfg
        uint32_t frame
        uint16_t width   # geometry of the current clip (read for the geometry error's message)
        uint16_t height

    roneld_status_t roneld_init(roneld_tracker_t *tracker, const roneld_config_t *cfg)
    roneld_status_t roneld_reset(roneld_tracker_t *tracker)
    roneld_status_t roneld_process(roneld_tracker_t *tracker, const roneld_maps_t *maps,
                                   roneld_result_t *result)
    uint32_t roneld_tracker_track_count(const roneld_tracker_t *tracker)
    roneld_status_t roneld_tracker_track(const roneld_tracker_t *tracker, uint32_t index,
                                         roneld_lane_t *lane)

    float RONELD_MAX_POINT_SIGMA

    ctypedef struct roneld_lane_in_t:
        const float *xy
        const float *confidence
        const float *sigma
        uint32_t n_points
        int slot

    roneld_status_t roneld_process_lanes(roneld_tracker_t *tracker, const roneld_lane_in_t *lanes,
                                         uint32_t count, uint32_t width, uint32_t height,
                                         roneld_result_t *result)

    float RONELD_POLYLINE_ROW_STEP
    roneld_status_t roneld_lane_polyline(const roneld_lane_t *lane, float row_step, float *xy,
                                         size_t capacity, size_t *count)


cdef extern from "roneld_stages.h" nogil:
    float RONELD_REPORT_WEIGHT_SHARE
    roneld_status_t roneld_threshold(const roneld_maps_t *maps, float *threshold,
                                     float *threshold_raw)
    roneld_status_t roneld_extract_points(const roneld_maps_t *maps, uint32_t map,
                                          float threshold_raw, roneld_point_t *points,
                                          uint32_t capacity, uint32_t *count)
    roneld_status_t roneld_fit_line_f32(const float *x, const float *y, const float *w,
                                        uint32_t n, float *a, float *b)
    roneld_status_t roneld_r2_f32(const float *x, const float *y, uint32_t n, float *r2)
    void roneld_line_to_hesse_f32(float a, float b, float *r, float *theta)
    void roneld_hesse_to_line_f32(float r, float theta, float *a, float *b)
    enum:
        RONELD_WALK_MOVE
        RONELD_WALK_SUBPIXEL
        RONELD_WALK_ROWS

    roneld_status_t roneld_point_sigma(const roneld_maps_t *maps, uint32_t map, float nx,
                                       float ny, float limit, uint8_t flags,
                                       roneld_point_t *point)
    roneld_status_t roneld_lane_build(const roneld_maps_t *maps, uint32_t map,
                                      float threshold_raw, const roneld_config_t *cfg,
                                      roneld_work_t *work, roneld_lane_t *lane)
    float roneld_lane_distance_f32(float a1, float b1, float a2, float b2, float height)

    ctypedef enum roneld_weight_event_t:
        RONELD_WEIGHT_NEW
        RONELD_WEIGHT_MATCHED
        RONELD_WEIGHT_UNSEEN

    roneld_status_t roneld_weight_next_f32(const roneld_config_t *cfg,
                                           roneld_weight_event_t event, float prev,
                                           float frame_weight, float *next)
    float roneld_merge_zeta_f32(float frame_weight, float sigma, float prev_weight,
                                float prev_sigma)

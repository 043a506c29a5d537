# _testhooks.pyx - test hooks that reach C paths Python input never can (used by the test
# suite only; nothing in pyroneld imports it).
# cython: language_level=3

from libc.stdint cimport uint32_t

from pyroneld._roneld cimport *



def _null_pointer_statuses():
    """Test hook: the status of every public entry point called with NULL pointers.

    Python code can never pass NULL, so this is how the test suite reaches
    RONELD_ERR_NULL; returns {function name: status}.
    """
    cdef roneld_config_t c
    cdef roneld_tracker_t t
    cdef roneld_maps_t m
    cdef roneld_result_t r
    cdef roneld_lane_t l
    cdef roneld_work_t work
    cdef float f = 0
    cdef size_t n = 0
    cdef uint32_t u = 0
    roneld_config_default(&c, RONELD_PRESET_RONELDV2)
    roneld_init(&t, &c)
    roneld_maps_chw(&m, RONELD_DTYPE_U8, NULL, 1, 1, 1)
    return {
        "roneld_config_default": roneld_config_default(NULL, RONELD_PRESET_RONELDV2),
        "roneld_config_check": roneld_config_check(NULL),
        "roneld_init(tracker)": roneld_init(NULL, &c),
        "roneld_init(cfg)": roneld_init(&t, NULL),
        "roneld_reset": roneld_reset(NULL),
        "roneld_process(tracker)": roneld_process(NULL, &m, &r),
        "roneld_process(maps)": roneld_process(&t, NULL, &r),
        "roneld_process(result)": roneld_process(&t, &m, NULL),
        "roneld_process(maps.data)": roneld_process(&t, &m, &r),
        "roneld_maps_chw": roneld_maps_chw(NULL, RONELD_DTYPE_U8, NULL, 1, 1, 1),
        "roneld_maps_hwc": roneld_maps_hwc(NULL, RONELD_DTYPE_U8, NULL, 1, 1, 1),
        "roneld_maps_check": roneld_maps_check(NULL),
        "roneld_tracker_track": roneld_tracker_track(&t, 0, NULL),
        "roneld_lane_polyline": roneld_lane_polyline(NULL, 0, NULL, 0, &n),
        "roneld_threshold": roneld_threshold(NULL, &f, NULL),
        "roneld_fit_line_f32": roneld_fit_line_f32(NULL, NULL, NULL, 1, &f, &f),
        "roneld_r2_f32": roneld_r2_f32(NULL, NULL, 1, &f),
        "roneld_weight_next_f32": roneld_weight_next_f32(NULL, RONELD_WEIGHT_NEW, 0, 0, &f),
        "roneld_extract_points": roneld_extract_points(&m, 0, 1, NULL, 0, &u),
        "roneld_lane_build(lane)": roneld_lane_build(&m, 0, 1, &c, &work, NULL),
        "roneld_lane_build(work)": roneld_lane_build(&m, 0, 1, &c, NULL, &l),
    }

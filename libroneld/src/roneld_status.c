/*
 * roneld_status.c - human-readable descriptions of roneld_status_t codes.
 * The strings are constant data (no mutable state).
 */
#include "roneld.h"

const char *roneld_status_str(roneld_status_t status)
{
    switch (status) {
    case RONELD_OK:
        return "ok";
    case RONELD_ERR_NULL:
        return "a required pointer argument is NULL";
    case RONELD_ERR_CONFIG:
        return "a configuration field is out of its documented range";
    case RONELD_ERR_MAP_COUNT:
        return "number of maps is 0 or above RONELD_MAX_MAPS, or map index out of range";
    case RONELD_ERR_MAP_SIZE:
        return "map width or height is 0 or above its compile-time limit";
    case RONELD_ERR_STRIDE:
        return "map strides reach outside the buffer or overflow";
    case RONELD_ERR_DTYPE:
        return "unknown map element type";
    case RONELD_ERR_MAP_VALUE:
        return "a float map value is NaN, infinite or outside [0, 1]";
    case RONELD_ERR_GEOMETRY:
        return "map size differs from the current clip's; reset the tracker first";
    case RONELD_ERR_STATE:
        return "tracker not initialised (or its memory was overwritten)";
    case RONELD_ERR_BUFFER:
        return "output buffer too small";
    case RONELD_ERR_ARG:
        return "an argument is out of range";
    default:
        return "unknown status";
    }
}

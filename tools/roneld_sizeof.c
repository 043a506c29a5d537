/*
 * roneld_sizeof.c - prints the memory the tracker needs with the limits it is
 * compiled with (make sizeof). sizeof(roneld_tracker_t) is the whole state.
 */
#include <stdio.h>

#include "roneld.h"

int main(void)
{
    printf("limits: maps=%u width=%u height=%u points=%u tracks=%u\n", (unsigned)RONELD_MAX_MAPS,
           (unsigned)RONELD_MAX_WIDTH, (unsigned)RONELD_MAX_HEIGHT, (unsigned)RONELD_MAX_POINTS,
           (unsigned)RONELD_MAX_TRACKS);
    printf("sizeof(roneld_tracker_t) = %zu bytes\n", sizeof(roneld_tracker_t));
    printf("sizeof(roneld_result_t)  = %zu bytes\n", sizeof(roneld_result_t));
    printf("sizeof(roneld_track_t)   = %zu bytes (one cache entry)\n", sizeof(roneld_track_t));
    printf("sizeof(roneld_config_t)  = %zu bytes\n", sizeof(roneld_config_t));
    return 0;
}

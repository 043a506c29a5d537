/*
 * bench_clock.h - the two helpers every C benchmark of tools/bench needs: a
 * monotonic clock in seconds and a comparison of doubles for qsort (medians).
 * The including file defines _POSIX_C_SOURCE (clock_gettime) before any
 * system header.
 */
#ifndef BENCH_CLOCK_H
#define BENCH_CLOCK_H

#include <time.h>

/* Seconds on the monotonic clock. */
static inline double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* qsort comparison of two doubles, ascending. */
static inline int bench_cmp(const void *a, const void *b)
{
    double x = *(const double *)a;
    double y = *(const double *)b;
    return (x > y) - (x < y);
}

#endif /* BENCH_CLOCK_H */

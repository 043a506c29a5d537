/*
 * roneld_math.c - the library's small numerical helpers: sin and cos in
 * single precision (for the Hesse form, spec 2.4), the root mean square (lane
 * sigma and confidence, spec 2.5 and 2.7), the median (the sigma floor of
 * the sigma-weighted fit, spec 2.5) and the range check of float fields.
 */
#include "roneld_internal.h"

/*
 * sin and cos of x in single precision, for |x| <= TRIG_MAX_ARG (the library
 * only needs |theta| < pi/2). Quadrant reduction by pi/2 in three parts
 * (Cody-Waite), then the minimax polynomials of Cephes' sinf/cosf on
 * [-pi/4, pi/4] (error about 1 ulp). The library's own version because libm's
 * sinf/cosf carry a Payne-Hanek reduction for huge arguments whose stack
 * frame alone would break the 1 KiB stack budget on Cortex-M, and because it
 * gives the same bits on every platform.
 */
#define TRIG_MAX_ARG     1.0e5f
#define TRIG_TWO_OVER_PI 0.636619772367581343f
#define TRIG_PIO2_1      1.5703125f /* pi/2 split into three parts */
#define TRIG_PIO2_2      4.837512969970703125e-4f
#define TRIG_PIO2_3      7.54978995489188216e-8f
#define TRIG_S1          (-1.6666654611e-1f) /* Cephes sinf coefficients */
#define TRIG_S2          8.3321608736e-3f
#define TRIG_S3          (-1.9515295891e-4f)
#define TRIG_C1          4.166664568298827e-2f /* Cephes cosf coefficients */
#define TRIG_C2          (-1.388731625493765e-3f)
#define TRIG_C3          2.443315711809948e-5f

void roneld_sincos_f32(float x, float *s_out, float *c_out)
{
    if (!(fabsf(x) <= TRIG_MAX_ARG)) {
        *s_out = 0.0f; /* outside the supported range (or NaN): a defined answer */
        *c_out = 1.0f;
        return;
    }
    float jf = x * TRIG_TWO_OVER_PI;
    int32_t j = (int32_t)(jf + (jf >= 0.0f ? 0.5f : -0.5f));
    float fj = (float)j;
    float y = ((x - fj * TRIG_PIO2_1) - fj * TRIG_PIO2_2) - fj * TRIG_PIO2_3;
    float z = y * y;
    float sy = y + y * z * (TRIG_S1 + z * (TRIG_S2 + z * TRIG_S3));
    float cy = 1.0f - 0.5f * z + z * z * (TRIG_C1 + z * (TRIG_C2 + z * TRIG_C3));
    switch ((uint32_t)j & 3U) {
    case 0U:
        *s_out = sy;
        *c_out = cy;
        break;
    case 1U:
        *s_out = cy;
        *c_out = -sy;
        break;
    case 2U:
        *s_out = -sy;
        *c_out = -cy;
        break;
    default:
        *s_out = -cy;
        *c_out = sy;
        break;
    }
}

float roneld_rms_f32(const float *v, uint32_t n)
{
    if (n == 0U) {
        return 0.0f;
    }
    float s = 0.0f;
    for (uint32_t i = 0U; i < n; ++i) {
        s += v[i] * v[i];
    }
    return sqrtf(s / (float)n);
}

float roneld_median_f32(const float *v, uint32_t n)
{
    float tmp[RONELD_MAX_POINTS];
    if (n == 0U) {
        return 0.0f;
    }
    n = n > RONELD_MAX_POINTS ? RONELD_MAX_POINTS : n;
    for (uint32_t i = 0U; i < n; ++i) {
        /* insertion sort: n <= RONELD_MAX_POINTS */
        float x = v[i];
        uint32_t j = i;
        while (j > 0U && tmp[j - 1U] > x) {
            tmp[j] = tmp[j - 1U];
            --j;
        }
        tmp[j] = x;
    }
    if ((n % 2U) == 1U) {
        return tmp[n / 2U];
    }
    return 0.5f * (tmp[n / 2U - 1U] + tmp[n / 2U]);
}

int roneld_in_range_f32(float v, float lo, float hi)
{
    return v >= lo && v <= hi;
}

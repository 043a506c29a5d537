/*
 * roneld_fit.c - spec 2.3/2.4: the weighted least-squares line x = a*y + b
 * (x as a function of the row: the row of a lane point is exact, its column
 * is the measurement), the coefficient of determination used by the curve
 * test, the Hesse normal form, and small statistics (RMS, median).
 */
#include "roneld_internal.h"

/* Relative size below which the weighted spread of y counts as zero. */
#define FIT_DEGENERATE_REL 1e-12f

static int fit_finite(float v)
{
    return v == v && v <= FLT_MAX && v >= -FLT_MAX;
}

roneld_status_t roneld_fit_line_f32(const float *x, const float *y, const float *w, uint32_t n,
                                    float *a, float *b)
{
    if (x == NULL || y == NULL || w == NULL || a == NULL || b == NULL) {
        return RONELD_ERR_NULL;
    }
    if (n < 1U) {
        return RONELD_ERR_ARG;
    }
    float sw = 0.0f;
    float sx = 0.0f;
    float sy = 0.0f;
    for (uint32_t i = 0U; i < n; ++i) {
        if (!(w[i] > 0.0f) || !fit_finite(w[i]) || !fit_finite(x[i]) || !fit_finite(y[i])) {
            return RONELD_ERR_ARG;
        }
        sw += w[i];
        sx += w[i] * x[i];
        sy += w[i] * y[i];
    }
    if (!(sw > 0.0f) || !fit_finite(sw)) {
        return RONELD_ERR_ARG;
    }
    float mx = sx / sw;
    float my = sy / sw;
    float syy = 0.0f;
    float sxy = 0.0f;
    float yy_scale = 0.0f;
    for (uint32_t i = 0U; i < n; ++i) {
        float dy = y[i] - my;
        syy += w[i] * dy * dy;
        sxy += w[i] * dy * (x[i] - mx);
        yy_scale += w[i] * y[i] * y[i];
    }
    if (!(syy > FIT_DEGENERATE_REL * yy_scale) || !fit_finite(sxy)) {
        /* all rows equal: vertical line through the weighted mean column */
        *a = 0.0f;
        *b = mx;
        return RONELD_OK;
    }
    *a = sxy / syy;
    *b = mx - *a * my;
    return RONELD_OK;
}

roneld_status_t roneld_r2_f32(const float *x, const float *y, uint32_t n, float *r2)
{
    if (x == NULL || y == NULL || r2 == NULL) {
        return RONELD_ERR_NULL;
    }
    if (n < 1U) {
        return RONELD_ERR_ARG;
    }
    float mx = 0.0f;
    float my = 0.0f;
    for (uint32_t i = 0U; i < n; ++i) {
        mx += x[i];
        my += y[i];
    }
    mx /= (float)n;
    my /= (float)n;
    float vx = 0.0f;
    float vy = 0.0f;
    float cxy = 0.0f;
    for (uint32_t i = 0U; i < n; ++i) {
        float dx = x[i] - mx;
        float dy = y[i] - my;
        vx += dx * dx;
        vy += dy * dy;
        cxy += dx * dy;
    }
    /* population moments; the 1/n factors cancel in cov^2 / (var x var y) */
    if (!(vx > 0.0f) || !(vy > 0.0f)) {
        *r2 = 1.0f;
        return RONELD_OK;
    }
    *r2 = (cxy * cxy) / (vx * vy);
    return RONELD_OK;
}

void roneld_line_to_hesse_f32(float a, float b, float *r, float *theta)
{
    /* x - a*y = b, normalised: cos(theta) = 1/sqrt(1+a^2) > 0, sin(theta) = -a/sqrt(1+a^2) */
    float inv = 1.0f / sqrtf(1.0f + a * a);
    if (theta != NULL) {
        *theta = atan2f(-a, 1.0f);
    }
    if (r != NULL) {
        *r = b * inv;
    }
}

/*
 * sin and cos of x in single precision, for |x| <= RONELD_TRIG_MAX_ARG (the
 * library only needs |theta| < pi/2). Quadrant reduction by pi/2 in three
 * parts (Cody-Waite), then the minimax polynomials of Cephes' sinf/cosf on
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

static void fit_sincos(float x, float *s_out, float *c_out)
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

void roneld_hesse_to_line_f32(float r, float theta, float *a, float *b)
{
    float c;
    float s;
    fit_sincos(theta, &s, &c);
    /* lanes are never horizontal; keep the division finite all the same */
    if (c < FLT_EPSILON) {
        c = FLT_EPSILON;
    }
    if (a != NULL) {
        *a = -s / c;
    }
    if (b != NULL) {
        *b = r / c;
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

/*
 * roneld_fit.c - spec 2.3/2.4: the weighted least-squares line x = a*y + b
 * (x as a function of the row: the row of a lane point is exact, its column
 * is the measurement), the coefficient of determination used by the curve
 * test, and the Hesse normal form of a line and back.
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

/* Central second moments of the points (kx x, ky y): the variances vx, vy and
 * the covariance cxy, each a sum over the points (population moments times n).
 * The factors are 1 for the plain moments (x * 1 is exact, so the result is
 * that of the unscaled sums, and no operation is added on the frame's path)
 * and the reciprocals of the largest magnitudes for the scaled ones. */
static void fit_moments(const float *x, const float *y, uint32_t n, float kx, float ky, float *vx,
                        float *vy, float *cxy)
{
    float mx = 0.0f;
    float my = 0.0f;
    for (uint32_t i = 0U; i < n; ++i) {
        mx += kx * x[i];
        my += ky * y[i];
    }
    mx /= (float)n;
    my /= (float)n;
    float sxx = 0.0f;
    float syy = 0.0f;
    float sxy = 0.0f;
    for (uint32_t i = 0U; i < n; ++i) {
        float dx = kx * x[i] - mx;
        float dy = ky * y[i] - my;
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    *vx = sxx;
    *vy = syy;
    *cxy = sxy;
}

/* r^2 of points scaled into [-1, 1] (r^2 does not change with scale), for
 * coordinates so large that the plain moments overflow; the correlation is
 * formed before squaring so no product leaves the float range. */
static float fit_r2_scaled(const float *x, const float *y, uint32_t n)
{
    float sx = 0.0f;
    float sy = 0.0f;
    for (uint32_t i = 0U; i < n; ++i) {
        sx = fmaxf(sx, fabsf(x[i]));
        sy = fmaxf(sy, fabsf(y[i]));
    }
    float vx;
    float vy;
    float cxy;
    /* sx, sy > 0: this runs only when the plain moments overflowed */
    fit_moments(x, y, n, 1.0f / sx, 1.0f / sy, &vx, &vy, &cxy);
    if (!(vx > 0.0f) || !(vy > 0.0f)) {
        return 1.0f;
    }
    float r = cxy / sqrtf(vx) / sqrtf(vy);
    return fminf(r * r, 1.0f);
}

roneld_status_t roneld_r2_f32(const float *x, const float *y, uint32_t n, float *r2)
{
    if (x == NULL || y == NULL || r2 == NULL) {
        return RONELD_ERR_NULL;
    }
    if (n < 1U) {
        return RONELD_ERR_ARG;
    }
    for (uint32_t i = 0U; i < n; ++i) {
        if (!(fabsf(x[i]) <= FLT_MAX) || !(fabsf(y[i]) <= FLT_MAX)) {
            return RONELD_ERR_ARG;
        }
    }
    float vx;
    float vy;
    float cxy;
    fit_moments(x, y, n, 1.0f, 1.0f, &vx, &vy, &cxy);
    /* population moments; the 1/n factors cancel in cov^2 / (var x var y) */
    if (!(vx > 0.0f) || !(vy > 0.0f)) {
        *r2 = 1.0f;
        return RONELD_OK;
    }
    float q = (cxy * cxy) / (vx * vy);
    /* finite coordinates whose moments overflow (sums or products beyond FLT_MAX) */
    *r2 = q <= FLT_MAX ? q : fit_r2_scaled(x, y, n);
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

void roneld_hesse_to_line_f32(float r, float theta, float *a, float *b)
{
    float c;
    float s;
    roneld_sincos_f32(theta, &s, &c);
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

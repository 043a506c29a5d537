# clang-tidy configuration for libroneld (make static-analysis; docs/EMBEDDED.md,
# "Static analysis"). Every family of checks is on; the few left out or tuned
# are listed with the reason.
#   readability-identifier-length: the maths uses the spec's names (x, y, a, b, n, k).
#   readability-uppercase-literal-suffix: the house style writes 1.0f and 8U
#     (../shared/spec/style.md habit 5); MISRA 7.3 asks only that 'l' be upper case.
#   bugprone-easily-swappable-parameters: the public API passes (x, y), (a, b) and
#     (height, width) pairs by design; every one is documented with its unit.
#   readability-magic-numbers: 0.5, 2 and 3 are the coefficients of the formulas
#     themselves (mean of two, cubic Hermite basis, the 1/3 of the RMS distance,
#     spec 2.6 and 2.12); every algorithm constant is a named macro.
#   readability-function-cognitive-complexity: threshold 30 instead of 25, for
#     the two per-pixel loops kept in one function so -Os does not add a call per
#     pixel (roneld_threshold.c threshold_max_u8, roneld_match.c).
Checks: >-
  -*,bugprone-*,cert-*,clang-analyzer-*,misc-*,performance-*,portability-*,readability-*,
  -readability-identifier-length,-readability-uppercase-literal-suffix,
  -bugprone-easily-swappable-parameters
WarningsAsErrors: '*'
CheckOptions:
  - key: readability-magic-numbers.IgnoredFloatingPointValues
    value: '0.5;1.0;2.0;3.0;100.0'
  - key: readability-function-cognitive-complexity.Threshold
    value: '30'

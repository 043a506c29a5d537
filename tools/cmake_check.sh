#!/usr/bin/env bash
# tools/cmake_check.sh - proves libroneld's CMake project the way a firmware integrator uses it
# (`make cmake-check`; docs/EMBEDDED.md, "CMake").
#   1. configure, build and install libroneld on the host into a temporary prefix;
#   2. build tests/cmake_consumer against the installed package (find_package) and against the
#      source tree (add_subdirectory), run both: one frame, both ego lanes found;
#   3. compile the consumer with the flags of the installed roneld.pc (pkg-config) and run it;
#   4. the limits travel with the target: with RONELD_MAX_TRACKS=8 (a cache variable) and with
#      a RONELD_USER_CONFIG_FILE, the consumer sees the smaller sizeof(roneld_tracker_t);
#   5. cross-build for Cortex-M4F with cmake/arm-none-eabi.cmake and compare the library's code
#      size with `make firmware`'s build/cortex-m4f/libroneld.a (same flags): within SIZE_SLACK.
# Environment: CMAKE (default cmake), ARM_PREFIX (default arm-none-eabi-), SKIP_CROSS=1 skips 5.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
CMAKE=${CMAKE:-cmake}
ARM_PREFIX=${ARM_PREFIX:-arm-none-eabi-}
SIZE_SLACK=${SIZE_SLACK:-16}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/roneld-cmake.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
say() { echo "cmake-check: $*"; }
fail() { echo "cmake-check: FAILED: $*" >&2; exit 1; }
quiet() { "$@" >"$WORK/log" 2>&1 || { cat "$WORK/log" >&2; fail "$*"; }; }

# Default limits: the formula of docs/EMBEDDED.md, 80 + (T + K)(28 + 8P) + 5K + 16P + K ceil(H/2).
SIZEOF_DEFAULT=7960
SIZEOF_T8=3448

run_consumer() {  # run_consumer BINARY EXPECTED_SIZEOF LABEL
    local out
    out=$("$1") || { echo "$out" >&2; fail "$3: the consumer did not find both lanes"; }
    grep -qx "sizeof_tracker $2" <<<"$out" \
        || { echo "$out" >&2; fail "$3: sizeof(roneld_tracker_t) is not $2"; }
    say "$3: $(tr '\n' ' ' <<<"$out")"
}

# 1. host build and install
quiet "$CMAKE" -S libroneld -B "$WORK/lib" -DCMAKE_BUILD_TYPE=Release -DRONELD_STRICT_WARNINGS=ON \
    -DCMAKE_INSTALL_PREFIX="$WORK/prefix"
quiet "$CMAKE" --build "$WORK/lib"
quiet "$CMAKE" --install "$WORK/lib"
for f in include/roneld.h include/roneld_limits.h include/roneld_stages.h lib/libroneld.a \
         lib/cmake/roneld/roneldConfig.cmake lib/pkgconfig/roneld.pc; do
    [ -f "$WORK/prefix/$f" ] || fail "install lacks $f"
done
[ ! -e "$WORK/prefix/include/roneld_internal.h" ] || fail "install carries the internal header"
nsrc=$(ls libroneld/src/*.c | wc -l)
nobj=$(ar t "$WORK/prefix/lib/libroneld.a" | wc -l)
[ "$nsrc" -eq "$nobj" ] || fail "libroneld.a holds $nobj objects for $nsrc sources"
say "host library installed ($nobj objects) into a temporary prefix"

# 2. consumers: installed package, then source tree
quiet "$CMAKE" -S tests/cmake_consumer -B "$WORK/pkg" -DCMAKE_PREFIX_PATH="$WORK/prefix"
quiet "$CMAKE" --build "$WORK/pkg"
run_consumer "$WORK/pkg/consumer" $SIZEOF_DEFAULT "find_package"
quiet "$CMAKE" -S tests/cmake_consumer -B "$WORK/sub" -DRONELD_CONSUMER_MODE=subdirectory \
    -DRONELD_SOURCE_DIR="$ROOT/libroneld"
quiet "$CMAKE" --build "$WORK/sub"
run_consumer "$WORK/sub/consumer" $SIZEOF_DEFAULT "add_subdirectory"

# 3. pkg-config
if command -v pkg-config >/dev/null; then
    export PKG_CONFIG_PATH="$WORK/prefix/lib/pkgconfig"
    pkg-config --exists --print-errors roneld || fail "pkg-config cannot read roneld.pc"
    # shellcheck disable=SC2046
    ${CC:-cc} -std=c99 tests/cmake_consumer/main.c $(pkg-config --cflags roneld) \
        $(pkg-config --libs --static roneld) -o "$WORK/pc-consumer"
    run_consumer "$WORK/pc-consumer" $SIZEOF_DEFAULT "pkg-config $(pkg-config --modversion roneld)"
elif [ "${CI:-}" = true ]; then
    fail "pkg-config is required in CI"
else
    say "pkg-config: skipped (pkg-config not installed)"
fi

# 4. limits as cache variables and as a user config file, in the installed package
quiet "$CMAKE" -S libroneld -B "$WORK/lib8" -DRONELD_MAX_TRACKS=8 -DCMAKE_INSTALL_PREFIX="$WORK/prefix8"
quiet "$CMAKE" --build "$WORK/lib8"
quiet "$CMAKE" --install "$WORK/lib8"
quiet "$CMAKE" -S tests/cmake_consumer -B "$WORK/pkg8" -DCMAKE_PREFIX_PATH="$WORK/prefix8"
quiet "$CMAKE" --build "$WORK/pkg8"
run_consumer "$WORK/pkg8/consumer" $SIZEOF_T8 "RONELD_MAX_TRACKS=8"
printf '#define RONELD_MAX_TRACKS 8U\n' >"$WORK/my_roneld_config.h"
quiet "$CMAKE" -S libroneld -B "$WORK/libcfg" -DRONELD_USER_CONFIG_FILE="$WORK/my_roneld_config.h" \
    -DCMAKE_INSTALL_PREFIX="$WORK/prefixcfg"
quiet "$CMAKE" --build "$WORK/libcfg"
quiet "$CMAKE" --install "$WORK/libcfg"
[ -f "$WORK/prefixcfg/include/my_roneld_config.h" ] || fail "the user config file is not installed"
quiet "$CMAKE" -S tests/cmake_consumer -B "$WORK/pkgcfg" -DCMAKE_PREFIX_PATH="$WORK/prefixcfg"
quiet "$CMAKE" --build "$WORK/pkgcfg"
run_consumer "$WORK/pkgcfg/consumer" $SIZEOF_T8 "RONELD_USER_CONFIG_FILE"

# 5. Cortex-M4F cross-build against make firmware's library
if [ "${SKIP_CROSS:-}" = 1 ]; then
    say "cross-build: skipped (SKIP_CROSS=1)"; exit 0
fi
command -v "${ARM_PREFIX}gcc" >/dev/null || fail "${ARM_PREFIX}gcc not found"
# make firmware compiles with -Os and no NDEBUG; MinSizeRel would add -DNDEBUG.
quiet "$CMAKE" -S libroneld -B "$WORK/m4f" -DCMAKE_TOOLCHAIN_FILE="$ROOT/libroneld/cmake/arm-none-eabi.cmake" \
    -DARM_TOOLCHAIN_PREFIX="$ARM_PREFIX" -DCMAKE_BUILD_TYPE=MinSizeRel -DCMAKE_C_FLAGS_MINSIZEREL=-Os \
    -DRONELD_STRICT_WARNINGS=ON
quiet "$CMAKE" --build "$WORK/m4f"
quiet make --no-print-directory build/cortex-m4f/libroneld.a ARM_PREFIX="$ARM_PREFIX"
text_of() { "${ARM_PREFIX}size" -t "$1" | awk 'END { print $1 }'; }
cm=$(text_of "$WORK/m4f/libroneld.a")
mk=$(text_of build/cortex-m4f/libroneld.a)
diff=$(( cm > mk ? cm - mk : mk - cm ))
say "Cortex-M4F .text: CMake $cm B, make firmware $mk B (difference $diff B, allowed $SIZE_SLACK)"
[ "$diff" -le "$SIZE_SLACK" ] || fail "the CMake Cortex-M4F library differs from make firmware's"
say "PASS"

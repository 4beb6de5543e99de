#!/usr/bin/env bash
# Negative self-test of scripts/check-purity.sh: it must FAIL on objects that reference the heap,
# libm/stdio or soft-float helpers and on a source using double, naming the offending symbol,
# and PASS on an integer-only object. Proves the purity test can fail.
# Usage: selftest.sh CHECK_SCRIPT CC HEAP_OBJ LIBM_STDIO_OBJ GOOD_OBJ FIXTURE_DIR
set -uo pipefail
check="$1" cc="$2" heap="$3" libm="$4" good="$5" dir="$6"
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

expect_fail() { # name, pattern expected in the output, args...
    local name="$1" pat="$2"
    shift 2
    if out=$("$check" "$@" 2>&1); then
        echo "SELFTEST FAIL: $name: check-purity.sh passed but must fail"; echo "$out"; fail=1
    elif ! grep -qE "$pat" <<<"$out"; then
        echo "SELFTEST FAIL: $name: output does not name '$pat'"; echo "$out"; fail=1
    else
        echo "ok: $name rejected:"; grep -E "^PURITY" <<<"$out" | sed 's/^/    /'
    fi
}

expect_fail "heap object" 'malloc .*\(heap\)' --no-src "$heap"
expect_fail "libm+stdio object" 'sqrt .*\(libm\)' --no-src "$libm"
expect_fail "libm+stdio object" 'puts .*\(stdio\)' --no-src "$libm"
expect_fail "double in source" 'uses floating point' --src-only --src "$dir/bad_src"
expect_fail "math.h in source" 'non-freestanding header <math.h>' --src-only --src "$dir/bad_src"
if out=$("$check" --no-src "$good" 2>&1); then
    echo "ok: integer-only object accepted"
else
    echo "SELFTEST FAIL: integer-only object rejected"; echo "$out"; fail=1
fi
# The comment-only mention of "double" must not be flagged: only one finding line in code.
n=$("$check" --src-only --src "$dir/bad_src" 2>&1 | grep -c 'uses floating point')
if [ "$n" -ne 1 ]; then
    echo "SELFTEST FAIL: expected exactly 1 floating-point finding (code, not comment), got $n"; fail=1
fi
# Soft-float helpers: only where the ARM cross compiler is installed.
if command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=soft -O2 -c "$dir/bad_softfloat.c" \
        -o "$tmp/bad_softfloat.o"
    expect_fail "ARM soft-float object" '__aeabi_f[a-z0-9]+ .*\(float\)' --no-src "$tmp/bad_softfloat.o"
    arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=soft -O2 -c "$dir/good_int.c" \
        -o "$tmp/good_int.o"
    if "$check" --no-src "$tmp/good_int.o" >/dev/null 2>&1; then
        echo "ok: ARM integer-only object accepted"
    else
        echo "SELFTEST FAIL: ARM integer-only object rejected"; fail=1
    fi
else
    echo "note: arm-none-eabi-gcc not installed; ARM soft-float case skipped"
fi
# The host compiler's soft-float helpers (x86 long double is hardware; use __float128 if any).
printf '__float128 f(__float128 a, __float128 b);\n__float128 f(__float128 a, __float128 b) { return a * b; }\n' >"$tmp/f128.c"
if "$cc" -O2 -c "$tmp/f128.c" -o "$tmp/f128.o" 2>/dev/null; then
    expect_fail "host __float128 object" '__(mul|float)[a-z0-9]+ .*\(float\)' --no-src "$tmp/f128.o"
fi
[ "$fail" -eq 0 ] && echo "purity self-test PASSED" || echo "purity self-test FAILED"
exit "$fail"

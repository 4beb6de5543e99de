#!/usr/bin/env bash
# Purity check of the portable core (issue 2): the objects of lib/ must not reference heap,
# floating-point (hardware or libgcc soft-float helpers), libm, stdio or OS symbols, and the lib
# sources must not use float/double or include a non-freestanding header.
#
# Usage: scripts/check-purity.sh [--no-src] [--src-only] [--src DIR]... [FILE.a|FILE.o]...
#   FILE...     archives / objects to inspect with nm (host nm, or arm-none-eabi-nm for ARM
#               objects; the right one is picked per file).
#   --src DIR   source directory to scan (default: lib/src and lib/include of this repository).
#   --no-src    skip the source scan (objects only).
#   --src-only  skip the objects (source scan only).
# With no FILE and no --src-only, it builds nothing and only scans the sources.
# Exits 0 if clean, 1 on any finding (each printed as "PURITY: <file>: <symbol> (<category>)"),
# 2 on usage or tool errors.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
srcdirs=()
files=()
do_src=1
do_obj=1
while [ $# -gt 0 ]; do
    case "$1" in
    --no-src) do_src=0 ;;
    --src-only) do_obj=0 ;;
    --src) shift; srcdirs+=("$1") ;;
    -h | --help) sed -n '2,14p' "$0"; exit 0 ;;
    *) files+=("$1") ;;
    esac
    shift
done
[ ${#srcdirs[@]} -eq 0 ] && srcdirs=("$root/lib/src" "$root/lib/include")

# Forbidden symbol patterns (extended regex over the whole symbol name), one category each.
heap='^(malloc|calloc|realloc|reallocarray|free|aligned_alloc|posix_memalign|memalign|valloc|pvalloc|sbrk|_sbrk|brk|_(malloc|calloc|realloc|free|memalign)_r|operator new|_Znw.*|_Zna.*|_Zdl.*|_Zda.*)$'
aeabi_float='^__aeabi_([fd][a-z0-9]*|u?i2[fd]|u?l2[fd]|h2f|f2h|d2h)$'
softfloat='^__((add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord)(sf|df|tf|xf|hf)[23]|fix(uns)?(sf|df|tf|xf|hf)(si|di|ti)|float(un)?(si|di|ti)(sf|df|tf|xf|hf)|(extend|trunc)(sf|df|tf|xf|hf)(sf|df|tf|xf|hf)2|powi(sf|df|tf|xf)2|(mul|div)(sc|dc|tc|xc)3)$'
libm_names='sin|cos|tan|sincos|asin|acos|atan|atan2|sinh|cosh|tanh|asinh|acosh|atanh|exp|exp2|exp10|expm1|log|log2|log10|log1p|logb|ilogb|pow|pow10|sqrt|cbrt|hypot|fabs|floor|ceil|round|lround|llround|trunc|fmod|remainder|remquo|ldexp|frexp|modf|rint|lrint|llrint|nearbyint|fmin|fmax|fdim|fma|copysign|erf|erfc|tgamma|lgamma|gamma|scalbn|scalbln|nan|nextafter|nexttoward|j0|j1|jn|y0|y1|yn|significand'
libm="^((${libm_names})[fl]?|__(ieee754|kernel|math)_.*|__fpclassify[fl]?|__isnan[fl]?|__isinf[fl]?|__signbit[fl]?|__finite[fl]?)$"
stdio='^(printf|fprintf|sprintf|snprintf|vprintf|vfprintf|vsprintf|vsnprintf|dprintf|asprintf|iprintf|fiprintf|siprintf|puts|fputs|putchar|fputc|putc|fwrite|fread|fopen|fdopen|freopen|fclose|fflush|fgets|fgetc|getc|getchar|gets|ungetc|scanf|sscanf|fscanf|vscanf|perror|fseek|ftell|rewind|setvbuf|setbuf|tmpfile|remove|rename|stdin|stdout|stderr|_impure_ptr|_(v?f?s?n?i?printf|puts|fputs|fwrite|fopen)_r|__(v?[sf]?n?printf|fprintf|vfprintf|sprintf|snprintf|vsnprintf|printf|puts)_chk|__printf_chk|__fprintf_chk)$'
os='^(write|read|open|close|lseek|ioctl|fcntl|mmap|munmap|time|clock|clock_gettime|gettimeofday|sleep|usleep|nanosleep|abort|exit|_exit|_Exit|atexit|getenv|setenv|system|signal|raise|kill|getpid|fork|pthread_.*|_write|_read|_open|_close|_lseek|_fstat|_isatty|_kill|_getpid)$'

fail=0
finding() { echo "PURITY: $1"; fail=1; }

nm_of() { # symbols (defined and undefined) of one file; host nm first, then arm-none-eabi-nm
    local f="$1" out
    if out=$(nm -A -P "$f" 2>/dev/null) && [ -n "$out" ]; then
        printf '%s\n' "$out"
        return 0
    fi
    if command -v arm-none-eabi-nm >/dev/null 2>&1 && out=$(arm-none-eabi-nm -A -P "$f" 2>/dev/null) &&
        [ -n "$out" ]; then
        printf '%s\n' "$out"
        return 0
    fi
    return 1
}

if [ "$do_obj" -eq 1 ]; then
    for f in "${files[@]}"; do
        if [ ! -f "$f" ]; then
            echo "check-purity: no such file: $f" >&2
            exit 2
        fi
        if ! syms=$(nm_of "$f"); then
            echo "check-purity: neither nm nor arm-none-eabi-nm reads any symbol from $f" >&2
            exit 2
        fi
        # nm -P -A: "archive[member]: symbol type value size" (or "file: symbol type ..."); one
        # awk pass classifies every symbol (ERE, same patterns as above).
        hits=$(printf '%s\n' "$syms" | awk -v heap="$heap" -v af="$aeabi_float" -v sf="$softfloat" \
            -v libm="$libm" -v stdio="$stdio" -v os="$os" '
            NF >= 3 {
                where = $1; sub(/:$/, "", where); sym = $2; type = $3; cat = ""
                if (sym ~ heap) cat = "heap"
                else if (sym ~ af || sym ~ sf) cat = "float"
                else if (sym ~ libm) cat = "libm"
                else if (sym ~ stdio) cat = "stdio"
                else if (sym ~ os) cat = "os"
                if (cat != "") printf "%s %s [%s] (%s)\n", where, sym, type, cat
            }')
        if [ -n "$hits" ]; then
            while IFS= read -r h; do finding "$h"; done <<<"$hits"
        fi
        echo "check-purity: scanned $(printf '%s\n' "$syms" | grep -c . ) symbols in $f"
    done
fi

if [ "$do_src" -eq 1 ]; then
    allowed_hdr='^(stdint\.h|stdbool\.h|stddef\.h|limits\.h|stdalign\.h|stdnoreturn\.h|iso646\.h)$'
    nsrc=0
    while IFS= read -r -d '' s; do
        nsrc=$((nsrc + 1))
        # Comments stripped by the preprocessor (no includes expanded, directives kept).
        if ! code=$(gcc -fpreprocessed -dD -E -P -x c "$s" 2>/dev/null); then
            echo "check-purity: cannot preprocess $s" >&2
            exit 2
        fi
        hits=$(printf '%s\n' "$code" | grep -nwE 'float|double|_Complex|__float128|long[[:space:]]+double' || true)
        [ -n "$hits" ] && while IFS= read -r h; do finding "$s: uses floating point: $h"; done <<<"$hits"
        while IFS= read -r inc; do
            hdr=$(sed -E 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*<([^>]*)>.*/\1/' <<<"$inc")
            [[ "$hdr" =~ $allowed_hdr ]] || finding "$s: non-freestanding header <$hdr>"
        done < <(printf '%s\n' "$code" | grep -E '^[[:space:]]*#[[:space:]]*include[[:space:]]*<' || true)
    done < <(find "${srcdirs[@]}" -type f \( -name '*.c' -o -name '*.h' \) -print0 2>/dev/null | sort -z)
    echo "check-purity: scanned $nsrc source files in ${srcdirs[*]}"
fi

if [ "$fail" -ne 0 ]; then
    echo "check-purity: FAILED"
    exit 1
fi
echo "check-purity: PASSED (no heap, float, libm, stdio or OS symbol; no float/double in sources)"
exit 0

#!/usr/bin/env bash
# Formatting gate (issue 6): every tracked *.c / *.h must match the repository's .clang-format.
# Usage: scripts/check-format.sh [--fix]   (--fix rewrites the files in place instead)
# Exits 1 and lists the files that differ; 0 when all are formatted.
set -uo pipefail
cd "$(dirname "$0")/.."
cf="${CLANG_FORMAT:-clang-format}"
command -v "$cf" >/dev/null 2>&1 || { echo "check-format: $cf not installed" >&2; exit 2; }
mapfile -t files < <(git ls-files '*.c' '*.h')
if [ "${1:-}" = "--fix" ]; then
    "$cf" -i --style=file "${files[@]}"
    echo "check-format: formatted ${#files[@]} files"
    exit 0
fi
bad=()
for f in "${files[@]}"; do
    [ -f "$f" ] || continue
    if ! "$cf" --dry-run -Werror --style=file "$f" >/dev/null 2>&1; then
        bad+=("$f")
    fi
done
if [ ${#bad[@]} -ne 0 ]; then
    echo "check-format: ${#bad[@]} of ${#files[@]} files are not clang-formatted:"
    printf '  %s\n' "${bad[@]}"
    echo "fix with: scripts/check-format.sh --fix   (or clang-format -i FILE)"
    exit 1
fi
echo "check-format: all ${#files[@]} tracked C files are clang-formatted"

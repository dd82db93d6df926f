#!/bin/sh
# The whole `mpml3d check` command on the generated 10 MB script, next to `xmllint --noout`
# on the same file, run as processes one after the other, RUNS times each (default 7):
# the medians of wall time, CPU time (user + system) and page faults of each, and the
# ratio of the walls. Target: mpml3d's median wall at most 1.0x xmllint's.
#
#   tests/bench/bench_check.sh BUILD_DIR [BYTES] [RUNS] [MPML3D]
#
# BUILD_DIR holds app/mpml3d and tests/bench/bench_language (which writes the script);
# MPML3D, when given, is the mpml3d to measure instead (an older build, for comparison).
set -eu
build=${1:?usage: bench_check.sh BUILD_DIR [BYTES] [RUNS] [MPML3D]}
bytes=${2:-10000000}
runs=${3:-7}
mpml3d=${4:-$build/app/mpml3d}
command -v xmllint >/dev/null || { echo "bench_check.sh: needs xmllint" >&2; exit 2; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
script=$dir/bench.mpml3d
"$build/tests/bench/bench_language" "--write-script=$bytes:$script"
# One line per run: wall seconds, CPU seconds, page faults.
measure() {
    /usr/bin/time -f '%e %U %S %R' -o "$dir/time" "$@" >/dev/null 2>&1 || true
    awk '{ printf "%s %.3f %s\n", $1, $2 + $3, $4 }' "$dir/time"
}
median() { # column $1 of the file $2
    sort -n -k "$1" "$2" | awk -v c="$1" '{ v[NR] = $c } END { print v[int((NR + 1) / 2)] }'
}
: >"$dir/mpml3d"
: >"$dir/xmllint"
i=0
while [ "$i" -lt "$runs" ]; do
    measure "$mpml3d" check "$script" >>"$dir/mpml3d"
    measure xmllint --noout "$script" >>"$dir/xmllint"
    i=$((i + 1))
done
for tool in mpml3d xmllint; do
    echo "$tool: wall $(median 1 "$dir/$tool") s, cpu $(median 2 "$dir/$tool") s," \
        "page faults $(median 3 "$dir/$tool") (medians of $runs)"
done
echo "wall ratio mpml3d / xmllint: $(awk -v a="$(median 1 "$dir/mpml3d")" \
    -v b="$(median 1 "$dir/xmllint")" 'BEGIN { printf "%.2f", a / b }')"

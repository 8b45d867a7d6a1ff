# bench/common.sh - what the whole-process benchmarks share (sourced by
# bench/jobs.sh and bench/peers.sh, with T a temporary directory):
# best CMD... runs CMD three times and prints "wall cpu" of the run with the
# least wall-clock time, in seconds (cpu: user + sys).
best() {
    b=""
    for i in 1 2 3; do
        /usr/bin/time -f "%e %U %S" -o "$T/t" "$@" >/dev/null 2>&1 || { echo "failed: $*" >&2; exit 1; }
        line=$(awk '{ printf "%.3f %.3f\n", $1, $2 + $3 }' "$T/t")
        if [ -z "$b" ] || awk -v a="$line" -v b="$b" 'BEGIN { split(a, x, " "); split(b, y, " "); exit !(x[1] < y[1]) }'; then
            b=$line
        fi
    done
    echo "$b"
}

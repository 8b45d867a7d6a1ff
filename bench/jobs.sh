#!/bin/sh
# bench/jobs.sh - -j N scaling, whole process (make bench): wall-clock and
# CPU seconds at 1, 2 and all cores for sinc-best on 60 s of 48 kHz stereo
# and for sinc on a 64-channel file, file to file; the serial part (the
# start, the decoding and the spool: the same run with --range 0:0 makes
# no output frame; the writer, also serial, is not in it) measured on its
# own, and from it Amdahl's figure for 16 and 64 cores. Best of 3
# wall-clock runs each. Then the batch form (-o DIR) over 40 clips at -j 1
# and -j 2: clips side by side.
#
#   B=build bench/jobs.sh
set -u
B=${B:-build}
R="$PWD/$B/reparam"
T=$(mktemp -d "${TMPDIR:-/tmp}/reparam-benchjobs.XXXXXX")
trap 'rm -rf "$T"' EXIT
cores=$(nproc 2>/dev/null || echo 2)
sox -V1 -n -r 48000 -c 2 -b 16 "$T/stereo.wav" synth 60 sine 440 sine 1000 gain -3
sox -V1 -n -r 48000 -c 64 -e float -b 32 "$T/ch64.wav" synth 10 sine 300 gain -3
. bench/common.sh
echo "reparam $("$R" --version | cut -d' ' -f2) -j scaling, whole process, $cores cores: wall s (cpu s), best of 3"
for job in "sinc-best stereo.wav 60 s of 48 kHz stereo" "sinc ch64.wav 10 s of 48 kHz x 64"; do
    set -- $job
    q=$1 f=$2
    shift 2
    echo "-q $q, $*:"
    one=""
    js="1 2"
    [ "$cores" -gt 2 ] && js="1 2 $cores"
    for j in $js; do
        r=$(best "$R" --quiet -j "$j" -q "$q" -v 1.0595 "$T/$f" "$T/out.wav")
        w=${r% *}
        [ -z "$one" ] && one=$w
        printf '  -j %-3s %8s s wall (%s s cpu)  %5.2fx\n' "$j" "$w" "${r#* }" \
            "$(awk -v a="$one" -v b="$w" 'BEGIN { print a / b }')"
    done
    s=$(best "$R" --quiet -j 2 -q "$q" -v 1.0595 --range 0:0 "$T/$f" "$T/out.wav")
    sw=${s% *}
    awk -v s="$sw" -v t="$one" 'BEGIN {
        p = (t - s) / t; if (p < 0) p = 0
        printf "  serial part (start, decode, spool: --range 0:0; the writer not in it): %.3f s of %.3f s = %.1f %%\n", s, t, 100 * (1 - p)
        printf "  Amdahl from it: 16 cores %.1fx, 64 cores %.1fx\n", 1 / ((1 - p) + p / 16), 1 / ((1 - p) + p / 64) }'
done
# the batch form: 40 copies of the CMU clip, clips side by side (-o DIR)
mkdir -p "$T/archive" "$T/out"
for i in $(seq 1 40); do cp tests/data/mocap/cmu_131_01.bvh "$T/archive/c$i.bvh"; done
echo "-o DIR over 40 copies of the CMU clip, -v 0.5 (cubic; sinc-best):"
for q in cubic sinc-best; do
    one=""
    for j in 1 2; do
        r=$(best "$R" --quiet -j "$j" -q "$q" -v 0.5 -o "$T/out" "$T"/archive/*.bvh)
        w=${r% *}
        [ -z "$one" ] && one=$w
        printf '  -q %-9s -j %-3s %8s s wall (%s s cpu)  %5.2fx\n' "$q" "$j" "$w" "${r#* }" \
            "$(awk -v a="$one" -v b="$w" 'BEGIN { print a / b }')"
    done
done

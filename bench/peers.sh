#!/bin/sh
# bench/peers.sh - the whole process against sox (make bench): file to
# file, 60 s of 48 kHz 16-bit stereo at the speeds users ask for, reparam's
# audio default (sinc) against `sox in out speed V` (soxr at sox's default
# quality) and sinc-best against `speed V rate -v`, both dithered to 16
# bits as each tool does by default. Best of 5 runs each (the least CPU); the
# ratio is reparam's CPU over sox's (above 1: reparam is slower), and
# reparam -j 2's wall over sox's. The output lengths are printed beside
# them: the same job.
#
#   B=build bench/peers.sh
set -u
B=${B:-build}
R="$PWD/$B/reparam"
T=$(mktemp -d "${TMPDIR:-/tmp}/reparam-benchpeers.XXXXXX")
trap 'rm -rf "$T"' EXIT
command -v sox >/dev/null || { echo "bench/peers.sh: sox is missing: apt-get install sox"; exit 1; }
. bench/common.sh
sox -V1 -n -r 48000 -c 2 -b 16 "$T/in.wav" synth 60 pinknoise synth 60 sine mix 440 gain -6
echo "whole process against $(sox --version | sed 's/.*SoX v/sox /'), 60 s of 48 kHz 16-bit stereo: CPU s (wall), best of 3"
printf '%-7s %-10s %16s %16s %7s %12s %18s\n' v kernel reparam sox ratio "-j 2 / sox" "frames (ours/sox)"
for v in 0.81 0.97 1.0595 1.1 1.3 1.7 2.3; do
    for q in sinc sinc-best; do
        r=$(best "$R" --quiet -q $q -v $v "$T/in.wav" "$T/ours.wav")
        j=$(best "$R" --quiet -j 2 -q $q -v $v "$T/in.wav" "$T/ours.wav")
        if [ $q = sinc ]; then
            s=$(best sox -V1 "$T/in.wav" "$T/sox.wav" speed $v)
        else
            s=$(best sox -V1 "$T/in.wav" "$T/sox.wav" speed $v rate -v 48000)
        fi
        printf '%-7s %-10s %8s (%5s) %8s (%5s) %6.2fx %11.2fx %9s/%s\n' $v $q "${r#* }" "${r% *}" \
            "${s#* }" "${s% *}" "$(awk -v a="${r#* }" -v b="${s#* }" 'BEGIN { print a / b }')" \
            "$(awk -v a="${j% *}" -v b="${s% *}" 'BEGIN { print a / b }')" \
            "$(soxi -s "$T/ours.wav")" "$(soxi -s "$T/sox.wav")"
    done
done

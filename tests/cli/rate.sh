#!/bin/sh
# tests/cli/rate.sh - --out-rate: a new output frame rate in the retime's
# pass. Frame counts against the test's own integral, BVH's Frame Time,
# a 1 Hz sine sampled at 120 Hz coming out at 30 fps within the cubic
# kernel's error, its time column at 1/30 s, audio rates, errors; a
# constant speed keeps its exact step, and --no-antialias reads every 4th
# captured pose.
#
#   B=build RUN="" PYTHON=/usr/bin/python3 tests/cli/rate.sh
set -u
NAME=rate
. tests/cli/common.sh
PYTHON=${PYTHON:-python3}
CLIP="$ROOT/tests/data/mocap/cmu_131_01.bvh"   # 994 frames at 120 Hz
cd "$T" || exit 1
# 120 Hz at v = 4 to 30 fps: a rate change at a constant speed keeps its
# exact step (16 source frames), so the BVH's last pose is not pulled onto
# the last frame: tau(N) = 994 / 4 x 30/120 = 62.1, 62 frames, the last at
# source frame 976; --keep-ends asks for it: tau(N-1) = 62.06, 63 frames,
# the last one the input's last pose
rp -v 4 --out-rate 30 "$CLIP" g30.bvh && grep -q '^Frames: 62$' g30.bvh && grep -q '^Frame Time: 0.0333333$' g30.bvh &&
    ok || bad "120 Hz at -v 4 to 30 fps: $(grep -A1 Frames: g30.bvh | tr '\n' ' ')"
rp -v 4 --keep-ends --out-rate 30 "$CLIP" k30.bvh && grep -q '^Frames: 63$' k30.bvh && ok ||
    bad "--keep-ends at 30 fps: $(grep Frames: k30.bvh)"
[ "$(tail -n 1 k30.bvh | tr -d '\r')" = "$(tail -n 1 "$CLIP" | tr -d '\r')" ] && ok ||
    bad "with --keep-ends the last frame is not the last pose: $(tail -n 1 k30.bvh)"
rp -v 4 --no-keep-ends --out-rate 30 "$CLIP" n30.bvh && grep -q '^Frames: 62$' n30.bvh && ok ||
    bad "--no-keep-ends at 30 fps: $(grep Frames: n30.bvh)"
# a velocity file still ends the clip on its last pose (keep-ends implied)
printf '0 1\n' > one.vel
rp -v one.vel --out-rate 30 "$CLIP" f30.bvh && grep -q '^Frames: 249$' f30.bvh &&
    [ "$(tail -n 1 f30.bvh | tr -d '\r')" = "$(tail -n 1 "$CLIP" | tr -d '\r')" ] && ok ||
    bad "-v FILE at 30 fps: $(grep Frames: f30.bvh)"
# --no-antialias: 120 Hz -> 30 fps is every 4th captured pose, as written
# in the file, with linear and cubic; the default (anti-aliased) is not
poses() { awk 'f { print } /^Frame Time/ { f = 1 }' "$1" | tr -d '\r'; }
poses "$CLIP" | awk 'NR % 4 == 1' > every4.txt
for q in linear cubic; do
    rp -q $q --no-antialias -v 1 --out-rate 30 "$CLIP" na-$q.bvh && poses na-$q.bvh > na.txt &&
        cmp -s every4.txt na.txt && ok || bad "--no-antialias -q $q at 30 fps: not every 4th pose ($(wc -l < na.txt) frames)"
done
rp -q cubic -v 1 --out-rate 30 "$CLIP" aa.bvh && poses aa.bvh > aa.txt && ! cmp -s every4.txt aa.txt && ok ||
    bad "anti-aliased at 30 fps gave the captured poses: the test above shows nothing"
rp -v 0.5 --keep-ends --out-rate 60 "$CLIP" k60.bvh && grep -q '^Frames: 994$' k60.bvh && ok ||
    bad "--keep-ends at 60 fps: $(grep Frames: k60.bvh)"
# a 1 Hz sine at 120 Hz, 4 s, to 30 fps at v = 1: the sine at k / 30
"$PYTHON" -c "
import math
print('time,s')
for k in range(480):
    print('%.6f,%.9f' % (k / 120, math.sin(2 * math.pi * k / 120)))" > sine.csv
rp -q cubic -v 1 --time-column time --out-rate 30 sine.csv s30.csv || bad "sine to 30 fps"
"$PYTHON" - s30.csv << 'PY' > sine.txt 2>&1 && ok || bad "the sine at 30 fps: $(cat sine.txt)"
import math, sys
rows = [l.split(',') for l in open(sys.argv[1]).read().split()[1:]]
assert len(rows) == 120, len(rows)
worst = dt = 0.0
for k, (t, s) in enumerate(rows[2:-2], 2):
    worst = max(worst, abs(float(s) - math.sin(2 * math.pi * k / 30)))
    dt = max(dt, abs(float(t) - k / 30))
print(f"worst {worst:.3g}, time column off by {dt:.3g} s")
sys.exit(0 if worst < 1e-3 and dt < 1e-6 else 1)
PY
# audio: 48 kHz a semitone up into 44.1 kHz
sox -V1 -n -r 48000 -c 2 in.wav synth 1 sine 440
rp --quiet --semitones 1 --out-rate 44100 in.wav o.wav && [ "$(soxi -r o.wav)" = 44100 ] &&
    [ "$(soxi -s o.wav)" = "$("$PYTHON" -c 'print(int(48000 / 2 ** (1 / 12) * 44100 / 48000 + 0.5))')" ] && ok ||
    bad "a semitone up into 44.1 kHz: $(soxi -r o.wav) Hz, $(soxi -s o.wav) frames"
rp --quiet --semitones 1 --out-rate 44100 in.wav - | sox -V1 -t wav - p.wav && [ "$(soxi -r p.wav)" = 44100 ] && ok ||
    bad "--out-rate onto a pipe"
expect 2 "--out-rate is for source and paper mode" -- -m output --out-rate 30 -v 1 in.wav o.wav
expect 2 "--out-rate '0': give a rate in Hz" -- --out-rate 0 -v 1 in.wav o.wav
no_temp . "rate runs"
# a rate an audio header cannot hold is refused, not rounded (1.5 Hz was
# written as 2 Hz, 44100.5 as 44101)
sox -n -r 48000 -c 1 -b 16 r1.wav synth 0.5 sine 440 gain -3
for r in 1.5 44100.5; do
    expect 1 "a rate of $r Hz: audio files hold whole rates" -- -v 1 -r $r r1.wav rr.wav
    [ ! -e rr.wav ] && ok || bad "-r $r left a file"
done
rp -v 1 -r 44100 r1.wav r44.wav && [ "$(soxi -r r44.wav)" = 44100 ] && ok || bad "-r 44100"
summary

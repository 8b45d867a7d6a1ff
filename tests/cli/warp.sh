#!/bin/sh
# tests/cli/warp.sh - -m warp: warp keys (output time -> source time) on
# a real clip and on audio: the last key the last frame, positions against
# the test's own linear model, the smooth curve never overshooting a key,
# a --map table replayed (the source-mode run's frames again), errors.
#
#   B=build RUN="" PYTHON=/usr/bin/python3 tests/cli/warp.sh
set -u
NAME=warp
. tests/cli/common.sh
PYTHON=${PYTHON:-python3}
CLIP="$ROOT/tests/data/mocap/cmu_131_01.bvh"   # 994 frames at 120 Hz
cd "$T" || exit 1
# forward at 2x, a hold, back to the start, on again: 6 s of output
printf '0 0\n2 4\n3 4\n4.5 1\n6 8\n' > walk.keys
rp -m warp -v walk.keys "$CLIP" warp.bvh && grep -q '^Frames: 721$' warp.bvh && ok ||
    bad "the last key (6 s at 120 Hz) is not the last frame: $(grep Frames: warp.bvh)"
rp -m warp -v walk.keys --map warp.csv "$CLIP" || bad "--map of a warp"
rp -m warp --curve smooth -v walk.keys --map smooth.csv "$CLIP" || bad "--map of a smooth warp"
if [ -z "$RUN" ]; then
    "$PYTHON" - warp.csv smooth.csv << 'PY' > model.txt 2>&1 && ok || bad "warp positions: $(cat model.txt)"
import sys
keys = [(0, 0), (2, 4), (3, 4), (4.5, 1), (6, 8)]
t = [a * 120 for a, _ in keys]
s = [min(b * 120, 993) for _, b in keys]   # clamped into the clip
def rows(path):
    with open(path) as f:
        next(f)
        return [tuple(float(x) for x in line.split(",")) for line in f]
worst = 0.0
for k, p, h in rows(sys.argv[1]):
    j = max(i for i in range(len(t) - 1) if t[i] <= k) if k < t[-1] else len(t) - 2
    x = (k - t[j]) / (t[j + 1] - t[j])
    want = min(keys[j][1] * 120 + x * (keys[j + 1][1] - keys[j][1]) * 120, 993)
    worst = max(worst, abs(p - want))
over = 0.0
for k, p, h in rows(sys.argv[2]):
    j = max(i for i in range(len(t) - 1) if t[i] <= k) if k < t[-1] else len(t) - 2
    lo, hi = min(s[j], s[j + 1]), max(s[j], s[j + 1])
    over = max(over, lo - p, p - hi)
print(f"linear: worst {worst:.3g} frames; smooth: overshoot {over:.3g}")
sys.exit(0 if worst < 1e-9 and over <= 1e-9 else 1)
PY
fi
# the source-mode run's --map replayed as keys: its frames again
rp -v "$ROOT/examples/fig3.vel" --map fig3.csv "$CLIP" fig3.bvh &&
    rp -m warp -v fig3.csv "$CLIP" replay.bvh && same fig3.bvh replay.bvh "fig3's --map replayed as warp keys" ||
    bad "fig3's --map replayed"
rp -m warp -v fig3.csv --map replay.csv "$CLIP" && cut -d, -f1,2 fig3.csv > a.txt && cut -d, -f1,2 replay.csv > b.txt &&
    same a.txt b.txt "--map of the replay" || bad "--map of the replay"
# audio: sinc through a warp, and its table replayed
sox -V1 -n -r 48000 -c 2 -e float -b 32 in.wav synth 1 sine 440 sine 1000 gain -3
printf '0 0\n0:00.5 0.25\n1 1\n' > a.keys
rp -m warp -q sinc -v a.keys in.wav -t f32 a1.f32 --map a.csv && rp -m warp -q sinc -v a.csv in.wav -t f32 a2.f32 &&
    same a1.f32 a2.f32 "an audio warp's table replayed" || bad "audio warp"
[ "$(wc -c < a1.f32)" -eq $((48001 * 8)) ] && ok || bad "audio warp length $(wc -c < a1.f32)"
expect 2 "-m warp takes a file of warp keys" -- -m warp -v 0.5 in.wav o.wav
expect 2 "--keep-ends with -m warp" -- -m warp --keep-ends -v a.keys in.wav o.wav
printf '0 0\n1 1\n0.5 2\n' > back.keys
expect 1 "back.keys:3: output time 0.5 is not after the key before (1)" -- -m warp -v back.keys in.wav o.wav
# a slope past 1e6 (a jump cut a nanosecond wide) is refused where it is:
# it made one output's kernel 10^11 taps wide, a run that did not end
printf '0 0\n0.5 0\n0.500000001 0.9\n1 1\n' > cut.keys
expect 1 "cut.keys:3: the warp's slope 9e+08 source frames an output frame is out of range" -- \
    -m warp -v cut.keys in.wav o.wav
[ -e o.wav ] && bad "a refused warp wrote o.wav" || ok
no_temp . "warp runs"
summary

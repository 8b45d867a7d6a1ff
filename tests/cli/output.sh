#!/bin/sh
# tests/cli/output.sh - output mode in the command line (--mode output):
# the README's tape-stop and reverse-and-return examples, freeze and
# reverse bit for bit on text and BVH, a pipe spooled to the same bytes
# as a file, its region table, map and labels, and its messages.
#
#   B=build RUN="" tests/cli/output.sh
set -u
NAME=output
. tests/cli/common.sh
EX="$ROOT/examples"
BVH="$ROOT/tests/data/mocap/cmu_131_01.bvh"
# expect STATUS TEXT -- ARGS: the exit status, and TEXT in stderr ("" for none)
expect() {
    want=$1 text=$2
    shift 3
    rp "$@" > out.txt 2> err.txt
    got=$?
    if [ "$got" != "$want" ]; then
        bad "reparam $* -> exit $got, not $want: $(head -c 300 err.txt)"
    elif [ -n "$text" ] && ! grep -qF -- "$text" err.txt; then
        bad "reparam $* -> stderr lacks '$text': $(head -c 300 err.txt)"
    elif [ -z "$text" ] && [ -s err.txt ]; then
        bad "reparam $* -> unexpected stderr: $(head -c 300 err.txt)"
    else
        ok
    fi
}
frames() { soxi -s "$1" 2>/dev/null; }
cd "$T" || exit 1

# mono and 3 s: valgrind runs all of this too
sox -n -r 48000 -c 1 -b 16 tone.wav synth 3 sine 440 gain -6 2>/dev/null

# ---- the README's examples ---------------------------------------------------
# tape stop: 2 s at full speed, to a halt over 0.5 s; the output ends there
expect 0 "" -- -m output -q sinc -v "$EX/tape-stop.vel" tone.wav stop.wav
[ "$(frames stop.wav)" = 120000 ] && ok || bad "tape stop: $(frames stop.wav) frames, not 120000"
# reverse and return: 1 s on, 1 s back to the start, then on to the end:
# 2 s + the 3 s input, the last output frame on the last input frame
expect 0 "" -- -m output -v "$EX/reverse-return.vel" tone.wav rr.wav
[ "$(frames rr.wav)" = 240000 ] && ok || bad "reverse-return: $(frames rr.wav) frames, not 240000"

# ---- a pipe is spooled: the same bytes as the file ----------------------------
cat tone.wav | rp -m output -v "$EX/reverse-return.vel" - rr-pipe.wav 2> err.txt
same rr.wav rr-pipe.wav "reverse-return from a pipe"
sox tone.wav -t wav - 2>/dev/null | rp -m output -v "$EX/reverse-return.vel" - - 2>/dev/null |
    sox -t wav - -t wav rr-sox.wav 2>/dev/null
sox rr.wav -t f32 a.f32 2>/dev/null; sox rr-sox.wav -t f32 b.f32 2>/dev/null
same a.f32 b.f32 "reverse-return from sox to sox"

# ---- freeze and reverse bit for bit (text: every value as written) --------------
python3 -c "
import math
print('time,a,b')
for i in range(200):
    print('%.2f,%.6f,%.6f' % (i / 100, math.sin(i * 0.1), math.cos(i * 0.037) * 3))
" > walk.csv
printf '0 1\n50f 1\n50f 0\n80f 0\n80f -1\n130f -1\n' > fr.vel
for q in linear cubic; do
    expect 0 "" -- -m output -q $q -v fr.vel --time-column time walk.csv fr-$q.csv
    # frames 50..80 hold input frame 50; after 80 the input runs backwards
    # from 50 to 0 (held there)
    python3 - "fr-$q.csv" walk.csv <<'EOF' && ok || bad "freeze/reverse with $q"
import sys
out = [l.split(',', 1)[1] for l in open(sys.argv[1]).read().split('\n')[1:] if l]
inp = [l.split(',', 1)[1] for l in open(sys.argv[2]).read().split('\n')[1:] if l]
assert len(out) == 130, len(out)
assert out[:51] == inp[:51]
assert all(out[k] == inp[50] for k in range(50, 81))
assert all(out[80 + j] == inp[50 - j] for j in range(0, 50)), 'reverse'
EOF
done
# the time column is the output's own clock, not resampled
sed -n '2p;131p' fr-cubic.csv | cut -d, -f1 | tr '\n' ' ' | grep -q '^0.00 1.29 $' && ok ||
    bad "time column: $(sed -n '2p;131p' fr-cubic.csv | cut -d, -f1 | tr '\n' ' ')"

# BVH: a held pose is the same row, a reversed stretch the rows backwards
printf '0 1\n0.5 1\n0.5 0\n1 0\n1 -1\n1.5 -1\n' > pose.vel
expect 0 "" -- -m output -v pose.vel "$BVH" pose.bvh
python3 - pose.bvh "$BVH" <<'EOF' && ok || bad "BVH freeze/reverse"
import sys
def rows(p):
    t = open(p, newline='').read().replace('\r\n', '\n').replace('\r', '\n').split('\n')
    i = next(i for i, l in enumerate(t) if l.startswith('Frame Time'))
    return [l for l in t[i + 1:] if l.strip()]
out, inp = rows(sys.argv[1]), rows(sys.argv[2])
assert len(out) == 180, len(out)        # 1.5 s at 120 Hz
assert out[:61] == inp[:61]
assert all(out[k] == inp[60] for k in range(60, 121))
assert all(out[120 + j] == inp[60 - j] for j in range(60))
EOF
grep -q '^Frames: 180' pose.bvh && ok || bad "BVH Frames: $(grep Frames: pose.bvh)"
cat "$BVH" | rp -m output -v pose.vel - pose-pipe.bvh 2>/dev/null
same pose.bvh pose-pipe.bvh "BVH from a pipe"

# the plugin takes the same parameters and gives the same bytes
expect 0 "" -- --plugin "$ROOT/$B/plugins/reparam.so" -m output -v "$EX/reverse-return.vel" \
    tone.wav rr-plug.wav
same rr.wav rr-plug.wav "output mode through the plugin"
expect 0 "" -- --plugin "$ROOT/$B/plugins/reparam.so" --curve smooth -v "$ROOT/examples/fig3.vel" \
    "$BVH" sm-plug.bvh
expect 0 "" -- --curve smooth -v "$ROOT/examples/fig3.vel" "$BVH" sm.bvh
same sm.bvh sm-plug.bvh "the smooth curve through the plugin"

# ---- --length cuts or holds; --regions, --map, labels --------------------------
expect 0 "" -- -m output -v 0.5 --length 500 --time-column time walk.csv long.csv
[ "$(($(wc -l < long.csv) - 1))" = 500 ] && ok || bad "--length 500: $(wc -l < long.csv) lines"
[ "$(tail -1 long.csv | cut -d, -f2-)" = "$(tail -1 walk.csv | cut -d, -f2-)" ] && ok ||
    bad "--length past the end holds the last frame"
expect 0 "" -- -m output -v 2 --length 20 --time-column time walk.csv short.csv
[ "$(($(wc -l < short.csv) - 1))" = 20 ] && ok || bad "--length 20: $(wc -l < short.csv) lines"

rp -m output --regions -v fr.vel --time-column time walk.csv > reg.txt 2> err.txt
grep -q '^# output mode' reg.txt && [ "$(grep -c '^  [0-9]' reg.txt)" = 3 ] && ok ||
    bad "output-mode region table: $(cat reg.txt err.txt)"
cat walk.csv | rp -m output --regions -v fr.vel --time-column time - > reg2.txt 2>/dev/null
same reg.txt reg2.txt "--regions on a pipe (spooled for its length)"
expect 0 "" -- -m output --map m.csv -v fr.vel --time-column time walk.csv
python3 - m.csv <<'EOF' && ok || bad "--map in output mode"
rows = [l.split(',') for l in open('m.csv').read().split('\n')[1:] if l]
assert len(rows) == 130
p = [float(r[1]) for r in rows]; h = [float(r[2]) for r in rows]
assert p[60] == 50 and h[60] == 0          # frozen
assert p[100] == 30 and h[100] == -1       # backwards
assert p[129] == 1
EOF

printf '0.200000\t0.200000\tpoint\n0.100000\t0.300000\tregion\n1.800000\t1.800000\tnever\n' > lab.txt
rp -m output --retime-labels lab.txt lab-out.txt -v fr.vel --time-column time walk.csv 2> err.txt
printf '0.200000\t0.200000\tpoint\n1.100000\t1.100000\tpoint\n0.100000\t0.300000\tregion\n1.000000\t1.200000\tregion\n' > lab-want.txt
same lab-want.txt lab-out.txt "labels in output mode (a reversed stretch shows them twice)"
grep -q "1 of its times the output never shows" err.txt && ok || bad "unseen label: $(cat err.txt)"

# ---- messages -------------------------------------------------------------------
printf '0 1\n50%% 0\n' > pct.vel
expect 1 "pct.vel:2: time 50% is a percentage: in output mode" -- -m output -v pct.vel tone.wav x.wav
[ -e x.wav ] && bad "a failed run left x.wav" || ok
expect 2 "--keep-ends is for source and paper mode" -- -m output --keep-ends -v 1 tone.wav x.wav
expect 2 "-v -1: a velocity must be in [1e-6, 1e6] (0 and below hold or reverse: --mode output)" \
    -- -v -1 tone.wav x.wav
# the smooth curve: a constant stays the identity; a ramp gives other positions
expect 0 "" -- --curve smooth -q cubic -v 1 tone.wav smooth1.wav
sox tone.wav -t f32 a.f32 2>/dev/null; sox smooth1.wav -t f32 b.f32 2>/dev/null
same a.f32 b.f32 "--curve smooth at v = 1"
expect 0 "" -- --curve smooth --map sm.csv -v "$ROOT/examples/fig3.vel" "$BVH"
expect 0 "" -- --map lin.csv -v "$ROOT/examples/fig3.vel" "$BVH"
cmp -s sm.csv lin.csv && bad "--curve smooth gave the linear curve's map" || ok
expect 2 "--mode 'backwards': use source, output, paper or warp" -- -m backwards -v 1 tone.wav x.wav
expect 2 "in output mode a velocity must be in [-1e6, 1e6]" -- -m output -v 2e6 tone.wav x.wav
rm -f x.wav
expect 1 "the output would have no frames: the curve never takes the input to its end" -- -m output -v 0 tone.wav x.wav
[ ! -e x.wav ] && ok || bad "-m output -v 0 wrote a file of no frames"
expect 1 "the output would have no frames" -- -m output -v 0 "$BVH" x.bvh
# the spool needs room: a TMPDIR it cannot write to is said, and nothing is written
mkdir ro && chmod a-w ro
if [ "$(id -u)" != 0 ]; then
    TMPDIR="$T/ro" rp -m output -v 1 tone.wav y.wav 2> err.txt
    [ $? = 1 ] && grep -q "cannot make a temporary file to read the input out of order" err.txt &&
        [ ! -e y.wav ] && ok || bad "unwritable TMPDIR: $(cat err.txt)"
fi
if [ -z "$RUN" ]; then # valgrind needs a TMPDIR of its own
TMPDIR="$T/none" rp -m output -v 1 tone.wav y.wav 2> err.txt
[ $? = 1 ] && grep -q "TMPDIR=$T/none" err.txt && [ ! -e y.wav ] && ok ||
    bad "missing TMPDIR: $(cat err.txt)"
fi

# reversing past the start: the integral is kept, not reset (doc/guide.md, "Freeze
# and reverse"): 1 s back from 0 at 10 Hz, then forward, holds frame 0 for
# output frames 1 to 20 and reaches frame 1 at output frame 21
{ echo x; seq 0 99; } > debt.csv
printf '0 -1\n1 -1\n1 1\n3 1\n' > debt.vel
rp -m output -v debt.vel --rate 10 -q linear --map debt-map.csv debt.csv debt-o.csv 2> err.txt &&
    [ "$(sed -n '3,22p' debt-map.csv | cut -d, -f2 | sort -u)" = 0 ] &&
    [ "$(sed -n 23p debt-map.csv | cut -d, -f2)" = 1 ] && [ "$(sed -n 23p debt-o.csv)" = 1 ] && ok ||
    bad "reverse past the start: $(sed -n '2,24p' debt-map.csv | tr '\n' ' ') $(cat err.txt)"

# --tape: the level follows the speed below 1 (issue 21): a constant 0.5
# through the bundled tape stop is 0.5 |h(k)| at every frame, so the stop
# ends in silence, and the frames at full speed are untouched
python3 -c "
import struct, sys
sys.stdout.buffer.write(struct.pack('192000f', *([0.5] * 192000)))" > half.f32
rp --raw f32 --rate 48000 --channels 1 -q linear --tape -m output -v "$ROOT/examples/tape-stop.vel" \
    --map tape-map.csv half.f32 -t f32 tape.f32 2> err.txt && python3 - tape.f32 tape-map.csv <<'PYEOF' && ok ||
import struct, sys
b = open(sys.argv[1], 'rb').read(); y = struct.unpack('%df' % (len(b) // 4), b)
h = [float(l.split(',')[2]) for l in open(sys.argv[2]).read().split('\n')[1:] if l]
assert len(h) == len(y) == 120000, (len(h), len(y))
for k in range(len(y)):
    want = 0.5 * min(1.0, abs(h[k]))
    assert abs(y[k] - want) <= 1e-6, (k, y[k], want)
assert y[:96000] == tuple([0.5] * 96000) and y[-1] < 1e-3, y[-1]
PYEOF
    bad "--tape on the tape stop: $(cat err.txt)"
expect_code() { rp "$@" > /dev/null 2> err.txt; echo $?; }
[ "$(expect_code --tape -v 1 "$ROOT/tests/data/mocap/good/lf.bvh" x.bvh)" = 2 ] &&
    grep -qF -- "--tape is for audio" err.txt && ok || bad "--tape on a BVH clip: $(cat err.txt)"

# a curve whose last piece runs backwards plays until the first frame (3 s
# forwards to the end, 3 s back), and --regions gives each region the
# curve's own mean speed (1, then -1: not 143999 / 144000)
printf '0 1\n3 1\n3 -1\n' > back.vel
rp -m output -q linear -v back.vel tone.wav -t f32 back.f32 &&
    [ "$(wc -c < back.f32)" -eq $(( (2 * 144000 + 1) * 4 )) ] && ok ||
    bad "a curve that ends backwards: $(wc -c < back.f32) bytes, not $(( (2 * 144000 + 1) * 4 ))"
rp -m output -v back.vel --regions tone.wav > back.txt &&
    awk '$1 == 1 && $8 == "1.000000" { a = 1 } $1 == 2 && $8 == "-1.000000" { b = 1 } END { exit !(a && b) }' back.txt &&
    ok || bad "--regions mean speeds: $(cat back.txt)"

summary

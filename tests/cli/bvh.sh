#!/bin/sh
# tests/cli/bvh.sh - motion capture through the `reparam` command: BVH read
# and written back byte for byte, the real-world variations of
# tests/data/mocap/good, the bad-file corpus of tests/data/mocap/bad with the
# exact message of each, retimed values against an independent
# interpolation (tests/cli/bvh_check.py), rotations across the +-180 seam.
#
#   B=build RUN="" tests/cli/bvh.sh
# RUN is a wrapper for reparam (valgrind under make check-valgrind): a few
# slow repeats run only without one.
set -u
NAME=bvh
. tests/cli/common.sh
CHECK="python3 $ROOT/tests/cli/bvh_check.py"
DATA="$ROOT/tests/data/mocap"
CMU="$DATA/cmu_131_01.bvh"

check() { # check WHAT bvh_check.py-args...
    what=$1
    shift
    if out=$($CHECK "$@" 2>&1); then ok; else bad "$what: $out"; fi
}
frames() { sed -n 's/^Frames:[[:space:]]*\([0-9]*\).*/\1/p' "$1" | tr -d '\r'; }
cd "$T" || exit 1
cp "$ROOT/examples/fig3.vel" fig3.vel
printf '0 1\n50%% 0.5\n100%% 0.75\n' > slow.vel

# ---- v = 1 gives the input back, byte for byte --------------------------
rp -v 1 "$CMU" cmu.bvh && same "$CMU" cmu.bvh "CMU clip at v = 1"
# (heavy: the repeats that valgrind, RUN set, leaves to the other builds)
heavy() { [ -z "$RUN" ]; }
if heavy; then
    rp -v 1 - - < "$CMU" > cmu-pipe.bvh && same "$CMU" cmu-pipe.bvh "CMU clip at v = 1, stdin to stdout"
fi
cat "$CMU" | rp -v 1 - cmu-cat.bvh && same "$CMU" cmu-cat.bvh "CMU clip at v = 1 from a pipe"
for f in "$DATA"/good/*.bvh; do
    n=$(basename "$f" .bvh)
    if rp -v 1 "$f" "$n.bvh" 2> err.txt; then
        case $n in
        *.relaid) # rows that wrap come out one frame a line, values kept
            if [ "$(tr -s ' \r\n' '\n\n\n' < "$f" | sed -n '/^Time:$/,$p')" = \
                 "$(tr -s ' \r\n' '\n\n\n' < "$n.bvh" | sed -n '/^Time:$/,$p')" ]; then ok
            else bad "$n: values differ after v = 1"; fi ;;
        *) same "$f" "$n.bvh" "$n at v = 1" ;;
        esac
    else
        bad "$n: refused: $(cat err.txt)"
    fi
done

# ---- the bad-file corpus: FILE:LINE: message, exit 1, nothing written ----
cp "$DATA"/bad/*.bvh .
for f in "$DATA"/bad/*.bvh; do
    n=$(basename "$f" .bvh)
    echo keep > out.bvh
    rp -v 1 "$n.bvh" out.bvh 2> err.txt
    code=$?
    want="reparam: $n.bvh$(cat "$DATA/bad/$n.err")"
    if [ $code -ne 1 ]; then bad "$n: exit $code, expected 1"
    elif [ "$(cat err.txt)" != "$want" ]; then bad "$n: said '$(cat err.txt)', expected '$want'"
    elif [ "$(cat out.bvh)" != keep ]; then bad "$n: the existing output was replaced"
    elif ls -a | grep -q 'reparam-'; then bad "$n: a temporary file was left"
    else ok; fi
done

# ---- retimed values ---------------------------------------------------------
# --rotations euler, linear kernel, h <= 1: the tent between the unwrapped
# neighbours, at the map's own positions, within half a unit of the
# column's last decimal
rp -q linear -v slow.vel --rotations euler --map slow.csv "$CMU" slow.bvh &&
    check "CMU slow, linear" interp "$CMU" slow.bvh slow.csv
$CHECK spinclip spin.bvh
rp -q linear -v slow.vel --rotations euler --map spin-slow.csv spin.bvh spin-slow.bvh &&
    check "spinning clip, linear" interp spin.bvh spin-slow.bvh spin-slow.csv
# the paper's curve, default kernel (cubic at 30 and 120 Hz), Euler angles:
# no spin through the seam, the turns kept, constant joints untouched
rp -v fig3.vel --rotations euler spin.bvh spin-fig3.bvh && check "spinning clip, fig3" spin spin.bvh spin-fig3.bvh
rp -v fig3.vel --rotations euler "$CMU" cmu-fig3e.bvh && check "CMU, fig3" spin "$CMU" cmu-fig3e.bvh
# BVH's default is quaternions: the same bytes as --rotations quat; the
# spinning clip's turns kept (one axis at a time: its angles are blended
# as they are); still joints untouched
rp -v fig3.vel "$CMU" cmu-fig3.bvh && rp -v fig3.vel --rotations quat "$CMU" cmu-fig3q.bvh &&
    same cmu-fig3.bvh cmu-fig3q.bvh "BVH's rotations default to quaternions"
rp -v fig3.vel spin.bvh spin-fig3q.bvh && check "spinning clip, fig3, quaternions" spin spin.bvh spin-fig3q.bvh
check "CMU, fig3, still joints" still "$CMU" cmu-fig3.bvh
if heavy; then
    rp -q sinc -v fig3.vel "$CMU" cmu-sinc.bvh && check "CMU, sinc, still joints" still "$CMU" cmu-sinc.bvh
fi
# --rotations quat: each joint's rotation is the blend of its neighbouring
# quaternions (a clip with 12 decimals for 1e-9; the CMU clip's 4 decimals
# give 1e-4 degrees; the slerp is not checked there: its right wrist and
# thumb jump by up to a radian between two frames, glitches of the capture,
# where a blend and a slerp part), never-moving joints kept, any block size
# the same
$CHECK quatclip quat.bvh
rp -q linear -v slow.vel --rotations quat --map quat.csv quat.bvh quat-slow.bvh &&
    check "quaternions, linear" quat quat.bvh quat-slow.bvh quat.csv
rp -q linear -v slow.vel --rotations quat "$CMU" cmu-quat.bvh &&
    check "CMU quaternions, linear" quat "$CMU" cmu-quat.bvh slow.csv 1e-5 4
rp -v fig3.vel --rotations quat "$CMU" cmu-quat-fig3.bvh &&
    check "CMU quaternions, fig3, still joints" still "$CMU" cmu-quat-fig3.bvh
if heavy; then
    rp --block-size 7 -v fig3.vel --rotations quat "$CMU" cmu-quat-bs7.bvh &&
        same cmu-quat-fig3.bvh cmu-quat-bs7.bvh "quaternions, block size 7"
    rp --plugin "$ROOT/$B/plugins/reparam.so" -v fig3.vel --rotations quat "$CMU" cmu-quat-p.bvh &&
        [ "$(frames cmu-quat-p.bvh)" = "$(frames cmu-quat-fig3.bvh)" ] && ok ||
        bad "--rotations quat through the plugin"
fi
printf "a,b\n1,2\n3,4\n" > plain.csv
rp -v 1 --rotations quat plain.csv x.csv 2> err.txt
[ $? -eq 1 ] && grep -qF "rotations quat is for BVH input" err.txt && ok || bad "--rotations quat on CSV: $(cat err.txt)"
# the same bytes for any block size (under valgrind, RUN set, one of them:
# the slow repeats are left to the other builds)
sizes="1 7 1000"
heavy || sizes=7
for bs in $sizes; do
    rp --block-size $bs -v fig3.vel "$CMU" "cmu-bs$bs.bvh" && same cmu-fig3.bvh "cmu-bs$bs.bvh" "block size $bs"
done
# the hierarchy kept, Frames: the output's count, Frame Time as written
head -c "$(grep -b -m1 '^Frames:' "$CMU" | cut -d: -f1)" "$CMU" > head-in
head -c "$(grep -b -m1 '^Frames:' cmu-fig3.bvh | cut -d: -f1)" cmu-fig3.bvh > head-out
same head-in head-out "hierarchy after retiming"
if [ "$(grep -m1 '^Frame Time' cmu-fig3.bvh)" = "Frame Time: .0083333" ]; then ok; else bad "Frame Time not kept"; fi
rp -v fig3.vel --map fig3.csv "$CMU"
if [ "$(frames cmu-fig3.bvh)" = "$(($(wc -l < fig3.csv) - 1))" ]; then ok; else bad "Frames: $(frames cmu-fig3.bvh) vs the map's rows"; fi

# ---- the rate is 1 / Frame Time, a whole rate where the time rounds to it ---
rp -v 1 --duration 2 "$CMU" d.bvh && [ "$(frames d.bvh)" = 240 ] && ok || bad ".0083333 is not 120 Hz: $(frames d.bvh)"
rp -v 1 --duration 2 "$DATA/good/lf.bvh" d30.bvh && [ "$(frames d30.bvh)" = 60 ] && ok || bad "0.033333 is not 30 Hz: $(frames d30.bvh)"
printf '0 1\n2s 1\n2s 0.5\n' > sec.vel
rp --regions -v sec.vel "$CMU" > regions.txt && grep -q '^  1  *0.000  *240.000' regions.txt && ok || bad "a time in s on a BVH: $(head -3 regions.txt)"

# ---- --length, --keep-ends, --regions, --map, --plugin ----------------------
rp -v fig3.vel --length 500 "$CMU" l.bvh && [ "$(frames l.bvh)" = 500 ] && ok || bad "--length 500 on BVH"
rp -v fig3.vel --keep-ends "$CMU" k.bvh
if [ "$(tail -n 1 k.bvh | cut -d' ' -f1-3)" = "$(tail -n 1 "$CMU" | cut -d' ' -f1-3)" ]; then ok; else bad "--keep-ends: the last frame is not the input's"; fi

# ---- clean ends: a BVH clip ends on its last pose; frames past it hold it ----
# a spin written 0 -> 720 degrees (not wrapped): -v 0.5 gives 2(N-1)+1
# frames ending on 720 (no Keys overshoot, no wrap back to 0.45)
python3 -c "
h = ['HIERARCHY', 'ROOT Hips', '{', '\tOFFSET 0 0 0',
     '\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation',
     '\tEnd Site', '\t{', '\t\tOFFSET 0 1 0', '\t}', '}', 'MOTION', 'Frames: 100',
     'Frame Time: 0.033333']
rows = ['%.4f 10.0000 0.0000 %.4f 0.0000 0.0000' % (0.01 * k, 720.0 * k / 99) for k in range(100)]
open('spin720.bvh', 'w').write('\n'.join(h + rows) + '\n')"
last_in=$(tail -n 1 spin720.bvh)
rp -v 0.5 spin720.bvh s5.bvh && [ "$(frames s5.bvh)" = 199 ] && [ "$(tail -n 1 s5.bvh)" = "$last_in" ] &&
    ok || bad "spin 0 -> 720 at -v 0.5: $(frames s5.bvh) frames, last $(tail -n 1 s5.bvh)"
# --no-keep-ends: N / v = 200 frames, the last (at 99.5) holding the pose
rp -v 0.5 --no-keep-ends spin720.bvh s5n.bvh && [ "$(frames s5n.bvh)" = 200 ] &&
    [ "$(tail -n 2 s5n.bvh | sort -u)" = "$last_in" ] && ok ||
    bad "--no-keep-ends: $(frames s5n.bvh) frames, last $(tail -n 2 s5n.bvh | tr '\n' '|')"
# the CMU clip at -v 0.25: 3973 frames ending on its last pose; without
# keep-ends 3976 = 4 N, whose last four (positions 993 .. 993.75) are it;
# the sinc kernel too (its weights are not 0 at the integers)
last_cmu=$(tail -n 1 "$CMU" | tr -d '\r')
for q in cubic sinc; do
    rp -q $q -v 0.25 "$CMU" c25.bvh && [ "$(frames c25.bvh)" = 3973 ] &&
        [ "$(tail -n 1 c25.bvh | tr -d '\r')" = "$last_cmu" ] && [ "$(sed -n '/^Frame Time/{n;p;q}' c25.bvh | tr -d '\r')" = "$(sed -n '/^Frame Time/{n;p;q}' "$CMU" | tr -d '\r')" ] &&
        ok || bad "CMU -v 0.25 -q $q: $(frames c25.bvh) frames, not on the first and last poses"
    rp -q $q -v 0.25 --no-keep-ends "$CMU" c25n.bvh && [ "$(frames c25n.bvh)" = 3976 ] &&
        [ "$(tail -n 4 c25n.bvh | tr -d '\r' | sort -u)" = "$last_cmu" ] && ok ||
        bad "CMU -v 0.25 --no-keep-ends -q $q: $(frames c25n.bvh) frames, the last four not the last pose"
done
# the second real clip (cgspeed's conversion, ZYX): ends on its last pose;
# at v = 1 every value comes back (the T-pose's whole numbers are written
# in the column's decimals, and its LF row end as the others' CRLF: one
# format a channel, one row end a file)
CMU12="$DATA/cmu_12_01.bvh"
rp -v 0.25 "$CMU12" c12.bvh && [ "$(frames c12.bvh)" = 2093 ] &&
    [ "$(tail -n 1 c12.bvh)" = "$(tail -n 1 "$CMU12")" ] && ok || bad "cmu_12_01 at -v 0.25: $(frames c12.bvh) frames"
rp -v 1 "$CMU12" c12v1.bvh && python3 -c "
import sys
a, b = (open(f).read().split('Frame Time')[1].split()[1:] for f in sys.argv[1:])
assert len(a) == len(b) and all(float(x) == float(y) for x, y in zip(a, b))" "$CMU12" c12v1.bvh &&
    ok || bad "cmu_12_01 at v = 1: values changed"
n=$(grep -n '^MOTION' "$CMU12" | cut -d: -f1)
tail -n +$((n + 4)) "$CMU12" > c12rows && tail -n +$((n + 4)) c12v1.bvh > c12v1rows &&
    same c12rows c12v1rows "cmu_12_01 at v = 1: rows 2 on, byte for byte (CRLF)"
[ "$(sed -n "$((n + 3))p" c12v1.bvh | od -An -c | tr -d ' \n' | tail -c 4)" = '\r\n' ] && ok ||
    bad "cmu_12_01 at v = 1: the first row's end is not the other rows' CRLF"
rp -q linear -v slow.vel --map slow12.csv "$CMU12" c12q.bvh && check "cmu_12_01 quaternions, linear" quat "$CMU12" c12q.bvh slow12.csv 1e-5 4
# --length or --duration give the length another way; output mode its own
rp -v 0.25 --length 4000 "$CMU" l4.bvh && [ "$(frames l4.bvh)" = 4000 ] && ok || bad "--length with the BVH default"
rp -v 0.25 --keep-ends --no-keep-ends "$CMU" x.bvh 2> err.txt; [ $? -eq 2 ] && grep -q 'choose one' err.txt && ok ||
    bad "--keep-ends --no-keep-ends: $(cat err.txt)"
PLUGIN="$ROOT/$B/plugins/reparam.so"
rp --plugin "$PLUGIN" -v fig3.vel "$CMU" p.bvh && [ "$(frames p.bvh)" = "$(frames cmu-fig3.bvh)" ] &&
    same head-in "$(head -c "$(grep -b -m1 '^Frames:' p.bvh | cut -d: -f1)" p.bvh > head-p; echo head-p)" "hierarchy through the plugin" ||
    bad "--plugin on BVH"

# ---- between formats ----------------------------------------------------------
rp -v 1 "$CMU" cols.csv && [ "$(head -n 1 cols.csv | cut -d, -f1-3)" = "Hips.Xposition,Hips.Yposition,Hips.Zposition" ] &&
    [ "$(sed -n 2p cols.csv | cut -d, -f1-3)" = "5.2300,16.9002,-33.8986" ] && ok || bad "BVH to CSV: $(head -c 80 cols.csv)"
rp -v 1 cols.csv back.bvh 2> err.txt
if [ $? -eq 1 ] && grep -qF "BVH output needs a BVH input" err.txt; then ok; else bad "CSV to BVH: $(cat err.txt)"; fi
rp -v 1 --rate 50 "$CMU" r.bvh 2> err.txt
if [ $? -eq 1 ] && grep -qF -- "--rate is for text and raw input" err.txt; then ok; else bad "--rate on BVH: $(cat err.txt)"; fi

# ---- angles in text and audio: --unwrap LIST[:PERIOD] ------------------------
# a heading that turns 7 degrees a frame, wrapping at +-180, and a sine
python3 -c "
import math
print('time,heading,x')
for k in range(200):
    print('%.4f,%.4f,%.4f' % (k / 100, (k * 7.0 + 180) % 360 - 180, math.sin(k / 10)))
" > heading.csv
# the largest turn between two frames of column COL, and the column's range
# (the input spans -180 .. 179: the window of one turn around it is -180.5 .. 179.5)
steps() { python3 -c "
import sys
rows = [l.split(',') for l in open('$1').read().split()[1:]]
v = [float(r[$2]) for r in rows]
print('%.4f %.4f %.4f' % (max(abs((v[k] - v[k - 1] + 180) % 360 - 180) for k in range(1, len(v))),
                          min(v), max(v)))"; }
rp -q linear -v 0.5 --time-column time --unwrap heading heading.csv hu.csv &&
    [ "$(steps hu.csv 1)" = "3.5000 -180.5000 179.0000" ] && ok || bad "--unwrap heading: $(steps hu.csv 1)"
rp -q linear -v 0.5 --time-column time --unwrap 2 heading.csv hu2.csv && same hu.csv hu2.csv "--unwrap by number"
rp -q linear -v 0.5 --time-column time --unwrap 'head*' heading.csv hu3.csv && same hu.csv hu3.csv "--unwrap by a pattern"
expect 2 "'yaw*' matches no channel of heading.csv" -- -q linear -v 0.5 --time-column time --unwrap 'yaw*' heading.csv o.csv
# on BVH a pattern names channels as JOINT.Xrotation: '*rotation' is what
# the default unwraps; a joint's rotations alone differ from none
rp -v 0.5 --unwrap '*rotation' "$DATA/cmu_131_01.bvh" ug.bvh && rp -v 0.5 "$DATA/cmu_131_01.bvh" ud.bvh &&
    same ud.bvh ug.bvh "--unwrap '*rotation' on BVH" || bad "--unwrap '*rotation'"
rp -q linear -v 0.5 --time-column time heading.csv hn.csv
s=$(steps hn.csv 1)
[ "${s%% *}" != 3.5000 ] && ok || bad "without --unwrap the heading should spin through the seam"
# the other columns are not touched
[ "$(cut -d, -f3 hu.csv)" = "$(cut -d, -f3 hn.csv)" ] && ok || bad "--unwrap changed another column"
# radians in a float WAV (its range from a pass of its own), and on a pipe
python3 -c "
import struct, math, sys
for k in range(400):
    sys.stdout.buffer.write(struct.pack('ff', (k * 0.2 + math.pi) % (2 * math.pi) - math.pi, math.sin(k / 9)))
" > rad.f32
rp --raw f32 --rate 100 --channels 2 -v 1 rad.f32 rad.wav
radsteps() { python3 -c "
import sys, struct, math
b = sys.stdin.buffer.read(); v = struct.unpack('%df' % (len(b) // 4), b)[0::2]
ok = all(-math.pi <= x <= math.pi for x in v)
print('%.3f %s' % (max(abs((v[k] - v[k - 1] + math.pi) % (2 * math.pi) - math.pi) for k in range(1, len(v))), ok))"; }
rp -q linear -v 0.5 --unwrap 1:6.283185307179586 rad.wav radu.wav &&
    [ "$(rp -v 1 radu.wav -t f32 - | radsteps)" = "0.100 True" ] && ok || bad "--unwrap on a float WAV: $(rp -v 1 radu.wav -t f32 - | radsteps)"
[ "$(rp --raw f32 --rate 100 --channels 2 -q linear -v 0.5 --unwrap 1:6.283185307179586 - -t f32 - < rad.f32 | radsteps)" = "0.100 True" ] &&
    ok || bad "--unwrap on a pipe"
for c in "1:column 1 is the time column" "4:'4': heading.csv has 3 columns" \
         "nope:heading.csv has no channel named 'nope'" "2:0:the period must be a number above 0" \
         "time:time is the time column"; do
    arg=${c%%:*} msg=${c#*:}
    case $c in 2:0:*) arg=2:0 msg=${c#2:0:} ;; esac
    rp -v 0.5 --time-column time --unwrap "$arg" heading.csv x.csv 2> err.txt
    [ $? -eq 2 ] && grep -qF -- "$msg" err.txt && ok || bad "--unwrap $arg: $(cat err.txt)"
done
# each malformed list says what is wrong with it, as a usage error (exit 2)
for c in "3-2|'3-2': a range runs upward (2-3)" "0|'0': channels count from 1" \
         "-3|'-3': channels count from 1" ":360|no channels before the period" \
         "2,,3|an empty item: give channels" ",2|an empty item at the start" \
         "2,|an empty item at the end"; do
    arg=${c%%|*} msg=${c#*|}
    rp -v 0.5 --time-column time --unwrap "$arg" heading.csv x.csv 2> err.txt
    [ $? -eq 2 ] && grep -qF -- "$msg" err.txt && ok || bad "--unwrap $arg: $(cat err.txt)"
done
# one name for two columns, or two joints called Hips: refused with both
# numbers, never one of them taken silently (issue 25, item 11)
printf 'time,a,b,a\n0,1,2,3\n0.1,2,3,4\n0.2,3,4,5\n' > dup.csv
rp -v 1 --time-column time --unwrap a dup.csv x.csv 2> err.txt
[ $? -eq 2 ] && grep -qF "'a' names more than one column of dup.csv (2, 4)" err.txt && ok ||
    bad "--unwrap on a duplicate column name: $(cat err.txt)"
rp -v 1 --time-column a dup.csv x.csv 2> err.txt
[ $? -eq 1 ] && grep -qF -- "--time-column a: the header names 2 columns so (2, 4)" err.txt && ok ||
    bad "--time-column on a duplicate column name: $(cat err.txt)"
sed 's/JOINT Spine/JOINT Hips/' "$DATA/good/lf.bvh" > twohips.bvh
rp -v 1 --unwrap Hips.Xrotation twohips.bvh x.bvh 2> err.txt
[ $? -eq 2 ] && grep -qF "'Hips.Xrotation' names more than one channel of twohips.bvh (5, 8)" err.txt && ok ||
    bad "--unwrap on two joints called Hips: $(cat err.txt)"
rp -v 1 --plot x.svg --plot-channel Hips.Yrotation twohips.bvh x.bvh 2> err.txt
[ $? -eq 1 ] && grep -qF "names more than one channel of twohips.bvh (6, 9)" err.txt && [ ! -e x.svg ] &&
    ok || bad "--plot-channel on two joints called Hips: $(cat err.txt)"
# exported as columns, every header field is unique, and reads back by name
rp -v 1 twohips.bvh twohips.csv && [ "$(head -n 1 twohips.csv)" = \
    "Hips.Xposition,Hips.Yposition,Hips.Zposition,Hips.Zrotation,Hips.Xrotation,Hips.Yrotation,Hips.Zrotation_2,Hips.Xrotation_2,Hips.Yrotation_2" ] &&
    ok || bad "duplicate BVH names exported as they are: $(head -n 1 twohips.csv)"
rp -v 1 --unwrap Hips.Xrotation_2 twohips.csv x.csv 2> err.txt && ok || bad "the unique name does not read back: $(cat err.txt)"
# Frame Time's limits said as rates (issue 25, item 9)
for ft in 1e-20 1e300; do
    sed "s/^Frame Time:.*/Frame Time: $ft/" "$DATA/good/lf.bvh" > ft.bvh
    rp -v 1 ft.bvh x.bvh 2> err.txt
    [ $? -eq 1 ] && grep -qF "Frame Time: $ft s is a rate of" err.txt && grep -qF "1e-6 Hz to 1e9 Hz" err.txt &&
        ok || bad "Frame Time: $ft: $(cat err.txt)"
done
rp -v 1 --unwrap Hips.Xposition "$DATA/good/lf.bvh" lfu.bvh && same "$DATA/good/lf.bvh" lfu.bvh "--unwrap on a BVH channel, v = 1"

# two poses at 1.7e308: the cubic's overshoot would pass a double; the
# library holds the input at +-2^1000 (said, counted), never a literal inf
# that our own reader refuses (issue 25, item 4; issue 32, item 4)
awk 'NR == 20 || NR == 21 { $2 = "1.7e308" } { print }' "$DATA/good/lf.bvh" > huge.bvh
rp -v 0.5 huge.bvh huge-o.bvh 2> err.txt &&
    grep -qF "huge.bvh: 2 input values past +-1.07e301 (2^1000) taken as +-1.07e301" err.txt &&
    ok || bad "huge.bvh: $(cat err.txt)"
grep -qi 'inf' huge-o.bvh && bad "huge-o.bvh holds an infinity" || ok
rp -v 1 huge-o.bvh huge-o2.bvh 2> err.txt && ok || bad "huge-o.bvh does not read back: $(cat err.txt)"

# ---- many clips at once: -o DIR, and the README's GNU parallel recipes --------
mkdir -p archive/a archive/b batch
cp "$CMU" archive/a/
cp "$DATA/good/lf.bvh" "$DATA/good/crlf.bvh" archive/b/
cp "$DATA/bad/short-row.bvh" archive/b/broken.bvh
for f in archive/a/cmu_131_01.bvh archive/b/lf.bvh archive/b/crlf.bvh; do
    rp -v fig3.vel "$f" "single-$(basename "$f")"
done
rp -v fig3.vel -o batch archive/a/cmu_131_01.bvh archive/b/broken.bvh archive/b/lf.bvh \
    archive/b/crlf.bvh 2> err.txt
code=$?
[ $code -eq 1 ] && ok || bad "a batch with a broken clip: exit $code, expected 1"
[ "$(tail -n 1 err.txt)" = "reparam: 3 done, 1 failed" ] && ok || bad "batch summary: $(tail -n 1 err.txt)"
grep -qF "broken.bvh:20: 8 values on the row of frame 2" err.txt && ok || bad "batch: the broken clip's message: $(cat err.txt)"
[ ! -e batch/broken.bvh ] && ok || bad "batch: the broken clip was written"
for f in cmu_131_01.bvh lf.bvh crlf.bvh; do
    same "single-$f" "batch/$f" "batch output $f"    # % times per clip's own length
done
rp -v 1 -t csv -o batch archive/b/lf.bvh 2> /dev/null && [ -s batch/lf.csv ] && ok || bad "-t csv -o: no batch/lf.csv"
rp -v 1 -o batch archive/b/lf.bvh batch/lf.bvh 2> err.txt
[ $? -eq 1 ] && grep -qF "would both be written to batch/lf.bvh: nothing done" err.txt && ok ||
    bad "two inputs of one name: $(cat err.txt)"
# one clip's output is, through a link, another clip's input: refused before
# the first write, both named, and the input untouched (issue 25, item 1)
mkdir -p f1 f2
cp "$DATA/good/lf.bvh" f1/a.bvh
cp "$DATA/good/lf.bvh" f1/b.bvh
ln -s ../f1/b.bvh f2/a.bvh
rp -v 0.5 -o f2 f1/a.bvh f1/b.bvh 2> err.txt
[ $? -eq 1 ] && grep -qF "f2/a.bvh: the output is the input f1/b.bvh" err.txt && ok ||
    bad "batch output through a link onto another input: $(cat err.txt)"
same "$DATA/good/lf.bvh" f1/b.bvh "batch: an input written through a link"
[ ! -e f2/b.bvh ] && ok || bad "batch: a clip was written though the run was refused"
rm -f archive/b/broken.bvh
if command -v parallel > /dev/null; then
    awk '/^<!-- mocap-recipes -->$/ { on = 1; next } /^<!-- \/mocap-recipes -->$/ { on = 0 }
         on && !/^```/ && NF' "$ROOT/README.md" > recipes.txt
    [ "$(wc -l < recipes.txt)" -ge 3 ] && ok || bad "README has no mocap recipes"
    n=0
    while IFS= read -r line; do
        n=$((n + 1))
        mkdir "par$n" && cp -r archive fig3.vel "par$n/"
        if (cd "par$n" && PATH="$ROOT/$B:$PATH" sh -ec "$line" > out.txt 2> err.txt); then
            for f in cmu_131_01.bvh lf.bvh crlf.bvh; do
                same "single-$f" "par$n/out/$f" "recipe $n: $f"
            done
        else
            bad "README recipe failed: $line: $(head -c 300 "par$n/err.txt")"
        fi
    done < recipes.txt
else
    bad "GNU parallel is missing: the README's recipes need it (apt-get install parallel)"
fi

# two --range pieces joined as doc/guide.md joins them: the single run
join_bvh() {
    awk 'FNR == 1 { part++; rows = 0 } /^Frame Time/ { rows = 1; if (part == 1) t = $0; next }
         /^Frames:/ { n += $2; next } rows { body = body $0 "\n"; next }
         part == 1 { head = head $0 "\n" }
         END { printf "%sFrames: %d\n%s\n%s", head, n, t, body }' "$@"
}
grep -qF "awk 'FNR == 1 { part++; rows = 0 } /^Frame Time/ { rows = 1; if (part == 1) t = \$0; next }" \
    "$ROOT/doc/guide.md" && ok || bad "doc/guide.md's BVH join is not this test's"
rp -v 0.5 --range 0:1000 "$CMU" ja.bvh && rp -v 0.5 --range 1000: "$CMU" jb.bvh &&
    rp -v 0.5 "$CMU" jwhole.bvh && join_bvh ja.bvh jb.bvh > jab.bvh && cmp -s jab.bvh jwhole.bvh &&
    ok || bad "two --range pieces of a BVH joined are not the single run"

echo "bvh: $pass passed, $fail failed"
[ "$fail" -eq 0 ]

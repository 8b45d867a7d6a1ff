#!/bin/sh
# tests/cli/plot.sh - --plot FILE.svg: valid XML (xmllint), a picture that
# renders and is not blank (rsvg-convert), every region boundary and
# breakpoint at the coordinates the map gives (the SVG parsed here, the
# frames from --regions and --map), channels by number and name, output
# mode and the smooth curve, the same picture with --regions alone, safe
# output, and a 20-minute 48 kHz pipe in a small SVG and bounded memory.
#
#   B=build RUN="" tests/cli/plot.sh
set -u
NAME=plot
. tests/cli/common.sh
BVH="$ROOT/tests/data/mocap/cmu_131_01.bvh"
FIG3="$ROOT/examples/fig3.vel"
cd "$T" || exit 1

# valid, renders, not blank: the PNG's pixels are not all one value
valid() {
    if ! xmllint --noout "$1" 2> xml.err; then bad "$1 is not valid XML: $(head -c 300 xml.err)"; return; fi
    ok
    if ! rsvg-convert "$1" -o "$1.png" 2> png.err; then bad "$1 does not render: $(cat png.err)"; return; fi
    python3 - "$1.png" <<'EOF' && ok || bad "$1 renders blank"
import sys, zlib, struct
b = open(sys.argv[1], 'rb').read()
assert b[:8] == b'\x89PNG\r\n\x1a\n'
i, idat = 8, b''
while i < len(b):
    n, = struct.unpack('>I', b[i:i + 4]); kind = b[i + 4:i + 8]
    if kind == b'IDAT': idat += b[i + 8:i + 8 + n]
    i += 12 + n
raw = zlib.decompress(idat)
# a blank picture decompresses to one byte value (and the filter bytes)
assert len(set(raw)) > 16, len(set(raw))
EOF
}

# every region and breakpoint where the map says: ARGS svg regions.txt map.csv vel
check_marks() {
    python3 - "$@" <<'EOF'
import sys, xml.etree.ElementTree as ET
svg, regions, mapcsv, vel, N = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], float(sys.argv[5])
ns = {'s': 'http://www.w3.org/2000/svg'}
root = ET.parse(svg).getroot()
panels = {g.get('id'): g for g in root.iter('{http://www.w3.org/2000/svg}g') if g.get('class') == 'panel'}
assert set(panels) == {'input', 'velocity', 'output', 'warp'}, panels.keys()
def axis(p):
    return [float(p.get(k)) for k in ('data-f0', 'data-f1', 'data-x0', 'data-x1',
                                      'data-v0', 'data-v1', 'data-y0', 'data-y1')]
def x_of(p, f):
    f0, f1, x0, x1 = axis(p)[:4]
    return x0 + (f - f0) / (f1 - f0) * (x1 - x0)
def y_of(p, v):
    v0, v1, y0, y1 = axis(p)[4:]
    return y0 + (v - v0) / (v1 - v0) * (y1 - y0)
# the regions as --regions prints them, clipped to the input
rows = [l.split() for l in open(regions) if l.strip() and not l.startswith('#') and not l.split()[0] == 'total']
spans = [(float(r[1]), min(float(r[2]), N)) for r in rows]
# tau from the map: where p(k) passes a source position (linear between k)
p = [float(l.split(',')[1]) for l in open(mapcsv).read().split('\n')[1:] if l]
def tau(s):
    if s <= 0: return 0.0
    for k in range(len(p) - 1):
        if p[k] <= s <= p[k + 1]:
            return k + (s - p[k]) / (p[k + 1] - p[k]) if p[k + 1] > p[k] else k
    return float(len(p))
# the time warp: its path's points are the map's positions at their frames
wp = [e for e in panels['warp'].iter('{http://www.w3.org/2000/svg}path') if e.get('class') == 'warp'][0]
import re
pts = [(float(a), float(b)) for a, b in re.findall(r'[ML]([-0-9.]+) ([-0-9.]+)', wp.get('d'))]
f0, f1, x0, x1, v0, v1, y0, y1 = axis(panels['warp'])
assert len(pts) > 500 and v0 == 0 and v1 == N - 1, (len(pts), v0, v1)
for x, y in pts[::50]:
    k = f0 + (x - x0) / (x1 - x0) * (f1 - f0)
    kk = min(int(round(k)), len(p) - 1)
    if abs(k - kk) < 0.02:
        assert abs(y - y_of(panels['warp'], p[kk])) < 0.05, (k, y, y_of(panels['warp'], p[kk]))
# frame numbers under the seconds where there is a rate
frames = [t.text for t in panels['input'].iter('{http://www.w3.org/2000/svg}text') if t.get('class') == 'tick-frame']
assert frames[:3] == ['0', '120', '240'], frames[:3]
for name, through in (('input', False), ('output', True), ('velocity', False)):
    rects = [r for r in panels[name].iter('{http://www.w3.org/2000/svg}rect') if r.get('class') == 'region']
    assert len(rects) == len(spans), (name, len(rects), len(spans))
    for r, (a, b) in zip(rects, spans):
        if through: a, b = tau(a), tau(b)
        x, w = float(r.get('x')), float(r.get('width'))
        assert abs(x - x_of(panels[name], a)) < 0.05, (name, r.get('data-region'), x, x_of(panels[name], a))
        assert abs(x + w - x_of(panels[name], b)) < 0.05, (name, r.get('data-region'), x + w, x_of(panels[name], b))
    labels = [t.text for t in panels[name].iter('{http://www.w3.org/2000/svg}text') if t.get('class') == 'region-label']
    assert labels == [str(i + 1) for i in range(len(spans))], labels
# the breakpoints of the velocity file (in % of the input), each at (t, v)
pts = []
for l in open(vel):
    l = l.split('#')[0].split()
    if len(l) == 2:
        pts.append((float(l[0].rstrip('%')) * N / 100, float(l[1])))
circles = [c for c in panels['velocity'].iter('{http://www.w3.org/2000/svg}circle') if c.get('class') == 'breakpoint']
assert len(circles) == len(pts), (len(circles), len(pts))
for c, (t, v) in zip(circles, pts):
    assert abs(float(c.get('cx')) - x_of(panels['velocity'], t)) < 0.01, (c.get('cx'), t)
    assert abs(float(c.get('cy')) - y_of(panels['velocity'], v)) < 0.01, (c.get('cy'), v)
# each signal panel has its trace
for name in ('input', 'output'):
    assert [e for e in panels[name].iter('{http://www.w3.org/2000/svg}path') if e.get('class') == 'signal']
EOF
}

# ---- BVH: the paper's figures for the CMU clip ------------------------------------
rp --plot walk.svg -v "$FIG3" "$BVH" walk.bvh 2> err.txt && [ ! -s err.txt ] && ok ||
    bad "--plot on BVH: $(cat err.txt)"
valid walk.svg
rp --regions -v "$FIG3" "$BVH" > regions.txt 2>/dev/null
rp --map map.csv -v "$FIG3" "$BVH" 2>/dev/null
N=$(sed -n 's/^Frames: *//p' "$BVH" | tr -d '\r')
check_marks walk.svg regions.txt map.csv "$FIG3" "$N" && ok || bad "marks of walk.svg"
grep -q 'Input: Hips.Xposition' walk.svg && ok || bad "the default channel is the first"
# --regions alone draws the same picture (one pass, nothing written)
rp --regions --plot walk2.svg -v "$FIG3" "$BVH" > regions2.txt 2> err.txt
same walk.svg walk2.svg "--plot with --regions alone"
same regions.txt regions2.txt "--regions beside --plot"
# a BVH channel by name, a text column by name and by number
rp --plot knee.svg --plot-channel LeftKnee.Xrotation -v "$FIG3" "$BVH" knee.bvh 2>/dev/null
grep -q 'Input: LeftKnee.Xrotation' knee.svg && ok || bad "--plot-channel LeftKnee.Xrotation"
# names as animators type them: without a rig's namespace, a joint alone
rp --plot ns.svg --plot-channel Hips.Yposition -v 0.5 "$ROOT/tests/data/mocap/good/names.bvh" ns.bvh 2>/dev/null &&
    grep -q 'Input: mixamorig:Hips.Yposition' ns.svg && ok || bad "--plot-channel Hips.Yposition on mixamorig:Hips"
rp --plot toe.svg --plot-channel RightToe -v "$FIG3" "$BVH" toe.bvh 2>/dev/null &&
    grep -q 'Input: RightToe.Zrotation' toe.svg && ok || bad "--plot-channel RightToe: its first channel"
rp --plot k.svg --plot-channel Knee -v "$FIG3" "$BVH" k.bvh 2> err.txt
grep -qF "has no channel named 'Knee' (close: LeftKnee.Zrotation" err.txt && ok || bad "close names: $(cat err.txt)"
cmp -s walk.svg knee.svg && bad "another channel drew the same picture" || ok
python3 -c "
import math
print('time,left,right')
for i in range(500):
    print('%.2f,%.5f,%.5f' % (i / 100, math.sin(i / 40), math.cos(i / 25)))" > walk.csv
rp --plot csv.svg --plot-channel right --time-column time -v "$FIG3" walk.csv w.csv 2>/dev/null
grep -q 'Input: right' csv.svg && ok || bad "--plot-channel right"
rp --plot csv3.svg --plot-channel 3 --time-column time -v "$FIG3" walk.csv w.csv 2>/dev/null
same csv.svg csv3.svg "--plot-channel 3 (the column) and right"
valid csv.svg

# ---- output mode and the smooth curve -----------------------------------------------
rp -m output --plot rr.svg -v "$ROOT/examples/reverse-return.vel" --time-column time walk.csv rr.csv 2>/dev/null
valid rr.svg
python3 - rr.svg <<'EOF' && ok || bad "output mode's regions are in output time"
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
g = {e.get('id'): e for e in root.iter('{http://www.w3.org/2000/svg}g') if e.get('class') == 'panel'}
rects = lambda p: [r for r in g[p].iter('{http://www.w3.org/2000/svg}rect') if r.get('class') == 'region']
# 1 s on, 1 s back, then on to the end: regions at 0, 100, 200 output frames
assert [float(r.get('data-from')) for r in rects('output')] == [0, 100, 200]
assert rects('input') == []
assert float(g['output'].get('data-f1')) == 700   # 2 s + the 5 s input
EOF
rp --curve smooth --plot sm.svg -v "$FIG3" "$BVH" sm.bvh 2>/dev/null
valid sm.svg
grep -q 'class="polygon"' sm.svg && grep -q 'class="curve"' sm.svg && ok ||
    bad "the smooth curve's picture has the curve and the polygon"

# the README's picture is what make demo draws today
(cd "$ROOT" && $RUN "$BIN" -v examples/fig3.vel --plot "$T/demo.svg" --plot-channel LeftKnee.Xrotation \
    tests/data/mocap/cmu_131_01.bvh "$T/demo.bvh" 2>/dev/null)
same "$ROOT/doc/demo-fig3.svg" demo.svg "doc/demo-fig3.svg against make demo's (copy the new one)"

# ---- messages and safe output ---------------------------------------------------------
rp --plot x.svg --plot-channel Nose.Xrotation -v "$FIG3" "$BVH" x.bvh 2> err.txt
[ $? = 1 ] && grep -q "has no channel named 'Nose.Xrotation'" err.txt && [ ! -e x.svg ] &&
    [ ! -e x.bvh ] && ok || bad "an unknown channel: $(cat err.txt)"
rp --plot-channel 2 -v 1 "$BVH" x.bvh 2> err.txt
[ $? = 2 ] && grep -q -- "--plot-channel is for --plot" err.txt && ok || bad "--plot-channel alone"
cp walk.bvh keep.bvh
rp --plot nodir/x.svg -v "$FIG3" "$BVH" keep.bvh 2> err.txt
[ $? = 1 ] && same walk.bvh keep.bvh "a --plot that cannot be written leaves the output" || bad "nodir: $(cat err.txt)"
sum=$(cksum < "$BVH")
rp --plot "$BVH" -v "$FIG3" "$BVH" y.bvh 2> err.txt
st=$?
[ $st = 1 ] && grep -q "plot file" err.txt && [ ! -e y.bvh ] && ok ||
    bad "--plot onto the input: $st $(cat err.txt)"
[ "$(cksum < "$BVH")" = "$sum" ] && ok || bad "the input was touched"
rp -o outdir --plot p.svg -v 1 "$BVH" 2> err.txt
[ $? = 2 ] && grep -q "writes one picture" err.txt && ok || bad "--plot with -o: $(cat err.txt)"

# ---- values near the doubles' own range, names that are not UTF-8 (issue 25) ----
# -1e308 to 1e308 spans more than a double holds: the tick loops once never
# ended (adding the step changed nothing) and filled the disk
printf 'x\n-1e308\n1e308\n-1e308\n' > huge.csv
printf 'x\n-1.79e308\n1.79e308\n-1.79e308\n' > huger.csv
for c in huge huger; do
    timeout 60 "$BIN" -q linear -v 1 --plot "$c.svg" "$c.csv" "$c-o.csv" 2> err.txt
    st=$?
    [ $st = 0 ] && ok || bad "--plot over $c.csv: exit $st $(cat err.txt)"
    [ -f "$c.svg" ] && [ "$(wc -c < "$c.svg")" -lt 100000 ] && valid "$c.svg" ||
        bad "$c.svg: missing or too large"
    grep -q '>inf<\|nan' "$c.svg" && bad "$c.svg has an infinite or NaN mark" || ok
done
# a file name and a column name that are not UTF-8: U+FFFD in their place
bad_name=$(printf 'bad\377\376.csv')
printf 'time,\377leg\n0,1\n0.1,2\n0.2,3\n' > "$bad_name"
rp -v 1 --time-column time --plot badname.svg "$bad_name" badname.csv 2> err.txt &&
    valid badname.svg || bad "--plot with a name that is not UTF-8: $(cat err.txt)"
[ "$(grep -c "$(printf '\357\277\275')" badname.svg)" -ge 2 ] && ok ||
    bad "badname.svg: no U+FFFD where the bytes were not UTF-8"

# ---- 20 minutes at 48 kHz through a pipe: a small picture, bounded memory -------------
if [ -z "$RUN" ] && [ -z "${SANITIZED:-}" ]; then
    printf '0 1\n300 1\n480 2\n660 2\n840 0.5\n1020 0.5\n1200 1\n' > long.vel
    rss=$(sox -n -r 48000 -c 1 -b 16 -t wav - synth 1200 sine 440 2>/dev/null |
          "$ROOT/$B/maxrss" "$BIN" -q linear --plot long.svg -v long.vel - - 2>&1 >/dev/null |
          grep '^maxrss_kib' | cut -d' ' -f2)
    size=$(wc -c < long.svg)
    echo "plot: a 20-minute 48 kHz pipe: a ${size}-byte SVG, peak RSS ${rss:-?} KiB"
    [ "$size" -lt 1000000 ] && ok || bad "the 20-minute SVG is $size bytes"
    if [ -n "$rss" ] && [ "$rss" -lt 16384 ]; then ok; else bad "peak RSS ${rss:-?} KiB >= 16 MiB"; fi
    valid long.svg
fi

summary

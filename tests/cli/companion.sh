#!/bin/sh
# tests/cli/companion.sh - label tracks and event times retimed with a clip
# (--retime-labels, --retime-times): each time against tau computed here
# in closed form, the text and line ends kept byte for byte, the messages
# for bad lines, and the forms it works in (beside a run, with --regions
# alone, in a batch).
#
#   B=build RUN="" tests/cli/companion.sh
set -u
NAME=companion
. tests/cli/common.sh
cd "$T" || exit 1

sox -n -r 8000 -c 1 -b 16 clip.wav synth 3 sine 440 gain -6 2>/dev/null
printf '0 1\n2 2\n4 0.5\n' > v.vel
# an Audacity label track as Audacity 3 exports it: point labels (start =
# end), region labels, a spectral line, text with tabs and UTF-8
printf '0.000000\t0.000000\tstart\n1.000000\t1.000000\tpoint one\n2.500000\t2.900000\tregion, with spaces\n\\\t100.000000\t2000.000000\n2.750000\t2.750000\tend\twith a tab \303\251\n' > labels.txt
sed 's/$/\r/' labels.txt > labels-crlf.txt

# tau(t) for v linear between (0 s, 1), (2 s, 2), (4 s, 0.5), held after:
# the closed form per piece, then %.6f as Audacity writes
expected() { python3 -c "
import math, sys
pts = [(0.0, 1.0), (2.0, 2.0), (4.0, 0.5)]
def tau(s):
    acc = 0.0
    for (a, va), (b, vb) in zip(pts, pts[1:]):
        if s <= a: break
        e = min(s, b); m = (vb - va) / (b - a); ve = va + m * (e - a)
        acc += (e - a) / va if abs(m) < 1e-15 else math.log(ve / va) / m
    if s > pts[-1][0]: acc += (s - pts[-1][0]) / pts[-1][1]
    return acc
for line in open(sys.argv[1], newline=''):
    body = line.rstrip('\r\n'); end = line[len(body):]
    if body.startswith('\\\\') or not body:
        sys.stdout.write(line); continue
    f = body.split('\t', 2)
    sys.stdout.write('%.6f\t%.6f' % (tau(float(f[0])), tau(float(f[1]))) +
                     ('\t' + f[2] if len(f) > 2 else '') + end)
" "$1"; }

rp -v v.vel --retime-labels labels.txt labels-out.txt clip.wav out.wav 2> err.txt &&
    [ -s out.wav ] && ok || bad "labels beside a run: $(cat err.txt)"
expected labels.txt > want.txt
same want.txt labels-out.txt "labels against tau in closed form"
rp -v v.vel --regions --retime-labels labels-crlf.txt labels-crlf-out.txt clip.wav > /dev/null 2>&1 &&
    ok || bad "labels with --regions alone"
expected labels-crlf.txt > want-crlf.txt
same want-crlf.txt labels-crlf-out.txt "CRLF labels, ends kept"
# times: comments, blank lines, what follows a time
printf '# events of the take\n0.5\n1.25  # touch\n\n2.9\n' > times.txt
rp -v v.vel --retime-times times.txt times-out.txt --map map.csv clip.wav 2> err.txt &&
    [ "$(sed -n 1p times-out.txt)" = "# events of the take" ] &&
    [ "$(sed -n 3p times-out.txt)" = "$(python3 -c 'import math; print("%.6f  # touch" % (2 * math.log(1 + 1.25 / 2)))')" ] &&
    [ -z "$(sed -n 4p times-out.txt)" ] && ok || bad "--retime-times: $(cat times-out.txt) $(cat err.txt)"
# a time past the input is mapped by the held end, and said
printf '10\n' > late.txt
rp -v v.vel --regions --retime-times late.txt late-out.txt clip.wav > /dev/null 2> err.txt
grep -qF "late.txt: 1 time lies outside the input (0 .. 3.000000 s): mapped by the curve's held ends" err.txt &&
    ok || bad "a time past the end: $(cat err.txt)"
# bad lines: FILE:LINE, nothing written
for c in "1.0 2.0 no tabs|:1: a label is START<TAB>END<TAB>TEXT" \
         "x1\t2\tt|:1: 'x1' is not a time in seconds" \
         "3\t2\tt|:1: the label ends (2.000000) before it starts (3.000000)" \
         "1\tnan\tt|:1: 'nan' is not a time in seconds"; do
    printf "${c%%|*}\n" > bad.txt
    rm -f bad-out.txt
    rp -v v.vel --regions --retime-labels bad.txt bad-out.txt clip.wav > /dev/null 2> err.txt
    code=$?
    if [ $code -eq 1 ] && grep -qF "bad.txt${c#*|}" err.txt && [ ! -e bad-out.txt ]; then ok
    else bad "bad label line '${c%%|*}': exit $code: $(cat err.txt)"; fi
done
# the label file is not the output, and no file is written twice
rp -v v.vel --retime-labels labels.txt labels.txt clip.wav o2.wav 2> err.txt
[ $? -eq 1 ] && ok || bad "labels written over themselves: $(cat err.txt)"
# a batch: {} is each input's name
mkdir -p clips lab out
cp clip.wav clips/a.wav
cp clip.wav clips/b.wav
cp labels.txt lab/a.txt
cp labels.txt lab/b.txt
rp -v v.vel -o out --retime-labels 'lab/{}.txt' 'out/{}.txt' clips/a.wav clips/b.wav 2> err.txt &&
    same want.txt out/a.txt "batch labels a" && same want.txt out/b.txt "batch labels b" ||
    bad "batch labels: $(cat err.txt)"
# one clip's retimed labels are, through a link, another clip's labels
rm -f out/a.txt out/b.txt out/a.wav out/b.wav
ln -s ../lab/b.txt out/a.txt
rp -v v.vel -o out --retime-labels 'lab/{}.txt' 'out/{}.txt' clips/a.wav clips/b.wav 2> err.txt
[ $? -eq 1 ] && grep -qF "out/a.txt: the retimed label or times file is the label or times file lab/b.txt" err.txt &&
    ok || bad "batch labels through a link onto another clip's labels: $(cat err.txt)"
same labels.txt lab/b.txt "batch: labels written through a link"
[ ! -e out/a.wav ] && [ ! -e out/b.wav ] && ok || bad "batch: a clip was written though the run was refused"
rm -f out/a.txt
# a times file takes the velocity file's units and writes each time back in
# its own; a stray carriage return ends a time (issue 25, item 9)
printf '0.5\n0.5s\n500ms\n%sf\n1\r\n' "$(python3 -c "print(int(0.5 * $(soxi -r clip.wav)))")" > units.txt
rp -v v.vel --retime-times units.txt units-out.txt clip.wav 2> err.txt && ok || bad "times with units: $(cat err.txt)"
python3 - units-out.txt "$(soxi -r clip.wav)" <<'PYEOF' && ok || bad "times with units: $(cat units-out.txt)"
import sys
rows = open(sys.argv[1], 'rb').read().split(b'\n')
rate = float(sys.argv[2])
s = float(rows[0]); assert rows[1].endswith(b's') and abs(float(rows[1][:-1]) - s) < 1e-6, rows
assert rows[2].endswith(b'ms') and abs(float(rows[2][:-2]) / 1000 - s) < 1e-6, rows
assert rows[3].endswith(b'f') and abs(float(rows[3][:-1]) / rate - s) < 1e-6, rows
assert rows[4].endswith(b'\r'), rows
PYEOF
rp -v v.vel -o out --retime-labels lab/a.txt out/a.txt clips/a.wav 2> err.txt
[ $? -eq 2 ] && grep -qF "needs {} in OUT" err.txt && ok || bad "batch without {}: $(cat err.txt)"

echo "companion: $pass passed, $fail failed"
[ "$fail" -eq 0 ]

#!/bin/sh
# tests/cli/audio.sh - audio outputs as audio people ask for them (issue
# 21): -b and -e, TPDF dither (measured by dither_check.py: noise power,
# flatness, no truncation distortion), the same dithered bytes for any
# block size, -j and --range pieces, the identity kept; WAVE extensible
# channel masks kept (read back by libsndfile, tests/cli/chanmap.c), on a
# pipe too; MP3 to WAV and FLAC at 16 bits (sox's precision); -C for
# FLAC, MP3, Vorbis and Opus; tags carried, --no-tags; --regions in
# seconds. Each row was refused, or lost, before.
#
#   B=build RUN="" PYTHON=/usr/bin/python3 tests/cli/audio.sh
set -u
NAME=audio
. tests/cli/common.sh
PYTHON=${PYTHON:-python3}
sox() { command sox -V1 "$@"; }
enc() { soxi "$1" 2>/dev/null | sed -n 's/^Sample Encoding: //p'; }
cd "$T" || exit 1
sox -n -r 48000 -c 2 -b 24 in24.wav synth 1 sine 440 sine 1000 gain -3
sox -n -r 48000 -c 2 -b 16 in16.wav synth 1 sine 440 sine 1000 gain -3
sox -n -r 48000 -c 2 -e float -b 32 inf.wav synth 1 sine 440 sine 1000 gain -3

# ---- -b and -e ------------------------------------------------------------
rp --quiet -v 1.1 -b 16 in24.wav b16.wav && [ "$(enc b16.wav)" = "16-bit Signed Integer PCM" ] && ok ||
    bad "-b 16: $(enc b16.wav)"
rp --quiet -v 1.1 -b 24 inf.wav b24.flac && [ "$(enc b24.flac)" = "24-bit FLAC" ] && ok ||
    bad "-b 24 to FLAC: $(enc b24.flac)"
rp --quiet -v 1.1 -e float in16.wav ef.wav && [ "$(enc ef.wav)" = "32-bit Floating Point PCM" ] && ok ||
    bad "-e float: $(enc ef.wav)"
rp --quiet -v 1.1 -b 32 inf.wav b32f.wav && [ "$(enc b32f.wav)" = "32-bit Floating Point PCM" ] && ok ||
    bad "-b 32 keeps a float input float: $(enc b32f.wav)"
rp --quiet -v 1.1 -b 32 in16.wav b32i.wav && [ "$(enc b32i.wav)" = "32-bit Signed Integer PCM" ] && ok ||
    bad "-b 32 from 16-bit: $(enc b32i.wav)"
rp --quiet -v 1.1 -e signed-integer inf.wav es.wav && [ "$(enc es.wav)" = "24-bit Signed Integer PCM" ] && ok ||
    bad "-e signed-integer from float: $(enc es.wav)"
rp --quiet -v 1.1 -b 8 in16.wav b8.wav && [ "$(enc b8.wav)" = "8-bit Unsigned Integer PCM" ] && ok ||
    bad "-b 8 in WAV: $(enc b8.wav)"
rp --quiet -v 1.1 -b 16 in24.wav - | sox -t wav - -t wav pipe16.wav && [ "$(enc pipe16.wav)" = "16-bit Signed Integer PCM" ] &&
    sox b16.wav -t s16 f.s16 && sox pipe16.wav -t s16 p.s16 && same f.s16 p.s16 "-b 16 onto a pipe" ||
    bad "-b 16 onto a pipe"
expect 1 "this format cannot hold 32-bit float samples (-b/-e); it holds 8-bit signed, 16-bit signed, 24-bit signed" -- -v 1.1 -e float in16.wav o.flac
expect 1 "cannot hold 8-bit signed samples" -- -v 1.1 -e signed -b 8 in16.wav o8.wav
rp -v 1.1 -e signed -b 8 in16.wav - 2> err.txt | cat > /dev/null; grep -qF "WAV cannot hold 8-bit signed samples" err.txt && ok || bad "-e signed -b 8 onto a pipe: $(cat err.txt)"
expect 1 "a lossy codec with no sample depth" -- -v 1.1 -b 16 in16.wav o.opus
expect 2 "-b and -e are for audio files; text is written as numbers" -- -v 1.1 -b 16 in16.wav o.csv
expect 2 "raw samples take their type from -t" -- -v 1.1 -e float in16.wav o.f32
expect 2 "-b '12': give 8, 16, 24, 32 or 64 bits" -- -v 1.1 -b 12 in16.wav o.wav
expect 2 "-e 'ulaw': give signed, unsigned or float" -- -v 1.1 -e ulaw in16.wav o.wav
expect 2 "-e float -b 16: float samples are 32 or 64 bits" -- -v 1.1 -e float -b 16 in16.wav o.wav
expect 2 "-e unsigned -b 16" -- -v 1.1 -e unsigned -b 16 in16.wav o.wav
[ -e o.flac ] || [ -e o.wav ] && bad "a refused run wrote its output" || ok

# ---- dither ---------------------------------------------------------------
if [ -z "$RUN" ] && "$PYTHON" -c 'import numpy' 2> /dev/null; then
    "$PYTHON" "$ROOT/tests/cli/dither_check.py" "$BIN" "$T" > dither.txt 2>&1 && ok ||
        bad "dither measured: $(cat dither.txt)"
elif [ -z "$RUN" ]; then
    bad "numpy is missing for $PYTHON: the dither is not measured (apt-get install python3-numpy)"
fi
rp --quiet -v 1.1 -b 16 --no-dither in24.wav nd.wav && ! cmp -s nd.wav b16.wav && ok ||
    bad "--no-dither gives the dithered bytes"
rp --quiet -v 1.1 -b 16 in24.wav b16-again.wav && same b16.wav b16-again.wav "the dither, run twice"
rp --quiet -v 1.1 -b 16 --block-size 77 in24.wav b16-blk.wav && same b16.wav b16-blk.wav "the dither, blocks of 77"
rp --quiet -j 2 -v 1.1 -b 16 in24.wav b16-j.wav && same b16.wav b16-j.wav "the dither, -j 2"
rp --quiet -v 1.1 -b 16 --range 0:20000 in24.wav r1.wav && rp --quiet -v 1.1 -b 16 --range 20000: in24.wav r2.wav &&
    sox r1.wav r2.wav rj.wav && sox rj.wav -t s16 rj.s16 && same f.s16 rj.s16 "the dither, --range pieces joined" ||
    bad "dithered --range pieces"
rp -v 1 -q linear in16.wav id16.wav && same in16.wav id16.wav "v = 1 linear on 16 bits, dither on: the identity"
rp -v 1 -q cubic -t s16 in16.wav id16.s16 && sox in16.wav -t s16 in16.s16 && same in16.s16 id16.s16 "v = 1 cubic to raw s16: the identity"
sox -D -n -r 48000 -c 1 -b 16 zero.wav trim 0 0.2   # -D: sox would dither its own silence
rp --quiet -v 1.3 zero.wav zero-out.wav && [ "$(sox zero-out.wav -n stat 2>&1 | sed -n 's/^Maximum amplitude: *//p')" = 0.000000 ] && ok ||
    bad "digital silence gets dither noise"

# ---- channel masks ----------------------------------------------------------
sox -n -r 48000 -c 6 -b 24 s51.wav synth 0.3 sine 300 gain -6
want=$("$ROOT/$B/chanmap" s51.wav)
case "$want" in *none) bad "sox wrote no channel mask: $want" ;; esac
rp --quiet -v 1.1 s51.wav o51.wav && [ "$("$ROOT/$B/chanmap" o51.wav)" = "$want" ] && ok ||
    bad "5.1 WAV: the mask read back is '$("$ROOT/$B/chanmap" o51.wav)', not '$want'"
rp --quiet -v 1.1 s51.wav - > p51.wav && [ "$("$ROOT/$B/chanmap" p51.wav)" = "$want" ] && ok ||
    bad "5.1 WAV onto a pipe: '$("$ROOT/$B/chanmap" p51.wav)', not '$want'"
rp --quiet -v 1.1 -e float s51.wav - > pf51.wav && [ "$("$ROOT/$B/chanmap" pf51.wav)" = "$want" ] && ok ||
    bad "5.1 float WAV onto a pipe: '$("$ROOT/$B/chanmap" pf51.wav)'"
sox o51.wav -t f32 o51.f32 && sox p51.wav -t f32 p51.f32 && same o51.f32 p51.f32 "5.1: file and pipe samples"
rp --quiet -v 1.1 in16.wav plain.wav && [ "$("$ROOT/$B/chanmap" plain.wav)" = "10000 none" ] && ok ||
    bad "a plain WAV came out extensible: $("$ROOT/$B/chanmap" plain.wav)"

# ---- lossy inputs -------------------------------------------------------------
if rp --quiet -v 1 -q linear in16.wav s.mp3 2> err.txt; then
    # at the precision it decodes to, 16 bits, as sox writes it
    rp --quiet -v 1.1 s.mp3 mp3.wav && [ "$(enc mp3.wav)" = "16-bit Signed Integer PCM" ] && ok ||
        bad "MP3 to WAV: $(enc mp3.wav)"
    rp --quiet -v 1.1 s.mp3 mp3.flac && [ "$(enc mp3.flac)" = "16-bit FLAC" ] && ok || bad "MP3 to FLAC: $(enc mp3.flac)"
    rp --quiet -v 1.1 -e float s.mp3 mp3-f.wav && [ "$(enc mp3-f.wav)" = "32-bit Floating Point PCM" ] && ok ||
        bad "MP3 to float WAV: $(enc mp3-f.wav)"
    rp --quiet -v 1.1 -b 24 s.mp3 mp3-24.flac && [ "$(enc mp3-24.flac)" = "24-bit FLAC" ] && ok ||
        bad "MP3 to 24-bit FLAC"
    cat s.mp3 | rp --quiet -v 1.1 - mp3p.wav && same mp3.wav mp3p.wav "MP3 on a pipe to WAV"
else
    bad "this libsndfile writes no MP3: $(cat err.txt)"
fi
# an MP3 with no Xing header (as sox writes it): libsndfile's length is an
# estimate (266846 frames said, fewer decode); read what decodes
if command -v ffmpeg > /dev/null; then
    sox -n -r 44100 -c 2 -b 16 song.wav synth 6 pluck 220 pluck 330 2> /dev/null
    ffmpeg -v error -nostdin -y -i song.wav -c:a libmp3lame -b:a 128k -write_xing 0 noxing.mp3 &&
        rp --quiet -v 1.1 noxing.mp3 noxing.wav 2> err.txt && [ -s noxing.wav ] && ok ||
        bad "an MP3 with no Xing header: $(cat err.txt)"
fi
# a WAV cut short: read what is there, with a note
sox -n -r 48000 -c 2 -b 16 full.wav synth 1 sine 440 gain -3
head -c 100000 full.wav > cut.wav
expect 0 "cut.wav: the file is shorter than its header says (cut short?): reading the 24989 frames it holds" -- \
    -v 1 cut.wav cut-out.wav
# -e unsigned alone is 8 bits: said, not done in silence
expect 0 "u8.wav: -e unsigned writes 8-bit samples (libsndfile's only unsigned type): the input's 16 bits go to 8 bits" -- \
    -v 1 -e unsigned in16.wav u8.wav
expect 0 "" -- -v 1 -e unsigned -b 8 in16.wav u8b.wav
[ ! -s err.txt ] && ok || bad "-e unsigned -b 8 still says: $(cat err.txt)"
# ---- -C as sox's, and the input's tags ------------------------------------
sox -n -r 48000 -c 2 -b 16 pink.wav synth 4 pinknoise gain -6
size() { wc -c < "$1" | tr -d ' '; }
rp --quiet -v 1 -q linear -C 0 pink.wav c0.flac && rp --quiet -v 1 -q linear -C 8 pink.wav c8.flac &&
    [ "$(size c8.flac)" -lt "$(size c0.flac)" ] && ok || bad "FLAC -C 8 is not smaller than -C 0"
if rp --quiet -v 1 -C 64 pink.wav c64.mp3 2> err.txt && rp --quiet -v 1 -C 256 pink.wav c256.mp3; then
    # the bitrate asked, as ffprobe reads it back (constant: within 2 %)
    for b in 64 256; do
        got=$(ffprobe -v error -show_entries format=bit_rate -of csv=p=0 c$b.mp3 2>/dev/null)
        [ -n "$got" ] && [ $((got / 1000 * 100 / b)) -ge 98 ] && [ $((got / 1000 * 100 / b)) -le 102 ] &&
            ok || bad "MP3 -C $b: ffprobe reads ${got:-nothing} b/s"
    done
else
    bad "MP3 -C: $(cat err.txt)"
fi
rp --quiet -v 1 -C 0 pink.wav q0.ogg && rp --quiet -v 1 -C 9 pink.wav q9.ogg &&
    [ "$(size q0.ogg)" -lt "$(size q9.ogg)" ] && ok || bad "Vorbis -C 9 is not larger than -C 0"
rp --quiet -v 1 -C 16 pink.wav o16.opus && rp --quiet -v 1 -C 128 pink.wav o128.opus &&
    [ "$(size o16.opus)" -lt "$(size o128.opus)" ] && ok || bad "Opus -C 128 is not larger than -C 16"
expect 2 "o.wav: -C is for FLAC, MP3, Ogg Vorbis and Opus outputs" -- -v 1 -C 5 pink.wav o.wav
expect 2 "o.csv: -C is for FLAC" -- -v 1 -C 5 pink.wav o.csv
expect 1 "o.flac: -C 9: FLAC's level is 0 to 8" -- -v 1 -C 9 pink.wav o.flac
expect 1 "o.mp3: -C 500: MP3's bitrate is 32 to 320 kbps" -- -v 1 -C 500 pink.wav o.mp3
expect 2 "-C 'x': give a number" -- -v 1 -C x pink.wav o.flac
[ ! -e o.flac ] && [ ! -e o.mp3 ] && ok || bad "a refused -C left a file"
# tags: FLAC's comments in, to FLAC, Ogg, MP3 and WAV (read back by libsndfile:
# tests/cli/chanmap.c --tags), and none with --no-tags
sox -n -r 48000 -c 2 -b 16 --comment "Title=A Tune" --add-comment "Artist=Someone" tagged.flac synth 1 sine 440
for ext in flac ogg mp3 wav; do
    rp --quiet -v 1.1 tagged.flac tag.$ext && "$ROOT/$B/chanmap" --tags tag.$ext > tags.txt &&
        grep -qx "title=A Tune" tags.txt && grep -qx "artist=Someone" tags.txt && ok ||
        bad "the tags did not reach .$ext: $(tr '\n' ' ' < tags.txt 2>/dev/null)"
done
rp --quiet -v 1.1 --no-tags tagged.flac notag.flac && "$ROOT/$B/chanmap" --tags notag.flac > tags.txt &&
    [ ! -s tags.txt ] && ok || bad "--no-tags kept: $(tr '\n' ' ' < tags.txt)"
# --regions: an audio input's times in seconds beside the frames
printf '0 1\n0.5 1\n0.5 0.5\n' > half.vel
rp --regions -v half.vel in16.wav > reg.txt &&
    head -1 reg.txt | grep -q "start_s.*end_s.*in_s.*out_s" &&
    awk '$1 == "2" { exit !($10 == "0.5000" && $11 == "1.0000" && $12 == "0.5000" && $13 == "1.0000") }' reg.txt &&
    ok || bad "--regions in seconds: $(cat reg.txt)"
# ---- time as people say it: end-relative, clock times, % in output mode ---------
# in16.wav is 1 s at 48 kHz: end-0.25s is 0.75 s, 0:00.75 too
printf '0 1\n0.75 1\n1 0.25\n' > abs.vel
printf '0 1\nend-0.25s 1\nend 0.25\n' > end.vel
printf '0 1\n0:00.75 1\n0:00:01 0.25\n' > clock.vel
printf '0 1\n75%% 1\n100%% 0.25\n' > pct.vel
rp -q linear -v abs.vel in16.wav -t f32 t-abs.f32 || bad "absolute times"
for f in end clock pct; do
    rp -q linear -v $f.vel in16.wav -t f32 t-$f.f32 && same t-abs.f32 t-$f.f32 "$f.vel = abs.vel" || bad "$f.vel"
done
# output mode: % and end- in the length --length gives
printf '0 1\n24000f 1\n24000f 0.5\n' > o-abs.vel
printf '0 1\n50%% 1\n50%% 0.5\n' > o-pct.vel
printf '0 1\nend-0.5s 1\nend-24000f 0.5\n' > o-end.vel
rp -m output --length 48000 -q linear -v o-abs.vel in16.wav -t f32 o-abs.f32 || bad "output mode, frames"
for f in o-pct o-end; do
    rp -m output --length 48000 -q linear -v $f.vel in16.wav -t f32 $f.f32 && same o-abs.f32 $f.f32 "$f.vel = o-abs.vel" || bad "$f.vel"
done
expect 1 "o-pct.vel:2: time 50% is a percentage: in output mode times are output times, and the output's length is known only when given" -- -m output -v o-pct.vel in16.wav o.wav
expect 1 "clock time go up to 59" -- -v "$ROOT/tests/data/bad/clock-60.vel" in16.wav o.wav
# --range from the end, --duration as a clock time
rp -v 1.1 in16.wav -t f32 whole.f32 && rp -v 1.1 --range -0.1s: in16.wav -t f32 last.f32 &&
    rp -v 1.1 --range end-4800: in16.wav -t f32 last2.f32 && same last.f32 last2.f32 "--range -0.1s: and end-4800:" &&
    tail -c "$(wc -c < last.f32)" whole.f32 > tail.f32 && same tail.f32 last.f32 "--range -0.1s: is the run's last 0.1 s" ||
    bad "--range from the end"
[ "$(wc -c < last.f32)" -eq $((4800 * 8)) ] && ok || bad "--range -0.1s: wrote $(wc -c < last.f32) bytes"
rp -v 1.1 --range 0:end-4800 in16.wav -t f32 head.f32 && cat head.f32 last.f32 | cmp -s - whole.f32 && ok ||
    bad "--range 0:end-4800 and -0.1s: do not join into the run"
rp --duration 0:01.5 -q linear in16.wav -t f32 d1.f32 && rp --duration 1.5 -q linear in16.wav -t f32 d2.f32 &&
    same d1.f32 d2.f32 "--duration 0:01.5 and 1.5" || bad "--duration 0:01.5"
expect 2 "--duration '1:5' is not a time" -- --duration 1:5 in16.wav o.wav
expect 2 "--range '-5:-9': the end comes before the start" -- -v 1 --range -5:-9 in16.wav o.wav
# ---- a tape stop at the end of a song: end-relative, the level falling to silence
printf '0 1\nend-0.3s 1\nend 0.001\n' > stop.vel
rp --quiet --tape -v stop.vel -q cubic in16.wav -t f32 stop.f32 &&
    "$PYTHON" -c '
import struct, sys
d = open(sys.argv[1], "rb").read()
x = struct.unpack("<%df" % (len(d) // 4), d)
last = max(abs(v) for v in x[-200:])
sys.exit(0 if last < 0.003 * max(abs(v) for v in x) else 1)' stop.f32 && ok ||
    bad "a tape stop at the end does not end near silence"
# ---- the LFO: vibrato, wow, flutter ---------------------------------------------
rp --quiet --lfo 5:20c -v 1 in16.wav vib.wav && [ "$(soxi -s vib.wav)" = 48000 ] && ok || bad "--lfo 5:20c"
rp --lfo 5:20c -v 1 --map vib.csv in16.wav 2> /dev/null
if [ -z "$RUN" ] && "$PYTHON" -c 'import numpy' 2> /dev/null; then
    # the positions against the closed form: depth 2^(20/1200) - 1
    "$PYTHON" - vib.csv << 'PY' > lfo.txt 2>&1 && ok || bad "--lfo positions: $(cat lfo.txt)"
import math, sys
d, c = 2 ** (20 / 1200) - 1, 5 / 48000
worst = 0.0
with open(sys.argv[1]) as f:
    next(f)
    for line in f:
        k, p, h = (float(x) for x in line.split(","))
        want = k + d * (1 - math.cos(2 * math.pi * ((k * c) % 1))) / (2 * math.pi * c)
        worst = max(worst, abs(p - want), abs(h - (1 + d * math.sin(2 * math.pi * ((k * c) % 1)))))
print(f"worst {worst:.3g}")
sys.exit(0 if worst < 1e-9 else 1)
PY
fi
# (a pipe's WAV header differs: its length was not known; the samples not)
cat in16.wav | rp --quiet --lfo 0.5:0.2%:triangle -v 1.1 - -t f32 wow-p.f32 &&
    rp --quiet --lfo 0.5:0.2%:triangle -v 1.1 in16.wav -t f32 wow.f32 &&
    same wow.f32 wow-p.f32 "--lfo from a pipe" || bad "--lfo from a pipe"
rp --quiet --lfo 0.5:0.2%:triangle -v 1.1 in16.wav wow.wav
rp --quiet -j 2 --lfo 0.5:0.2%:triangle -v 1.1 in16.wav wow-j.wav && same wow.wav wow-j.wav "--lfo at -j 2"
rp --quiet -v 1.1 in16.wav flat.wav && ! cmp -s flat.wav wow.wav && ok || bad "--lfo changed nothing"
rp --quiet -m output --lfo 2:1.5 -v 1 in16.wav deep.wav && ok || bad "output mode takes an LFO past the speed"
expect 1 "an LFO of depth 1.5 would stop or reverse the playback where the curve runs at 1, its slowest" -- --lfo 2:1.5 -v 1 in16.wav o.wav
expect 2 "--lfo '5': give HZ:DEPTH[:SHAPE]" -- --lfo 5 -v 1 in16.wav o.wav
expect 2 "the shape 'square' is sine or triangle" -- --lfo 5:20c:square -v 1 in16.wav o.wav
expect 2 "the depth 'x' is not a speed" -- --lfo 5:x -v 1 in16.wav o.wav
printf '0.1\tone\n' > lab.txt
expect 2 "--retime-labels with --lfo" -- --lfo 5:20c --retime-labels lab.txt lab2.txt -v 1 in16.wav o.wav
no_temp . "audio runs"
summary

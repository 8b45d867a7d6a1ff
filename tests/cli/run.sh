#!/bin/sh
# tests/cli/run.sh - the `reparam` command against the built binary:
# options and exit codes, messages, block-size invariance, pipelines with
# the real sox, text columns, safe output, install + pkg-config.
#
#   B=build RUN="" tests/cli/run.sh
# RUN is a wrapper for reparam (valgrind under make check-valgrind); the
# slow cases (a 20-minute stream, signals) run only without one. SANITIZED=1
# (make check-asan) skips what measures or links an uninstrumented build:
# the memory figure and the install test.
set -u
NAME=cli
. tests/cli/common.sh

# sox warns about the float WAV headers libsndfile writes; the tests need no notes
sox() { command sox -V1 "$@"; }
soxi() { command soxi "$@" 2>/dev/null; }

cd "$T" || exit 1
cp "$ROOT/examples/fig3.vel" fig3.vel
printf '0 1\n0.05 1\n0.1 2\n0.15 0.5\n0.2 1\n' > ramp.vel
sox -n -r 48000 -c 3 -e float -b 32 in3.wav synth 0.3 sine 440 sine 1000 sine 97 gain -3
sox -n -r 48000 -c 2 -b 16 in16.wav synth 0.3 sine 440 sine 660 gain -3 2>/dev/null
"$ROOT/$B/mkwalk" > walk.csv

# ---- help, version, usage -------------------------------------------------
expect 0 "" -- --help
for opt in --velocity --mode --quality --curve --length --duration --keep-ends \
           --block-size --type --raw --rate --channels --time-column --regions --map \
           --progress --quiet --help --version; do
    grep -q -- "$opt" out.txt 2>/dev/null || bad "--help does not mention $opt"
done
rp --help > help.txt; grep -q "Example" help.txt && ok || bad "--help has no example"
# the man page and the manual's table document every option --help lists
# (--help is printed from the options table, cli/options_table.c)
for opt in $(grep -o -- '--[a-z][a-z-]*' help.txt | sort -u); do
    sed 's/\\-/-/g' "$ROOT/doc/reparam.1" | grep -q -- "$opt" || bad "doc/reparam.1 lacks $opt"
    grep -q -- "$opt" "$ROOT/doc/guide.md" || bad "doc/guide.md lacks $opt"
done
ok
# a near miss is answered, and what reparam does not do is said
expect 2 "unknown option '--qualty' (did you mean --quality?)" -- --qualty sinc -v 1 in16.wav o.wav
expect 2 "unknown option '--dur' (did you mean --duration?)" -- --dur 3 -v 1 in16.wav o.wav
expect 2 "speed is -v" -- --speed 2 in16.wav o.wav
expect 2 "for one without the other use a time-stretcher such as rubberband" -- --pitch 2 in16.wav o.wav
# the kernels: --help lists the library's, each is in the man page and runs;
# the interpolating ones give the input back at v = 1
sed -n '/^Kernels (-q):$/,/^$/p' help.txt | awk 'NF { print $1 }' | grep -v '^Kernels' > kernels.txt
[ "$(wc -l < kernels.txt)" -ge 5 ] && ok || bad "--help lists $(wc -l < kernels.txt) kernels"
awk 'length > 80 { bad = 1 } END { exit bad }' help.txt && ok || bad "--help has lines past 80 columns"
sox in3.wav -t f32 in3.f32
while read -r kname; do
    sed 's/\\-/-/g' "$ROOT/doc/reparam.1" | grep -q -- "$kname" || bad "doc/reparam.1 lacks the kernel $kname"
    rp -q "$kname" -v 0.7 in3.wav "k-$kname.wav" 2> err.txt && ok || bad "-q $kname: $(cat err.txt)"
    case $kname in
    linear|cubic|lanczos3)
        rp -q "$kname" -v 1 in3.wav -t f32 "k-$kname.f32" && same in3.f32 "k-$kname.f32" "-q $kname at v = 1" ;;
    esac
done < kernels.txt
expect 0 "" -- --version
grep -q "^reparam [0-9]" out.txt && ok || bad "--version: $(cat out.txt)"
expect 2 "no velocity" --
expect 2 "unknown option '--bogus'" -- --bogus -v 1 in16.wav o.wav
expect 2 "no INPUT" -- -v 1
expect 2 "no OUTPUT" -- -v 1 in16.wav
expect 2 "too many arguments" -- -v 1 in16.wav o.wav extra
expect 2 "--block-size '0' is not a whole number" -- --block-size 0 -v 1 in16.wav o.wav
expect 2 "--block-size 'x7' is not a whole number" -- --block-size x7 -v 1 in16.wav o.wav
expect 2 "--block-size needs a value" -- -v 1 in16.wav o.wav --block-size
expect 2 "--mode 'fast': use source, output, paper or warp" -- -m fast -v 1 in16.wav o.wav
expect 2 "--curve 'cubic': use linear or smooth" -- --curve cubic -v 1 in16.wav o.wav
expect 2 "--param is for --plugin" -- -P speed=2 -v 1 in16.wav o.wav
expect 2 "--param 'speed': use ID=VALUE" -- --plugin x.so -P speed in16.wav o.wav
expect 2 "--regions needs the built-in map" -- --plugin x.so --regions -v 1 in16.wav
expect 2 "--list-plugins takes no other arguments" -- --list-plugins in16.wav
expect 2 "--unwrap 1-3: '1-3': in16.wav has 2 channels" -- --unwrap 1-3 -v 1 in16.wav o.wav
expect 1 "--rotations quat is for BVH input" -- --rotations quat -v 1 in16.wav o.wav
expect 2 "--rotations 'slerp': use euler or quat" -- --rotations slerp -v 1 in16.wav o.wav
expect 2 "--length and --duration" -- --length 5 --duration 1 -v 1 in16.wav o.wav
expect 2 "--length 0: give 1 to 2^50" -- --length 0 -v 1 in16.wav o.wav
expect 2 "--length 9223372036854775807: give 1 to 2^50" -- \
    --length 9223372036854775807 -v 1 in16.wav o.wav
expect 2 "--length 99999999999999999999: give 1 to 2^50" -- \
    --length 99999999999999999999 -v 1 in16.wav o.wav
expect 2 "--length '12x' is not a whole number" -- --length 12x -v 1 in16.wav o.wav
expect 2 "--length 2000000000000000: give 1 to 2^50" -- --length 2000000000000000 -v 1 in16.wav o.wav
# E-notation naming a whole number is a whole number; fractions and hex are not
expect 2 "--length 1e300: give 1 to 2^50" -- --length 1e300 -v 1 in16.wav o.wav
expect 2 "--length '1.5' is not a whole number" -- --length 1.5 -v 1 in16.wav o.wav
expect 2 "--length '0x10' is not a whole number" -- --length 0x10 -v 1 in16.wav o.wav
expect 0 "" -- --length 2.2e3 -q cubic -v 1 in16.wav e.wav
[ "$(soxi -s e.wav)" = 2200 ] && ok || bad "--length 2.2e3 did not give 2200 frames"
expect 2 "--duration 0: give more than 0" -- --duration 0 -v 1 in16.wav o.wav
expect 2 "--duration 1e300: give more than 0" -- --duration 1e300 -v 1 in16.wav o.wav
expect 1 "--duration 1e-06 s is 0 frames at 48000 Hz" -- --duration 1e-6 -v 1 in16.wav o.wav
expect 2 "--raw needs --rate and --channels" -- --raw f32 -v 1 - o.wav
expect 2 "--raw 'u8'" -- --raw u8 --rate 8000 --channels 1 -v 1 - o.wav
expect 2 "--type 'mp9'" -- -t mp9 -v 1 in16.wav o
expect 2 "--regions writes nothing" -- --regions -v 1 in16.wav o.wav
expect 2 "--map - and OUTPUT - both" -- --map - -v 1 in16.wav -

# ---- failures while running: exit 1, file[:line]: message ------------------
expect 1 "reparam: nope.wav: No such file or directory" -- -v 1 nope.wav o.wav
expect 1 "reparam: -v nope.vel: no such file, and not a number" -- -v nope.vel in16.wav o.wav
expect 2 "-v nan: no such file, and a velocity must be a finite number" -- -v nan in16.wav o.wav
expect 2 "-v inf: no such file, and a velocity must be a finite number" -- -v inf in16.wav o.wav
expect 2 "-v 0.5x: no such file, and not a number ('x' after 0.5" -- -v 0.5x in16.wav o.wav
expect 2 "-v 50%: no such file, and not a number ('%' after 50" -- -v 50% in16.wav o.wav
expect 2 "-v 0.5 x: no such file, and not a number (' x' after 0.5" -- -v '0.5 x' in16.wav o.wav
expect 2 "-v -: the velocity cannot come from stdin" -- -v - in16.wav o.wav
expect 2 "-v 0x1p-1: no such file, and not a decimal number" -- -v 0x1p-1 in16.wav o.wav
expect 2 "reparam: -v 1e-7: a velocity must be in [1e-6, 1e6]" -- -v 1e-7 in16.wav o.wav
# a velocity file is text: refused at the first NUL byte, not read whole
expect 1 "reparam: /dev/zero:1: NUL byte in the text" -- -v /dev/zero in16.wav o.wav
# (random bytes may open with a newline or a '#': the error's line varies)
expect 1 "reparam: /dev/urandom:" -- -v /dev/urandom in16.wav o.wav
grep -q "^reparam: /dev/urandom:[0-9][0-9]*: " err.txt && ok || bad "/dev/urandom: no line number: $(cat err.txt)"
expect 1 "in16.wav:1: NUL byte in the text" -- -v in16.wav in3.wav o.wav
if [ -z "$RUN" ]; then
    yes '0 1' | head -c 70000000 > big.vel
    expect 1 "big.vel: larger than 64 MiB: not a velocity file" -- -v big.vel in16.wav o.wav
    rm -f big.vel
fi
expect 2 "reparam: -v 2e6: a velocity must be in [1e-6, 1e6]" -- -v 2e6 in16.wav o.wav
printf '0 1\n0.1 x\n' > bad.vel
expect 1 "reparam: bad.vel:2: velocity 'x' is not a number" -- -v bad.vel in16.wav o.wav
printf '0 1\n0.2 1\n0.1 1\n' > back.vel
expect 1 "back.vel:3: time 0.1 is before the previous 0.2" -- -v back.vel in16.wav o.wav
printf 'a,b,c\n1,2,3\n4,5,6\n7,8\n' > cols.csv
expect 1 "reparam: cols.csv:4: 2 columns, expected 3" -- -v 0.5 cols.csv o.csv
printf 'a,b\n1,2\n3,zz\n' > nan.csv
expect 1 "nan.csv:3: column 2: \"zz\" is not a number" -- -v 0.5 nan.csv o.csv
printf 'a,b\n1,2\n3,4\n' > norate.csv
expect 1 "the sample rate is needed (give --rate or --time-column)" -- -v ramp.vel norate.csv o.csv
expect 1 "no such column" -- --time-column nope -v 1 walk.csv o.csv
# the first data row says what is wrong with it; a byte order mark is no field's
printf 'a,b\n"1","2"\n' > quoted.csv
expect 1 "quoted.csv:2: column 1: \"\"1\"\" is not a number (quoted fields are not read)" -- \
    --rate 100 -v 1 quoted.csv o.csv
printf 'a,b\n1;2\n' > semi.csv
expect 1 "semi.csv:2: column 1: \"1;2\" is not a number (';' separates nothing here" -- \
    --rate 100 -v 1 semi.csv o.csv
printf 'a,b\n1,2,\n' > trail.csv
expect 1 "trail.csv:2: column 3: \"\" is not a number (an empty field)" -- --rate 100 -v 1 trail.csv o.csv
printf '\357\273\277time,x\n0,1\n0.01,2\n0.02,3\n' > bom.csv
expect 0 "" -- -v 1 --time-column time bom.csv bom-out.csv
[ "$(head -1 bom-out.csv)" = "time,x" ] && ok || bad "the BOM was kept: $(head -1 bom-out.csv | od -c | head -1)"
printf 't,x\n0,1\n1,2\n2,3\n6,4\n' > jumpy.csv
expect 1 "jumpy.csv:5: time column: 6 is off the uniform steps of 1" -- --time-column t -v 1 jumpy.csv o.csv
expect 2 "cannot tell the output format" -- -v 1 in16.wav noext
mkdir -p adir && expect 2 "adir is a directory: name the output file, or give -o DIR" -- -v 1 in16.wav adir &&
    expect 2 "adir is a directory" -- -t wav -v 1 in16.wav adir
printf 'not audio at all\n' > junk.wav
expect 1 "reparam: junk.wav: " -- -v 1 junk.wav o.wav
# libsndfile's words explained (hardening item 21)
expect 1 "junk.wav: not an audio format libsndfile knows, nor text (.csv .tsv .txt) or .bvh by its name (libsndfile: Format not recognised)" -- -v 1 junk.wav o.wav
python3 -c "
import struct, sys
d = b'\0\0' * 10
sys.stdout.buffer.write(b'RIFF' + struct.pack('<I', 36 + len(d)) + b'WAVEfmt ' +
    struct.pack('<IHHIIHH', 16, 1, 1, 0, 0, 2, 16) + b'data' + struct.pack('<I', len(d)) + d)" > rate0.wav
expect 1 "rate0.wav: the header is incomplete (a sample rate or channel count of 0?) (libsndfile:" -- -v 1 rate0.wav o.wav
# bytes that start like MPEG audio on a pipe are read from a spooled file:
# libsndfile 1.2's MPEG reader overran a heap buffer on this one from a pipe
# (found by make fuzz; the sanitizer builds would stop here)
cat "$ROOT/tests/data/audio/mpeg-sync-junk.bin" | rp -v 1 - o.wav 2> err.txt
code=$?
[ $code -eq 1 ] && grep -qF "stdin: libsndfile could not read it as MPEG audio" err.txt && ok ||
    bad "MPEG-like junk on a pipe: exit $code: $(tail -c 300 err.txt)"
# options a format has no use for are refused, not ignored
expect 1 "in16.wav: --rate is for raw and text input: this file has its own rate, 48000 Hz" -- --rate 50 -v 1 in16.wav o.wav
expect 1 "in16.wav: --time-column is for text input" -- --time-column 1 -v 1 in16.wav o.wav
printf 't,x\n0,1\n0.0083333,2\n0.0166667,3\n0.025,4\n' > t120.csv
expect 1 "t120.csv: --rate 50, but the time column steps at 120 Hz: give one of them" -- --rate 50 --time-column t -v 1 t120.csv o.csv
expect 0 "" -- --rate 120 --time-column t -v 1 t120.csv o.csv
expect 1 "t120.csv: --time-column 0: columns count from 1" -- --time-column 0 -v 1 t120.csv o.csv
# stdin redirected from a file has a length: --keep-ends works, and the
# WAV written is plain (no RF64 start for an unknown length)
rp --keep-ends -q cubic -v 0.5 - keep-stdin.wav < in16.wav && rp --keep-ends -q cubic -v 0.5 in16.wav keep-file.wav &&
    same keep-stdin.wav keep-file.wav "stdin from a file, --keep-ends"
# NaN and infinities are refused in every input, with the frame and the channel
python3 - <<'PY'
import struct
d = [0.1] * 200; d[77] = float('nan'); d[150] = float('inf')
data = struct.pack('<200f', *d)
open('nan.f32', 'wb').write(data)
fmt = struct.pack('<HHIIHH', 3, 2, 100, 800, 8, 32)
open('nan.wav', 'wb').write(b'RIFF' + struct.pack('<I', 36 + len(data)) + b'WAVEfmt ' +
                            struct.pack('<I', 16) + fmt + b'data' + struct.pack('<I', len(data)) + data)
d[77] = 0.1
open('inf.f32', 'wb').write(struct.pack('<200f', *d))
PY
expect 1 "nan.wav: frame 38 (from 0), channel 2: NaN is not a sample" -- -v 1 nan.wav o.wav
expect 1 "stdin: frame 38 (from 0), channel 2: NaN is not a sample" -- -v 1 - o.wav < nan.wav
expect 1 "nan.f32: frame 38 (from 0), channel 2: NaN is not a sample" -- \
    --raw f32 --rate 100 --channels 2 -v 1 nan.f32 o.f32
expect 1 "inf.f32: frame 75 (from 0), channel 1: an infinity is not a sample" -- \
    --raw f32 --rate 100 --channels 2 -v 1 inf.f32 -t s16 o.s16
[ -e o.wav ] || [ -e o.f32 ] || [ -e o.s16 ] && bad "a refused input left an output" || ok

# a truncated Ogg: libsndfile cannot tell its length, which is unknown, not huge
sox -n -r 48000 -c 2 noise.ogg synth 5 whitenoise 2>/dev/null
head -c 50000 noise.ogg > trunc.ogg
expect 0 "" -- -v 0.5 trunc.ogg trunc-out.wav
[ "$(soxi -s trunc-out.wav)" -gt 0 ] 2>/dev/null && ok || bad "a truncated Ogg gave no frames"
head -c 10 in3.wav > trunc.wav
expect 1 "reparam: trunc.wav: " -- -v 1 trunc.wav o.wav
mkfifo pipe16
cat in16.wav > pipe16 & expect 1 "needs the input length, and a pipe has none" -- --keep-ends -v 1 - o.wav < pipe16
wait
cat in16.wav > pipe16 & expect 1 "a pipe has no length" -- -v fig3.vel - o.wav < pipe16
wait
sox in16.wav -t wav - | rp --regions -v 0.5 - > regions-pipe.txt 2> regions-pipe.err
[ $? -eq 1 ] && grep -q "stdin: --regions needs the input's length, and a pipe has none" \
    regions-pipe.err && ok || bad "--regions on a pipe: $(cat regions-pipe.err)"
grep -q -E 'inf|nan' regions-pipe.txt && bad "--regions on a pipe printed non-numbers" || ok

# ---- identity and formats ----------------------------------------------------
expect 0 "" -- -q cubic -v 1 in16.wav id16.wav
same in16.wav id16.wav "16-bit WAV at v = 1"
expect 0 "" -- -q cubic -v 1 in3.wav id3.wav
sox in3.wav -t f32 a.f32; sox id3.wav -t f32 b.f32
same a.f32 b.f32 "float WAV at v = 1"
soxi -e id3.wav | grep -q "Floating" && ok || bad "float input did not stay float"
soxi -b id16.wav | grep -q "^16$" && ok || bad "16-bit input did not stay 16-bit"
expect 0 "" -- -v 0.5 in16.wav slow.flac
[ "$(soxi -s slow.flac)" = 28800 ] && ok || bad "v = 0.5 flac has $(soxi -s slow.flac) frames, expected 28800"
[ "$(soxi -r slow.flac)" = 48000 ] && ok || bad "rate not kept"
expect 0 "" -- -v 2 in3.wav -t au fast
[ "$(soxi -s fast)" = 7200 ] && ok || bad "v = 2 au has $(soxi -s fast) frames, expected 7200"
sox in3.wav -t f32 - > in3.f32
expect 1 "o.wav: a rate of 1e+10 Hz: audio files hold whole rates from 1 to 2147483647 Hz" -- \
    --raw f32 --rate 1e10 --channels 3 -v 1 in3.f32 o.wav
expect 1 "o.wav: a rate of 3e+09 Hz: audio files hold whole rates" -- \
    --raw f32 --rate 3e9 --channels 3 -v 1 in3.f32 o.wav
expect 1 "o.wav: a rate of 1e-300 Hz: audio files hold whole rates" -- \
    --raw f32 --rate 1e-300 --channels 3 -v 1 in3.f32 o.wav
expect 0 "" -- -q cubic --raw f32 --rate 48000 --channels 3 -v 1 in3.f32 out3.f32
same in3.f32 out3.f32 "raw f32 at v = 1"
rp --raw f32 --rate 48000 --channels 3 -v 0.5 in3.f32 -t f32 - > raw-pipe.f32
expect 0 "" -- --raw f32 --rate 48000 --channels 3 -v 0.5 in3.f32 raw-file.f32
same raw-pipe.f32 raw-file.f32 "raw to stdout and to a file"
expect 0 "" -- -q linear --raw f32 --rate 48000 --channels 3 -v 1 in3.f32 back.wav
sox back.wav -t f32 back.f32; same in3.f32 back.f32 "raw f32 to WAV"

sox -n -r 8000 -c 64 -e float -b 32 in64.wav synth 0.1 sine 300 gain -3
expect 0 "" -- -q cubic -v 1 in64.wav id64.wav
sox in64.wav -t f32 a64.f32; sox id64.wav -t f32 b64.f32
same a64.f32 b64.f32 "64 channels at v = 1"
[ "$(soxi -c id64.wav)" = 64 ] && ok || bad "64 channels not kept"

for t in s16 f64; do
    sox in16.wav -t $t - > in.$t
    expect 0 "" -- -q cubic --raw $t --rate 48000 --channels 2 -v 1 in.$t out.$t
    same in.$t out.$t "raw $t at v = 1"
    expect 0 "" -- --raw $t --rate 48000 --channels 2 -v 0.5 in.$t -t wav raw-$t.wav
    [ "$(soxi -s raw-$t.wav)" = 28800 ] && ok || bad "raw $t at v = 0.5: $(soxi -s raw-$t.wav) frames"
done

# ---- every audio format --help names writes and reads back as itself -------------
for f in wav:RIFF flac:fLaC aiff:FORM au:.snd caf:caff ogg:vorbis oga:vorbis opus:OpusHead; do
    e=${f%%:*} magic=${f#*:}
    expect 0 "" -- -v 0.8 in16.wav fmt.$e
    head -c 200 fmt.$e | grep -a -q -F "$magic" && ok || bad ".$e was not written as $magic"
    expect 0 "" -- -v 0.8 in16.wav -t $e fmt-t
    head -c 200 fmt-t | grep -a -q -F "$magic" && ok || bad "-t $e was not written as $magic"
    expect 0 "" -- --regions -v 1 fmt.$e
done

# ---- the default kernel: sinc for audio (8 kHz and above), cubic below ---------
expect 0 "" -- -v 0.7 in3.wav def.wav
expect 0 "" -- -q sinc -v 0.7 in3.wav sinc.wav
same def.wav sinc.wav "the default kernel at 48 kHz is sinc"
expect 0 "" -- -q cubic -v 0.7 in3.wav cub.wav
cmp -s def.wav cub.wav && bad "the default at 48 kHz gave cubic's bytes" || ok
expect 0 "" -- -q sinc-best -v 0.7 in3.wav best.wav
[ "$(soxi -s best.wav)" = "$(soxi -s sinc.wav)" ] && ok || bad "sinc-best: $(soxi -s best.wav) frames"
expect 0 "" -- -v 0.7 --time-column time walk.csv def.csv
expect 0 "" -- -q cubic -v 0.7 --time-column time walk.csv cub.csv
same def.csv cub.csv "the default kernel at 120 Hz is cubic"
# the names in the message are the list's (kernels.txt, from --help)
names=$(awk '{ a[NR] = $1 } END { for (i = 1; i <= NR; i++) printf "%s%s", a[i], i == NR ? "" : i == NR - 1 ? " or " : ", " }' kernels.txt)
expect 2 "--quality 'best': use $names" -- -q best -v 1 in16.wav o.wav

# ---- the same bytes for every block size -------------------------------------
expect 0 "" -- -v ramp.vel in3.wav ref.wav
for bs in 1 7 4096; do
    expect 0 "" -- --block-size $bs -v ramp.vel in3.wav bs$bs.wav
    same ref.wav bs$bs.wav "--block-size $bs"
done
expect 0 "" -- --block-size 1 -q linear -v ramp.vel walk.csv --time-column time w1.csv
expect 0 "" -- -q linear -v ramp.vel walk.csv --time-column time w2.csv
same w1.csv w2.csv "--block-size 1 on text"

# every copy of the loops (REPARAM_SIMD caps the instruction set) gives the same bytes
for isa in plain avx2 avx512; do
    REPARAM_SIMD=$isa rp -v ramp.vel in3.wav simd-$isa.wav 2>/dev/null && ok || bad "REPARAM_SIMD=$isa"
    same ref.wav simd-$isa.wav "REPARAM_SIMD=$isa"
    REPARAM_SIMD=$isa rp -q cubic -v ramp.vel in64.wav simd64-$isa.wav 2>/dev/null
    rp -q cubic -v ramp.vel in64.wav simd64.wav 2>/dev/null
    same simd64.wav simd64-$isa.wav "REPARAM_SIMD=$isa, 64 channels"
done
# the clock's next second, waited for (not slept): the run is a second later
s0=$(date +%s)
wait_for "the clock's next second" sh -c "[ \$(date +%s) -gt $s0 ]"
expect 0 "" -- -v ramp.vel in3.wav again.wav
same ref.wav again.wav "a second run a second later (no timestamp in the file)"

# ---- compressed input on a pipe: FLAC, Ogg Vorbis, Opus as from a file (issue 21) --
for ext in flac ogg opus; do
    rp -q linear -v 1 in16.wav "cpipe.$ext" 2> /dev/null
    cat "cpipe.$ext" | rp -q linear -v 1.0595 - cpipe-p.wav 2> err.txt &&
        rp -q linear -v 1.0595 "cpipe.$ext" cpipe-f.wav && same cpipe-f.wav cpipe-p.wav "$ext on a pipe" ||
        bad "$ext on a pipe: $(cat err.txt)"
done

# ---- pipelines with sox: the same samples as file to file --------------------
expect 0 "" -- -v ramp.vel in16.wav file16.wav
sox in16.wav -t wav - | rp -v ramp.vel - - 2>/dev/null | sox -t wav - pipe16.wav
sox file16.wav -t s16 f.s16; sox pipe16.wav -t s16 p.s16
same f.s16 p.s16 "sox | reparam | sox, 16-bit"
sox in3.wav -t wav - | rp -v ramp.vel - - | sox -t wav - pipe3.wav
sox ref.wav -t f32 f.f32; sox pipe3.wav -t f32 p.f32
same f.f32 p.f32 "sox | reparam | sox, float"
for bits in 8 24 32; do
    sox -n -r 8000 -c 2 -b $bits in$bits.wav synth 0.2 sine 300 gain -6
    expect 0 "" -- -q linear -v 1 in$bits.wav id$bits.wav
    sox in$bits.wav -t s32 a.s32; sox id$bits.wav -t s32 b.s32
    same a.s32 b.s32 "$bits-bit at v = 1"
    [ "$(soxi -b id$bits.wav)" = $bits ] && ok || bad "$bits-bit did not stay $bits-bit"
    expect 0 "" -- -v ramp.vel in$bits.wav f$bits.wav
    sox in$bits.wav -t wav - | rp -v ramp.vel - - | sox -t wav - p$bits.wav
    sox f$bits.wav -t s32 a.s32; sox p$bits.wav -t s32 b.s32
    same a.s32 b.s32 "sox | reparam | sox, $bits-bit"
done
sox in3.wav -t wav - | rp -v ramp.vel - piped-in.wav
sox piped-in.wav -t f32 pi.f32; same f.f32 pi.f32 "stdin to a file"
rp -v ramp.vel in3.wav - | sox -t wav - piped-out.wav
sox piped-out.wav -t f32 po.f32; same f.f32 po.f32 "a file to stdout"

# ---- inputs that cannot seek, by name: a FIFO, <(cmd) -----------------------------
rm -f in.fifo in-fifo.csv
mkfifo in.fifo in-fifo.csv
( sox in16.wav -t wav - > in.fifo & )
expect 0 "" -- -q cubic -v 1 in.fifo fifo-out.wav
sox fifo-out.wav -t s16 fifo.s16; sox in16.wav -t s16 in16.s16
same in16.s16 fifo.s16 "WAV from a FIFO without an extension"
( cat walk.csv > in-fifo.csv & )
expect 0 "" -- -v 1 --time-column time in-fifo.csv fifo-out.csv
same walk.csv fifo-out.csv "CSV from a FIFO named .csv"
( printf 'not audio' > in.fifo & )
expect 1 "in.fifo: " -- -v 1 in.fifo fifo-bad.wav
rm -f in.fifo in-fifo.csv

# ---- text columns --------------------------------------------------------------
expect 0 "" -- -v 1 --time-column time walk.csv same.csv
same walk.csv same.csv "CSV at v = 1"
expect 0 "" -- -v 0.5 --time-column time walk.csv half.csv
n_in=$(($(wc -l < walk.csv) - 1)); n_out=$(($(wc -l < half.csv) - 1))
[ "$n_out" -eq $((2 * n_in)) ] && ok || bad "v = 0.5 CSV: $n_out rows for $n_in"
head -1 half.csv | grep -q '^time,hip,knee,ankle,pelvis_y$' && ok || bad "header not kept"
# the time column is regenerated at 120 Hz with 4 decimals, not resampled
awk -F, 'NR > 1 { t = (NR - 2) / 120; if ($1 != sprintf("%.4f", t)) { print NR": "$1; exit 1 } }' \
    half.csv && ok || bad "time column not regenerated"
awk -F, 'NR > 1 && $2 !~ /^-?[0-9]+\.[0-9][0-9][0-9]$/ { print; exit 1 }' half.csv \
    && ok || bad "decimals not kept"
# tab- and blank-separated columns keep their separators
tr ',' '\t' < walk.csv > walk.tsv
expect 0 "" -- -v 1 --time-column time walk.tsv same.tsv
same walk.tsv same.tsv "TSV at v = 1"
tr ',' ' ' < walk.csv > walk.txt
expect 0 "" -- -v 1 --time-column 1 walk.txt same.txt
same walk.txt same.txt "blank-separated text at v = 1"
expect 0 "" -- -v 0.5 --time-column time walk.tsv half.tsv
# header and rows both take the output's delimiter
expect 0 "" -- -v 1 --time-column time walk.tsv tsv2.csv
same walk.csv tsv2.csv "TSV in, CSV out: header and rows with commas"
expect 0 "" -- -v 1 --time-column 1 walk.txt txt2.tsv
same walk.tsv txt2.tsv "blank-separated in, TSV out"
tr '\t' ',' < half.tsv > half-from-tsv.csv
same half.csv half-from-tsv.csv "TSV and CSV give the same numbers"
# text on stdin: told from audio by its first bytes, spooled, the same result
# (the spool in a TMPDIR of this test's own: other runs may spool at once)
mkdir stdintmp
TMPDIR="$T/stdintmp" rp -v 0.5 --time-column time - stdin-half.csv < walk.csv && ok ||
    bad "text on stdin"
same half.csv stdin-half.csv "text on stdin and from a file"
cat walk.csv | TMPDIR="$T/stdintmp" rp -v fig3.vel --time-column time - - > stdin-fig3.csv &&
    ok || bad "text through a pipe"
rp -v fig3.vel --time-column time walk.csv file-fig3.csv
same file-fig3.csv stdin-fig3.csv "text through a pipe, % times included"
[ -z "$(ls stdintmp)" ] && ok || bad "a spooled stdin was left in TMPDIR: $(ls stdintmp)"
expect 1 "stdin: no input" -- -v 1 - o.wav < /dev/null
# paper mode and --map on the walk
expect 0 "" -- --regions -m paper -v fig3.vel --time-column time walk.csv
grep -c '^  [1-9]' out.txt | grep -q '^7$' && ok || bad "--regions: $(cat out.txt)"
# its last line is the output's length, as the file has it (keep-ends on BVH)
rp --regions -v fig3.vel "$ROOT/tests/data/mocap/cmu_131_01.bvh" > reg-bvh.txt &&
    rp -v fig3.vel "$ROOT/tests/data/mocap/cmu_131_01.bvh" reg.bvh &&
    [ "$(sed -n 's/^# the output: \([0-9]*\) frames$/\1/p' reg-bvh.txt)" = "$(sed -n 's/^Frames: //p' reg.bvh | tr -d '\r')" ] &&
    ok || bad "--regions' output length is not the file's: $(tail -1 reg-bvh.txt)"
head -1 out.txt | grep -q '^# region' && ok || bad "--regions header"
grep -q '^  total' out.txt && ok || bad "--regions total line"
expect 0 "" -- --map map.csv -v 1 in16.wav
head -1 map.csv | grep -q '^k,position,step$' && ok || bad "--map header"
[ "$(($(wc -l < map.csv) - 1))" -eq 14400 ] && ok || bad "--map rows"
awk -F, 'NR > 1 && ($1 != $2 || $3 != 1) { exit 1 }' map.csv && ok || bad "--map at v = 1"
# --rate gives text without a time column its rate: 0.1 s is 10 frames at 100 Hz
printf '0 1\n0.1 1\n0.1 0.5\n' > step.vel
awk -F, 'NR > 1 { print $2 "," $3 }' walk.csv | head -40 > notime.csv
expect 0 "" -- --rate 100 -v step.vel notime.csv step.csv
[ "$(wc -l < step.csv)" -eq 70 ] && ok || bad "--rate 100 text: $(wc -l < step.csv) rows, expected 10 + 2 * 30"
head -10 notime.csv > a.txt; head -10 step.csv > b.txt; same a.txt b.txt "text before the step"
expect 0 "" -- -v 0.5 --keep-ends --time-column time walk.csv ends.csv
[ "$(tail -1 ends.csv | cut -d, -f2-)" = "$(tail -1 walk.csv | cut -d, -f2-)" ] && ok \
    || bad "--keep-ends: last pose $(tail -1 ends.csv)"
expect 0 "" -- --length 1000 -v fig3.vel --time-column time walk.csv l.csv
[ "$(($(wc -l < l.csv) - 1))" -eq 1000 ] && ok || bad "--length 1000"
expect 0 "" -- --duration 2.5 -v fig3.vel --time-column time walk.csv d.csv
[ "$(($(wc -l < d.csv) - 1))" -eq 300 ] && ok || bad "--duration 2.5 at 120 Hz"

# ---- the progress bar: on with --progress for a long run, never otherwise ----------
if [ -z "$RUN" ]; then
    # the input stays open until the --progress run shows its bar (waited
    # for, under a time limit); a run without --progress and one with
    # --quiet read the same bytes through FIFOs meanwhile: neither shows one
    bar_shown() { grep -q 'reparam: \[\|reparam: [0-9]* frames' prog.err; }
    : > prog.err
    mkfifo nobar.fifo quiet.fifo
    rp -v 0.5 nobar.fifo nobar.wav 2> nobar.err & p1=$!
    rp --progress --quiet -v 0.5 quiet.fifo quiet.wav 2> quiet.err & p2=$!
    (sox in16.wav -t wav -; WAIT_LIMIT=30 wait_for "the progress bar" bar_shown) |
        tee nobar.fifo quiet.fifo | rp --progress -v 0.5 - prog.wav 2> prog.err
    wait $p1
    wait $p2
    bar_shown && ok || bad "--progress showed nothing"
    [ -s nobar.err ] && bad "a bar without a terminal: $(cat nobar.err)" || ok
    [ -s quiet.err ] && bad "--quiet showed a bar" || ok
fi

# a steep drop from a very high speed needs a wide window: said, not silent
# (on a pipe: a file's window is never longer than the file)
printf '0f 1e5\n100f 1e5\n100f 1\n' > drop.vel
cat in64.wav | rp -q linear -v drop.vel - drop.wav 2> drop.err
grep -q "MiB of stream memory" drop.err && ok || bad "a steep drop on a pipe: no note: $(cat drop.err)"
expect 0 "" -- -q linear -v drop.vel in64.wav drop.wav

# ---- an empty result is said, not written silently ------------------------------
sox -n -r 8000 -c 1 tiny.wav synth 0.06 sine 300 2>/dev/null
expect 0 "tiny-out.wav: the output has no frames (the input has 480" -- -v 1e6 tiny.wav tiny-out.wav
[ "$(soxi -s tiny-out.wav)" = 0 ] && ok || bad "an empty result was not an empty file"
: > nothing.f32
expect 0 "nothing-out.f32: the output has no frames (the input has 0" -- --raw f32 --rate 100 \
    --channels 1 --length 10 -v 1 nothing.f32 nothing-out.f32

# ---- clipping is reported, --quiet keeps quiet --------------------------------
sox -n -r 8000 -c 1 -b 16 loud.wav synth 0.2 square 300 gain -n 2>/dev/null
expect 0 "samples clipped" -- -v 0.7 loud.wav loud-out.wav
expect 0 "" -- --quiet -v 0.7 loud.wav loud-out.wav
[ -s err.txt ] && bad "--quiet printed: $(cat err.txt)" || ok

# past a float's or a double's range: clamped and counted, never an infinity
# that our own readers refuse (issue 25, item 4)
python3 -c "
import struct, sys
sys.stdout.buffer.write(struct.pack('4800f', *[3.4e38 if (i // 50) % 2 == 0 else -3.4e38 for i in range(4800)]))" > sqmax.f32
rp --raw f32 --rate 48000 --channels 1 -q linear -v 1 sqmax.f32 sqmax.wav 2> /dev/null
rp -q linear -v 1 sqmax.wav -t f32 sqmax-back.f32 2> /dev/null
same sqmax.f32 sqmax-back.f32 "a float32 square wave at +-3.4e38 through v = 1"
expect 0 "samples clipped to the format's range" -- -v 0.7 sqmax.wav sqmax-o.wav
expect 0 "" -- -q linear -v 1 sqmax-o.wav sqmax-o2.wav
rp -v 0.7 sqmax.wav -t f32 - 2> /dev/null | python3 -c "
import math, struct, sys
b = sys.stdin.buffer.read(); v = struct.unpack('%df' % (len(b) // 4), b)
sys.exit(0 if v and all(math.isfinite(x) for x in v) else 1)" && ok || bad "sqmax: an infinity in the f32 output"
# a column near the largest double: held at +-2^1000 as read (said), so
# no sum passes it; at 11 digits nothing rounds past it either
printf 'x\n1\n1.7000000000e308\n1.7000000000e308\n1\n1\n' > huge11.csv
expect 0 "2 input values past +-1.07e301 (2^1000) taken as +-1.07e301" -- -v 0.5 huge11.csv huge11-o.csv
expect 0 "" -- -v 1 huge11-o.csv huge11-o2.csv
grep -qi 'inf' huge11-o.csv && bad "huge11-o.csv holds an infinity: $(cat huge11-o.csv)" || ok

# ---- safe output ------------------------------------------------------------------
mkdir keep; cp in16.wav keep/out.wav; cp keep/out.wav keep/orig.wav
expect 1 "bad.vel:2" -- -v bad.vel in3.wav keep/out.wav
same keep/orig.wav keep/out.wav "a failed run kept the existing output"
no_temp keep "a failed run"
expect 1 "cols.csv:4" -- -v 1 cols.csv keep/cols.csv
[ -e keep/cols.csv ] && bad "a failed text run left a partial output" || ok
no_temp keep "a failed text run"
cp in16.wav self.wav
expect 1 "the output is the input" -- -v 0.5 self.wav self.wav
same in16.wav self.wav "the input as output"
expect 1 "reparam: /dev/full: No space left on device" -- -v 0.5 in3.wav -t wav /dev/full
expect 1 "No space left on device" -- -v 0.5 --time-column time walk.csv -t csv /dev/full
# ---- every file a run writes differs from every file it reads and writes ------
mkdir dist; cp in16.wav dist/a.wav; cp ramp.vel dist/r.vel; cp in16.wav dist/keep.wav
expect 1 "a.wav: the --map file is the input" -- --map dist/a.wav -v 1 dist/a.wav dist/o.wav
same in16.wav dist/a.wav "--map onto the input"
[ -e dist/o.wav ] && bad "--map onto the input wrote the output" || ok
expect 1 "o.wav: the --map file is the output" -- --map dist/o.wav -v 1 dist/a.wav dist/o.wav
[ -e dist/o.wav ] && bad "--map onto the output wrote something" || ok
expect 1 "r.vel: the output is the velocity file" -- -t wav -v dist/r.vel dist/a.wav dist/r.vel
same ramp.vel dist/r.vel "the output onto the velocity file"
expect 1 "the --map file is the velocity file" -- --map dist/r.vel -v dist/r.vel dist/a.wav
same ramp.vel dist/r.vel "--map onto the velocity file"
expect 1 "the output is the input" -- -v 0.5 dist/a.wav dist/../dist/./a.wav
ln dist/a.wav dist/hard.wav
expect 1 "hard.wav: the output is the input" -- -v 0.5 dist/a.wav dist/hard.wav
expect 1 "the output is the input (stdin)" -- -v 0.5 - dist/a.wav < dist/a.wav
same in16.wav dist/a.wav "outputs onto the input by other names"
# a --map that cannot be written fails the run before the output is touched
cp in16.wav dist/keep.orig
expect 1 "nodir/m.csv: cannot create a file beside it" -- --map dist/nodir/m.csv -v 0.5 \
    dist/a.wav dist/keep.wav
same dist/keep.orig dist/keep.wav "a --map in a missing directory kept the output"
expect 1 "/dev/full: No space left on device" -- --map /dev/full -v 0.5 dist/a.wav dist/keep.wav
same dist/keep.orig dist/keep.wav "a --map onto a full device kept the output"
no_temp dist "a failed --map"
expect 0 "" -- --map dist/m.csv -v 0.5 dist/a.wav dist/both.wav
[ -s dist/m.csv ] && [ "$(soxi -s dist/both.wav)" = 28800 ] && ok || bad "--map with an output"
# a symlink as the output is written through to its target
mkdir dist/sub; cp in16.wav dist/sub/t.wav; chmod 640 dist/sub/t.wav
ln -s sub/t.wav dist/rel.wav; ln -s rel.wav dist/chain.wav; ln -s "$T/dist/sub/t.wav" dist/abs.wav
for l in rel chain abs; do
    expect 0 "" -- -v 2 dist/a.wav dist/$l.wav
    [ -L dist/$l.wav ] && ok || bad "the symlink $l.wav was replaced by a file"
    [ "$(soxi -s dist/sub/t.wav)" = 7200 ] && ok || bad "the target of $l.wav was not written"
    cp in16.wav dist/sub/t.wav
done
expect 0 "" -- -v 2 dist/a.wav dist/rel.wav
[ "$(stat -c %a dist/sub/t.wav)" = 640 ] && ok || bad "the link's target lost its mode"
no_temp dist/sub "a write through a link"
ln -s sub/new.wav dist/dangling.wav
expect 0 "" -- -v 2 dist/a.wav dist/dangling.wav
[ -L dist/dangling.wav ] && [ "$(soxi -s dist/sub/new.wav)" = 7200 ] && ok \
    || bad "a dangling link as the output"
expect 1 "rel.wav: the output is the input" -- -v 2 dist/sub/t.wav dist/rel.wav
ln -s loop1.wav dist/loop2.wav; ln -s loop2.wav dist/loop1.wav
expect 1 "loop1.wav: Too many levels of symbolic links" -- -v 2 dist/a.wav dist/loop1.wav
# WAV past 4 GiB: RF64, with a note; a WAV that fits stays RIFF
sox -n -r 8000 -c 1 -b 16 dist/short.wav synth 0.1 sine 300 2>/dev/null
hdr=$(rp -q linear --length 2200000000 -v 1 dist/short.wav -t wav - 2>dist/rf64.err | head -c 4)
[ "$hdr" = RF64 ] && ok || bad "a 4.4 GB WAV to a pipe starts with '$hdr', not RF64"
grep -q "do not fit in WAV (4 GiB at most): writing RF64" dist/rf64.err && ok \
    || bad "no RF64 note on a pipe: $(cat dist/rf64.err)"
[ "$(head -c 4 id16.wav)" = RIFF ] && ok || bad "a small WAV is not RIFF"
if [ -z "$RUN" ] && [ -z "${SANITIZED:-}" ]; then
    # the real thing: 4.4 GB on disk, read back whole (about 25 s here)
    expect 0 "writing RF64" -- -q linear --length 2200000000 -v 1 dist/short.wav dist/big.wav
    [ "$(head -c 4 dist/big.wav)" = RF64 ] && [ "$(soxi -s dist/big.wav)" = 2200000000 ] && ok \
        || bad "a 4.4 GB WAV file: $(head -c 4 dist/big.wav), $(soxi -s dist/big.wav) frames"
    rm -f dist/big.wav
fi

if [ -z "$RUN" ]; then
    # a background job of a script starts with SIGINT ignored, and reparam
    # keeps a signal that was ignored at startup ignored (as for nohup): the
    # job is started with the default actions, as from a terminal
    dfl='import os, signal, sys
for s in (signal.SIGINT, signal.SIGTERM, signal.SIGQUIT): signal.signal(s, signal.SIG_DFL)
os.execv(sys.argv[1], sys.argv[1:])'
    # the temporary beside the output: a named one, or (O_TMPFILE) an open
    # file of that directory with no name
    has_temp() { ls -a "$1" | grep -q reparam- || ls -l /proc/$2/fd 2>/dev/null | grep -q "$1/#"; }
    for sig in INT TERM QUIT KILL; do
        # reparam reads a FIFO that the test holds open: it is mid-run, with
        # its temporary file beside the output, when the signal comes
        mkdir -p sig$sig; cp in16.wav sig$sig/out.wav
        mkfifo sig$sig.fifo
        python3 -c "$dfl" "$BIN" -v 0.5 - sig$sig/out.wav < sig$sig.fifo 2>/dev/null &
        rpid=$!
        exec 3> sig$sig.fifo
        sox in16.wav -t wav - >&3
        wait_for "a temporary file while running (SIG$sig)" has_temp "$(pwd)/sig$sig" $rpid && ok
        # SIGKILL, which no handler sees, leaves nothing only where the
        # temporary has no name (issue 25, item 14)
        unnamed=0
        python3 -c "import os, sys; os.close(os.open(sys.argv[1], os.O_TMPFILE | os.O_WRONLY))" \
            "sig$sig" 2>/dev/null && unnamed=1
        if [ $sig = KILL ] && [ $unnamed = 0 ]; then
            echo "cli: this file system has no O_TMPFILE: SIGKILL leaves a named temporary"
            kill -9 $rpid; wait $rpid; exec 3>&-; rm -f sig$sig/.*reparam-*; continue
        fi
        kill -$sig $rpid
        gone() { ! kill -0 $rpid 2>/dev/null; }
        WAIT_LIMIT=30 wait_for "SIG$sig to end reparam" gone || kill -9 $rpid 2>/dev/null
        wait $rpid
        st=$?
        exec 3>&-
        [ $st -gt 128 ] && ok || bad "SIG$sig: exit status $st, expected death by the signal"
        same in16.wav sig$sig/out.wav "SIG$sig kept the existing output"
        no_temp sig$sig "SIG$sig"
    done
fi

if [ -z "$RUN" ]; then
    # SIGPIPE: stderr (the progress bar) into a pipe whose reader is gone
    # when the first bar is drawn (after a read half a second into the
    # run). The input comes as a live source's would, 20 ms of audio at a
    # time, until the reader is gone (or 60 s, the failure): however late
    # the run starts, its input is still coming when its bar is due. A
    # reader that read the first byte and then left (head -c 1) raced with
    # the run's last writes: under load reparam could draw again and commit
    # its output before head had exited.
    mkdir -p sigpipe
    live='import struct, sys, time
o = sys.stdout.buffer
o.write(b"RIFF" + struct.pack("<I", 0xFFFFFFFF) + b"WAVEfmt " +
        struct.pack("<IHHIIHH", 16, 1, 2, 48000, 192000, 4, 16) + b"data" +
        struct.pack("<I", 0xFFFFFFFF))
end = time.monotonic() + 60
try:
    while time.monotonic() < end:
        o.write(bytes(3840))
        o.flush()
        time.sleep(0.02)
except BrokenPipeError:
    pass'
    python3 -c "$live" 2>/dev/null | rp --progress -v 0.5 - sigpipe/out.wav 2>&1 >/dev/null | true
    no_temp sigpipe "SIGPIPE on stderr"
    [ -e sigpipe/out.wav ] && bad "SIGPIPE left an output" || ok
    # SIGINT while text from stdin is being spooled
    mkdir -p spooltmp
    mkfifo spool.fifo
    TMPDIR="$T/spooltmp" python3 -c "$dfl" "$BIN" -v 0.5 --time-column time - spool.csv \
        < spool.fifo 2>/dev/null &
    rpid=$!
    exec 3> spool.fifo
    cat walk.csv >&3
    # the signal once the spool is there; then the FIFO's end closed before
    # the wait, so that a run the signal missed ends too (it waited for
    # more input, the test for it to end: a deadlock)
    spooling() { [ -n "$(ls spooltmp)" ]; }
    wait_for "a spool directory while spooling" spooling && ok
    kill -INT $rpid
    exec 3>&-
    wait $rpid
    st=$?
    [ $st -gt 128 ] && ok || bad "SIGINT while spooling: exit status $st, expected death by the signal"
    [ -z "$(ls -A spooltmp)" ] && ok || bad "SIGINT while spooling left $(ls -A spooltmp)"
    rm -f spool.fifo
fi

# the time limit every test runs under (tests/limit.sh): a run that never
# ends is stopped, with its children, and fails with a message
out=$("$ROOT/tests/limit.sh" 1 "a hang" sh -c 'tail -f /dev/null; echo not stopped')
st=$?
[ $st -eq 1 ] && [ "$out" = "FAIL: a hang: still running after 1 s (the time limit): stopped" ] && ok \
    || bad "tests/limit.sh on a hang: exit $st, '$out'"

# ---- plugins: the built-in path and plugins/reparam.so give the same bytes ---------
PLUG="$ROOT/$B/plugins/reparam.so"
exports=$(nm -D --defined-only "$PLUG" | awk '$2 ~ /^[A-Za-z]$/ { print $2, $3 }')
[ "$exports" = "T reparam_plugin_descriptor" ] && ok || bad "nm -D of the plugin: $exports"
for bs in 1 7 4096; do
    expect 0 "" -- --plugin "$PLUG" --block-size $bs -v ramp.vel in3.wav plug$bs.wav
    same ref.wav plug$bs.wav "--plugin, --block-size $bs"
done
expect 0 "" -- --plugin "$PLUG" -q sinc-best -v ramp.vel in3.wav plug-best.wav
expect 0 "" -- -q sinc-best -v ramp.vel in3.wav builtin-best.wav
same builtin-best.wav plug-best.wav "--plugin -q sinc-best"
expect 0 "" -- --plugin "$PLUG:speed" -v 0.5 in3.wav plug-speed.wav
expect 0 "" -- -v 0.5 in3.wav builtin-speed.wav
same builtin-speed.wav plug-speed.wav "--plugin FILE:speed"
expect 0 "" -- --plugin "$PLUG" -P velocity_text="0f 1" -P quality=linear in16.wav plug16.wav
same in16.wav plug16.wav "--plugin with --param at v = 1"
expect 0 "" -- --plugin "$PLUG" -m paper -q linear --keep-ends -v fig3.vel in3.wav pk.wav
expect 0 "" -- -m paper -q linear --keep-ends -v fig3.vel in3.wav bk.wav
same bk.wav pk.wav "--plugin with -m -q --keep-ends"
# doubles through the plugin (ABI 1.1): text, f64 and 32-bit PCM give the
# built-in path's bytes (they went through float in 1.0)
printf 't,x,y\n0,1.123456789012,2\n0.01,2.5,-1e-3\n0.02,-3.25,7.000000000001\n0.03,1e-3,0.1\n' > dbl.csv
expect 0 "" -- --time-column t -v 0.7 dbl.csv dbl-b.csv
expect 0 "" -- --plugin "$PLUG" --time-column t -v 0.7 dbl.csv dbl-p.csv
same dbl-b.csv dbl-p.csv "--plugin on text (doubles)"
sox -n -r 48000 -c 2 -e float -b 64 in64.wav synth 0.2 sine 440 sine 1001 gain -3 2>/dev/null
sox -n -r 48000 -c 2 -e signed -b 32 in32.wav synth 0.2 sine 440 sine 1001 gain -3 2>/dev/null
for f in in64 in32; do
    expect 0 "" -- -v ramp.vel "$f.wav" "$f-b.wav"
    expect 0 "" -- --plugin "$PLUG" -v ramp.vel "$f.wav" "$f-p.wav"
    same "$f-b.wav" "$f-p.wav" "--plugin on $f.wav (doubles)"
    expect 0 "" -- --plugin "$PLUG" -q cubic -v 1 "$f.wav" "$f-1.wav"
    # the samples (sox writes another header for these)
    sox "$f.wav" -t raw "$f.raw"
    sox "$f-1.wav" -t raw "$f-1.raw"
    same "$f.raw" "$f-1.raw" "--plugin at v = 1 on $f.wav"
done
# an ABI 1.0 plugin (floats only, a 1.0 descriptor) still runs
printf 'a,b\n0.5,1.25\n2,-3.5\n' > cp.csv
expect 0 "" -- --plugin "$ROOT/$B/tests/old_float.so" --rate 10 cp.csv cpo.csv
expect 0 "" -- -q cubic -v 1 --rate 10 cp.csv cpb.csv
same cpb.csv cpo.csv "an ABI 1.0 plugin"
expect 1 "parameter mode: mode 'fast': use source, output or paper" -- --plugin "$PLUG" -P mode=fast \
    -v ramp.vel in3.wav o.wav
expect 1 "no parameter 'bogus'" -- --plugin "$PLUG" -P bogus=1 -v ramp.vel in3.wav o.wav
expect 1 "speed is required" -- --plugin "$PLUG:speed" in3.wav o.wav
expect 1 "no label 'nope' (it has: reparam, speed)" -- --plugin "$PLUG:nope" -v 1 in3.wav o.wav
expect 1 "built for plugin ABI 0.9; this host takes 1.x" -- \
    --plugin "$ROOT/$B/tests/bad_major.so" -v 1 in3.wav o.wav
expect 1 "not found on REPARAM_PLUGIN_PATH" -- --plugin nowhere -v 1 in3.wav o.wav
# the host trusts nothing a plugin returns while it runs
expect 1 "process() made no progress" -- --plugin "$ROOT/$B/tests/stall.so" in3.wav o.wav
expect 1 "returned status 7, which the plugin ABI does not have" -- \
    --plugin "$ROOT/$B/tests/bad_status.so" in3.wav o.wav
expect 1 "process() failed with status -6 and no detail" -- \
    --plugin "$ROOT/$B/tests/no_detail.so" in3.wav o.wav
[ -e o.wav ] && bad "a plugin that failed left o.wav" || ok
expect 1 "descriptor 'bad': parameter 0 has no id or no name" -- \
    --plugin "$ROOT/$B/tests/null_id.so" -P x=1 in3.wav o.wav
expect 1 "its discovery function gives descriptors past index 255" -- \
    --plugin "$ROOT/$B/tests/endless.so:nope" in3.wav o.wav
REPARAM_PLUGIN_PATH="/nonexistent:$ROOT/$B/plugins" rp --plugin reparam:speed -v 2 in3.wav sp2.wav \
    && ok || bad "--plugin found by REPARAM_PLUGIN_PATH"
# a directory twice on the path is listed once; a directory is not a plugin
REPARAM_PLUGIN_PATH="$ROOT/$B/plugins:$ROOT/$B/plugins/" rp --list-plugins > list2.txt 2>&1
[ "$(grep -c '^reparam ' list2.txt)" = 1 ] && ok || bad "--list-plugins names a plugin twice: $(cat list2.txt)"
mkdir -p plugdir
expect 1 "./plugdir: a directory, not a plugin file" -- --plugin ./plugdir -v 1 in16.wav o.wav
REPARAM_PLUGIN_PATH="$ROOT/$B/plugins:$ROOT/$B/tests" rp --list-plugins > list.txt 2>&1
grep -q "^reparam .*reparam.so" list.txt && grep -q "^speed " list.txt && ok || bad "--list-plugins: $(cat list.txt)"
grep -q "bad_major.so: descriptor 0: it was built for plugin ABI 0.9" list.txt && ok \
    || bad "--list-plugins does not name the broken plugin: $(cat list.txt)"
grep -q "endless.so: its discovery function gives descriptors past index 255" list.txt && ok \
    || bad "--list-plugins does not stop at an endless discovery: $(head -c 300 list.txt)"
grep -q "null_id.so: descriptor 0: descriptor 'bad': parameter 0 has no id" list.txt && ok \
    || bad "--list-plugins does not refuse a parameter without an id"
# the host example reads a number whole: abc is not 0, 0.5junk not 0.5
for v in abc 0.5junk; do
    $RUN "$ROOT/$B/examples/host" "$PLUG:speed" in3.wav hostbad.wav speed=$v > hostbad.txt 2>&1
    [ $? -ne 0 ] && grep -qF "speed=$v: not a number" hostbad.txt && ok ||
        bad "the host example took speed=$v: $(cat hostbad.txt)"
done
# examples/host.c, the README's walk-through, over the same file
$RUN "$ROOT/$B/examples/host" "$PLUG:speed" in3.wav host.wav speed=0.5 > host.txt \
    && ok || bad "examples/host failed"
sox host.wav -t f32 h.f32; sox builtin-speed.wav -t f32 b.f32
same b.f32 h.f32 "examples/host and the built-in path"
grep -q "host.wav: 14400 frames in, 28800 out" host.txt && ok || bad "host: $(cat host.txt)"
$RUN "$ROOT/$B/examples/host" "$PLUG" in3.wav host2.wav velocity=ramp.vel quality=sinc \
    > /dev/null && ok || bad "examples/host with a velocity file"
sox host2.wav -t f32 h2.f32; same f.f32 h2.f32 "examples/host with ramp.vel"

# ---- small things a mature tool gets right (hardening item 22) --------------------
# the progress bar ends full
sox -n -r 48000 -c 2 -b 16 long10.wav synth 10 sine 440 gain -6 2>/dev/null
rp --progress --block-size 1 -q sinc-best -v 0.5 long10.wav o10.wav 2> err.txt
last=$(tr '\r' '\n' < err.txt | grep -v '^$' | tail -n 1)
case $last in *"100%"*) ok ;; *) bad "the progress bar ends at: $last" ;; esac
# an exponent column keeps its significant digits, not 17 of them
printf 'x,y\n2E+2,1.5e-05\n3E+2,2.5e-05\n1E+2,1.25e-05\n' > ex.csv
rp -v 0.7 -q linear ex.csv exo.csv && [ "$(sed -n 3p exo.csv)" = "270,2.2e-05" ] && ok ||
    bad "exponent columns: $(sed -n 3p exo.csv)"
# a log whose time column starts at 100 s, and a breakpoint past its end
printf 'time,x\n100.00,1\n100.01,2\n100.02,3\n100.03,4\n' > late.csv
printf '0 1\n5 2\n' > late.vel
expect 0 "late.vel: its times count from the first frame (0 s), not from the time column's first value (100 s)" -- \
    -v late.vel --time-column time late.csv o.csv
expect 0 "late.vel: a breakpoint at 5 s is past the input's end (0.04 s): it changes nothing" -- \
    -v late.vel --time-column time late.csv o.csv

# ---- libsndfile's bare texts said in our words, with the file's name (issue 25) ----
expect 1 "o.sd2: libsndfile writes Sound Designer II only by its own file name" -- -v 1 in16.wav o.sd2
[ ! -e o.sd2 ] && ok || bad "a refused SD2 output was written"
rp -v 1 in16.wav -t wav - >&- 2> err.txt
[ $? = 1 ] && grep -qF "stdout is closed: give an OUTPUT file, or redirect stdout" err.txt && ok ||
    bad "stdout closed: $(cat err.txt)"
rp -q linear -v 1 in16.wav closed-out.wav >&- 2> err.txt && same in16.wav closed-out.wav "stdout closed, a file output" ||
    bad "stdout closed with a file output: $(cat err.txt)"
for t in flac aiff wav; do
    expect 1 "/dev/full: No space left on device: the file system is full; free some space" -- -v 1 in16.wav -t $t /dev/full
done

# ---- 8192 channels (was 1024: about 341 BVH joints; issue 25, item 12) ------------
python3 -c "
import struct, sys
sys.stdout.buffer.write(struct.pack('%df' % (20 * 5000), *[((i * 7919) % 1000) / 1000.0 for i in range(20 * 5000)]))" > wide.f32
rp --raw f32 --rate 100 --channels 5000 -q linear -v 1 wide.f32 -t f32 wide-o.f32 2> err.txt &&
    same wide.f32 wide-o.f32 "5000 channels through v = 1" || bad "5000 channels: $(cat err.txt)"
expect 2 "--channels '8193' is not a whole number from 1 to 8192" -- --raw f32 --rate 100 --channels 8193 -v 1 wide.f32 -t f32 x.f32

# ---- speed as musicians say it, and ratios (issue 21) ------------------------------
sox in3.wav -t f32 in3-s.f32 2> /dev/null
rp --semitones 1 -q linear in3.wav -t f32 st-a.f32 && rp -v 1.0594630943592953 -q linear in3.wav -t f32 st-b.f32 &&
    same st-a.f32 st-b.f32 "--semitones 1 and -v 2^(1/12)" || bad "--semitones 1"
rp --cents 100 -q linear in3.wav -t f32 st-c.f32 && same st-a.f32 st-c.f32 "--cents 100 and --semitones 1" || bad "--cents"
rp --semitones -12 -q linear in3.wav st-d.wav && [ "$(soxi -s st-d.wav)" = 28800 ] && ok || bad "--semitones -12: $(soxi -s st-d.wav)"
rp -v 45/33.3333 -q linear in3.wav st-e.wav && [ "$(soxi -s st-e.wav)" = "$(python3 -c "print(int(14400 / (45 / 33.3333) + 0.5))")" ] && ok ||
    bad "-v 45/33.3333: $(soxi -s st-e.wav)"
expect 2 "not a ratio A/B of two numbers (B not 0)" -- -v 1/0 in3.wav o.wav
expect 2 "-v and --semitones/--cents both give the speed" -- -v 1 --semitones 2 in3.wav o.wav
expect 2 "--semitones 'up' is not a number" -- --semitones up in3.wav o.wav
# ---- --range: output frames A to B-1, ranges of one run join into its bytes ----
rp -v 1.0595 in3.wav -t f32 rg-whole.f32 &&
    rp -v 1.0595 --range 0:4000 in3.wav -t f32 rg-1.f32 &&
    rp -v 1.0595 --range 4000:0.1s in3.wav -t f32 rg-2.f32 &&
    rp -v 1.0595 --range 0.1s: in3.wav -t f32 rg-3.f32 &&
    cat rg-1.f32 rg-2.f32 rg-3.f32 > rg-join.f32 && same rg-whole.f32 rg-join.f32 "--range pieces (sinc)" ||
    bad "--range pieces (sinc)"
# output mode (a hold and a reverse), the tape level, a pipe, and WAV joined by sox
printf '0 1\n0.05 1\n0.08 0\n0.1 0\n0.1 -1\n0.15 -1\n0.2 1\n' > rg-out.vel
rp -m output --tape -v rg-out.vel in3.wav -t f32 rg-owhole.f32 &&
    rp -m output --tape -v rg-out.vel --range :3000 in3.wav -t f32 rg-o1.f32 2>/dev/null
[ $? -ne 0 ] && ok || bad "--range :3000 (no start) was taken"
rp -m output --tape -v rg-out.vel --range 0:3001 in3.wav -t f32 rg-o1.f32 &&
    cat in3.wav | rp -m output --tape -v rg-out.vel --range 3001:6500 - -t f32 rg-o2.f32 &&
    rp -m output --tape -v rg-out.vel --range 6500: in3.wav -t f32 rg-o3.f32 &&
    cat rg-o1.f32 rg-o2.f32 rg-o3.f32 > rg-ojoin.f32 && same rg-owhole.f32 rg-ojoin.f32 "--range pieces (output mode, --tape, a pipe)" ||
    bad "--range pieces (output mode, --tape, a pipe)"
rp -v 1.0595 in3.wav rg-whole.wav && rp -v 1.0595 --range 0:5000 in3.wav rg-w1.wav &&
    rp -v 1.0595 --range 5000: in3.wav rg-w2.wav && sox rg-w1.wav rg-w2.wav rg-wjoin.wav &&
    sox rg-whole.wav -t f32 rg-w.f32 && sox rg-wjoin.wav -t f32 rg-wj.f32 &&
    same rg-w.f32 rg-wj.f32 "--range WAV pieces joined by sox" || bad "--range WAV pieces joined by sox"
[ "$(soxi -s rg-w1.wav)" = 5000 ] && ok || bad "--range 0:5000 wrote $(soxi -s rg-w1.wav) frames"
# text: the regenerated time column goes on from the range's start
rp -v 0.5 -q cubic walk.csv rg-t.csv && rp -v 0.5 -q cubic --range 0:100 walk.csv rg-t1.csv &&
    rp -v 0.5 -q cubic --range 100: walk.csv rg-t2.csv &&
    { cat rg-t1.csv; tail -n +2 rg-t2.csv; } > rg-tjoin.csv && same rg-t.csv rg-tjoin.csv "--range text pieces (header once)" ||
    bad "--range text pieces"
# BVH: the clip's frames A to B-1
rp -v 0.5 --range 10:25 "$ROOT/tests/data/mocap/cmu_131_01.bvh" rg.bvh &&
    grep -q "^Frames: 15" rg.bvh && ok || bad "--range 10:25 on BVH: $(grep Frames: rg.bvh)"
expect 1 "--range starts at output frame 99999, past the output's end" -- -v 1 --range 99999: in3.wav o.wav
expect 2 "--range '5:2': the end comes before the start" -- -v 1 --range 5:2 in3.wav o.wav
expect 2 "--range 'x': give A:B" -- -v 1 --range x in3.wav o.wav
expect 2 "--range writes part of the output; --plot is about the whole run" -- -v 1 --range 0:5 --plot p.svg in3.wav o.wav
# BVH's quaternion rotations: ranges join into the whole run's bytes
CMU="$ROOT/tests/data/mocap/cmu_131_01.bvh"
rp -v 0.5 "$CMU" rq.bvh && rp -v 0.5 --range 0:700 "$CMU" rq1.bvh && rp -v 0.5 --range 700: "$CMU" rq2.bvh &&
    [ "$(sed -n '/^Frame Time/,$p' rq.bvh | tail -n +2)" = "$(sed -n '/^Frame Time/,$p' rq1.bvh | tail -n +2; sed -n '/^Frame Time/,$p' rq2.bvh | tail -n +2)" ] &&
    ok || bad "--range pieces of a BVH (quaternion rotations) are not the whole run's frames"
[ ! -e o.wav ] && ok || bad "a refused --range left o.wav"
# --duration or --length alone: the constant speed that fits
rp --duration 0.15 -q linear in3.wav st-f.wav && [ "$(soxi -s st-f.wav)" = 7200 ] && ok || bad "--duration alone: $(soxi -s st-f.wav)"
rp --length 1000 -q linear in3.wav st-g.wav && [ "$(soxi -s st-g.wav)" = 1000 ] && ok || bad "--length alone: $(soxi -s st-g.wav)"

# ---- numbers with blanks around them, as strtod takes them before ---------------
expect 0 "" -- -v ' 0.5' in16.wav o-sp1.wav
expect 0 "" -- -v '0.5 ' in16.wav o-sp2.wav
same o-sp1.wav o-sp2.wav "-v ' 0.5' and -v '0.5 '"

# ---- a million breakpoints load in about a second, on either curve ---------------
# (the smooth curve once scanned to the nearest step for every piece: 1e6
# breakpoints took more than 2 minutes; a hang guard, not a speed figure,
# run where the build is not instrumented)
if [ -z "$RUN" ] && [ -z "${SANITIZED:-}" ]; then
    awk 'BEGIN { srand(7); for (i = 0; i < 1000000; i++) printf "%.6f %.4f\n", i * 0.001, 0.5 + rand() }' > mega.vel
    sox -n -r 1000 -c 1 -e float -b 32 mega.wav synth 1000 sine 10
    for curve in linear smooth; do
        timeout 100 "$BIN" --curve $curve -q linear -v mega.vel mega.wav mega-o.wav 2> err.txt
        st=$?
        [ $st = 0 ] && ok || bad "1e6 breakpoints, --curve $curve: exit $st $(head -c 300 err.txt)"
    done
fi

# ---- messages that say what is wrong -------------------------------------
expect 2 "--semitones and --cents give the speed once" -- --semitones 1 --cents 2 in16.wav o.wav
expect 2 "--lfo '5:1e9c': 1e+09 cents is a depth of inf, past a speed of 1e6" -- \
    -v 1 --lfo 5:1e9c in16.wav o.wav
expect 0 "--lfo 5:600c: 600 cents is a speed depth of 0.414214: the speed swings from 0.585786 to 1.41421" -- \
    -v 1 --lfo 5:600c in16.wav o.wav
expect 2 "--lfo '0x5:20c': the rate '0x5' is not a number of Hz" -- -v 1 --lfo 0x5:20c in16.wav o.wav
expect 2 "" -- -v 0x1 in16.wav o.wav

# ---- huge outputs: said before the first sample, refused past 1 TiB or the free space ----
sox -n -r 48000 -c 2 -b 16 s3.wav synth 3 sine 440 gain -6 2>/dev/null
expect 1 "s3big.wav: the output would be 4.0 PB (1000000000000000 frames of 2 channels), more than reparam writes without --force (1 TiB)" -- \
    --length 1000000000000000 -v 1 s3.wav s3big.wav
[ ! -e s3big.wav ] && ok || bad "a refused huge output was written"
# twice the free space here, where that is below 1 TiB: refused for the space
free_kb=$(df -Pk . | awk 'NR == 2 { print $4 }')
if [ -n "$free_kb" ] && [ "$free_kb" -lt 268435456 ]; then
    expect 1 "and its file system has" -- --length $((free_kb * 512)) -v 1 s3.wav s3big.wav
    # stdout: a pipe is not a file system (it was tested as the cwd's),
    # a regular file is (fstatvfs)
    rp --length $((free_kb * 512)) -v 1 s3.wav -t wav - 2> err.txt | head -c 100 > /dev/null
    grep -qF "file system has" err.txt && bad "a pipe refused for the cwd's free space: $(cat err.txt)" || ok
    rp --length $((free_kb * 512)) -v 1 s3.wav -t wav - > s3big-stdout.wav 2> err.txt
    [ $? = 1 ] && grep -qF "stdout: the output would be" err.txt && ok ||
        bad "stdout as a regular file: not refused past its free space: $(cat err.txt)"
    rm -f s3big-stdout.wav
    # a compressed output's bound, after the format's best ratio (FLAC 4:1)
    expect 1 "even compressed 4:1, and its file system has" -- --length $((free_kb * 2048)) -v 1 s3.wav s3big.flac
    [ ! -e s3big.flac ] && ok || bad "a refused FLAC was written"
fi
# a small output onto a smaller file system is refused too (before, only
# outputs above 1 GiB were held to the free space): a 1 MiB tmpfs, where
# this machine lets us mount one (root, as CI runs)
mkdir -p small
if [ "$(id -u)" = 0 ] && mount -t tmpfs -o size=1m tmpfs small 2> /dev/null; then
    expect 1 "small/two.wav: the output would be 1.9 MB, and its file system has" -- \
        --length 480000 -v 1 s3.wav small/two.wav
    [ ! -e small/two.wav ] && ok || bad "a refused small output was written"
    rp --quiet -v 1 s3.wav small/fits.wav 2> err.txt && [ -s small/fits.wav ] && ok ||
        bad "an output that fits was refused: $(cat err.txt)"
    umount small
fi
# --force writes it: the run is still going when timeout stops it
if [ -z "$RUN" ]; then
    timeout 2 "$BIN" --force --quiet --length 1000000000000000 -v 1 s3.wav -t f32 /dev/null
    [ $? -eq 124 ] && ok || bad "--force did not let a huge output start"
fi
# above 1 GiB the size is said before the first sample (here to a pipe that
# takes 100 bytes of it; a compressed format says "up to")
rp --length 300000000 -v 1 s3.wav -t wav - 2> err.txt | head -c 100 > /dev/null
grep -qF "stdout: the output will be 1.2 GB (300000000 frames)" err.txt && ok || bad "no size note: $(cat err.txt)"
rp --length 300000000 -v 1 s3.wav -t flac - 2> err.txt | head -c 100 > /dev/null
grep -qF "stdout: the output will be up to 1.2 GB" err.txt && ok || bad "no size note for FLAC: $(cat err.txt)"

# ---- the README's pipeline recipes, each line as it is written there ----------
mkdir recipes
sox -n -r 48000 -c 2 -e float -b 32 recipes/in.wav synth 0.5 sine 440 sine 660 gain -3
printf '0 1\n0.1 1\n0.2 2\n0.3 0.5\n0.5 1\n' > recipes/ramp.vel
awk '/^<!-- recipes -->$/ { on = 1; next } /^<!-- \/recipes -->$/ { on = 0 }
     on && !/^```/ && NF' "$ROOT/README.md" > recipes/lines
[ -s recipes/lines ] && ok || bad "README has no recipes block"
while IFS= read -r line; do
    if (cd recipes && PATH="$ROOT/$B:$PATH" sh -ec "$line" > out.txt 2> err.txt); then ok
    else bad "README recipe failed: $line: $(head -c 300 recipes/err.txt)"; fi
done < recipes/lines
# the render farm's pieces, joined, are the single run's samples
(cd recipes && PATH="$ROOT/$B:$PATH" reparam --quiet -q sinc-best -v ramp.vel in.wav single.wav &&
    sox single.wav -t f32 single.f32 && sox farm.wav -t f32 farm.f32) &&
    same recipes/single.f32 recipes/farm.f32 "the README's render farm" || bad "the README's render farm"

# ---- a 20-minute stream through a pipe in bounded memory ------------------------
if [ -z "$RUN" ] && [ -z "${SANITIZED:-}" ]; then
    # the bench's ramp in seconds (a pipe has no length for % times)
    printf '0 1\n300 1\n480 2\n660 2\n840 0.5\n1020 0.5\n1200 1\n' > long.vel
    rss=$(sox -n -r 48000 -c 2 -b 16 -t wav - synth 1200 sine 440 2>/dev/null |
          "$ROOT/$B/maxrss" "$BIN" -v long.vel - - 2>&1 >/dev/null |
          grep '^maxrss_kib' | cut -d' ' -f2)
    echo "cli: peak RSS of a 20-minute 48 kHz stereo stream through a pipe: ${rss:-?} KiB"
    if [ -n "$rss" ] && [ "$rss" -lt 16384 ]; then ok; else bad "peak RSS ${rss:-?} KiB >= 16 MiB"; fi
fi

# ---- make install into a DESTDIR, then build against it with pkg-config -----------
if [ -z "$RUN" ] && [ -z "${SANITIZED:-}" ]; then
    D="$T/dest"
    if make -s -C "$ROOT" install DESTDIR="$D" PREFIX=/usr/local B="$B" >install.log 2>&1; then
        ok
        for f in bin/reparam share/man/man1/reparam.1 include/reparam.h lib/libreparam.a \
                 lib/libreparam.so lib/pkgconfig/reparam.pc include/reparam_plugin.h \
                 lib/reparam/plugins/reparam.so; do
            [ -e "$D/usr/local/$f" ] && ok || bad "make install did not install $f"
        done
        if [ -e /usr/include/ladspa.h ]; then
            [ -e "$D/usr/local/lib/ladspa/reparam-ladspa.so" ] && ok ||
                bad "make install did not put the LADSPA plugin where hosts look (lib/ladspa)"
        fi
        cat > use.c <<'EOF'
#include <stdio.h>
#include <reparam.h>
int main(void)
{
    int err;
    rp_map_config cfg;
    rp_map *m;
    rp_map_config_init(&cfg);
    m = rp_map_new(&cfg, &err);
    long long n;
    if (!m)
        return 1;
    n = rp_map_output_length(m, 100);
    rp_map_free(m);
    printf("%s %lld\n", rp_version(), n);
    return n == 100 ? 0 : 1;
}
EOF
        flags=$(PKG_CONFIG_PATH="$D/usr/local/lib/pkgconfig" PKG_CONFIG_SYSROOT_DIR="$D" \
                pkg-config --cflags --libs reparam)
        if cc -std=c99 -Wall -Werror use.c -o use $flags -Wl,-rpath,"$D/usr/local/lib" &&
           ./use > use.out && grep -qx "$(sed -n 's/^VERSION *= *//p' "$ROOT/Makefile") 100" use.out; then ok
        else bad "a program built with pkg-config --cflags --libs reparam ($flags)"; fi
    else
        bad "make install DESTDIR: $(tail -3 install.log)"
    fi
    # a second install with another prefix writes its own reparam.pc (0.9.0
    # kept the first install's in $B and installed it again)
    D2="$T/dest2"
    if make -s -C "$ROOT" install DESTDIR="$D2" PREFIX=/opt/rp B="$B" >install2.log 2>&1; then
        grep -qx "prefix=/opt/rp" "$D2/opt/rp/lib/pkgconfig/reparam.pc" &&
            grep -qx "prefix=/usr/local" "$D/usr/local/lib/pkgconfig/reparam.pc" && ok ||
            bad "reparam.pc of the second prefix: $(head -3 "$D2/opt/rp/lib/pkgconfig/reparam.pc")"
    else
        bad "make install PREFIX=/opt/rp: $(tail -3 install2.log)"
    fi
fi

echo "cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]

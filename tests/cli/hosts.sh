#!/bin/sh
# tests/cli/hosts.sh - the LADSPA and LV2 plugins (plugins/ladspa.c,
# plugins/lv2.c, over plugins/live_ports.c) in real hosts. LADSPA:
# analyseplugin lists its labels and ports with their ranges and
# defaults; sox's ladspa effect gives the library's live stream's samples
# (tests/cli/live_ref.py, through ctypes) for mono and stereo, cubic and
# sinc, and so does ffmpeg's -af ladspa; its latency port is the delay
# (sox -l compensates it exactly at pace); a stop with the tape level ends
# in silence; it exports only ladspa_descriptor; the README's host lines
# run as written. LV2: lv2info lists the bundle's ports and its latency
# port; lv2apply and ffmpeg's -af lv2 give the library's samples.
#
#   B=build RUN="" tests/cli/hosts.sh
set -u
NAME=hosts
. tests/cli/common.sh
SO="$ROOT/$B/plugins/reparam-ladspa.so"
LIB="$ROOT/$B/libreparam.so"
export LADSPA_PATH="$ROOT/$B/plugins"
sox() { command sox -V1 "$@"; }
cd "$T" || exit 1
if [ ! -e "$SO" ]; then
    bad "no $SO (Debian's ladspa-sdk gives ladspa.h: make check installs it)"
    summary
    exit 1
fi
# the float samples of a file, and two sets compared within TOL
f32() { sox "$1" -t f32 "$2"; }
close() { python3 -c '
import sys, array
a = array.array("f"); a.frombytes(open(sys.argv[1], "rb").read())
b = array.array("f"); b.frombytes(open(sys.argv[2], "rb").read())
w = max((abs(p - q) for p, q in zip(a, b)), default=0.0) if len(a) == len(b) else 1e9
print("%.3g" % w); sys.exit(0 if w <= float(sys.argv[3]) else 1)' "$1" "$2" "$3"; }

if command -v analyseplugin >/dev/null; then
    analyseplugin "$SO" > ap.txt 2>&1 && ok || bad "analyseplugin: $(head -3 ap.txt)"
    for want in 'Plugin Label: "reparam_live_mono"' 'Plugin Label: "reparam_live_stereo"' \
                '"Speed (1 = pace, 0 = stopped, < 0 backwards)" input, control, -4 to 4, default 1' \
                '"latency" output, control' '"Maximum lag (s; on activate)" input, control, 1 to 100, default 10, logarithmic' \
                '"Input R" input, audio'; do
        grep -qF -- "$want" ap.txt && ok || bad "analyseplugin lacks: $want"
    done
else
    bad "analyseplugin is missing (apt-get install ladspa-sdk)"
fi
nm -D --defined-only "$SO" | awk '$2 == "T" { print $3 }' > syms.txt
[ "$(cat syms.txt)" = ladspa_descriptor ] && ok || bad "the plugin exports more than ladspa_descriptor: $(tr '\n' ' ' < syms.txt)"

sox -n -r 48000 -c 1 -b 16 m.wav synth 1.5 sine 440 gain -6
sox -n -r 48000 -c 2 -b 16 s.wav synth 1.5 sine 440 sine 1000 gain -6
f32 m.wav m.f32 && f32 s.wav s.f32
# the ports in order: speed ramp lfo-rate lfo-depth stop stop-time tape kernel max-lag
# (sox wants a value for the latency output port too unless -l)
sox m.wav -e float -b 32 half.wav ladspa reparam-ladspa reparam_live_mono 0.5 0 0 0 0 1 0 0 10 0 &&
    f32 half.wav half.f32 && python3 "$ROOT/tests/cli/live_ref.py" "$LIB" m.f32 ref-half.f32 1 1 0.5 0 &&
    close ref-half.f32 half.f32 1e-6 > d.txt && ok || bad "sox ladspa mono, cubic, 0.5: $(cat d.txt 2>/dev/null) off the library"
sox s.wav -e float -b 32 st.wav ladspa reparam-ladspa reparam_live_stereo 0.8 0 0 0 0 1 0 1 10 0 &&
    f32 st.wav st.f32 && python3 "$ROOT/tests/cli/live_ref.py" "$LIB" s.f32 ref-st.f32 2 2 0.8 0 &&
    close ref-st.f32 st.f32 1e-6 > d.txt && ok || bad "sox ladspa stereo, sinc, 0.8: $(cat d.txt 2>/dev/null) off the library"
# at pace with the latency compensated (-l): the input itself (Keys interpolates)
sox m.wav -e float -b 32 pace.wav ladspa -l reparam-ladspa reparam_live_mono 1 0 0 0 0 1 0 0 10 &&
    f32 pace.wav pace.f32 && close m.f32 pace.f32 0 > d.txt && ok || bad "sox ladspa -l at pace: $(cat d.txt 2>/dev/null) off the input"
# a stop over 0.2 s with the tape level: silence after it
sox m.wav -e float -b 32 stop.wav ladspa reparam-ladspa reparam_live_mono 1 0 0 0 1 0.2 1 0 10 0 &&
    peak=$(sox stop.wav -n trim 0.5 stats 2>&1 | awk '/^Pk lev dB/ { print $4 }') &&
    [ "$peak" = "-inf" ] && ok || bad "a tape stop does not end in silence (peak ${peak:-?} dB)"
# ffmpeg's -af ladspa: the same samples (controls by number: c0 speed, c1 ramp, c7 kernel)
if command -v ffmpeg >/dev/null; then
    ff() { ffmpeg -hide_banner -loglevel error -nostdin -y "$@"; }
    ff -i m.wav -af "ladspa=file=reparam-ladspa:plugin=reparam_live_mono:controls=c0=0.5|c1=0|c7=0" \
        -c:a pcm_f32le ffm.wav && f32 ffm.wav ffm.f32 && close ref-half.f32 ffm.f32 1e-6 > d.txt && ok ||
        bad "ffmpeg -af ladspa mono, cubic, 0.5: $(cat d.txt 2>/dev/null) off the library"
    ff -i s.wav -af "ladspa=file=reparam-ladspa:plugin=reparam_live_stereo:controls=c0=0.8|c1=0|c7=1" \
        -c:a pcm_f32le ffs.wav && f32 ffs.wav ffs.f32 && close ref-st.f32 ffs.f32 1e-6 > d.txt && ok ||
        bad "ffmpeg -af ladspa stereo, sinc, 0.8: $(cat d.txt 2>/dev/null) off the library"
else
    bad "ffmpeg is missing (apt-get install ffmpeg): its -af ladspa is one of the hosts tested"
fi
# LV2: the bundle in $B/lv2, found through LV2_PATH
export LV2_PATH="$ROOT/$B/lv2"
if [ -e "$ROOT/$B/lv2/reparam-live.lv2/reparam-live.so" ] && command -v lv2info >/dev/null; then
    lv2info urn:reparam:live-stereo > li.txt 2>&1 && ok || bad "lv2info: $(head -3 li.txt)"
    for want in "Has latency:       yes, reported by port 9" "Symbol:      speed" \
                "Symbol:      max_lag" "Symbol:      in_r" "Default:     10.000000"; do
        grep -qF -- "$want" li.txt && ok || bad "lv2info lacks: $want"
    done
    nm -D --defined-only "$ROOT/$B/lv2/reparam-live.lv2/reparam-live.so" | awk '$2 == "T" { print $3 }' > syms.txt
    [ "$(cat syms.txt)" = lv2_descriptor ] && ok || bad "the LV2 library exports more than lv2_descriptor"
    # lv2apply writes its input's format: float in, float out
    sox m.wav -e float -b 32 mf.wav && sox s.wav -e float -b 32 sf.wav
    lv2apply -i mf.wav -o lvm.wav -c speed 0.5 -c ramp 0 -c kernel 0 urn:reparam:live-mono &&
        f32 lvm.wav lvm.f32 && close ref-half.f32 lvm.f32 1e-6 > d.txt && ok ||
        bad "lv2apply mono, cubic, 0.5: $(cat d.txt 2>/dev/null) off the library"
    lv2apply -i sf.wav -o lvs.wav -c speed 0.8 -c ramp 0 -c kernel 1 urn:reparam:live-stereo &&
        f32 lvs.wav lvs.f32 && close ref-st.f32 lvs.f32 1e-6 > d.txt && ok ||
        bad "lv2apply stereo, sinc, 0.8: $(cat d.txt 2>/dev/null) off the library"
    if command -v ffmpeg >/dev/null; then
        ff -i m.wav -af 'lv2=p=urn\\:reparam\\:live-mono:c=speed=0.5|ramp=0|kernel=0' \
            -c:a pcm_f32le ffl.wav && f32 ffl.wav ffl.f32 && close ref-half.f32 ffl.f32 1e-6 > d.txt && ok ||
            bad "ffmpeg -af lv2 mono, cubic, 0.5: $(cat d.txt 2>/dev/null) off the library"
    fi
else
    bad "no LV2 bundle in $B/lv2 or no lv2info (Debian's lv2-dev and lilv-utils: make check installs them)"
fi
# the README's host lines, each as it is written there
sox -n -r 48000 -c 2 -b 16 in.wav synth 1 sine 440 sine 660 gain -9
awk '/^<!-- ladspa-recipes -->$/ { on = 1; next } /^<!-- \/ladspa-recipes -->$/ { on = 0 }
     on && !/^```/ && NF' "$ROOT/README.md" > lines
[ "$(wc -l < lines)" -ge 3 ] && ok || bad "README has no ladspa-recipes block"
while IFS= read -r line; do
    if sh -ec "$line" > out.txt 2> err.txt < /dev/null; then ok
    else bad "README host line failed: $line: $(head -c 300 err.txt)"; fi
done < lines
summary

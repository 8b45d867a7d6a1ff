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
# port; lv2apply and ffmpeg's -af lv2 give the library's samples. Both in
# ecasound with the speed automated: no click where the lag is caught up.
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
                '"latency" output, control, default 0' \
                '"Kernel (0 or 1 sinc, 2 sinc-best, 3 cubic; on activate)" input, control, 0 to 3, default 0, integer' \
                '"Maximum lag (s; on activate)" input, control, 1 to 100, default 10, logarithmic' \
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
# latency (kernel 3 is cubic, 0 and 1 sinc; every port has a default, so
# sox takes the leading ones alone)
sox m.wav -e float -b 32 half.wav ladspa reparam-ladspa reparam_live_mono 0.5 0 0 0 0 1 0 3 10 0 &&
    f32 half.wav half.f32 && python3 "$ROOT/tests/cli/live_ref.py" "$LIB" m.f32 ref-half.f32 1 1 0.5 0 &&
    close ref-half.f32 half.f32 1e-6 > d.txt && ok || bad "sox ladspa mono, cubic, 0.5: $(cat d.txt 2>/dev/null) off the library"
sox s.wav -e float -b 32 st.wav ladspa reparam-ladspa reparam_live_stereo 0.8 0 0 0 0 1 0 1 10 0 &&
    f32 st.wav st.f32 && python3 "$ROOT/tests/cli/live_ref.py" "$LIB" s.f32 ref-st.f32 2 2 0.8 0 &&
    close ref-st.f32 st.f32 1e-6 > d.txt && ok || bad "sox ladspa stereo, sinc, 0.8: $(cat d.txt 2>/dev/null) off the library"
# at pace with the latency compensated (-l): the input itself (Keys interpolates)
sox m.wav -e float -b 32 pace.wav ladspa -l reparam-ladspa reparam_live_mono 1 0 0 0 0 1 0 3 10 &&
    f32 pace.wav pace.f32 && close m.f32 pace.f32 0 > d.txt && ok || bad "sox ladspa -l at pace: $(cat d.txt 2>/dev/null) off the input"
# a stop over 0.2 s with the tape level: silence after it
sox m.wav -e float -b 32 stop.wav ladspa reparam-ladspa reparam_live_mono 1 0 0 0 1 0.2 1 3 10 0 &&
    peak=$(sox stop.wav -n trim 0.5 stats 2>&1 | awk '/^Pk lev dB/ { print $4 }') &&
    [ "$peak" = "-inf" ] && ok || bad "a tape stop does not end in silence (peak ${peak:-?} dB)"
# ffmpeg's -af ladspa: the same samples (controls by number: c0 speed, c1 ramp, c7 kernel)
if command -v ffmpeg >/dev/null; then
    ff() { ffmpeg -hide_banner -loglevel error -nostdin -y "$@"; }
    ff -i m.wav -af "ladspa=file=reparam-ladspa:plugin=reparam_live_mono:controls=c0=0.5|c1=0|c7=3" \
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
    lv2apply -i mf.wav -o lvm.wav -c speed 0.5 -c ramp 0 -c kernel 3 urn:reparam:live-mono &&
        f32 lvm.wav lvm.f32 && close ref-half.f32 lvm.f32 1e-6 > d.txt && ok ||
        bad "lv2apply mono, cubic, 0.5: $(cat d.txt 2>/dev/null) off the library"
    lv2apply -i sf.wav -o lvs.wav -c speed 0.8 -c ramp 0 -c kernel 1 urn:reparam:live-stereo &&
        f32 lvs.wav lvs.f32 && close ref-st.f32 lvs.f32 1e-6 > d.txt && ok ||
        bad "lv2apply stereo, sinc, 0.8: $(cat d.txt 2>/dev/null) off the library"
    if command -v ffmpeg >/dev/null; then
        ff -i m.wav -af 'lv2=p=urn\\:reparam\\:live-mono:c=speed=0.5|ramp=0|kernel=3' \
            -c:a pcm_f32le ffl.wav && f32 ffl.wav ffl.f32 && close ref-half.f32 ffl.f32 1e-6 > d.txt && ok ||
            bad "ffmpeg -af lv2 mono, cubic, 0.5: $(cat d.txt 2>/dev/null) off the library"
    fi
else
    bad "no LV2 bundle in $B/lv2 or no lv2info (Debian's lv2-dev and lilv-utils: make check installs them)"
fi
# ecasound automates the speed as a DAW does (-klg: a dip to 0.8 and a
# catch-up at 1.2, held; -kl: 0.5 -> 2 over the clip; the stop toggled on
# and off: a tape stop and restart), through both plugins and every
# kernel: no sample-to-sample step on a 1 kHz tone larger than a clean
# tone's at the fastest speed (0.9.0: 2.9x at the catch-up), no energy
# above the band the input can reach (tests/cli/steps.py); and on
# band-limited noise. Float files: 16 bits' own noise floor would hide it.
if command -v ecasound >/dev/null; then
    sox -n -r 48000 -c 2 -e float -b 32 esine.wav synth 6 sine 1000 gain -6
    sox -n -r 48000 -c 2 -e float -b 32 enoise.wav synth 6 whitenoise sinc -3000 gain -12
    eca() { # plugin kernel input automation...
        pl=$1 k=$2 in=$3
        shift 3
        if [ "$pl" = ladspa ]; then fx="-el:reparam_live_stereo,1,100,0,0,0,0.5,0,$k,10"
        else fx="-elv2:urn:reparam:live-stereo,1,100,0,0,0,0.5,0,$k,10"; fi
        rm -f eca.raw   # ecasound writes a raw file over the old one, not anew
        ecasound -q -i "$in" -f:f32_le,2,48000 -o eca.raw "$fx" "$@" > eca.txt 2>&1 && [ -s eca.raw ]
    }
    for pl in ladspa lv2; do
        for k in 0 2 3; do
            # sinc and sinc-best: the tone's own step to 0.2 %, nothing above
            # its band to 120 dB; cubic (3) is cubic: 3 %, 55 dB
            if [ $k = 3 ]; then f=1.03 lt=-55 ln=-50; else f=1.002 lt=-120 ln=-110; fi
            for case in "dip 1.2 4800 -klg:1,0,2,4,0,0.5,2,0.4,4,0.6,6,0.6" \
                        "ramp 2 8000 -kl:1,0.5,2,6" \
                        "stop 1 4000 -klg:5,0,1,5,0,0,2,0,2.01,1,3.5,1,3.51,0"; do
                set -- $case
                eca $pl $k esine.wav "$4" &&
                    "${PYTHON:-python3}" "$ROOT/tests/cli/steps.py" eca.raw 2 0.5 1000 "$2" $f "$3" $lt > st.txt &&
                    ok || bad "ecasound $pl kernel $k, $1 on a tone: $(cat eca.txt st.txt 2>/dev/null | tr '\n' ' ')"
            done
            eca $pl $k enoise.wav -klg:1,0,2,4,0,0.5,2,0.4,4,0.6,6,0.6 &&
                "${PYTHON:-python3}" "$ROOT/tests/cli/steps.py" eca.raw 2 0 0 1.2 1 6000 $ln > st.txt &&
                ok || bad "ecasound $pl kernel $k, dip on noise: $(cat eca.txt st.txt 2>/dev/null | tr '\n' ' ')"
        done
    done
    # a speed given alone (ecasound fills the other controls with 0): the
    # kernel 0 is sinc, so a 15 kHz tone comes through clean
    sox -n -r 48000 -c 2 -e float -b 32 hf.wav synth 2 sine 15000 gain -6
    rm -f eca.raw   # ecasound writes a raw file over the old one, not anew
    ecasound -q -i hf.wav -f:f32_le,2,48000 -o eca.raw -el:reparam_live_stereo,0.9 > eca.txt 2>&1 &&
        "${PYTHON:-python3}" "$ROOT/tests/cli/steps.py" eca.raw 2 0.5 15000 0.9 1.002 16000 -100 > st.txt &&
        ok || bad "ecasound with the speed alone: $(cat eca.txt st.txt 2>/dev/null | tr '\n' ' ')"
else
    bad "ecasound is missing (apt-get install ecasound): the host that automates the controls"
fi
# Ardour, where it is installed (not by make check: 85 packages), loads
# the LV2 plugin headless and sets its speed. Automating it and exporting
# a session by script are not done here yet: ecasound is the automating
# host above
ARDOUR_LUA=$(command -v ardour8-lua || command -v ardour7-lua || true)
if [ -n "$ARDOUR_LUA" ]; then
    (cd "$T" && LV2_PATH="$ROOT/$B/lv2" timeout 120 "$ARDOUR_LUA" "$ROOT/tests/cli/ardour_load.lua" \
        "$T/ardour-session" > ardour.txt 2>&1)
    grep -qx loaded ardour.txt && grep -qx set ardour.txt && ok ||
        bad "Ardour does not load the LV2 plugin: $(tail -5 ardour.txt | tr '\n' ' ')"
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

#!/bin/sh
# tests/cli/jobs.sh - -j N, one run's output made by N threads
# (cli/jobs_run.c): the same bytes as -j 1 for every kernel and mode
# (output mode with a hold and a reverse), from a file and a pipe, with
# --range, on BVH and in the batch form; its usage errors; a failed write
# leaves nothing behind. make check-tsan runs it under ThreadSanitizer.
#
#   B=build RUN="" tests/cli/jobs.sh
set -u
NAME=jobs
. tests/cli/common.sh
sox() { command sox -V1 "$@"; }
cd "$T" || exit 1
cp "$ROOT/examples/fig3.vel" fig3.vel
printf '0 1\n0.05 1\n0.08 0\n0.1 0\n0.1 -1\n0.15 -1\n0.2 1\n' > rg-out.vel
sox -n -r 48000 -c 2 -e float -b 32 jin.wav synth 1.2 sine 440 sine 1000 gain -3
# every kernel of the library's list (--help's)
JQ=$("$BIN" --help | sed -n '/^Kernels (-q):$/,/^$/p' | awk 'NF && !/^Kernels/ { print $1 }')
[ "$(echo $JQ | wc -w)" -ge 5 ] && ok || bad "--help lists the kernels: $JQ"
JM="source output paper" JN="2 3 8"
[ -n "$RUN" ] && JQ="cubic sinc" JM="source output" JN=2   # valgrind: each path once
for q in $JQ; do
    for m in $JM; do
        vel=rg-out.vel
        [ "$m" = source ] && vel=1.0595
        [ "$m" = paper ] && vel=fig3.vel
        rp -m $m -q $q -v $vel jin.wav -t f32 j1.f32 || bad "-j 1 -m $m -q $q"
        for j in $JN; do
            rp -j $j -m $m -q $q -v $vel jin.wav -t f32 jn.f32 && same j1.f32 jn.f32 "-j $j -m $m -q $q" ||
                bad "-j $j -m $m -q $q"
        done
    done
done
cat jin.wav | rp -j 2 -q sinc -v 1.0595 - -t f32 jp.f32 && rp -q sinc -v 1.0595 jin.wav -t f32 jf.f32 &&
    same jf.f32 jp.f32 "-j 2 from a pipe" || bad "-j 2 from a pipe"
rp -j 3 -q sinc -v 1.0595 --range 10000:40000 jin.wav -t f32 jr.f32 &&
    rp -q sinc -v 1.0595 --range 10000:40000 jin.wav -t f32 jr1.f32 && same jr1.f32 jr.f32 "-j 3 --range" ||
    bad "-j 3 --range"
rp -j 2 -v 0.5 "$ROOT/tests/data/mocap/cmu_131_01.bvh" j2.bvh && rp -v 0.5 "$ROOT/tests/data/mocap/cmu_131_01.bvh" j1.bvh &&
    same j1.bvh j2.bvh "-j 2 on BVH" || bad "-j 2 on BVH"
expect 2 "-j '0' is not a whole number of threads from 1 to 256" -- -j 0 -v 1 jin.wav o.wav
expect 2 "-j 'x' is not a whole number" -- --jobs x -v 1 jin.wav o.wav
# quaternion rotations (BVH's default): each frame's angles are a function
# of the frame, so threads give the same bytes
rp -j 2 -v fig3.vel --rotations quat "$ROOT/tests/data/mocap/cmu_131_01.bvh" jq2.bvh &&
    rp -v fig3.vel --rotations quat "$ROOT/tests/data/mocap/cmu_131_01.bvh" jq1.bvh &&
    same jq1.bvh jq2.bvh "-j 2 --rotations quat on BVH" || bad "-j 2 --rotations quat on BVH"
if [ -w /dev/full ]; then
    expect 1 "" -- -j 2 -v 1.0595 jin.wav -t f32 /dev/full
fi
mkdir -p jdir/out && cp jin.wav jdir/ && rp -j 2 --quiet -q sinc -v 1.0595 -o jdir/out jdir/jin.wav &&
    rp -q sinc -v 1.0595 jin.wav jone.wav && same jone.wav jdir/out/jin.wav "-j 2 -o DIR" || bad "-j 2 -o DIR"
# -o DIR that is not there yet is made; one whose parent is missing is not
rp --quiet -v 1.0595 -o newdir jin.wav && [ -f newdir/jin.wav ] && ok || bad "-o made no new folder"
expect 1 "-o nowhere/deeper: cannot make the folder" -- -v 1 -o nowhere/deeper jin.wav
# the batch form with several clips: the clips side by side (-j 2, -j 3;
# -j 5 over 4 clips gives one clip 1 thread each, -j 8 two), a bad clip
# failing alone, every line of stderr whole, the bytes of -j 1
mkdir -p bat/in bat/o1 bat/on && cp jin.wav bat/in/a.wav &&
    sox -n -r 44100 -c 1 bat/in/b.flac synth 0.7 sine 300 &&
    cp "$ROOT/tests/data/mocap/cmu_131_01.bvh" bat/in/c.bvh && echo garbage > bat/in/d.wav
rp -q sinc -v 0.8 -o bat/o1 bat/in/a.wav bat/in/b.flac bat/in/c.bvh bat/in/d.wav 2>bat/e1
[ $? -eq 1 ] || bad "a batch with a bad clip: exit 1"
for j in 2 3 5 8; do
    rm -f bat/on/*
    rp -j $j -q sinc -v 0.8 -o bat/on bat/in/a.wav bat/in/b.flac bat/in/c.bvh bat/in/d.wav 2>bat/en
    [ $? -eq 1 ] || bad "-j $j batch with a bad clip: exit 1"
    for f in a.wav b.flac c.bvh; do
        same bat/o1/$f bat/on/$f "-j $j -o DIR, clip $f" || bad "-j $j -o DIR, clip $f"
    done
    [ ! -e bat/on/d.wav ] || bad "-j $j batch wrote the bad clip"
    sort bat/e1 > bat/s1 && sort bat/en > bat/sn && cmp -s bat/s1 bat/sn ||
        bad "-j $j batch: its messages are -j 1's, whole lines"
done
# quaternion rotations, clips side by side
rp --quiet --rotations quat -v 0.5 -o bat/o1 bat/in/c.bvh && cp bat/in/c.bvh bat/in/e.bvh &&
    rp -j 2 --quiet --rotations quat -v 0.5 -o bat/on bat/in/c.bvh bat/in/e.bvh &&
    same bat/o1/c.bvh bat/on/c.bvh "-j 2 --rotations quat -o DIR" &&
    same bat/o1/c.bvh bat/on/e.bvh "-j 2 --rotations quat -o DIR, second clip" ||
    bad "-j 2 --rotations quat -o DIR"
# many short clips side by side: the threads claim and free the temporary
# files' slots (cli/outfile.c) over and over, so ThreadSanitizer sees
# any access to them outside the lock
small="$ROOT/tests/data/mocap/good/channels.bvh"
mkdir -p many/in many/o1 many/on && rp --quiet -v 0.5 -o many/o1 "$small" &&
    for i in $(seq 1 100); do cp "$small" many/in/c$i.bvh; done &&
    rp -j 2 --quiet -v 0.5 -o many/on many/in/*.bvh || bad "-j 2 over 100 short clips"
n=0
for i in $(seq 1 100); do cmp -s many/o1/channels.bvh many/on/c$i.bvh || n=$((n + 1)); done
[ $n -eq 0 ] && ok || bad "-j 2 over 100 short clips: $n differ from -j 1's"
no_temp . "-j runs"
summary

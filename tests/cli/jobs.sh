#!/bin/sh
# tests/cli/jobs.sh - -j N, one run's output made by N threads
# (src/cli/jobs_run.c): the same bytes as -j 1 for every kernel and mode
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
JQ="linear cubic lanczos3 sinc sinc-best" JM="source output paper" JN="2 3 8"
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
expect 2 "-j with --rotations quat" -- -j 2 --rotations quat -v 1 jin.wav o.wav
if [ -w /dev/full ]; then
    expect 1 "" -- -j 2 -v 1.0595 jin.wav -t f32 /dev/full
fi
mkdir -p jdir/out && cp jin.wav jdir/ && rp -j 2 --quiet -q sinc -v 1.0595 -o jdir/out jdir/jin.wav &&
    rp -q sinc -v 1.0595 jin.wav jone.wav && same jone.wav jdir/out/jin.wav "-j 2 -o DIR" || bad "-j 2 -o DIR"
no_temp . "-j runs"
summary

#!/bin/sh
# tests/toy_kernel.sh - CONTRIBUTING.md's "A new kernel", followed to the
# letter in a scratch copy of the tree: its toy kernel file (extracted from
# the recipe itself), its line in lib/kernel/kernel_list.c, its value in
# include/reparam.h, and nothing else. Then the kernel suites, the command
# line's -q and --help, the offline plugin and Python must take it: the
# recipe cannot go stale without this test failing.
NAME=toy
. tests/cli/common.sh
TREE="$T/tree"
mkdir -p "$TREE"
# the tree as committed (or as it stands, outside a git checkout)
if git -C "$ROOT" rev-parse --git-dir > /dev/null 2>&1; then
    (cd "$ROOT" && git ls-files -z | xargs -0 cp --parents -t "$TREE") || bad "copy the tree"
else
    (cd "$ROOT" && tar cf - --exclude='./build*' .) | (cd "$TREE" && tar xf -) || bad "copy the tree"
fi
cd "$TREE" || exit 1
# step 1: the file, from the recipe
tests/embed_example.sh extract CONTRIBUTING.md lib/kernel/kernel_welch.c toy-kernel && ok \
    || bad "CONTRIBUTING.md has no toy-kernel block"
# step 2: its extern beside the others, its entry at the end of kernels[]
awk '/^static const kernel_desc \*const kernels\[\] = \{$/ {
         print "extern const kernel_desc rpi_kernel_welch;"; table = 1 }
     table && /^};$/ { print "    &rpi_kernel_welch,"; table = 0 }
     { print }' lib/kernel/kernel_list.c > list.c && mv list.c lib/kernel/kernel_list.c
grep -q '&rpi_kernel_welch,' lib/kernel/kernel_list.c && ok || bad "kernel_list.c: no kernels[] table"
# step 3: the next value of rp_kernel
next=$(sed -n 's/^ *RP_KERNEL_[A-Z0-9_]* = \([0-9][0-9]*\),.*/\1/p' include/reparam.h | sort -n | tail -1)
awk -v v=$((next + 1)) '/^} rp_kernel;$/ { print "    RP_KERNEL_WELCH = " v "," } { print }' \
    include/reparam.h > reparam.h && mv reparam.h include/reparam.h
grep -q "RP_KERNEL_WELCH = $((next + 1))," include/reparam.h && ok || bad "reparam.h: no rp_kernel"
# the build, and the suites that loop over every kernel
SUITES="kernel stream ends output"
if make -s -j2 B=build lib cli plugin $(for s in $SUITES; do echo build/tests/check_$s; done) \
        > build.log 2>&1; then ok; else bad "the tree with the toy does not build: $(tail -5 build.log)"; fi
for s in $SUITES; do
    build/tests/check_$s > "$s.log" 2>&1 && ok || bad "check_$s over the toy: $(grep -m3 ':F:\|:E:' "$s.log")"
done
# the command line: listed, taken by -q, through the stream and the renderer
R=build/reparam
"$R" --help | grep -q '^  welch  *Welch' && ok || bad "--help does not list the toy"
sox -R -n -r 8000 -c 2 in.wav synth 0.5 sine 440 2>/dev/null
"$R" --quiet -q welch -v 0.7 in.wav o1.wav && [ -s o1.wav ] && ok || bad "-q welch"
printf '0 1\n0.1 1\n0.1 -1\n0.2 -1\n0.2 2\n' > turn.vel
"$R" --quiet -q welch -m output -v turn.vel in.wav o2.wav && [ -s o2.wav ] && ok \
    || bad "-q welch in output mode (the renderer)"
"$R" --quiet --plugin build/plugins/reparam.so -P quality=welch -v 0.7 in.wav o3.wav && ok \
    || bad "the plugin's quality=welch"
cmp -s o1.wav o3.wav && ok || bad "the plugin's welch is not the built-in's"
REPARAM_LIB=build/libreparam.so PYTHONPATH=python ${PYTHON:-python3} -c '
import reparam, numpy as np
assert "welch" in [n for n, _ in reparam.kernels()]
assert len(reparam.retime(np.zeros(100), 100, 0.5, kernel="welch")) == 200' && ok \
    || bad "Python: reparam.kernels() or kernel=welch"
summary

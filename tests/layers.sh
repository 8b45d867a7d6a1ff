#!/bin/sh
# tests/layers.sh - the layers of doc/DESIGN.md's module map, held against
# the objects themselves: what each part's objects take from another part
# (their undefined symbols that the other defines).
#   - the command line and the plugins take from the library only its
#     public API, rp_* of include/reparam.h (the build gives them include/
#     and their own folder alone: this checks the link too);
#   - a kernel takes nothing from the map or the stream; the map nothing
#     from the kernels or the stream (the stream is above both); the
#     channels (lib/chan) nothing from any of them, nor the BVH clips
#     (lib/bvh), which take lib/chan's public rp_channels_* alone.
NAME=layers
. tests/cli/common.sh
OBJ="$ROOT/$B/obj"
defined() { nm --defined-only "$@" 2>/dev/null | awk '$2 ~ /^[TDBR]$/ { print $3 }' | sort -u; }
undefined() { nm -u "$@" 2>/dev/null | awk '{ print $NF }' | sort -u; }
# the plugins' own objects (their .so carries the library inside)
for f in "$ROOT"/plugins/*.c; do
    cc -std=c99 -I"$ROOT/include" -I"$ROOT/plugins" -fPIC -c "$f" -o "$T/plugin_$(basename "$f" .c).o" \
        2>/dev/null || echo "layers: $f needs headers this machine lacks: not checked"
done
defined $(find "$OBJ/lib" -name '*.o') > "$T/lib.txt"
[ -s "$T/lib.txt" ] && ok || bad "no library objects in $OBJ/lib"
for part in cli plugins; do
    if [ $part = cli ]; then objs=$(find "$OBJ/cli" -name '*.o'); else objs=$(ls "$T"/plugin_*.o 2>/dev/null); fi
    [ -n "$objs" ] || { bad "no objects of $part"; continue; }
    undefined $objs | comm -12 - "$T/lib.txt" | grep -v '^rp_' > "$T/taken.txt"
    [ -s "$T/taken.txt" ] && bad "$part takes from lib/ more than its public API: $(tr '\n' ' ' < "$T/taken.txt")" || ok
done
for pair in kernel:map kernel:stream map:kernel map:stream chan:map chan:kernel chan:stream \
            bvh:map bvh:kernel bvh:stream; do
    a=${pair%%:*} b=${pair#*:}
    defined $(find "$OBJ/lib/$b" -name '*.o') > "$T/b.txt"
    undefined $(find "$OBJ/lib/$a" -name '*.o') | comm -12 - "$T/b.txt" > "$T/taken.txt"
    [ -s "$T/taken.txt" ] && bad "lib/$a takes from lib/$b: $(tr '\n' ' ' < "$T/taken.txt")" || ok
done
summary

#!/bin/sh
# embed_example.sh - keep the docs' embedding examples honest.
#   embed_example.sh extract FILE OUT.c [TAG]   the C program in FILE
#   embed_example.sh verify FILE RUN.out [TAG]  its printed output must match
# The program sits in a ```c fence between <!-- TAG:program --> and
# <!-- /TAG:program -->, the output it prints in a fence between
# <!-- TAG:output --> and <!-- /TAG:output -->; TAG is embed (the
# README's) unless given (embed-stream: doc/guide.md's stream).
set -eu
KIND=${4:-embed}
block() { # FILE TAG: the lines inside the fence of that block (TAG may carry a prefix: embed-stream)
    awk -v tag="$2" -v kind="$KIND" '
        $0 == "<!-- " kind ":" tag " -->" { on = 1; next }
        $0 == "<!-- /" kind ":" tag " -->" { on = 0; next }
        on && /^```/ { fence = !fence; next }
        on && fence { print }' "$1"
}
case "${1:-}" in
extract)
    block "$2" program > "$3"
    [ -s "$3" ] || { echo "$0: no $KIND:program block in $2" >&2; exit 1; } ;;
verify)
    expected=$(block "$2" output)
    [ -n "$expected" ] || { echo "$0: no $KIND:output block in $2" >&2; exit 1; }
    if [ "$expected" != "$(cat "$3")" ]; then
        echo "$0: the example's output differs from $2:" >&2
        block "$2" output | diff - "$3" >&2 || true
        exit 1
    fi ;;
*)
    echo "usage: $0 extract FILE OUT.c [TAG] | verify FILE RUN.out [TAG]" >&2; exit 2 ;;
esac

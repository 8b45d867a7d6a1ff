#!/bin/sh
# embed_example.sh - keep the README's embedding example honest.
#   embed_example.sh extract README.md OUT.c   the C program of the README
#   embed_example.sh verify README.md RUN.out  its printed output must match
# The program sits in a ```c fence between <!-- embed:program --> and
# <!-- /embed:program -->, the output it prints in a fence between
# <!-- embed:output --> and <!-- /embed:output -->.
set -eu
block() { # README TAG: the lines inside the fence of that block
    awk -v tag="$2" '
        $0 == "<!-- embed:" tag " -->" { on = 1; next }
        $0 == "<!-- /embed:" tag " -->" { on = 0; next }
        on && /^```/ { fence = !fence; next }
        on && fence { print }' "$1"
}
case "${1:-}" in
extract)
    block "$2" program > "$3"
    [ -s "$3" ] || { echo "$0: no embed:program block in $2" >&2; exit 1; } ;;
verify)
    expected=$(block "$2" output)
    [ -n "$expected" ] || { echo "$0: no embed:output block in $2" >&2; exit 1; }
    if [ "$expected" != "$(cat "$3")" ]; then
        echo "$0: the example's output differs from $2:" >&2
        block "$2" output | diff - "$3" >&2 || true
        exit 1
    fi ;;
*)
    echo "usage: $0 extract README OUT.c | verify README RUN.out" >&2; exit 2 ;;
esac

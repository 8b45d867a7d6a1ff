#!/bin/sh
# tests/limit.sh SECONDS NAME COMMAND...: run a test under a time limit.
# A test that is still running after SECONDS is stopped (its whole process
# group: reparam and the tools it drives too) and fails with a message that
# says so, rather than holding CI until someone kills it by hand.
secs=$1
name=$2
shift 2
timeout -k 10 "$secs" "$@"
st=$?
if [ "$st" -eq 124 ] || [ "$st" -eq 137 ]; then
    echo "FAIL: $name: still running after $secs s (the time limit): stopped"
    st=1
fi
exit "$st"

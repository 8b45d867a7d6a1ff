# tests/cli/common.sh - what every tests/cli/*.sh starts with; sourced
# from the repository's root with NAME set (the temporary directory's):
#   B      the build directory (build, build-asan, build-valgrind)
#   RUN    a wrapper for reparam (valgrind under make check-valgrind)
#   ROOT   the repository, BIN the reparam under test, T a fresh temporary
#          directory removed at the end
#   rp ARGS         reparam under RUN
#   ok, bad TEXT    count a check (bad says what failed)
#   same A B WHAT   A and B have the same bytes
#   expect CODE MSG -- ARGS   reparam ARGS exits CODE with MSG in stderr
#   no_temp DIR WHAT          no temporary file of ours left in DIR
#   summary         "NAME: N passed, M failed", and the exit status
B=${B:-build}
RUN=${RUN:-}
ROOT=$(pwd)
BIN="$ROOT/$B/reparam"
T=$(mktemp -d "${TMPDIR:-/tmp}/reparam-$NAME.XXXXXX")
trap 'chmod -R u+w "$T" 2>/dev/null; rm -rf "$T"' EXIT
pass=0
fail=0
rp() { $RUN "$BIN" "$@"; }
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
same() { if cmp -s "$1" "$2"; then ok; else bad "$3: $1 and $2 differ"; fi; }
summary() {
    echo "$NAME: $pass passed, $fail failed"
    [ "$fail" = 0 ]
}
# expect CODE 'stderr substring' -- args...: run reparam, check both
expect() {
    code=$1 msg=$2
    shift 3
    rp "$@" > "$T/out.txt" 2> "$T/err.txt"
    got=$?
    if [ "$got" -ne "$code" ]; then
        bad "reparam $* -> exit $got, expected $code: $(head -c 300 "$T/err.txt")"
    elif [ -n "$msg" ] && ! grep -qF -- "$msg" "$T/err.txt"; then
        bad "reparam $* -> stderr lacks '$msg': $(head -c 300 "$T/err.txt")"
    else
        ok
    fi
}

no_temp() { # no temporary file left in a directory
    if ls -a "$1" | grep -q 'reparam-'; then bad "$2: a temporary file was left"; else ok; fi
}

# wait_for WHAT CMD...: until CMD succeeds, for another process to be
# ready (a file it makes, a line it writes), polling, never longer than
# WAIT_LIMIT seconds (60): then a FAIL naming WHAT and false. A test waits
# for the thing itself, not for a sleep that a busy machine outlasts.
wait_for() {
    what=$1
    shift
    deadline=$(( $(date +%s) + ${WAIT_LIMIT:-60} ))
    until "$@"; do
        if [ "$(date +%s)" -ge "$deadline" ]; then
            bad "waited ${WAIT_LIMIT:-60} s for $what"
            return 1
        fi
        sleep 0.05 # one poll; the deadline above is the time limit
    done
}

# bench/common.sh - what the whole-process benchmarks share (sourced by
# bench/jobs.sh and bench/peers.sh, with T a temporary directory):
# best CMD... runs CMD five times and prints "wall cpu" of the run with the
# least CPU time, in seconds to the microsecond (cpu: user + sys of the
# process and its children, from getrusage: GNU time rounds to 10 ms, as
# long as a whole run of 60 s of audio takes now).
best() {
    python3 - "$@" <<'PY' || { echo "failed: $*" >&2; exit 1; }
import resource, subprocess, sys, time
best = None
for _ in range(5):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        sys.exit(1)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if best is None or cpu < best[1]:
        best = (wall, cpu)
print("%.4f %.4f" % best)
PY
}

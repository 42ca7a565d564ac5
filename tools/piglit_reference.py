#!/usr/bin/env python3
"""Run piglit's own shader_runner over .shader_test files, the reference for `tessera run`.

Runs `shader_runner FILE -auto -fbo` (one process per test, as piglit does) on Mesa's
llvmpipe through EGL's surfaceless platform, `--jobs` tests at a time, and records each
test's status (pass, fail, skip, warn, crash, timeout) with its wall time.

    tools/piglit_reference.py [--piglit DIR] [--jobs 2] [--out results.csv] SET...

A SET is a directory relative to the piglit directory (default: the Debian package's
/usr/lib/x86_64-linux-gnu/piglit), e.g. `tests/spec/glsl-1.10`. The output CSV has one
`path,status,seconds` line per test (paths relative to the piglit directory, sorted); the
summary printed at the end gives the counts per set and the total wall time. The list of
tests llvmpipe passes is `grep ',pass,' results.csv`.
"""

import argparse
import concurrent.futures
import os
import re
import subprocess
import sys
import time

DEFAULT_PIGLIT = "/usr/lib/x86_64-linux-gnu/piglit"
RESULT_RE = re.compile(r'PIGLIT: \{"result": "([a-z-]+)" \}')


def run_one(runner, path, timeout):
    env = dict(os.environ, PIGLIT_PLATFORM="surfaceless_egl")
    start = time.monotonic()
    try:
        proc = subprocess.run([runner, path, "-auto", "-fbo"], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        return "timeout", time.monotonic() - start
    seconds = time.monotonic() - start
    out = proc.stdout.decode("utf-8", "replace")
    found = RESULT_RE.findall(out)
    if proc.returncode < 0:
        return "crash", seconds
    if not found:
        # piglit's framework calls a test without a result line that exited a crash.
        return "crash", seconds
    status = found[-1]
    # piglit reports a failing test with exit status 1; any other non-zero status with a
    # result line means the process died after reporting.
    if proc.returncode not in (0, 1):
        return "crash", seconds
    return status, seconds


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--piglit", default=DEFAULT_PIGLIT)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--out", default="llvmpipe-results.csv")
    ap.add_argument("sets", nargs="+")
    args = ap.parse_args()

    runner = os.path.join(args.piglit, "bin", "shader_runner")
    files = []
    for s in args.sets:
        root = os.path.join(args.piglit, s)
        for dirpath, _, names in os.walk(root):
            for n in names:
                if n.endswith(".shader_test"):
                    files.append(os.path.relpath(os.path.join(dirpath, n), args.piglit))
    files.sort()

    start = time.monotonic()
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futs = {pool.submit(run_one, runner, os.path.join(args.piglit, f), args.timeout): f
                for f in files}
        for fut in concurrent.futures.as_completed(futs):
            results[futs[fut]] = fut.result()
    wall = time.monotonic() - start

    with open(args.out, "w") as out:
        for f in files:
            status, seconds = results[f]
            out.write("{},{},{:.3f}\n".format(f, status, seconds))

    for s in args.sets:
        counts = {}
        prefix = s.rstrip("/") + "/"
        for f in files:
            if f.startswith(prefix):
                st = results[f][0]
                counts[st] = counts.get(st, 0) + 1
        total = sum(counts.values())
        print("{}: {} files: {}".format(
            s, total, ", ".join("{} {}".format(k, v) for k, v in sorted(counts.items()))))
    print("{} tests, {} jobs, wall time {:.1f} s".format(len(files), args.jobs, wall))
    return 0


if __name__ == "__main__":
    sys.exit(main())

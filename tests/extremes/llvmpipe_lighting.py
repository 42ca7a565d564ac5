#!/usr/bin/env python3
"""Compares the lighting cases of tests/extremes.rs with Mesa's llvmpipe (manual, not a test).

Builds and runs llvmpipe_lighting.c (the same points and GL state on llvmpipe), reads
Tessera's pixels from a dump of the Rust tests, and prints per case and shading path how
many points differ and by how much (in 1/255 steps), with the differing points.

    TESSERA_EXTREMES_DUMP=1 cargo test --release -p tessera --test extremes -- \\
        --nocapture --test-threads 1 > /tmp/dump.txt
    tests/extremes/llvmpipe_lighting.py /tmp/dump.txt [precise|fast]
"""

import collections
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def llvmpipe_lines():
    exe = os.path.join(tempfile.mkdtemp(), "llvmpipe_lighting")
    subprocess.run(["cc", "-O1", "-o", exe, os.path.join(HERE, "llvmpipe_lighting.c"),
                    "-lEGL", "-lOpenGL", "-lm"], check=True)
    env = dict(os.environ, EGL_PLATFORM="surfaceless")
    out = subprocess.run([exe, os.path.join(REPO, "shaders/tutorial")], env=env, check=True,
                         stdout=subprocess.PIPE).stdout.decode()
    return out.splitlines()


def parse(lines):
    px = {}
    for line in lines:
        case, path, xy, rgba = line.split("|")
        px[(case, path, xy)] = [int(v) for v in rgba.split()]
    return px


def main():
    dump, prec = sys.argv[1], (sys.argv[2] if len(sys.argv) > 2 else "precise")
    # The test harness may print "test name ... " before a test's first line.
    tag = "DUMP %s|" % prec
    ours = parse(l[l.index(tag) + len(tag):].rstrip("\n") for l in open(dump) if tag in l)
    theirs = parse(llvmpipe_lines())
    per_case = collections.OrderedDict()
    for key, mesa in theirs.items():
        if key not in ours:
            continue
        d = max(abs(a - b) for a, b in zip(ours[key], mesa))
        per_case.setdefault(key[:2], []).append((d, key[2], ours[key], mesa))
    for (case, path), rows in per_case.items():
        worst = max(r[0] for r in rows)
        differ = [r for r in rows if r[0] > 1]
        print("%-40s %-10s max %3d/255, %d of %d points differ by more than 1/255"
              % (case, path, worst, len(differ), len(rows)))
        for d, xy, a, b in differ:
            print("    (%s): tessera %s llvmpipe %s" % (xy, a, b))


if __name__ == "__main__":
    main()

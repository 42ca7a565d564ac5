#!/usr/bin/env python3
"""The C-ABI benchmarks of libOSMesa, side by side: Mesa's libOSMesa.so.8 (llvmpipe) and
Tessera's, each C program of osmesa/benches/c built once against Mesa's headers and run
against both libraries (ours first on LD_LIBRARY_PATH, as for the tests in osmesa/tests).

    python3 osmesa/benches/run.py [--quick] [--only PART]... [--json FILE]

- immediate: ns per call of glColor4f/glNormal3f/glVertex3f, 1M vertices (3M calls) in
  glBegin/glEnd batches, median of 5 rounds; the calls alone and with glEnd + glFinish;
- scenes: frame time of the 16 tutorial scenes at 1920x1080 (median and minimum of N frames
  after a warm-up frame), and the largest pixel difference between the two libraries' last
  frames, so a fast wrong picture shows;
- first frame: context creation + compile + upload + first draw + glFinish at 512x512, one
  fresh process per scene and library, alternating, median of the rounds (Mesa's on-disk
  shader cache disabled, so both compile cold), with the ratio per scene and its geomean;
  the program's own work before its first GL call (shader files, torus, texture images) is
  done before the clock starts;
- the C ABI against the Rust API: the same scenes drawn by `tessera render` (the Rust API,
  `scenes/tutorial/*.toml`) at the same size and frame count, run alternately with the C
  runs, so that the cost of the binding shows as a ratio.

Both libraries use every core: llvmpipe's LP_NUM_THREADS defaults to the core count, as does
our rayon pool. Numbers on a shared machine are noisy; the runner says how many cores it saw.
Needs cc, Mesa's libosmesa6-dev, and our library (built here with cargo if missing).
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
SHADERS = ROOT / "shaders" / "tutorial"
MESA_LIB = Path("/usr/lib/x86_64-linux-gnu/libOSMesa.so.8")
PARTS = ["immediate", "scenes", "rust_api", "first_frame"]
SCENES = [
    "hello", "color", "flatten", "wave", "toon1", "toon2", "toon3", "dirlight1", "dirlight2",
    "dirlight_pixel", "pointlight_pixel", "spotlight_pixel", "texture_simple",
    "texture_modulate", "multitex_add", "multitex_glow",
]


def fail(msg):
    sys.exit("osmesa bench: " + msg)


def our_library():
    lib = ROOT / "target" / "release" / "libOSMesa.so"
    if not lib.exists():
        subprocess.run(["cargo", "build", "--release", "-p", "tessera-osmesa"], cwd=ROOT, check=True)
    return lib


def compile_all(work):
    if not Path("/usr/include/GL/osmesa.h").exists() or not MESA_LIB.exists():
        fail("Mesa's OSMesa is missing: apt-get install libosmesa6 libosmesa6-dev")
    bins = {}
    for name in ["immediate", "scenes", "first_frame"]:
        out = work / "bin" / name
        out.parent.mkdir(parents=True, exist_ok=True)
        subprocess.run(
            ["cc", "-O2", "-std=c99", "-D_POSIX_C_SOURCE=200809L", "-Wall", "-Wno-unused-function",
             str(HERE / "c" / (name + ".c")), "-o", str(out), "-lOSMesa", "-lm"],
            check=True,
        )
        bins[name] = out
    return bins


def lib_dir(work, ours):
    d = work / "lib"
    d.mkdir(parents=True, exist_ok=True)
    for name in ["libOSMesa.so.8", "libOSMesa.so"]:
        link = d / name
        if link.is_symlink() or link.exists():
            link.unlink()
        link.symlink_to(ours)
    return d


def run(binary, args, lib, ours_dir, expect_lib):
    """Runs `binary OUT_DIR args...` (OUT_DIR a new directory under target/osmesa-bench/runs);
    returns (its stdout lines split into words, OUT_DIR)."""
    env = dict(os.environ)
    env.pop("LD_LIBRARY_PATH", None)
    env["MESA_SHADER_CACHE_DISABLE"] = "true"
    if lib == "ours":
        env["LD_LIBRARY_PATH"] = str(ours_dir)
    runs = ROOT / "target" / "osmesa-bench" / "runs"
    runs.mkdir(parents=True, exist_ok=True)
    out = Path(tempfile.mkdtemp(prefix="%s-%s-" % (binary.name, lib), dir=runs))
    p = subprocess.run([str(binary), str(out)] + [str(a) for a in args], env=env,
                       capture_output=True, text=True)
    if p.returncode != 0:
        fail("%s %s against %s: exit %d\n%s" % (binary.name, args, lib, p.returncode, p.stderr))
    loaded = (out / "library.txt").read_text().strip()
    if Path(loaded).resolve() != expect_lib.resolve():
        fail("the %s run loaded %s, not %s" % (lib, loaded, expect_lib))
    rows = [line.split() for line in p.stdout.splitlines() if line.strip()]
    return rows, out


def read_pam(path):
    data = path.read_bytes()
    at = data.index(b"ENDHDR\n")
    fields = dict(l.split(" ", 1) for l in data[:at].decode().splitlines()[1:] if " " in l)
    return int(fields["WIDTH"]), int(fields["HEIGHT"]), data[at + 7:]


def image_difference(a, b):
    """(largest channel difference, pixels differing by more than 2/255)."""
    _, _, x = read_pam(a)
    _, _, y = read_pam(b)
    largest, beyond = 0, 0
    for i in range(0, min(len(x), len(y)), 4):
        d = max(abs(x[i + k] - y[i + k]) for k in range(4))
        largest = max(largest, d)
        beyond += d > 2
    return largest, beyond


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="3 scenes, 2 frames, 2 rounds")
    ap.add_argument("--json", type=Path, help="also write the results here")
    ap.add_argument("--only", action="append", choices=PARTS,
                    help="run only this part (repeatable); default: all")
    opts = ap.parse_args()
    work = ROOT / "target" / "osmesa-bench"
    shutil.rmtree(work / "runs", ignore_errors=True)
    ours = our_library()
    bins = compile_all(work)
    ours_dir = lib_dir(work, ours)
    libs = {"mesa": MESA_LIB, "ours": ours}
    scenes = ["hello", "toon3", "multitex_glow"] if opts.quick else SCENES
    frames = 2 if opts.quick else 5
    rounds = 2 if opts.quick else 5
    results = {"cores": os.cpu_count(), "immediate": {}, "scenes": {}, "first_frame": {},
               "rust_api": {}}
    parts = set(opts.only or PARTS)

    for lib, path in libs.items() if "immediate" in parts else []:
        rows, _ = run(bins["immediate"], [rounds], lib, ours_dir, path)
        results["immediate"][lib] = {r[0]: float(r[1]) for r in rows}

    outs = {}
    for lib, path in libs.items() if "scenes" in parts else []:
        rows, out = run(bins["scenes"], [SHADERS, 1920, 1080, frames] + scenes, lib, ours_dir, path)
        outs[lib] = out
        for r in rows:
            if r[0] == "frame_ms":
                results["scenes"].setdefault(r[1], {})[lib] = {"median": r[2], "min": r[3]}
    for name in scenes if outs else []:
        a, b = outs["mesa"] / (name + ".pam"), outs["ours"] / (name + ".pam")
        if a.exists() and b.exists():
            results["scenes"][name]["difference"] = image_difference(a, b)

    tessera = ROOT / "target" / "release" / "tessera"
    if "rust_api" in parts and not tessera.exists():
        subprocess.run(["cargo", "build", "--release", "--bin", "tessera"], cwd=ROOT, check=True)
    for name in scenes if "rust_api" in parts else []:
        c_abi, rust = [], []
        for _ in range(rounds):
            rows, _ = run(bins["scenes"], [SHADERS, 1920, 1080, frames, name], "ours", ours_dir, ours)
            c_abi += [float(r[2]) for r in rows if r[0] == "frame_ms"]
            p = subprocess.run(
                [str(tessera), "render", str(ROOT / "scenes" / "tutorial" / (name + ".toml")),
                 "--size", "1920x1080", "--frames", str(frames),
                 "-o", str(work / "runs" / (name + "-rust.png"))],
                capture_output=True, text=True, check=True)
            for line in (p.stdout + p.stderr).splitlines():
                if "frames: median" in line:
                    rust.append(float(line.split("median")[1].split()[0]))
        if c_abi and rust:
            c_abi.sort()
            rust.sort()
            results["rust_api"][name] = {"c_abi": c_abi[len(c_abi) // 2], "rust": rust[len(rust) // 2]}

    samples = {}
    for _ in range(rounds if "first_frame" in parts else 0):
        for name in scenes:
            for lib, path in libs.items():
                rows, _ = run(bins["first_frame"], [SHADERS, name, 512, 512], lib, ours_dir, path)
                for r in rows:
                    if r[0] == "first_frame_ms":
                        samples.setdefault(name, {}).setdefault(lib, []).append(float(r[2]))
    for name, by_lib in samples.items():
        for lib, v in by_lib.items():
            v.sort()
            results["first_frame"].setdefault(name, {})[lib] = v[len(v) // 2]

    print("## libOSMesa through the C ABI: Mesa 22.3 (llvmpipe) and Tessera (%d cores seen;"
          " a shared machine, so the numbers are noisy)\n" % results["cores"])
    if results["immediate"]:
        print("| immediate mode, ns per call | Mesa | Tessera |\n|---|---|---|")
        for key, label in [("calls_ns_per_call", "glColor4f/glNormal3f/glVertex3f"),
                           ("total_ns_per_call", "with glEnd + glFinish")]:
            print("| %s | %.1f | %.1f |" % (label, results["immediate"]["mesa"][key],
                                            results["immediate"]["ours"][key]))
    if results["scenes"]:
        print("\n| scene at 1920x1080, ms per frame (median / min of %d) | Mesa | Tessera |"
              " largest difference, pixels > 2/255 |\n|---|---|---|---|" % frames)
    for name in scenes if results["scenes"] else []:
        s = results["scenes"].get(name, {})
        cell = lambda lib: "%s / %s" % (s[lib]["median"], s[lib]["min"]) if lib in s else "-"
        diff = s.get("difference")
        print("| %s | %s | %s | %s |" % (name, cell("mesa"), cell("ours"),
                                         "%d/255, %d" % tuple(diff) if diff else "-"))
    if results["first_frame"]:
        print("\n| first frame at 512x512, ms (create + compile + draw + glFinish), median of %d"
              " | Mesa | Tessera | Mesa / Tessera |\n|---|---|---|---|" % rounds)
    speedups = []
    for name in scenes if results["first_frame"] else []:
        f = results["first_frame"].get(name, {})
        m, o = f.get("mesa", float("nan")), f.get("ours", float("nan"))
        speedups.append(m / o)
        print("| %s | %.1f | %.1f | %.2fx |" % (name, m, o, speedups[-1]))
    if speedups:
        g = 1.0
        for x in speedups:
            g *= x
        print("| geomean | | | %.2fx |" % g ** (1 / len(speedups)))
    if results["rust_api"]:
        print("\n| scene at 1920x1080, ms per frame (median of %d rounds) | C ABI | Rust API |"
              " ratio |\n|---|---|---|---|" % rounds)
    ratios = []
    for name in scenes:
        r = results["rust_api"].get(name)
        if r:
            ratios.append(r["c_abi"] / r["rust"])
            print("| %s | %.1f | %.1f | %.3f |" % (name, r["c_abi"], r["rust"], ratios[-1]))
    if ratios:
        g = 1.0
        for x in ratios:
            g *= x
        print("| geomean | | | %.3f |" % g ** (1 / len(ratios)))
    if opts.json:
        opts.json.write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()

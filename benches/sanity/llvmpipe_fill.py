#!/usr/bin/env python3
"""Sanity check of the comparison harness's llvmpipe fill figure, without the harness.

Draws the fill case (`fill_spotlight_quad`: the tutorial's spot-light-per-pixel fragment
shader, unchanged, over a 24x24-quad grid filling a 1920x1080 framebuffer, depth test on, a
clear per frame) with piglit's own `shader_runner` on llvmpipe, and times 1 and 101 frames
per process: the difference / 100 is one frame, free of process start-up and shader compile.
shader_runner cannot set GL light state, so the vertex stage computes the same varyings from
the scene's light as constants; the fragment stage reads GL's default light 0 (cutoff 180, so
every pixel takes the full spot-light path, the costliest case).

    python3 benches/sanity/llvmpipe_fill.py [--runs 5] [--sync]

Needs `apt-get install -y piglit libgl1-mesa-dri libegl-mesa0`.
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SHADER_RUNNER = "/usr/lib/x86_64-linux-gnu/piglit/bin/shader_runner"
REPO = Path(__file__).resolve().parents[2]
W, H, GRID = 1920, 1080, 24

VERTEX = """attribute vec2 pos;
varying vec4 diffuse,ambientGlobal,ambient;
varying vec3 normal,lightDir,halfVector;
varying float dist;
void main()
{
	vec4 ecPos = vec4(pos * 1.6568542, -4.0, 1.0);
	normal = vec3(0.0, 0.0, 1.0);
	vec3 aux = vec3(vec4(0.0, 1.0, 3.0, 1.0) - ecPos);
	lightDir = normalize(aux);
	dist = length(aux);
	halfVector = normalize(normalize(vec3(0.0, 1.0, 3.0)) + vec3(0.0, 0.0, 1.0));
	diffuse = vec4(0.8, 0.8, 0.8, 1.0);
	ambient = vec4(0.06, 0.06, 0.06, 1.0);
	ambientGlobal = vec4(0.04, 0.04, 0.04, 1.0);
	gl_Position = vec4(pos, 0.0, 1.0);
}
"""


def shader_test(frames: int, sync: bool) -> str:
    frag = (REPO / "shaders/tutorial/spotlight_pixel.frag").read_text()
    rows = []
    for j in range(GRID):
        for i in range(GRID):
            x0, x1 = -1 + 2 * i / GRID, -1 + 2 * (i + 1) / GRID
            y0, y1 = -1 + 2 * j / GRID, -1 + 2 * (j + 1) / GRID
            for x, y in [(x0, y0), (x1, y0), (x1, y1), (x0, y0), (x1, y1), (x0, y1)]:
                rows.append(f"{x:.6f} {y:.6f}")
    frame = f"clear\ndraw arrays GL_TRIANGLES 0 {6 * GRID * GRID}\n"
    if sync:
        # A one-pixel read-back ends each frame, as the harness's glFinish does; without it
        # llvmpipe overlaps one frame's setup with the previous frame's tiles.
        frame += "probe rgba 0 0 0.831373 0.831373 0.831373 1.0\n"
    return (
        f"[require]\nGLSL >= 1.10\nSIZE {W} {H}\n\n[vertex shader]\n{VERTEX}\n"
        f"[fragment shader]\n{frag}\n[vertex data]\npos/float/2\n" + "\n".join(rows) + "\n\n"
        "[test]\nenable GL_DEPTH_TEST\ndepthfunc GL_LEQUAL\n" + frame * frames
    )


def timed(path: Path, threads: int) -> float:
    env = dict(os.environ, PIGLIT_PLATFORM="surfaceless_egl", LP_NUM_THREADS=str(threads),
               MESA_SHADER_CACHE_DISABLE="true")
    start = time.perf_counter()
    r = subprocess.run([SHADER_RUNNER, str(path), "-auto", "-fbo"], env=env,
                       capture_output=True, text=True)
    elapsed = time.perf_counter() - start
    if '"pass"' not in r.stdout:
        sys.exit(f"shader_runner failed on {path}:\n{r.stdout}{r.stderr}")
    return elapsed


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--sync", action="store_true",
                    help="wait for every frame (a one-pixel read-back), as the harness does")
    args = ap.parse_args()
    if not Path(SHADER_RUNNER).exists():
        sys.exit("shader_runner not found: apt-get install -y piglit libgl1-mesa-dri libegl-mesa0")
    with tempfile.TemporaryDirectory() as d:
        one, many = Path(d, "fill1.shader_test"), Path(d, "fill101.shader_test")
        one.write_text(shader_test(1, args.sync))
        many.write_text(shader_test(101, args.sync))
        for threads in (1, 2):
            a, b = [], []
            for _ in range(args.runs):
                a.append(timed(one, threads))
                b.append(timed(many, threads))
            ms = (statistics.median(b) - statistics.median(a)) / 100 * 1e3
            mode = "each frame waited for" if args.sync else "frames pipelined"
            print(f"llvmpipe via shader_runner ({mode}), {threads} thread(s): {ms:.1f} ms per "
                  f"{W}x{H} frame, {W * H / ms / 1e3:.1f} Mpix/s (median of {args.runs} runs)")


if __name__ == "__main__":
    main()

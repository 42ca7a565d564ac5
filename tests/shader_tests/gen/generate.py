#!/usr/bin/env python3
"""Generates tests/shader_tests/*.shader_test: the 16 Lighthouse3D tutorial shaders
(shaders/tutorial/*.vert|frag) as piglit shader_runner tests.

Every expected value below is computed here, in double precision, from the shader's own
formula and the OpenGL 2.1 state it reads, never from a Tessera (or Mesa) rendering. The
state the tests can set is what shader_runner's commands offer: `light`, `color`,
`uniform`, `ortho`/`frustum`, textures, `[vertex data]`. shader_runner has no command for
materials or normals, so every test sees GL's defaults for them (GL 2.1, tables 6.8-6.11):

    material: ambient (0.2, 0.2, 0.2, 1)  diffuse (0.8, 0.8, 0.8, 1)  specular (0, 0, 0, 1)
              shininess 0
    light 0:  ambient (0, 0, 0, 1)  diffuse (1, 1, 1, 1)  specular (1, 1, 1, 1)
              position (0, 0, 1, 0)  spot direction (0, 0, -1)  exponent 0  cutoff 180
              attenuation (1, 0, 0)
    light model ambient (0.2, 0.2, 0.2, 1);  current normal (0, 0, 1)

Matrices are identity unless a test sets `ortho`/`frustum` (which also reset the
modelview), so gl_NormalMatrix is identity and the eye-space normal is (0, 0, 1). Lights are
set while the modelview is identity, so eye-space light parameters are the values given.
With a zero material specular, every specular term is 0 in RGB (its alpha only adds to an
alpha that is clamped to 1 anyway); the tests keep N.H > 0 so no pow(0, 0) appears.

Pixel values: a framebuffer channel holds round(255 c) / 255 of the clamped colour c, and
shader_runner's pixel probes allow 0.01, so the exact value computed here is the expectation.
Varyings are interpolated like the rasterizer does: `draw rect` is a triangle strip (v0 v1 v2,
v2 v1 v3) and every probed pixel centre is located in its triangle and interpolated with
barycentric weights (the tests that interpolate use orthographic projections, w = 1).
Probes stay away from the strip's diagonal, texel edges, toon bands and the spot cone edge.

    generate.py           rewrite the .shader_test files
    generate.py --check   exit 1 if a file differs from what this script generates
    generate.py --print   print the expected values instead
"""

import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.dirname(HERE)
REPO = os.path.dirname(os.path.dirname(OUT))
SHADERS = os.path.join(REPO, "shaders", "tutorial")

W = H = 250

MAT_AMBIENT = (0.2, 0.2, 0.2, 1.0)
MAT_DIFFUSE = (0.8, 0.8, 0.8, 1.0)
MAT_SPECULAR = (0.0, 0.0, 0.0, 1.0)
MODEL_AMBIENT = (0.2, 0.2, 0.2, 1.0)
NORMAL = (0.0, 0.0, 1.0)

RED, GREEN, BLUE, WHITE = (1, 0, 0, 1), (0, 1, 0, 1), (0, 0, 1, 1), (1, 1, 1, 1)


# ---- small vector helpers -------------------------------------------------------------
def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def mul(a, b):
    return tuple(x * y for x, y in zip(a, b))


def scale(s, a):
    return tuple(s * x for x in a)


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def length(a):
    return math.sqrt(dot(a, a))


def normalize(a):
    n = length(a)
    return tuple(x / n for x in a)


def clamp01(c):
    return tuple(min(max(x, 0.0), 1.0) for x in c)


def smoothstep(e0, e1, x):
    # GLSL's definition; the tutorial passes edge0 > edge1, which the formula handles.
    t = min(max((x - e0) / (e1 - e0), 0.0), 1.0)
    return t * t * (3.0 - 2.0 * t)


def fmt(v):
    return " ".join("%.6g" % x for x in v)


# ---- rasterization of `draw rect` ------------------------------------------------------
def win(p):
    """NDC (x, y) to window coordinates."""
    return ((p[0] + 1.0) * W / 2.0, (p[1] + 1.0) * H / 2.0)


def rect_vertices(x, y, w, h):
    return [(x, y), (x + w, y), (x, y + h), (x + w, y + h)]


def barycentric(p, a, b, c):
    det = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1])
    l0 = ((b[1] - c[1]) * (p[0] - c[0]) + (c[0] - b[0]) * (p[1] - c[1])) / det
    l1 = ((c[1] - a[1]) * (p[0] - c[0]) + (a[0] - c[0]) * (p[1] - c[1])) / det
    return (l0, l1, 1.0 - l0 - l1)


def interpolate(verts_ndc, values, px, py):
    """The value at pixel (px, py) of a varying given per strip vertex."""
    centre = (px + 0.5, py + 0.5)
    wv = [win(v) for v in verts_ndc]
    for tri in ((0, 1, 2), (2, 1, 3)):
        l = barycentric(centre, *(wv[i] for i in tri))
        if min(l) >= 1e-9:
            # At least 2 pixels from the triangle's edges, so a correct rasterizer agrees.
            assert min(l) > 0.01, (px, py, l)
            vs = [values[i] for i in tri]
            return tuple(sum(l[k] * vs[k][j] for k in range(3)) for j in range(len(vs[0])))
    raise AssertionError("pixel (%d, %d) outside the rectangle" % (px, py))


# ---- tests ------------------------------------------------------------------------------
class Test:
    def __init__(self, name, shader, about):
        self.name = name
        self.shader = shader
        self.about = about
        self.require = ["GLSL >= 1.10"]
        self.vertex_data = None
        self.lines = []
        self.values = []

    def cmd(self, line, why=None):
        if why:
            for w in why.split("\n"):
                self.lines.append("# " + w)
        self.lines.append(line)

    def probe(self, x, y, rgba, why, rgb_only=False):
        c = clamp01(rgba)
        n = 3 if rgb_only else 4
        self.values.append((x, y, c[:n], why))
        self.cmd("probe %s %d %d %s" % ("rgb" if rgb_only else "rgba", x, y, fmt(c[:n])), why)

    def text(self):
        vert = open(os.path.join(SHADERS, self.shader + ".vert")).read()
        frag = open(os.path.join(SHADERS, self.shader + ".frag")).read()
        out = ["# Generated by tests/shader_tests/gen/generate.py; do not edit.",
               "# Tutorial shaders %s.vert and %s.frag (shaders/tutorial)." % (self.shader,
                                                                                 self.shader)]
        out += ["# " + l for l in self.about.strip().split("\n")]
        out += ["", "[require]"] + self.require + ["", "[vertex shader]", vert.rstrip("\n"),
                                                   "", "[fragment shader]", frag.rstrip("\n"), ""]
        if self.vertex_data:
            out += ["[vertex data]"] + self.vertex_data + [""]
        out += ["[test]"] + self.lines
        return "\n".join(out) + "\n"


def lit_directional(light_pos, light_diffuse=(1, 1, 1, 1), light_ambient=(0, 0, 0, 1)):
    """dirlight1/2 and dirlight_pixel: Ga*Ma + La*Ma + max(N.L, 0)*Ld*Md (+ 0 specular)."""
    ndotl = max(dot(NORMAL, normalize(light_pos[:3])), 0.0)
    diffuse = mul(MAT_DIFFUSE, light_diffuse)
    ambient = mul(MAT_AMBIENT, light_ambient)
    global_ambient = mul(MODEL_AMBIENT, MAT_AMBIENT)
    return add(add(scale(ndotl, diffuse), global_ambient), ambient), ndotl


def t_hello():
    t = Test("tutorial-hello", "hello", "gl_Position = ftransform(); a constant colour.")
    t.cmd("clear color 0.0 0.0 0.0 0.0")
    t.cmd("clear")
    t.cmd("draw rect -0.5 -0.5 1.0 1.0",
          "NDC [-0.5, 0.5]^2 covers pixel centres 62.5..186.5: pixels 62..186.")
    t.cmd("probe rect rgba (63, 63, 123, 123) (0.4, 0.4, 0.8, 1.0)")
    t.cmd("probe rect rgba (0, 0, 250, 61) (0.0, 0.0, 0.0, 0.0)")
    t.cmd("probe rect rgba (188, 0, 62, 250) (0.0, 0.0, 0.0, 0.0)")
    t.cmd("probe rgba 125 125 0.4 0.4 0.8 1.0")
    return t


def t_hello_frustum():
    # The same shader on a [vertex data] triangle seen through a frustum: the coverage
    # follows from the projection, computed here.
    t = Test("tutorial-hello-frustum", "hello",
             "A [vertex data] triangle at z = -2 through frustum(-1, 1, -1, 1, 1, 3).\n"
             "Generic attribute 0 aliases gl_Vertex (GL 2.1 section 2.7), so ftransform()\n"
             "sees the column named 0.")
    tri = [(-1.0, -1.0, -2.0), (1.5, -1.0, -2.0), (-1.0, 1.5, -2.0)]
    t.vertex_data = ["0/float/3"] + ["%s" % fmt(v) for v in tri]
    t.cmd("frustum -1.0 1.0 -1.0 1.0 1.0 3.0")
    t.cmd("clear color 0.0 0.0 0.0 1.0")
    t.cmd("clear")
    t.cmd("draw arrays GL_TRIANGLES 0 3")
    # frustum: x_clip = 2n/(r-l) x = x and w = -z = 2, so x_ndc = x / 2 (y likewise).
    proj = [(v[0] / -v[2], v[1] / -v[2]) for v in tri]
    wv = [win(p) for p in proj]
    inside = [(80, 80), (150, 80), (80, 150), (110, 110)]
    outside = [(40, 40), (200, 200), (160, 160), (230, 70)]
    for (x, y) in inside + outside:
        l = barycentric((x + 0.5, y + 0.5), *wv)
        covered = min(l) > 0
        assert abs(min(l)) > 0.01
        t.probe(x, y, (0.4, 0.4, 0.8, 1.0) if covered else (0, 0, 0, 1),
                "window triangle %s: barycentrics %s -> %s" % (
                    ", ".join("(%.2f, %.2f)" % p for p in wv), fmt(l),
                    "inside" if covered else "outside"))
    return t


def t_color():
    t = Test("tutorial-color", "color", "gl_FrontColor = gl_Color, from the `color' command.")
    t.cmd("clear color 1.0 1.0 1.0 1.0")
    t.cmd("clear")
    t.cmd("color 0.25 0.75 0.5 0.25")
    t.cmd("draw rect ortho 20 30 100 50",
          "Pixels 20..119 x 30..79 (converted to NDC; the matrices are identity).")
    t.cmd("probe rect rgba (21, 31, 98, 48) (0.25, 0.75, 0.5, 0.25)")
    t.cmd("ortho", "A window-coordinate projection: now `draw rect` takes pixels.")
    t.cmd("color 1.0 0.0 0.5 1.0")
    t.cmd("draw rect 30 150 40 40")
    t.cmd("probe rect rgba (31, 151, 38, 38) (1.0, 0.0, 0.5, 1.0)")
    t.cmd("probe rgba 200 200 1.0 1.0 1.0 1.0")
    t.cmd("probe rgba 70 55 0.25 0.75 0.5 0.25")
    return t


def t_flatten():
    t = Test("tutorial-flatten", "flatten",
             "v.z = 0 before the projection: a triangle at z = 5, outside glOrtho's\n"
             "[-1, 1] depth range, is drawn only because of the flattening.")
    tri = [(-0.8, -0.8, 5.0), (0.8, -0.8, 5.0), (0.0, 0.8, 5.0)]
    t.vertex_data = ["0/float/3"] + [fmt(v) for v in tri]
    t.cmd("ortho -1.0 1.0 -1.0 1.0")
    t.cmd("clear color 0.0 0.0 0.0 0.0")
    t.cmd("clear")
    t.cmd("draw arrays GL_TRIANGLES 0 3")
    wv = [win(v[:2]) for v in tri]
    for (x, y) in [(125, 125), (60, 40), (190, 40), (125, 200), (40, 200), (210, 150)]:
        l = barycentric((x + 0.5, y + 0.5), *wv)
        assert abs(min(l)) > 0.01
        covered = min(l) > 0
        t.probe(x, y, (0.4, 0.4, 0.8, 1.0) if covered else (0, 0, 0, 0),
                "barycentrics %s: %s" % (fmt(l), "inside" if covered else "outside"))
    return t


def t_wave():
    time = 100.0
    t = Test("tutorial-wave", "wave",
             "v.z = 0.25 sin(5 x + 0.01 time) per vertex; with identity matrices the depth\n"
             "is 0.5 + 0.5 z, interpolated across the rectangle (z depends on x only, so\n"
             "depth is linear in x between the corners). `probe depth` allows 0.01.")
    t.require.append("depthbuffer")
    t.cmd("clear color 0.0 0.0 0.0 0.0")
    t.cmd("clear depth 1.0")
    t.cmd("clear")
    t.cmd("enable GL_DEPTH_TEST", "Depth is written only with the test enabled (LESS, 1.0).")
    t.cmd("uniform float time %g" % time)
    t.cmd("draw rect -1 -1 2 2")
    t.cmd("probe all rgba 0.4 0.4 0.8 1.0")
    verts = rect_vertices(-1, -1, 2, 2)
    depth = [(0.5 + 0.5 * 0.25 * math.sin(5 * v[0] + 0.01 * time),) for v in verts]
    for (x, y) in [(3, 10), (60, 200), (124, 30), (190, 120), (246, 240)]:
        d = interpolate(verts, depth, x, y)[0]
        t.cmd("probe depth %d %d %.6f" % (x, y, d),
              "x_ndc = %.5f: depth %.6f" % ((x + 0.5) / W * 2 - 1, d))
    return t


def directional_test(name, shader, about, per_pixel):
    t = Test(name, shader, about)
    t.cmd("clear color 0.0 0.0 0.0 0.0")
    t.cmd("clear")
    cases = [
        ((0.6, 0.0, 0.8, 0.0), (1, 1, 1, 1), (0, 0, 0, 1), (-1.0, -1.0, 1.0, 1.0)),
        ((0.0, -0.28, 0.96, 0.0), (0.5, 0.6, 0.7, 1.0), (0, 0, 0, 1), (0.0, -1.0, 1.0, 1.0)),
        ((1.0, 2.0, 2.0, 0.0), (1, 1, 1, 1), (0.3, 0.2, 0.1, 1.0), (-1.0, 0.0, 1.0, 1.0)),
        ((0.0, 0.0, -1.0, 0.0), (1, 1, 1, 1), (0.5, 0.5, 0.5, 1.0), (0.0, 0.0, 1.0, 1.0)),
    ]
    for pos, diffuse, ambient, rect in cases:
        t.cmd("light 0 GL_POSITION float %s" % fmt(pos))
        t.cmd("light 0 GL_DIFFUSE float %s" % fmt(diffuse))
        t.cmd("light 0 GL_AMBIENT float %s" % fmt(ambient))
        t.cmd("draw rect %s" % fmt(rect))
        c, ndotl = lit_directional(pos, diffuse, ambient)
        cx = int(((rect[0] + rect[2] / 2) + 1) * W / 2)
        cy = int(((rect[1] + rect[3] / 2) + 1) * H / 2)
        t.probe(cx, cy, c,
                "N.L = %.4f: %.4f*Ld*Md + Ga*Ma + La*Ma = (%s), alpha clamped" % (
                    ndotl, ndotl, fmt(c[:3])))
        t.cmd("probe rect rgba (%d, %d, 110, 110) (%s)" % (
            cx - 55, cy - 55, ", ".join("%.6g" % x for x in clamp01(c))),
            "Constant over the quadrant: the normal and the light direction are." if per_pixel
            else "Constant over the quadrant: all vertices get the same colour.")
    return t


def point_light_test(name, shader, spot):
    lpos = (0.2, 0.3, 0.8, 1.0)
    att = (0.5, 0.4, 0.3)
    lamb = (0.1, 0.1, 0.1, 1.0)
    about = ("A positional light at (%s) with attenuation k = (%s) over the full-window\n"
             "rectangle at z = 0. Per vertex: lightDir = normalize(L - V), dist = |L - V|;\n"
             "per fragment, with the interpolated values:\n"
             "  N.L = max(n . normalize(lightDir), 0), att = 1 / (k0 + k1 d + k2 d^2),\n"
             "  colour = Ga*Ma + att (Ld*Md N.L + La*Ma)" % (fmt(lpos), fmt(att)))
    if spot:
        sdir = normalize((0.0, 0.0, -1.0))
        cutoff, exponent = 52.0, 2.0
        about += ("\n  times spotEffect^%g inside the cone: spot direction (%s), cutoff %g deg\n"
                  "  (spotEffect = spotDir . normalize(-lightDir) > cos cutoff); outside the\n"
                  "  cone only Ga*Ma remains." % (exponent, fmt(sdir), cutoff))
    t = Test(name, shader, about)
    t.cmd("clear color 0.0 0.0 0.0 0.0")
    t.cmd("clear")
    t.cmd("light 0 GL_POSITION float %s" % fmt(lpos))
    t.cmd("light 0 GL_AMBIENT float %s" % fmt(lamb))
    t.cmd("light 0 GL_CONSTANT_ATTENUATION float %g" % att[0])
    t.cmd("light 0 GL_LINEAR_ATTENUATION float %g" % att[1])
    t.cmd("light 0 GL_QUADRATIC_ATTENUATION float %g" % att[2])
    if spot:
        t.cmd("light 0 GL_SPOT_DIRECTION float %s" % fmt(sdir))
        t.cmd("light 0 GL_SPOT_CUTOFF float %g" % cutoff)
        t.cmd("light 0 GL_SPOT_EXPONENT float %g" % exponent)
    t.cmd("draw rect -1 -1 2 2")
    verts = rect_vertices(-1, -1, 2, 2)
    ldirs, dists = [], []
    for v in verts:
        aux = sub(lpos[:3], (v[0], v[1], 0.0))
        ldirs.append(normalize(aux))
        dists.append((length(aux),))
    diffuse = mul(MAT_DIFFUSE, (1, 1, 1, 1))
    ambient = mul(MAT_AMBIENT, lamb)
    gamb = mul(MODEL_AMBIENT, MAT_AMBIENT)
    points = [(150, 160), (30, 40), (220, 60), (200, 230), (60, 210), (170, 100), (15, 200)]
    points.append((5, 5) if spot else (100, 40))
    for (x, y) in points:
        ld = interpolate(verts, ldirs, x, y)
        d = interpolate(verts, dists, x, y)[0]
        ndotl = max(dot(NORMAL, normalize(ld)), 0.0)
        assert ndotl > 0.0
        a = 1.0 / (att[0] + att[1] * d + att[2] * d * d)
        why = "lightDir %s, dist %.4f, N.L %.4f, att %.4f" % (fmt(ld), d, ndotl, a)
        if spot:
            effect = dot(sdir, normalize(scale(-1.0, ld)))
            cosc = math.cos(math.radians(cutoff))
            assert abs(effect - cosc) > 0.02, (x, y, effect, cosc)
            if effect > cosc:
                a *= effect ** exponent
                why += ", spot %.4f > %.4f: att %.4f" % (effect, cosc, a)
            else:
                a = None
                why += ", spot %.4f <= %.4f: outside the cone" % (effect, cosc)
        c = gamb if a is None else add(gamb, scale(a, add(scale(ndotl, diffuse), ambient)))
        t.probe(x, y, c, why, rgb_only=True)
    return t


def texture_test(name, shader, about, modulate, light_pos=(0.0, 0.6, 0.8, 0.0)):
    t = Test(name, shader, about)
    t.cmd("texture rgbw 0 (8, 8)",
          "piglit_rgbw_texture: lower left red, lower right green, upper left blue,\n"
          "upper right white; nearest filtering.")
    t.cmd("uniform int tex 0")
    if modulate:
        t.cmd("light 0 GL_POSITION float %s" % fmt(light_pos))
    t.cmd("draw rect tex -1 -1 2 2 0 0 1 1")
    intensity = max(dot(NORMAL, normalize(light_pos[:3])), 0.0)
    cf = add(scale(intensity, MAT_DIFFUSE[:3]), MAT_AMBIENT[:3])
    for (x, y), texel, name_ in [((40, 50), RED, "red"), ((200, 70), GREEN, "green"),
                                 ((60, 190), BLUE, "blue"), ((180, 220), WHITE, "white")]:
        if modulate:
            c = mul(texel[:3], cf) + (texel[3] * MAT_DIFFUSE[3],)
            why = "%s texel * (intensity %.2f * Md + Ma) = %s" % (name_, intensity, fmt(c))
        else:
            c = texel
            why = "%s texel" % name_
        t.probe(x, y, c, why)
    return t


def multitex_test(name, shader, glow):
    light_pos = (0.0, 0.6, 0.8, 0.0)
    black, white = (0.0, 0.0, 0.0, 0.0), (0.25, 0.5, 0.125, 0.5)
    intensity = max(dot(NORMAL, normalize(light_pos[:3])), 0.0)
    cf = add(scale(intensity, MAT_DIFFUSE[:3]), MAT_AMBIENT[:3])
    if glow:
        about = ("c = cf * texel0 + smoothstep(1.0, 0.2, intensity) * texel1; intensity = N.L\n"
                 "= %.2f, so coef = %.6f (GLSL's formula for edge0 > edge1)." % (
                     intensity, smoothstep(1.0, 0.2, intensity)))
    else:
        about = "(texel0 + texel1) * cf, cf = intensity * Md + Ma, alpha = (a0 + a1) * Md.a."
    t = Test(name, shader, about)
    t.cmd("texture rgbw 0 (8, 8)")
    t.cmd("texture checkerboard 1 0 (8, 8) (%s) (%s)" % (
        ", ".join("%g" % x for x in black), ", ".join("%g" % x for x in white)),
        "piglit_checkerboard_texture: 'black' lower left and upper right.")
    t.cmd("uniform int tex 0")
    t.cmd("uniform int l3d 1")
    t.cmd("light 0 GL_POSITION float %s" % fmt(light_pos))
    t.cmd("draw rect tex -1 -1 2 2 0 0 1 1")
    quads = [((40, 50), RED, black, "red + black"), ((200, 70), GREEN, white, "green + white"),
             ((60, 190), BLUE, white, "blue + white"), ((180, 220), WHITE, black, "white + black")]
    for (x, y), t0, t1, what in quads:
        if glow:
            coef = smoothstep(1.0, 0.2, intensity)
            rgb = add(mul(cf, t0[:3]), scale(coef, t1[:3]))
            a = MAT_DIFFUSE[3] * t0[3]
        else:
            s = add(t0, t1)
            rgb = mul(s[:3], cf)
            a = s[3] * MAT_DIFFUSE[3]
        c = rgb + (a,)
        t.probe(x, y, c, "%s: %s" % (what, fmt(clamp01(c))))
    return t


TOON = [(0.95, (1.0, 0.5, 0.5, 1.0)), (0.5, (0.6, 0.3, 0.3, 1.0)),
        (0.25, (0.4, 0.2, 0.2, 1.0)), (-1e9, (0.2, 0.1, 0.1, 1.0))]


def toon_colour(i):
    for threshold, c in TOON:
        if i > threshold:
            return c


def toon_test(name, shader, about, how):
    t = Test(name, shader, about)
    t.cmd("clear color 0.0 0.0 0.0 0.0")
    t.cmd("clear")
    # One rectangle per band; intensities well away from the thresholds.
    rects = [(-1.0, -1.0), (0.0, -1.0), (-1.0, 0.0), (0.0, 0.0)]
    for (rx, ry), z in zip(rects, [0.99, 0.8, 0.4, 0.1]):
        if how == "uniform":
            d = (math.sqrt(1 - z * z), 0.0, z)
            t.cmd("uniform vec3 lightDir %s" % fmt(d))
            i = dot(d, NORMAL)
        else:
            # toon3 reads gl_LightSource[0].position without normalizing it.
            d = (0.5, 0.25, z, 0.0)
            t.cmd("light 0 GL_POSITION float %s" % fmt(d))
            i = dot(d[:3], NORMAL)
        t.cmd("draw rect %g %g 1 1" % (rx, ry))
        px, py = int((rx + 0.5 + 1) * W / 2), int((ry + 0.5 + 1) * H / 2)
        t.probe(px, py, toon_colour(i), "intensity %.3f" % i)
    return t


def tests():
    return [
        t_hello(),
        t_hello_frustum(),
        t_color(),
        t_flatten(),
        t_wave(),
        directional_test("tutorial-dirlight1", "dirlight1",
                         "Per-vertex diffuse + ambient, directional light 0.", False),
        directional_test("tutorial-dirlight2", "dirlight2",
                         "Per-vertex diffuse + ambient + specular; with the default material\n"
                         "specular (0, 0, 0, 1) the specular RGB is 0.", False),
        directional_test("tutorial-dirlight-pixel", "dirlight_pixel",
                         "Per-pixel directional light.", True),
        point_light_test("tutorial-pointlight-pixel", "pointlight_pixel", False),
        point_light_test("tutorial-spotlight-pixel", "spotlight_pixel", True),
        texture_test("tutorial-texture-simple", "texture_simple",
                     "texture2D of the unit-0 texture, GL_REPLACE-like.", False),
        texture_test("tutorial-texture-modulate", "texture_modulate",
                     "texel * lit colour; light direction (0, 0.6, 0.8): intensity 0.8.", True),
        multitex_test("tutorial-multitex-add", "multitex_add", False),
        multitex_test("tutorial-multitex-glow", "multitex_glow", True),
        toon_test("tutorial-toon1", "toon1",
                  "intensity = lightDir . gl_Normal per vertex; one band per rectangle.",
                  "uniform"),
        toon_test("tutorial-toon2", "toon2",
                  "intensity = lightDir . normalize(normal) per fragment.", "uniform"),
        toon_test("tutorial-toon3", "toon3",
                  "intensity = gl_LightSource[0].position.xyz . n per fragment.", "light"),
    ]


def main():
    mode = sys.argv[1] if len(sys.argv) > 1 else ""
    stale = []
    for t in tests():
        path = os.path.join(OUT, t.name + ".shader_test")
        text = t.text()
        if mode == "--print":
            print(t.name)
            for x, y, c, why in t.values:
                print("  (%3d, %3d) %-36s %s" % (x, y, fmt(c), why))
        elif mode == "--check":
            try:
                on_disk = open(path).read()
            except OSError:
                on_disk = None
            if on_disk != text:
                stale.append(path)
        else:
            with open(path, "w") as f:
                f.write(text)
    if stale:
        print("out of date (run tests/shader_tests/gen/generate.py):", *stale, sep="\n  ")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

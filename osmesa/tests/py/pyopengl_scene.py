"""PyOpenGL on its osmesa platform: a context on a numpy buffer, shaders built with
OpenGL.GL.shaders, a VBO of numpy data, a texture from a numpy array, and glReadPixels back
into numpy (colour as bytes, depth as floats).

usage: PYOPENGL_PLATFORM=osmesa python3 pyopengl_scene.py OUT_DIR

Writes what the C programs write (osmesa/tests/c/common.h): values.txt, one fact per line,
and PAM images, top row first, for the Rust test to compare between Mesa's library and ours.
"""

import os
import sys

import numpy as np
from OpenGL import GL, arrays, osmesa
from OpenGL.GL import shaders

W, H = 96, 64

VS = """
attribute vec2 pos;
attribute vec3 color;
varying vec3 c;
varying vec2 uv;
uniform float depth;
void main() {
    c = color;
    uv = pos * 0.5 + 0.5;
    gl_Position = vec4(pos, depth, 1.0);
}
"""

FS = """
uniform sampler2D tex;
uniform vec4 tint;
varying vec3 c;
varying vec2 uv;
void main() {
    gl_FragColor = vec4(c, 1.0) * texture2D(tex, uv * 2.0) * tint;
}
"""


def write_pam(out, name, rgba_bottom_up):
    """An H x W x 4 uint8 array, GL row order, as NAME.pam top row first."""
    top_down = np.ascontiguousarray(rgba_bottom_up[::-1])
    h, w = top_down.shape[:2]
    with open(os.path.join(out, name + ".pam"), "wb") as f:
        f.write(b"P7\nWIDTH %d\nHEIGHT %d\nDEPTH 4\nMAXVAL 255\nTUPLTYPE RGB_ALPHA\nENDHDR\n" % (w, h))
        f.write(top_down.tobytes())


def record_library(out):
    """The libOSMesa this process loaded, as the C programs record it (common.h)."""
    with open("/proc/self/maps") as maps, open(os.path.join(out, "library.txt"), "w") as f:
        for line in maps:
            at = line.find("/")
            if at >= 0 and "libOSMesa" in line[at:]:
                f.write(line[at:])
                break


def main():
    out = sys.argv[1]
    values = open(os.path.join(out, "values.txt"), "w")

    def value(key, text):
        values.write("%s %s\n" % (key, text))
        values.flush()

    ctx = osmesa.OSMesaCreateContextExt(osmesa.OSMESA_RGBA, 24, 0, 0, None)
    record_library(out)
    value("context", int(bool(ctx)))
    buf = arrays.GLubyteArray.zeros((H, W, 4))
    value("make_current", int(bool(osmesa.OSMesaMakeCurrent(ctx, buf, GL.GL_UNSIGNED_BYTE, W, H))))
    value("current_is_ctx", int(osmesa.OSMesaGetCurrentContext() is not None))
    # PyOpenGL and GLFW read the version from the first token.
    value("gl_version_token", GL.glGetString(GL.GL_VERSION).decode().split()[0])
    GL.glViewport(0, 0, W, H)
    GL.glDisable(GL.GL_DITHER)

    program = shaders.compileProgram(
        shaders.compileShader(VS, GL.GL_VERTEX_SHADER),
        shaders.compileShader(FS, GL.GL_FRAGMENT_SHADER),
    )
    value("program_linked", GL.glGetProgramiv(program, GL.GL_LINK_STATUS))
    GL.glUseProgram(program)

    # Two overlapping triangles at two depths, interleaved position and colour in one VBO.
    data = np.array(
        [
            # x, y, r, g, b
            [-0.9, -0.9, 1.0, 0.2, 0.2],
            [0.7, -0.8, 0.2, 1.0, 0.2],
            [-0.2, 0.9, 0.2, 0.2, 1.0],
            [-0.6, 0.7, 1.0, 1.0, 0.0],
            [0.9, 0.8, 0.0, 1.0, 1.0],
            [0.4, -0.9, 1.0, 0.0, 1.0],
        ],
        dtype=np.float32,
    )
    vbo = GL.glGenBuffers(1)
    GL.glBindBuffer(GL.GL_ARRAY_BUFFER, vbo)
    GL.glBufferData(GL.GL_ARRAY_BUFFER, data.nbytes, data, GL.GL_STATIC_DRAW)
    value("buffer_size", GL.glGetBufferParameteriv(GL.GL_ARRAY_BUFFER, GL.GL_BUFFER_SIZE))
    pos = GL.glGetAttribLocation(program, "pos")
    color = GL.glGetAttribLocation(program, "color")
    stride = data.strides[0]
    GL.glEnableVertexAttribArray(pos)
    GL.glVertexAttribPointer(pos, 2, GL.GL_FLOAT, GL.GL_FALSE, stride, GL.GLvoidp(0))
    GL.glEnableVertexAttribArray(color)
    GL.glVertexAttribPointer(color, 3, GL.GL_FLOAT, GL.GL_FALSE, stride, GL.GLvoidp(8))

    # A 4x4 texture of grey levels, nearest filtering, repeated twice across.
    texels = np.zeros((4, 4, 4), dtype=np.uint8)
    for y in range(4):
        for x in range(4):
            texels[y, x] = (255 - 40 * x, 255 - 40 * y, 200 + 15 * ((x + y) % 2), 255)
    tex = GL.glGenTextures(1)
    GL.glBindTexture(GL.GL_TEXTURE_2D, tex)
    GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 1)
    GL.glTexImage2D(GL.GL_TEXTURE_2D, 0, GL.GL_RGBA, 4, 4, 0, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE, texels)
    GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MIN_FILTER, GL.GL_NEAREST)
    GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MAG_FILTER, GL.GL_NEAREST)
    GL.glUniform1i(GL.glGetUniformLocation(program, "tex"), 0)
    GL.glUniform4f(GL.glGetUniformLocation(program, "tint"), 1.0, 0.9, 0.8, 1.0)

    GL.glEnable(GL.GL_DEPTH_TEST)
    GL.glClearColor(0.1, 0.1, 0.15, 1.0)
    GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
    depth = GL.glGetUniformLocation(program, "depth")
    GL.glUniform1f(depth, 0.2)
    GL.glDrawArrays(GL.GL_TRIANGLES, 0, 3)
    GL.glUniform1f(depth, -0.3)
    GL.glDrawArrays(GL.GL_TRIANGLES, 3, 3)
    GL.glFinish()
    value("error_after_draw", GL.glGetError())

    GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
    rgba = np.frombuffer(
        GL.glReadPixels(0, 0, W, H, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE), dtype=np.uint8
    ).reshape(H, W, 4)
    write_pam(out, "scene", rgba)
    # The buffer PyOpenGL handed to MakeCurrent holds the same picture after glFinish.
    value("buffer_equals_read_pixels", int(np.array_equal(np.asarray(buf).reshape(H, W, 4), rgba)))
    z = np.asarray(
        GL.glReadPixels(0, 0, W, H, GL.GL_DEPTH_COMPONENT, GL.GL_FLOAT), dtype=np.float32
    ).reshape(H, W)
    # Window depth of the two triangles (0.5 * z + 0.5) and the clear value, where each shows.
    value("depth_first_triangle", "%.5f" % z[10, 20])
    value("depth_second_triangle", "%.5f" % z[50, 60])
    value("depth_clear", "%.5f" % z[H - 1, 0])
    value("error_after_read", GL.glGetError())
    osmesa.OSMesaDestroyContext(ctx)


if __name__ == "__main__":
    main()

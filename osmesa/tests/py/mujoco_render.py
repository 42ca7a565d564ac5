"""MuJoCo on its osmesa backend: a small model (a plane, a box, a sphere, a light) rendered
to RGB and depth with mujoco.Renderer, as a robotics user renders observations offscreen.

usage: MUJOCO_GL=osmesa PYOPENGL_PLATFORM=osmesa python mujoco_render.py OUT_DIR

Writes values.txt and PAM images like the C programs (osmesa/tests/c/common.h); the depth
image is the metric depth mapped to grey (near 0.5 m black, 3.5 m white). A failure to set up
the context is written as "error TEXT" on the last line of values.txt and exits 3, so that the
test can tell MuJoCo's known refusal from a crash.
"""

import os
import sys
import traceback

import numpy as np

W, H = 96, 72

MODEL = """
<mujoco>
  <visual><global offwidth="96" offheight="72"/></visual>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" diffuse="0.8 0.8 0.8"/>
    <geom type="plane" size="2 2 0.1" rgba="0.6 0.6 0.6 1"/>
    <geom type="box" pos="-0.3 0 0.2" size="0.2 0.2 0.2" rgba="0.9 0.2 0.2 1"/>
    <geom type="sphere" pos="0.35 0.1 0.25" size="0.25" rgba="0.2 0.4 0.9 1"/>
    <camera name="front" pos="0 -1.6 0.9" xyaxes="1 0 0 0 0.5 1"/>
  </worldbody>
</mujoco>
"""


def write_pam(out, name, rgb):
    """An H x W x 3 uint8 array, top row first, as NAME.pam (alpha 255)."""
    h, w = rgb.shape[:2]
    rgba = np.concatenate([rgb, np.full((h, w, 1), 255, np.uint8)], axis=2)
    with open(os.path.join(out, name + ".pam"), "wb") as f:
        f.write(b"P7\nWIDTH %d\nHEIGHT %d\nDEPTH 4\nMAXVAL 255\nTUPLTYPE RGB_ALPHA\nENDHDR\n" % (w, h))
        f.write(np.ascontiguousarray(rgba).tobytes())


def record_library(out):
    with open("/proc/self/maps") as maps, open(os.path.join(out, "library.txt"), "w") as f:
        for line in maps:
            at = line.find("/")
            if at >= 0 and "libOSMesa" in line[at:]:
                f.write(line[at:])
                break


def offscreen_samples(renderer):
    """The sample count MuJoCo settled on for its offscreen buffer and what GL says its colour
    renderbuffer has (MuJoCo asks for 4 and lowers the request to GL_MAX_SAMPLES); its
    context is still current."""
    from OpenGL import GL

    con = renderer._mjr_context
    GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, con.offColor)
    got = GL.glGetRenderbufferParameteriv(GL.GL_RENDERBUFFER, GL.GL_RENDERBUFFER_SAMPLES)
    return con.offSamples, int(got)


def main():
    out = sys.argv[1]
    values = open(os.path.join(out, "values.txt"), "w")
    import mujoco

    values.write("mujoco %s\n" % mujoco.__version__)
    try:
        model = mujoco.MjModel.from_xml_string(MODEL)
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        renderer = mujoco.Renderer(model, H, W)
        record_library(out)
        renderer.update_scene(data, camera="front")
        rgb = renderer.render()
        renderer.enable_depth_rendering()
        renderer.update_scene(data, camera="front")
        depth = renderer.render()
        samples = offscreen_samples(renderer)
    except Exception as e:  # the set-up error MuJoCo raises, reported for the test
        record_library(out)
        traceback.print_exc()
        values.write("error %s\n" % " ".join(str(e).split()))
        values.close()
        sys.exit(3)
    write_pam(out, "rgb", rgb)
    grey = np.clip((depth - 0.5) / 3.0 * 255 + 0.5, 0, 255).astype(np.uint8)
    write_pam(out, "depth", np.repeat(grey[:, :, None], 3, axis=2))
    values.write("offscreen_samples %d %d\n" % samples)
    values.write("depth_centre %.4f\n" % depth[H // 2, W // 2])
    values.write("rendered 1\n")
    values.close()


if __name__ == "__main__":
    main()

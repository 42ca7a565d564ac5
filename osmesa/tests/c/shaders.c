/* Shaders with uniforms and attributes: generic attributes from arrays (float, normalized
 * unsigned bytes, a bound location, a constant attribute), every glUniform form the program
 * declares (float and int scalars and vectors, bool, mat2/3/4 with and without transpose,
 * arrays, a sampler), their read-back, and the active uniform and attribute lists.
 *
 * usage: shaders OUT_DIR */
#include "common.h"

#define W 96
#define H 96

static const char *VS =
    "attribute vec2 pos;\n"
    "attribute vec4 rgba;      /* normalized unsigned bytes */\n"
    "attribute float weight;   /* bound to location 5 before the link */\n"
    "attribute vec3 constant;  /* no array: glVertexAttrib3f */\n"
    "uniform mat4 xform;\n"
    "uniform mat3 tint;\n"
    "uniform mat2 swirl;\n"
    "varying vec4 color;\n"
    "varying vec2 uv;\n"
    "void main() {\n"
    "  vec2 p = swirl * pos;\n"
    "  gl_Position = xform * vec4(p, 0.0, 1.0);\n"
    "  color = vec4(tint * rgba.rgb * weight + constant, rgba.a);\n"
    "  uv = pos * 0.5 + 0.5;\n"
    "}\n";

static const char *FS =
    "uniform sampler2D tex;\n"
    "uniform float gain;\n"
    "uniform vec2 offset2;\n"
    "uniform vec3 bias;\n"
    "uniform vec4 mixer;\n"
    "uniform int bands;\n"
    "uniform ivec2 cells;\n"
    "uniform bool invert;\n"
    "uniform float levels[3];\n"
    "varying vec4 color;\n"
    "varying vec2 uv;\n"
    "void main() {\n"
    "  vec4 t = texture2D(tex, uv * vec2(cells) + offset2);\n"
    "  vec3 c = mix(color.rgb, t.rgb, mixer.x) * gain + bias;\n"
    "  float q = floor(uv.x * float(bands)) / float(bands);\n"
    "  c.b += q * levels[1] + levels[0] - levels[2];\n"
    "  if (invert) c = vec3(1.0) - c;\n"
    "  gl_FragColor = vec4(c, color.a * mixer.w);\n"
    "}\n";

static int by_name(const void *a, const void *b)
{
    return strcmp((const char *)a, (const char *)b);
}

/* The active uniforms or attributes, sorted by name: their order is the implementation's. */
static void active_list(GLuint p, int attributes)
{
    char lines[32][128];
    GLint n = 0, i;
    glGetProgramiv(p, attributes ? GL_ACTIVE_ATTRIBUTES : GL_ACTIVE_UNIFORMS, &n);
    value(attributes ? "active_attributes" : "active_uniforms", "%d", n);
    if (n > 32)
        n = 32;
    for (i = 0; i < n; i++) {
        char name[64] = "";
        GLint size = 0;
        GLenum type = 0;
        if (attributes)
            glGetActiveAttrib(p, (GLuint)i, sizeof name, NULL, &size, &type, name);
        else
            glGetActiveUniform(p, (GLuint)i, sizeof name, NULL, &size, &type, name);
        snprintf(lines[i], sizeof lines[i], "%s_%s size %d type 0x%04x",
                 attributes ? "attribute" : "uniform", name, size, type);
    }
    qsort(lines, (size_t)n, sizeof lines[0], by_name);
    for (i = 0; i < n; i++)
        fprintf(g_values, "%s\n", lines[i]);
}

int main(int argc, char **argv)
{
    unsigned char *buffer, tex[8 * 8 * 4];
    OSMesaContext ctx;
    GLuint p, t;
    GLint pos, rgba, weight, constant, i;
    const float pos_data[8] = {-0.8f, -0.8f, 0.8f, -0.8f, -0.8f, 0.8f, 0.8f, 0.8f};
    const unsigned char rgba_data[16] = {255, 0, 0, 255, 0, 255, 0, 200,
                                         0, 0, 255, 150, 255, 255, 255, 255};
    const float weight_data[4] = {1.0f, 0.5f, 0.75f, 0.25f};
    /* Row-major data, passed with transpose = GL_TRUE: a scale by 0.9 and a shift right. */
    const float xform_rows[16] = {0.9f, 0, 0, 0.05f, 0, 0.9f, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    const float tint[9] = {0.8f, 0.1f, 0, 0.1f, 0.7f, 0.1f, 0, 0.2f, 0.9f};
    const float swirl[4] = {0.96f, 0.28f, -0.28f, 0.96f};
    const float levels[3] = {0.05f, 0.2f, 0.1f};
    const float bias[3] = {0.02f, 0.0f, -0.02f};
    GLfloat back[16];
    GLint iback[2] = {0, 0};
    start(argc, argv);
    ctx = make_context(W, H, &buffer);
    glDisable(GL_DITHER);

    {
        GLuint v = glCreateShader(GL_VERTEX_SHADER), f = glCreateShader(GL_FRAGMENT_SHADER);
        GLint lk = 0;
        glShaderSource(v, 1, &VS, NULL);
        glShaderSource(f, 1, &FS, NULL);
        glCompileShader(v);
        glCompileShader(f);
        p = glCreateProgram();
        glAttachShader(p, v);
        glAttachShader(p, f);
        glBindAttribLocation(p, 5, "weight");
        glLinkProgram(p);
        glGetProgramiv(p, GL_LINK_STATUS, &lk);
        value("link", "%d", lk);
        if (!lk) {
            print_shader_info_log(v);
            print_shader_info_log(f);
            print_program_info_log(p);
            return 0;
        }
    }
    glUseProgram(p);
    active_list(p, 0);
    active_list(p, 1);
    pos = glGetAttribLocation(p, "pos");
    rgba = glGetAttribLocation(p, "rgba");
    weight = glGetAttribLocation(p, "weight");
    constant = glGetAttribLocation(p, "constant");
    value("weight_location", "%d", weight);
    value("attribute_locations_distinct", "%d",
          pos >= 0 && rgba >= 0 && constant >= 0 && pos != rgba && pos != constant &&
              rgba != constant && pos != 5 && rgba != 5 && constant != 5);
    value("missing_attribute", "%d", glGetAttribLocation(p, "notThere"));
    value("missing_uniform", "%d", glGetUniformLocation(p, "notThere"));
    check_error("program");

    /* An 8x8 texture of coloured cells, nearest filtering. */
    for (i = 0; i < 64; i++) {
        tex[i * 4] = (unsigned char)((i % 8) * 32);
        tex[i * 4 + 1] = (unsigned char)((i / 8) * 32);
        tex[i * 4 + 2] = (unsigned char)(((i % 8) ^ (i / 8)) * 32);
        tex[i * 4 + 3] = 255;
    }
    glGenTextures(1, &t);
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(GL_TEXTURE_2D, t);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 8, 8, 0, GL_RGBA, GL_UNSIGNED_BYTE, tex);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glActiveTexture(GL_TEXTURE0);

    glUniform1i(glGetUniformLocation(p, "tex"), 2);
    glUniform1f(glGetUniformLocation(p, "gain"), 0.9f);
    glUniform2f(glGetUniformLocation(p, "offset2"), 0.0625f, 0.0f);
    glUniform3fv(glGetUniformLocation(p, "bias"), 1, bias);
    glUniform4f(glGetUniformLocation(p, "mixer"), 0.35f, 0, 0, 1);
    glUniform1i(glGetUniformLocation(p, "bands"), 4);
    glUniform2i(glGetUniformLocation(p, "cells"), 2, 1);
    glUniform1i(glGetUniformLocation(p, "invert"), 0);
    glUniform1fv(glGetUniformLocation(p, "levels"), 3, levels);
    glUniformMatrix4fv(glGetUniformLocation(p, "xform"), 1, GL_TRUE, xform_rows);
    glUniformMatrix3fv(glGetUniformLocation(p, "tint"), 1, GL_FALSE, tint);
    glUniformMatrix2fv(glGetUniformLocation(p, "swirl"), 1, GL_FALSE, swirl);
    check_error("uniforms");

    /* Read-back: the transposed matrix comes back column-major. */
    glGetUniformfv(p, glGetUniformLocation(p, "xform"), back);
    value("xform_read_back", "%g %g %g %g %g %g %g %g %g %g %g %g %g %g %g %g", back[0], back[1],
          back[2], back[3], back[4], back[5], back[6], back[7], back[8], back[9], back[10],
          back[11], back[12], back[13], back[14], back[15]);
    glGetUniformfv(p, glGetUniformLocation(p, "levels[2]"), back);
    value("levels2_read_back", "%g", back[0]);
    glGetUniformiv(p, glGetUniformLocation(p, "cells"), iback);
    value("cells_read_back", "%d %d", iback[0], iback[1]);
    check_error("read-back");
    /* A wrong-typed call: glUniform1i on a float is GL_INVALID_OPERATION, the value stays. */
    glUniform1i(glGetUniformLocation(p, "gain"), 3);
    check_error("glUniform1i on a float");
    glUniform1f(-1, 5.0f);
    check_error("glUniform1f at location -1 (ignored)");

    glEnableVertexAttribArray(pos);
    glVertexAttribPointer(pos, 2, GL_FLOAT, GL_FALSE, 0, pos_data);
    glEnableVertexAttribArray(rgba);
    glVertexAttribPointer(rgba, 4, GL_UNSIGNED_BYTE, GL_TRUE, 0, rgba_data);
    glEnableVertexAttribArray(5);
    glVertexAttribPointer(5, 1, GL_FLOAT, GL_FALSE, 0, weight_data);
    glVertexAttrib3f(constant, 0.05f, 0.1f, 0.0f);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glClearColor(0.2f, 0.2f, 0.2f, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glFinish();
    check_error("draw");
    save_frame("uniforms_attributes", W, H);

    /* The same with the bool set and the rgba attribute unnormalized (so 0 or 255). */
    glUniform1i(glGetUniformLocation(p, "invert"), 1);
    glVertexAttribPointer(rgba, 4, GL_UNSIGNED_BYTE, GL_FALSE, 0, rgba_data);
    glClear(GL_COLOR_BUFFER_BIT);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glFinish();
    check_error("draw inverted");
    save_frame("inverted_unnormalized", W, H);
    {
        GLint enabled = -1, size = -1, normalized = -1;
        glGetVertexAttribiv(rgba, GL_VERTEX_ATTRIB_ARRAY_ENABLED, &enabled);
        glGetVertexAttribiv(rgba, GL_VERTEX_ATTRIB_ARRAY_SIZE, &size);
        glGetVertexAttribiv(rgba, GL_VERTEX_ATTRIB_ARRAY_NORMALIZED, &normalized);
        value("rgba_array_state", "enabled %d size %d normalized %d", enabled, size, normalized);
        glGetVertexAttribfv(constant, GL_CURRENT_VERTEX_ATTRIB, back);
        value("constant_current", "%g %g %g %g", back[0], back[1], back[2], back[3]);
    }
    check_error("attribute queries");
    OSMesaDestroyContext(ctx);
    free(buffer);
    return 0;
}

/* The Lighthouse3D tutorial's setup chapters ("OpenGL Setup for GLSL", "Comm. OpenGL =>
 * GLSL") on OSMesa: setShaders with the info-log printers, a toon frame of the tutorial scene,
 * a shader that fails to compile, the uniform example, the attribute example (immediate mode
 * and vertex arrays), and cleaning up.
 *
 * usage: tutorial_setup OUT_DIR SHADER_DIR   (SHADER_DIR: the repository's shaders/tutorial) */
#include "common.h"
#include "tutorial.h"

#define W 128
#define H 128

static GLuint v, f, p;

/* The tutorial's setShaders (OpenGL 2.0 syntax) with its printers after each step; `vsrc` and
 * `fsrc` are malloc'ed sources it frees, as textFileRead's results are freed there. */
static void setShaders(char *vs, char *fs)
{
    const char *vv = vs, *ff = fs;
    v = glCreateShader(GL_VERTEX_SHADER);
    f = glCreateShader(GL_FRAGMENT_SHADER);
    glShaderSource(v, 1, &vv, NULL);
    glShaderSource(f, 1, &ff, NULL);
    free(vs);
    free(fs);
    glCompileShader(v);
    glCompileShader(f);
    value("vertex_log_printed", "%d", print_shader_info_log(v));
    value("fragment_log_printed", "%d", print_shader_info_log(f));
    p = glCreateProgram();
    glAttachShader(p, v);
    glAttachShader(p, f);
    glLinkProgram(p);
    value("program_log_printed", "%d", print_program_info_log(p));
    glUseProgram(p);
}

static GLint geti(GLenum pname)
{
    GLint x = -12345;
    glGetIntegerv(pname, &x);
    return x;
}

static void shader_status(const char *key, GLuint s)
{
    GLint st = -1, ty = -1;
    glGetShaderiv(s, GL_COMPILE_STATUS, &st);
    glGetShaderiv(s, GL_SHADER_TYPE, &ty);
    value(key, "compile %d type 0x%04x", st, ty);
}

/* A full-window quad, identity matrices. */
static void full_quad(void)
{
    glBegin(GL_QUADS);
    glNormal3f(0, 0, 1);
    glVertex2f(-1, -1);
    glVertex2f(1, -1);
    glVertex2f(1, 1);
    glVertex2f(-1, 1);
    glEnd();
}

static void identity_matrices(void)
{
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
}

static void toon_frame(const char *shader_dir)
{
    float *vertices;
    GLuint *indices;
    GLsizei n;
    char *vs = text_file_read_in(shader_dir, "toon3.vert");
    char *fs = text_file_read_in(shader_dir, "toon3.frag");
    GLint st = 0;
    setShaders(vs, fs);
    shader_status("toon_vertex", v);
    shader_status("toon_fragment", f);
    glGetProgramiv(p, GL_LINK_STATUS, &st);
    value("toon_link", "%d", st);
    value("toon_current_program_is_p", "%d", geti(GL_CURRENT_PROGRAM) == (GLint)p);
    check_error("setShaders");

    /* One frame of the tutorial scene, the torus from client-side arrays. */
    tut_state(TUT_DIRECTIONAL, W, H);
    n = tut_torus(60, 40, &vertices, &indices);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glVertexPointer(3, GL_FLOAT, TUT_STRIDE * 4, vertices);
    glNormalPointer(GL_FLOAT, TUT_STRIDE * 4, vertices + 3);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, n, GL_UNSIGNED_INT, indices);
    glFinish();
    check_error("toon frame");
    save_frame("toon3", W, H);
    glDisableClientState(GL_VERTEX_ARRAY);
    glDisableClientState(GL_NORMAL_ARRAY);
    free(vertices);
    free(indices);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
}

/* "Trouble shooting: the InfoLog": a vertex shader naming an undeclared variable. */
static void broken_shader(const char *shader_dir)
{
    GLuint good = p;
    GLint st = -1, len = 0;
    char log[4096] = "";
    char *vs = strdup("void main()\n{\n  gl_Position = ftransform() * undefinedThing;\n}\n");
    char *fs = text_file_read_in(shader_dir, "toon3.frag");
    setShaders(vs, fs);
    shader_status("broken_vertex", v);
    glGetShaderInfoLog(v, sizeof log, &len, log);
    value("broken_log_names_the_identifier", "%d", strstr(log, "undefinedThing") != NULL);
    value("broken_log_names_line_3", "%d", strstr(log, "0:3(") != NULL);
    glGetProgramiv(p, GL_LINK_STATUS, &st);
    value("broken_link", "%d", st);
    check_error("glUseProgram of a program that did not link");
    value("broken_current_program_is_the_good_one", "%d", geti(GL_CURRENT_PROGRAM) == (GLint)good);
    glDeleteProgram(p);
    glDeleteShader(v);
    glDeleteShader(f);
}

static void uniform_example(void)
{
    float sc[4] = {0.8f, 0.2f, 0.1f, 0.5f};
    float threshold[2] = {0.05f, 0.1f};
    float colors[12] = {0.1f, 0, 0, 0.1f, 0, 0.1f, 0, 0.1f, 0, 0, 0.2f, 0.2f};
    GLint loc1, loc2, loc3, loc4, loct0, loct1;
    GLfloat back[4] = {-1, -1, -1, -1};
    setShaders(strdup("void main() { gl_Position = ftransform(); }"),
               strdup("uniform float specIntensity;\n"
                      "uniform vec4 specColor;\n"
                      "uniform float t[2];\n"
                      "uniform vec4 colors[3];\n"
                      "void main() {\n"
                      "  gl_FragColor = specColor * specIntensity\n"
                      "    + vec4(t[0], t[1], 0.0, 0.0) + colors[0] + colors[1] + colors[2];\n"
                      "}\n"));
    identity_matrices();
    loc1 = glGetUniformLocation(p, "specIntensity");
    glUniform1f(loc1, 0.5f);
    loc2 = glGetUniformLocation(p, "specColor");
    glUniform4fv(loc2, 1, sc);
    loc3 = glGetUniformLocation(p, "t");
    glUniform1fv(loc3, 2, threshold);
    loc4 = glGetUniformLocation(p, "colors");
    glUniform4fv(loc4, 3, colors);
    check_error("uniforms set");
    value("uniform_locations_found", "%d %d %d %d", loc1 >= 0, loc2 >= 0, loc3 >= 0, loc4 >= 0);
    glGetUniformfv(p, loc2, back);
    value("uniform_specColor_read_back", "%g %g %g %g", back[0], back[1], back[2], back[3]);
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    full_quad();
    value_pixel("uniform_pixel", 5, 5);
    save_frame("uniforms", W, H);

    /* The alternatives: glUniform4f for specColor, the elements of t by their own names. */
    glUniform4f(loc2, 0.2f, 0.4f, 0.6f, 0.8f);
    loct0 = glGetUniformLocation(p, "t[0]");
    glUniform1f(loct0, 0.3f);
    loct1 = glGetUniformLocation(p, "t[1]");
    glUniform1f(loct1, 0.25f);
    value("uniform_t0_is_t", "%d", loct0 == loc3);
    value("uniform_t1_found", "%d", loct1 >= 0 && loct1 != loct0);
    full_quad();
    value_pixel("uniform_pixel_alternatives", 5, 5);
    /* "Once a new link process is performed all values will be reset to zero." */
    glLinkProgram(p);
    full_quad();
    value_pixel("uniform_pixel_after_relink", 5, 5);
    check_error("uniform example");
    glUseProgram(0);
    glDeleteProgram(p);
    glDeleteShader(v);
    glDeleteShader(f);
}

static const char *ATTRIB_VS = "attribute float height;\n"
                               "varying float h;\n"
                               "void main() { h = height; gl_Position = ftransform(); }\n";
static const char *ATTRIB_FS =
    "varying float h;\n"
    "void main() { gl_FragColor = vec4(h / 4.0 + 0.5, 0.0, 0.0, 1.0); }\n";

static void attribute_example(void)
{
    float vertices[8] = {-1, 1, 1, 1, -1, -1, 1, -1};
    float heights[4] = {2, 2, -2, -2};
    GLint loc;
    setShaders(strdup(ATTRIB_VS), strdup(ATTRIB_FS));
    identity_matrices();
    loc = glGetAttribLocation(p, "height");
    value("attribute_found", "%d", loc >= 0);
    glClear(GL_COLOR_BUFFER_BIT);
    glBegin(GL_TRIANGLE_STRIP);
    glVertexAttrib1f(loc, 2.0);
    glVertex2f(-1, 1);
    glVertexAttrib1f(loc, 2.0);
    glVertex2f(1, 1);
    glVertexAttrib1f(loc, -2.0);
    glVertex2f(-1, -1);
    glVertexAttrib1f(loc, -2.0);
    glVertex2f(1, -1);
    glEnd();
    check_error("attribute immediate mode");
    save_frame("attribute_immediate", W, H);

    glClear(GL_COLOR_BUFFER_BIT);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableVertexAttribArray(loc);
    glVertexPointer(2, GL_FLOAT, 0, vertices);
    glVertexAttribPointer(loc, 1, GL_FLOAT, 0, 0, heights);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glDisableVertexAttribArray(loc);
    glDisableClientState(GL_VERTEX_ARRAY);
    check_error("attribute arrays");
    save_frame("attribute_arrays", W, H);
}

/* "Cleaning up": detach and delete (deferred while attached or in use). */
static void cleaning_up(void)
{
    GLint st = -1;
    glDeleteShader(v);
    glGetShaderiv(v, GL_DELETE_STATUS, &st);
    value("cleanup_attached_shader", "is_shader %d delete_status %d", glIsShader(v), st);
    glDetachShader(p, v);
    value("cleanup_detached_shader", "is_shader %d", glIsShader(v));
    glDetachShader(p, f);
    glDeleteShader(f);
    glDeleteProgram(p);
    value("cleanup_program_in_use", "is_program %d", glIsProgram(p));
    glClear(GL_COLOR_BUFFER_BIT);
    full_quad();
    value_pixel("cleanup_still_draws", 64, 100);
    glUseProgram(0);
    value("cleanup_program_unused", "is_program %d", glIsProgram(p));
    check_error("cleanup");
    glDeleteProgram(p);
    check_error("glDeleteProgram of a deleted program");
}

int main(int argc, char **argv)
{
    unsigned char *buffer;
    OSMesaContext ctx;
    start(argc, argv);
    if (argc < 3)
        die("usage: %s OUT_DIR SHADER_DIR", argv[0]);
    ctx = make_context(W, H, &buffer);
    toon_frame(argv[2]);
    broken_shader(argv[2]);
    uniform_example();
    attribute_example();
    cleaning_up();
    OSMesaDestroyContext(ctx);
    free(buffer);
    return 0;
}

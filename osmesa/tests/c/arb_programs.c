/* ARB assembly programs through the C ABI: a lit vertex program reading state bindings
 * (state.matrix.mvp rows, state.light[0], state.material, state.lightprod) and env/local
 * parameters, a fragment program sampling a texture with TXP and discarding with KIL, a
 * vertex program with fixed fragment processing and the reverse; load errors (position and
 * string), glGetProgramivARB, parameter read-back, and the enables.
 *
 * usage: arb_programs OUT_DIR */
#include "common.h"

#define W 64
#define H 64

static const char *vp_lit =
    "!!ARBvp1.0\n"
    "ATTRIB pos = vertex.position;\n"
    "ATTRIB nrm = vertex.normal;\n"
    "PARAM mvp[4] = { state.matrix.mvp };\n"
    "PARAM mv[4] = { state.matrix.modelview.invtrans };\n"
    "PARAM light = state.light[0].position;\n"
    "PARAM half = state.light[0].half;\n"
    "PARAM amb = state.lightprod[0].ambient;\n"
    "PARAM dif = state.lightprod[0].diffuse;\n"
    "PARAM spec = state.lightprod[0].specular;\n"
    "PARAM shine = state.material.shininess;\n"
    "PARAM tint = program.env[3];\n"
    "PARAM scale = program.local[1];\n"
    "TEMP n, d, l;\n"
    "DP4 result.position.x, mvp[0], pos;\n"
    "DP4 result.position.y, mvp[1], pos;\n"
    "DP4 result.position.z, mvp[2], pos;\n"
    "DP4 result.position.w, mvp[3], pos;\n"
    "DP3 n.x, mv[0], nrm;\n"
    "DP3 n.y, mv[1], nrm;\n"
    "DP3 n.z, mv[2], nrm;\n"
    "DP3 d.w, n, n;\n"
    "RSQ d.w, d.w;\n"
    "MUL n.xyz, n, d.w;\n"
    "DP3 d.x, n, light;\n"
    "DP3 d.y, n, half;\n"
    "MOV d.w, shine.x;\n"
    "LIT l, d;\n"
    "MAD n, l.y, dif, amb;\n"
    "MAD n, l.z, spec, n;\n"
    "MUL n, n, scale;\n"
    "ADD result.color, n, tint;\n"
    "MOV result.texcoord[0], vertex.texcoord[0];\n"
    "END\n";

static const char *fp_tex =
    "!!ARBfp1.0\n"
    "TEMP t, c;\n"
    "TXP t, fragment.texcoord[0], texture[0], 2D;\n"
    "SUB c, t, program.local[0];\n"
    "KIL c.x;\n"
    "MUL result.color, t, fragment.color;\n"
    "END\n";

static const char *vp_plain =
    "!!ARBvp1.0\nOPTION ARB_position_invariant;\n"
    "SWZ result.color, vertex.color, y, x, 1, 0;\nMOV result.color.w, {1}.x;\nEND\n";

static const char *fp_plain =
    "!!ARBfp1.0\nOPTION ARB_fog_linear;\nMOV result.color, fragment.color;\nEND\n";

/* Vertex k of the quad, with its normal, colour and projective texture coordinates. */
static void corner(int k)
{
    static const float pos[4][2] = {{-0.8f, -0.8f}, {0.8f, -0.8f}, {0.8f, 0.8f}, {-0.8f, 0.8f}};
    static const float nrm[4][2] = {{0.3f, 0.2f}, {-0.3f, 0.2f}, {-0.3f, -0.2f}, {0.3f, -0.2f}};
    static const float tc[4][4] = {{0, 0, 0, 1}, {2, 0, 0, 2}, {1, 1, 0, 1}, {0, 0.5f, 0, 0.5f}};
    glNormal3f(nrm[k][0], nrm[k][1], 1);
    if (k < 2)
        glColor4f(0.9f, 0.6f, 0.3f, 1);
    else
        glColor4f(0.2f, 0.4f, 0.8f, 1);
    glTexCoord4fv(tc[k]);
    glVertex3f(pos[k][0], pos[k][1], 0);
}

/* The quad as two explicit triangles: how GL_QUADS is split is the implementation's choice
 * (Mesa and Tessera take different diagonals), and per-vertex lighting differs across it. */
static void quad(void)
{
    static const int order[6] = {0, 1, 2, 0, 2, 3};
    int i;
    glBegin(GL_TRIANGLES);
    for (i = 0; i < 6; i++)
        corner(order[i]);
    glEnd();
}

static void frame(const char *name)
{
    glClear(GL_COLOR_BUFFER_BIT);
    quad();
    glFinish();
    check_error(name);
    save_frame(name, W, H);
}

static void load(GLenum target, const char *name, const char *src)
{
    GLint pos = -2;
    glProgramStringARB(target, GL_PROGRAM_FORMAT_ASCII_ARB, (GLsizei)strlen(src), src);
    glGetIntegerv(GL_PROGRAM_ERROR_POSITION_ARB, &pos);
    value(name, "error_position %d", pos);
    check_error(name);
}

int main(int argc, char **argv)
{
    unsigned char *buffer;
    OSMesaContext ctx;
    GLuint progs[4], tex;
    GLint iv = -1;
    GLfloat f[4] = {0};
    GLdouble d[4] = {0};
    unsigned char texels[4 * 4 * 4];
    const char *bad = "!!ARBvp1.0\nTEMP a;\nMOV a, undeclared;\nEND\n";
    const GLubyte *err;
    int i;
    char got[2048];
    start(argc, argv);
    ctx = make_context(W, H, &buffer);
    glDisable(GL_DITHER);
    glClearColor(0.1f, 0.1f, 0.1f, 1);
    for (i = 0; i < 16; i++) {
        texels[4 * i + 0] = (unsigned char)(i * 16);
        texels[4 * i + 1] = (unsigned char)(255 - i * 16);
        texels[4 * i + 2] = (unsigned char)((i % 4) * 80);
        texels[4 * i + 3] = 255;
    }
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 4, 4, 0, GL_RGBA, GL_UNSIGNED_BYTE, texels);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    {
        GLfloat lpos[4] = {0.2f, 0.3f, 1, 0}, white[4] = {1, 1, 1, 1};
        GLfloat mat_amb[4] = {0.2f, 0.1f, 0.1f, 1}, mat_dif[4] = {0.6f, 0.5f, 0.3f, 1};
        glLightfv(GL_LIGHT0, GL_POSITION, lpos);
        glLightfv(GL_LIGHT0, GL_DIFFUSE, white);
        glLightfv(GL_LIGHT0, GL_SPECULAR, white);
        glMaterialfv(GL_FRONT, GL_AMBIENT, mat_amb);
        glMaterialfv(GL_FRONT, GL_DIFFUSE, mat_dif);
        glMaterialfv(GL_FRONT, GL_SPECULAR, white);
        glMaterialf(GL_FRONT, GL_SHININESS, 20);
    }
    glMatrixMode(GL_MODELVIEW);
    glRotatef(20, 0, 0, 1);

    glGenProgramsARB(4, progs);
    value("is_program_before_bind", "%d", glIsProgramARB(progs[0]));
    glBindProgramARB(GL_VERTEX_PROGRAM_ARB, progs[0]);
    value("is_program_after_bind", "%d", glIsProgramARB(progs[0]));
    load(GL_VERTEX_PROGRAM_ARB, "vp_lit", vp_lit);
    glGetProgramivARB(GL_VERTEX_PROGRAM_ARB, GL_PROGRAM_INSTRUCTIONS_ARB, &iv);
    value("vp_lit_instructions", "%d", iv);
    glGetProgramivARB(GL_VERTEX_PROGRAM_ARB, GL_PROGRAM_TEMPORARIES_ARB, &iv);
    value("vp_lit_temporaries", "%d", iv);
    glGetProgramivARB(GL_VERTEX_PROGRAM_ARB, GL_PROGRAM_LENGTH_ARB, &iv);
    value("vp_lit_length", "%d", iv);
    glGetProgramivARB(GL_VERTEX_PROGRAM_ARB, GL_PROGRAM_BINDING_ARB, &iv);
    value("vp_lit_binding_is_name", "%d", iv == (GLint)progs[0]);
    memset(got, 0, sizeof got);
    glGetProgramStringARB(GL_VERTEX_PROGRAM_ARB, GL_PROGRAM_STRING_ARB, got);
    value("vp_lit_string_matches", "%d", strncmp(got, vp_lit, sizeof got - 1) == 0);
    glProgramEnvParameter4fARB(GL_VERTEX_PROGRAM_ARB, 3, 0.05f, 0.1f, 0.0f, 0.0f);
    glProgramLocalParameter4dARB(GL_VERTEX_PROGRAM_ARB, 1, 0.9, 0.95, 1.0, 1.0);
    glGetProgramEnvParameterfvARB(GL_VERTEX_PROGRAM_ARB, 3, f);
    value("env3", "%g %g %g %g", f[0], f[1], f[2], f[3]);
    glGetProgramLocalParameterdvARB(GL_VERTEX_PROGRAM_ARB, 1, d);
    value("local1", "%g %g %g %g", d[0], d[1], d[2], d[3]);
    check_error("parameters");
    glEnable(GL_VERTEX_PROGRAM_ARB);
    value("vertex_program_enabled", "%d", glIsEnabled(GL_VERTEX_PROGRAM_ARB));
    frame("vp_lit_fixed_fragment");

    glBindProgramARB(GL_FRAGMENT_PROGRAM_ARB, progs[1]);
    load(GL_FRAGMENT_PROGRAM_ARB, "fp_tex", fp_tex);
    glGetProgramivARB(GL_FRAGMENT_PROGRAM_ARB, GL_PROGRAM_TEX_INSTRUCTIONS_ARB, &iv);
    value("fp_tex_tex_instructions", "%d", iv);
    glGetProgramivARB(GL_FRAGMENT_PROGRAM_ARB, GL_PROGRAM_ALU_INSTRUCTIONS_ARB, &iv);
    value("fp_tex_alu_instructions", "%d", iv);
    glProgramLocalParameter4fvARB(GL_FRAGMENT_PROGRAM_ARB, 0, (const GLfloat[]){0.3f, 0, 0, 0});
    glEnable(GL_FRAGMENT_PROGRAM_ARB);
    frame("vp_lit_fp_tex");

    glDisable(GL_VERTEX_PROGRAM_ARB);
    glColor4f(0.8f, 0.8f, 0.8f, 1);
    frame("fixed_vertex_fp_tex");

    glBindProgramARB(GL_VERTEX_PROGRAM_ARB, progs[2]);
    load(GL_VERTEX_PROGRAM_ARB, "vp_plain", vp_plain);
    glBindProgramARB(GL_FRAGMENT_PROGRAM_ARB, progs[3]);
    load(GL_FRAGMENT_PROGRAM_ARB, "fp_plain", fp_plain);
    glEnable(GL_VERTEX_PROGRAM_ARB);
    glFogf(GL_FOG_START, 0);
    glFogf(GL_FOG_END, 2);
    frame("vp_plain_fp_plain");

    /* A load error: GL_INVALID_OPERATION, the position of the undeclared name, a message;
     * the program keeps its previous string. */
    glProgramStringARB(GL_VERTEX_PROGRAM_ARB, GL_PROGRAM_FORMAT_ASCII_ARB, (GLsizei)strlen(bad),
                       bad);
    value("bad_error", "0x%04x", glGetError());
    glGetIntegerv(GL_PROGRAM_ERROR_POSITION_ARB, &iv);
    value("bad_error_position", "%d", iv);
    err = glGetString(GL_PROGRAM_ERROR_STRING_ARB);
    value("bad_error_string_present", "%d", err != NULL && err[0] != 0);
    frame("after_bad_load");

    /* Binding a vertex program name as a fragment program. */
    glBindProgramARB(GL_FRAGMENT_PROGRAM_ARB, progs[0]);
    value("bind_other_target_error", "0x%04x", glGetError());
    glDeleteProgramsARB(4, progs);
    value("is_program_after_delete", "%d", glIsProgramARB(progs[0]));
    check_error("delete");
    OSMesaDestroyContext(ctx);
    free(buffer);
    return 0;
}

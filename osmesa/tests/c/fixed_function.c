/* A fixed-function lit scene: three lights (directional, attenuated point, spot), materials
 * set directly and through glColorMaterial, the depth test, and a few primitives (indexed
 * triangles, quads, a fan, a strip), smooth and flat shaded, one-sided and two-sided. Lines and
 * points go in an image of their own, since GL lets their rasterization vary more.
 *
 * usage: fixed_function OUT_DIR */
#include "common.h"
#include "tutorial.h"

#define W 160
#define H 160

static void lights(void)
{
    const GLfloat white[4] = {1, 1, 1, 1}, dim[4] = {0.1f, 0.1f, 0.1f, 1};
    const GLfloat l0[4] = {-0.4f, 0.6f, 0.7f, 0};
    const GLfloat l1_pos[4] = {1.5f, -0.5f, 1.5f, 1}, l1_col[4] = {0.2f, 0.6f, 1.0f, 1};
    const GLfloat l2_pos[4] = {0, 2.5f, 0.5f, 1}, l2_dir[3] = {0, -1, -0.2f};
    const GLfloat l2_col[4] = {1.0f, 0.5f, 0.2f, 1};
    const GLfloat model_ambient[4] = {0.15f, 0.1f, 0.1f, 1};
    glEnable(GL_LIGHTING);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, model_ambient);
    glEnable(GL_LIGHT0);
    glLightfv(GL_LIGHT0, GL_POSITION, l0);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, white);
    glLightfv(GL_LIGHT0, GL_SPECULAR, white);
    glLightfv(GL_LIGHT0, GL_AMBIENT, dim);
    glEnable(GL_LIGHT1);
    glLightfv(GL_LIGHT1, GL_POSITION, l1_pos);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, l1_col);
    glLightfv(GL_LIGHT1, GL_SPECULAR, l1_col);
    glLightf(GL_LIGHT1, GL_CONSTANT_ATTENUATION, 0.5f);
    glLightf(GL_LIGHT1, GL_LINEAR_ATTENUATION, 0.2f);
    glLightf(GL_LIGHT1, GL_QUADRATIC_ATTENUATION, 0.1f);
    glEnable(GL_LIGHT2);
    glLightfv(GL_LIGHT2, GL_POSITION, l2_pos);
    glLightfv(GL_LIGHT2, GL_SPOT_DIRECTION, l2_dir);
    glLightf(GL_LIGHT2, GL_SPOT_CUTOFF, 25);
    glLightf(GL_LIGHT2, GL_SPOT_EXPONENT, 4);
    glLightfv(GL_LIGHT2, GL_DIFFUSE, l2_col);
}

static void material(float r, float g, float b, float shininess)
{
    const GLfloat amb[4] = {r * 0.3f, g * 0.3f, b * 0.3f, 1}, dif[4] = {r, g, b, 1};
    const GLfloat spec[4] = {0.7f, 0.7f, 0.7f, 1};
    glMaterialfv(GL_FRONT, GL_AMBIENT, amb);
    glMaterialfv(GL_FRONT, GL_DIFFUSE, dif);
    glMaterialfv(GL_FRONT, GL_SPECULAR, spec);
    glMaterialf(GL_FRONT, GL_SHININESS, shininess);
}

static void camera(void)
{
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glFrustum(-0.6, 0.6, -0.6, 0.6, 1.5, 20);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glTranslatef(0, -0.3f, -5);
    glRotatef(25, 1, 0, 0);
}

/* The floor as explicit triangles: GL leaves the split of a quad into triangles to the
 * implementation, and with per-vertex spot lighting the diagonal shows. */
static void floor_quad(void)
{
    int i, j, k;
    material(0.7f, 0.7f, 0.6f, 10);
    glBegin(GL_TRIANGLES);
    glNormal3f(0, 1, 0);
    for (i = -4; i < 4; i++)
        for (j = -4; j < 4; j++) {
            static const int corner[6][2] = {{0, 0}, {0, 1}, {1, 1}, {0, 0}, {1, 1}, {1, 0}};
            for (k = 0; k < 6; k++)
                glVertex3f((i + corner[k][0]) * 0.5f, -1, (j + corner[k][1]) * 0.5f);
        }
    glEnd();
}

/* A wall of quads lit by the directional light alone, with one normal: every vertex gets the
 * same colour, so any split of the quads gives the same pixels. */
static void wall(void)
{
    int i;
    glDisable(GL_LIGHT1);
    glDisable(GL_LIGHT2);
    material(0.5f, 0.8f, 0.9f, 30);
    glBegin(GL_QUADS);
    glNormal3f(0.3f, 0.2f, 0.93f);
    for (i = 0; i < 4; i++) {
        glVertex3f(-2.0f + i * 0.5f, -0.2f, -2.5f);
        glVertex3f(-1.5f + i * 0.5f, -0.2f, -2.5f);
        glVertex3f(-1.5f + i * 0.5f, 1.2f, -2.5f);
        glVertex3f(-2.0f + i * 0.5f, 1.2f, -2.5f);
    }
    glEnd();
    glEnable(GL_LIGHT1);
    glEnable(GL_LIGHT2);
}

static void torus(void)
{
    float *v;
    GLuint *ix;
    GLsizei n = tut_torus(48, 24, &v, &ix);
    material(0.9f, 0.3f, 0.2f, 60);
    glPushMatrix();
    glTranslatef(-0.6f, 0, 0);
    glRotatef(70, 1, 0, 0);
    glScalef(0.6f, 0.6f, 0.6f);
    glEnable(GL_NORMALIZE);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glVertexPointer(3, GL_FLOAT, TUT_STRIDE * 4, v);
    glNormalPointer(GL_FLOAT, TUT_STRIDE * 4, v + 3);
    glDrawElements(GL_TRIANGLES, n, GL_UNSIGNED_INT, ix);
    glDisableClientState(GL_VERTEX_ARRAY);
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisable(GL_NORMALIZE);
    glPopMatrix();
    free(v);
    free(ix);
}

/* A cone (fan) coloured through glColorMaterial, and an open band (strip). */
static void cone_and_band(void)
{
    const float pi = 3.14159265f;
    int i;
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT, GL_AMBIENT_AND_DIFFUSE);
    glPushMatrix();
    glTranslatef(0.9f, -1, 0.2f);
    glBegin(GL_TRIANGLE_FAN);
    glColor3f(0.2f, 0.9f, 0.3f);
    glNormal3f(0, 1, 0);
    glVertex3f(0, 1.4f, 0);
    for (i = 0; i <= 24; i++) {
        float a = 2 * pi * i / 24;
        glColor3f(0.2f, 0.9f - 0.02f * i, 0.3f + 0.02f * i);
        glNormal3f(cosf(a) * 0.9f, 0.45f, sinf(a) * 0.9f);
        glVertex3f(cosf(a) * 0.5f, 0, sinf(a) * 0.5f);
    }
    glEnd();
    glPopMatrix();
    glDisable(GL_COLOR_MATERIAL);
    material(0.3f, 0.4f, 0.95f, 20);
    glBegin(GL_TRIANGLE_STRIP);
    for (i = 0; i <= 16; i++) {
        float a = pi * i / 16;
        glNormal3f(cosf(a), 0, sinf(a));
        glVertex3f(cosf(a) * 1.6f, 0.3f, sinf(a) * 1.6f - 1.2f);
        glVertex3f(cosf(a) * 1.6f, -0.2f, sinf(a) * 1.6f - 1.2f);
    }
    glEnd();
}

static void lit_scene(const char *name)
{
    glClearColor(0.05f, 0.05f, 0.1f, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    camera();
    lights();
    floor_quad();
    wall();
    torus();
    cone_and_band();
    glFinish();
    check_error(name);
    save_frame(name, W, H);
}

/* Lines and points, unlit, over the depth-tested floor. */
static void lines_and_points(void)
{
    int i;
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    camera();
    floor_quad();
    glDisable(GL_LIGHTING);
    glBegin(GL_LINES);
    for (i = 0; i < 8; i++) {
        glColor3f(1, i / 8.0f, 0);
        glVertex3f(-1.8f + i * 0.45f, -1.2f, 1);
        glVertex3f(-1.5f + i * 0.4f, 1.2f, -1);
    }
    glEnd();
    glPointSize(3);
    glBegin(GL_POINTS);
    for (i = 0; i < 10; i++) {
        glColor3f(0, 1, i / 10.0f);
        glVertex3f(-1.5f + i * 0.33f, 0.8f, 0.3f);
    }
    glEnd();
    glPointSize(1);
    glFinish();
    check_error("lines and points");
    save_frame("lines_points", W, H);
}

/* GL stores light positions and spot directions in eye space: the modelview at glLight time
 * applies, and a query reads the transformed values back. */
static void light_queries(void)
{
    GLfloat p[4] = {0, 0, 0, 0}, d[3] = {0, 0, 0}, m[4] = {0, 0, 0, 0};
    glGetLightfv(GL_LIGHT1, GL_POSITION, p);
    value("light1_eye_position", "%.5f %.5f %.5f %.5f", p[0], p[1], p[2], p[3]);
    glGetLightfv(GL_LIGHT2, GL_SPOT_DIRECTION, d);
    value("light2_eye_spot_direction", "%.5f %.5f %.5f", d[0], d[1], d[2]);
    glGetMaterialfv(GL_FRONT, GL_AMBIENT, m);
    value("material_front_ambient", "%.5f %.5f %.5f %.5f", m[0], m[1], m[2], m[3]);
    glGetLightfv(GL_LIGHT2, GL_SPOT_CUTOFF, p);
    value("light2_cutoff", "%g", p[0]);
    check_error("light queries");
}

int main(int argc, char **argv)
{
    unsigned char *buffer;
    OSMesaContext ctx;
    start(argc, argv);
    ctx = make_context(W, H, &buffer);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_DITHER);
    glEnable(GL_CULL_FACE);
    lit_scene("lit_smooth");
    light_queries();
    glShadeModel(GL_FLAT);
    lit_scene("lit_flat");
    glShadeModel(GL_SMOOTH);
    /* The band's inside faces the camera: two-sided lighting lights it with flipped normals. */
    glDisable(GL_CULL_FACE);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, 1);
    glMaterialf(GL_BACK, GL_SHININESS, 5);
    lit_scene("lit_two_sided");
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, 0);
    lines_and_points();
    OSMesaDestroyContext(ctx);
    free(buffer);
    return 0;
}

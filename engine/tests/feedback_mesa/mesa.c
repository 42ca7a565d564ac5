/* Mesa's selection and feedback values for the scenes of engine/tests/feedback.rs
 * (`mesa_reference`), printed one scene a line: "name count value...".
 * Regenerate the committed reference from the repository root with
 *   cc -o /tmp/feedback_mesa engine/tests/feedback_mesa/mesa.c -lOSMesa \
 *     && /tmp/feedback_mesa > engine/tests/feedback_mesa/mesa.txt
 * (Debian libosmesa6 22.3.6 made the committed file). */
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <stdio.h>
#include <stdlib.h>

static GLfloat fb[4096];
static GLuint sel[256];

static void setup(void)
{
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, 100, 0, 100, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_LIGHTING);
    glDisable(GL_LIGHT0);
    glDisable(GL_CULL_FACE);
    glDisable(GL_TEXTURE_2D);
    glColor4f(1, 1, 1, 1);
    glNormal3f(0, 0, 1);
    glTexCoord4f(0, 0, 0, 1);
    glMatrixMode(GL_TEXTURE);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
}

static void begin_fb(GLenum type)
{
    setup();
    glFeedbackBuffer(4096, type, fb);
    glRenderMode(GL_FEEDBACK);
}

static void end_fb(const char *name)
{
    GLint n = glRenderMode(GL_RENDER);
    printf("%s %d", name, n);
    for (GLint i = 0; i < n; i++)
        printf(" %.9g", fb[i]);
    printf("\n");
}

int main(void)
{
    static unsigned char pixels[100 * 100 * 4];
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
    if (!ctx || !OSMesaMakeCurrent(ctx, pixels, GL_UNSIGNED_BYTE, 100, 100))
        return 2;

    begin_fb(GL_3D_COLOR);
    glBegin(GL_TRIANGLES);
    glColor4f(1, 0, 0, 1); glVertex3f(10, 10, 0);
    glColor4f(0, 1, 0, 0.5); glVertex3f(90, 10, 0.5);
    glColor4f(0, 0, 1, 0.25); glVertex3f(50, 80, -0.5);
    glEnd();
    end_fb("triangle");

    begin_fb(GL_3D_COLOR);
    glBegin(GL_TRIANGLES);
    glColor3f(1, 0, 0); glVertex2f(50, 10);
    glColor3f(0, 1, 0); glVertex2f(150, 10);
    glColor3f(0, 0, 1); glVertex2f(50, 90);
    glEnd();
    end_fb("clipped");

    begin_fb(GL_2D);
    glBegin(GL_POINTS); glVertex2f(1, 2); glVertex2f(-5, 2); glEnd();
    glPassThrough(7.5);
    glBegin(GL_LINE_STRIP); glVertex2f(10, 10); glVertex2f(20, 10); glVertex2f(20, 30); glEnd();
    glBegin(GL_LINES);
    glVertex2f(0, 50); glVertex2f(200, 50); glVertex2f(5, 5); glVertex2f(6, 6);
    glEnd();
    glBegin(GL_LINE_LOOP); glVertex2f(10, 10); glVertex2f(20, 10); glVertex2f(20, 30); glEnd();
    end_fb("points_lines");

    begin_fb(GL_3D_COLOR);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_CULL_FACE);
    glNormal3f(0, 0, 1);
    glBegin(GL_TRIANGLES);
    glVertex2f(10, 10); glVertex2f(20, 10); glVertex2f(10, 20);
    glVertex2f(10, 10); glVertex2f(10, 20); glVertex2f(20, 10);
    glEnd();
    end_fb("lit_culled");

    begin_fb(GL_2D);
    glBegin(GL_QUADS);
    glVertex2f(10, 10); glVertex2f(30, 10); glVertex2f(30, 30); glVertex2f(10, 30);
    glEnd();
    glBegin(GL_POLYGON);
    glVertex2f(40, 40); glVertex2f(60, 40); glVertex2f(70, 50); glVertex2f(60, 60); glVertex2f(40, 60);
    glEnd();
    end_fb("quad_polygon");

    begin_fb(GL_2D);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glBegin(GL_QUADS);
    glVertex2f(10, 10); glVertex2f(30, 10); glVertex2f(30, 30); glVertex2f(10, 30);
    glEnd();
    glPolygonMode(GL_FRONT_AND_BACK, GL_POINT);
    glBegin(GL_TRIANGLES);
    glVertex2f(50, 50); glVertex2f(60, 50); glVertex2f(50, 60);
    glEnd();
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    end_fb("polygon_modes");

    {
        GLuint tex;
        static const unsigned char white[4] = {255, 255, 255, 255};
        begin_fb(GL_4D_COLOR_TEXTURE);
        glGenTextures(1, &tex);
        glBindTexture(GL_TEXTURE_2D, tex);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, white);
        glEnable(GL_TEXTURE_2D);
        glMatrixMode(GL_TEXTURE);
        glTranslatef(0.5f, 0, 0);
        glMatrixMode(GL_MODELVIEW);
        glBegin(GL_POINTS);
        glColor4f(0.25f, 0.5f, 0.75f, 1);
        glTexCoord2f(0.25f, 0.5f);
        glVertex3f(30, 40, 0);
        glEnd();
        end_fb("texture_4d");
    }

    begin_fb(GL_3D);
    glRasterPos2f(12, 34);
    glBitmap(0, 0, 0, 0, 5, 0, NULL);
    {
        static const unsigned char px[4] = {0, 0, 0, 0};
        glDrawPixels(1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
    }
    glCopyPixels(0, 0, 1, 1, GL_COLOR);
    end_fb("raster_pos");

    {
        static const GLfloat pts[12] = {10, 10, 0, 30, 90, 0.5f, 70, 5, -0.5f, 90, 60, 0.25f};
        static const GLfloat colors[8] = {1, 0, 0, 1, 0, 0, 1, 0};
        begin_fb(GL_3D_COLOR);
        glMap1f(GL_MAP1_VERTEX_3, 2, 4, 3, 4, pts);
        glMap1f(GL_MAP1_COLOR_4, 2, 4, 4, 2, colors);
        glEnable(GL_MAP1_VERTEX_3);
        glEnable(GL_MAP1_COLOR_4);
        glMapGrid1f(8, 2, 4);
        glEvalMesh1(GL_POINT, 0, 8);
        end_fb("eval_curve");
        glDisable(GL_MAP1_VERTEX_3);
        glDisable(GL_MAP1_COLOR_4);
    }

    {
        GLint hits;
        setup();
        glSelectBuffer(256, sel);
        glRenderMode(GL_SELECT);
        glInitNames();
        glPushName(1);
        glBegin(GL_TRIANGLES);
        glVertex3f(10, 10, 0); glVertex3f(20, 10, 0); glVertex3f(10, 20, 0);
        glEnd();
        glLoadName(2);
        glBegin(GL_TRIANGLES);
        glVertex2f(200, 10); glVertex2f(220, 10); glVertex2f(200, 20);
        glEnd();
        glPushName(3);
        glBegin(GL_TRIANGLES);
        glVertex3f(10, 10, 0); glVertex3f(20, 10, -0.5f); glVertex3f(10, 20, -2);
        glEnd();
        glPopName();
        glBegin(GL_LINES);
        glVertex3f(10, 10, 0.5f); glVertex3f(20, 10, -0.5f);
        glEnd();
        hits = glRenderMode(GL_RENDER);
        printf("selection %d", hits);
        {
            GLuint *p = sel;
            for (GLint h = 0; h < hits; h++) {
                GLuint n = p[0];
                for (GLuint k = 0; k < n + 3; k++)
                    printf(" %u", p[k]);
                p += n + 3;
            }
        }
        printf("\n");
    }
    OSMesaDestroyContext(ctx);
    return 0;
}

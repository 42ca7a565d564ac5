/* Vertex buffer objects with glDrawElements: interleaved positions, normals and colours in an
 * array buffer; indices in an element buffer as GL_UNSIGNED_BYTE, _SHORT and _INT; updates by
 * glBufferSubData and glMapBuffer; glDrawRangeElements; the buffer queries; and deletion while
 * bound.
 *
 * usage: vbo OUT_DIR */
#include "common.h"

#define W 96
#define H 96

/* A 5 x 5 grid of quads over [-0.9, 0.9]^2: 36 vertices of (x, y, z, r, g, b, a) floats. */
#define GRID 6
#define FLOATS 7

static void grid(float *v)
{
    int i, j;
    for (j = 0; j < GRID; j++)
        for (i = 0; i < GRID; i++) {
            float *o = v + (j * GRID + i) * FLOATS;
            o[0] = -0.9f + 1.8f * i / (GRID - 1);
            o[1] = -0.9f + 1.8f * j / (GRID - 1);
            o[2] = 0.1f * (i - j);
            o[3] = (float)i / (GRID - 1);
            o[4] = (float)j / (GRID - 1);
            o[5] = 0.5f;
            o[6] = 1;
        }
}

/* Two triangles per grid cell. */
static int indices(unsigned *ix)
{
    int i, j, k = 0;
    for (j = 0; j + 1 < GRID; j++)
        for (i = 0; i + 1 < GRID; i++) {
            unsigned a = j * GRID + i, b = a + 1, c = a + GRID + 1, d = a + GRID;
            ix[k++] = a, ix[k++] = b, ix[k++] = c;
            ix[k++] = a, ix[k++] = c, ix[k++] = d;
        }
    return k;
}

static GLint buffer_param(GLenum target, GLenum pname)
{
    GLint x = -1;
    glGetBufferParameteriv(target, pname, &x);
    return x;
}

static void draw(const char *name, GLenum type, const void *offset, GLsizei count)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, count, type, offset);
    glFinish();
    check_error(name);
    save_frame(name, W, H);
}

int main(int argc, char **argv)
{
    unsigned char *buffer;
    OSMesaContext ctx;
    float v[GRID * GRID * FLOATS];
    unsigned ix[(GRID - 1) * (GRID - 1) * 6];
    unsigned char ix8[sizeof ix / sizeof ix[0]];
    unsigned short ix16[sizeof ix / sizeof ix[0]];
    GLuint bufs[3];
    GLint n, k, bound = -1;
    float *mapped;
    start(argc, argv);
    ctx = make_context(W, H, &buffer);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_DITHER);
    glClearColor(0, 0, 0, 1);
    grid(v);
    n = indices(ix);
    for (k = 0; k < n; k++) {
        ix8[k] = (unsigned char)ix[k];
        ix16[k] = (unsigned short)ix[k];
    }

    glGenBuffers(3, bufs);
    value("buffers_distinct", "%d", bufs[0] != bufs[1] && bufs[1] != bufs[2] && bufs[0]);
    value("is_buffer_before_bind", "%d", glIsBuffer(bufs[0]));
    glBindBuffer(GL_ARRAY_BUFFER, bufs[0]);
    value("is_buffer_after_bind", "%d", glIsBuffer(bufs[0]));
    glBufferData(GL_ARRAY_BUFFER, sizeof v, v, GL_STATIC_DRAW);
    value("array_buffer", "size %d usage 0x%04x access 0x%04x mapped %d",
          buffer_param(GL_ARRAY_BUFFER, GL_BUFFER_SIZE),
          buffer_param(GL_ARRAY_BUFFER, GL_BUFFER_USAGE),
          buffer_param(GL_ARRAY_BUFFER, GL_BUFFER_ACCESS),
          buffer_param(GL_ARRAY_BUFFER, GL_BUFFER_MAPPED));
    check_error("glGetBufferParameteriv");
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, FLOATS * 4, (const void *)0);
    glColorPointer(4, GL_FLOAT, FLOATS * 4, (const void *)(3 * 4));
    glGetIntegerv(GL_VERTEX_ARRAY_BUFFER_BINDING, &bound);
    value("vertex_array_buffer_binding_is_buffer", "%d", bound == (GLint)bufs[0]);
    check_error("glGetIntegerv(GL_VERTEX_ARRAY_BUFFER_BINDING)");

    /* Indices of each type: the element buffer holds the three index arrays back to back. */
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, bufs[1]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof ix + sizeof ix16 + sizeof ix8, NULL,
                 GL_DYNAMIC_DRAW);
    glBufferSubData(GL_ELEMENT_ARRAY_BUFFER, 0, sizeof ix, ix);
    glBufferSubData(GL_ELEMENT_ARRAY_BUFFER, sizeof ix, sizeof ix16, ix16);
    glBufferSubData(GL_ELEMENT_ARRAY_BUFFER, sizeof ix + sizeof ix16, sizeof ix8, ix8);
    check_error("element buffer");
    draw("uint", GL_UNSIGNED_INT, (const void *)0, n);
    draw("ushort", GL_UNSIGNED_SHORT, (const void *)sizeof ix, n);
    draw("ubyte", GL_UNSIGNED_BYTE, (const void *)(sizeof ix + sizeof ix16), n);
    /* The second half of the cells only, by an offset into the indices. */
    draw("uint_offset", GL_UNSIGNED_INT, (const void *)(sizeof ix / 2), n / 2);

    /* glDrawRangeElements with the exact range of the first row of cells. */
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawRangeElements(GL_TRIANGLES, 0, 2 * GRID - 1, (GRID - 1) * 6, GL_UNSIGNED_SHORT,
                        (const void *)sizeof ix);
    glFinish();
    check_error("glDrawRangeElements");
    save_frame("range", W, H);

    /* glMapBuffer: darken every colour to a quarter, then unmap and draw. */
    mapped = glMapBuffer(GL_ARRAY_BUFFER, GL_READ_WRITE);
    value("mapped_pointer", "%d", mapped != NULL);
    check_error("glMapBuffer");
    value("mapped_while_mapped", "%d access 0x%04x", buffer_param(GL_ARRAY_BUFFER, GL_BUFFER_MAPPED),
          buffer_param(GL_ARRAY_BUFFER, GL_BUFFER_ACCESS));
    if (mapped) {
        value("mapped_holds_the_data", "%d", memcmp(mapped, v, sizeof v) == 0);
        for (k = 0; k < GRID * GRID; k++) {
            mapped[k * FLOATS + 3] *= 0.25f;
            mapped[k * FLOATS + 4] *= 0.25f;
        }
    }
    value("unmap", "%d", glUnmapBuffer(GL_ARRAY_BUFFER));
    check_error("map and unmap");
    glUnmapBuffer(GL_ARRAY_BUFFER);
    check_error("unmap of an unmapped buffer");
    draw("after_map", GL_UNSIGNED_INT, (const void *)0, n);

    /* A third buffer as a second vertex source: colours only, switched in by rebinding. */
    {
        float colors[GRID * GRID * 3];
        for (k = 0; k < GRID * GRID; k++) {
            colors[k * 3] = 1;
            colors[k * 3 + 1] = (float)(k % 3) / 2;
            colors[k * 3 + 2] = 0;
        }
        glBindBuffer(GL_ARRAY_BUFFER, bufs[2]);
        glBufferData(GL_ARRAY_BUFFER, sizeof colors, colors, GL_STREAM_DRAW);
        glColorPointer(3, GL_FLOAT, 0, (const void *)0);
        draw("two_buffers", GL_UNSIGNED_INT, (const void *)0, n);
    }

    /* Deleting a bound buffer unbinds it. */
    glDeleteBuffers(1, &bufs[2]);
    bound = -1;
    glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &bound);
    value("array_binding_after_delete", "%d", bound);
    value("is_buffer_after_delete", "%d", glIsBuffer(bufs[2]));
    glDeleteBuffers(2, bufs);
    check_error("delete");
    OSMesaDestroyContext(ctx);
    free(buffer);
    return 0;
}

/* gpu_host.c: a game-toolkit host that draws a libscm scene with the GPU,
 * from triangle meshes (scm_mesh.h), no cairo: through SDL2's renderer
 * (SDL_RenderGeometryRaw, the arrays passed as they are) or through
 * OpenGL ES 2 (vertex buffers and two small shaders, for engines that
 * bring their own renderer). Drag a tug point with the mouse; the scene's
 * behaviours run every frame.
 *
 *   gpu_host SCENE.json [--renderer sdl|gles2] [--size WxH] [--still]
 *            [--short-indices] [--frames N] [--screenshot OUT.bmp]
 *
 * It prints "point NAME X Y" (window pixels) for every tug point at the
 * start and at the end, and after --frames N frames it writes the last one
 * to OUT.bmp and quits. --still: no stepping (the picture the file holds).
 * Layers (scm_mesh_batch LAYER_BEGIN/END) are offscreen render targets:
 * SDL target textures, or GL framebuffers. A GL ES 2 without 32-bit
 * indices (GL_OES_element_index_uint), or --short-indices, draws batch by
 * batch with 16-bit indices relative to the batch's first vertex. Exit status: 0, 1 for a bad
 * scene or mesh, 2 for bad arguments, 3 when no window can be opened. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <SDL.h>
#include <SDL_opengles2.h>

#include <scm/scm.h>

#include "../src/cli/view_map.h"

#define HIT 12.0     /* pixels: how near the mouse picks a tug point */
#define MARGIN 16.0  /* pixels round the picture */
#define MAX_LAYERS 8 /* nested offscreen layers; deeper ones draw directly */

typedef struct host {
    scm_file *file;
    scm_scene *scene;
    scm_display_list *list;
    scm_mesh *mesh;
    scm_mesh_options opts; /* the view: the first frame fitted to the window */
    int width, height, dragging;
    /* SDL's renderer */
    SDL_Renderer *ren;
    SDL_Texture *targets[MAX_LAYERS];
    /* GL ES 2 */
    SDL_GLContext gl;
    GLuint mesh_program, layer_program, buffers[3], fbos[MAX_LAYERS], textures[MAX_LAYERS];
    GLint size_uniform, opacity_uniform;
    int short_indices;        /* 16-bit indices, batch by batch */
    uint16_t *shorts;
    size_t cap_shorts;
} host;

static int fail(const char *what, const scm_error *err)
{
    fprintf(stderr, "gpu_host: %s: %s\n", what, err->message);
    return 1;
}

/* ---- the scene ------------------------------------------------------------ */

static int point_at(const host *h, double x, double y)
{
    size_t p;
    int best = -1;
    double best_d = HIT;
    for (p = 0; p < scm_scene_tug_point_count(h->scene); p++) {
        double pos[2], w[2];
        if (scm_scene_tug_point_position(h->scene, p, pos, NULL) != SCM_OK)
            continue;
        affine_to_window(h->opts.transform, pos, w);
        if (hypot(w[0] - x, w[1] - y) < best_d) {
            best_d = hypot(w[0] - x, w[1] - y);
            best = (int)p;
        }
    }
    return best;
}

static void drag_to(host *h, double x, double y)
{
    double goal[2];
    scm_error err;
    affine_to_picture(h->opts.transform, x, y, goal);
    if (scm_scene_tug(h->scene, (size_t)h->dragging, goal, NULL, 0, NULL, NULL, &err) != SCM_OK)
        fprintf(stderr, "gpu_host: %s\n", err.message);
}

/* The scene's picture as a mesh in window pixels. */
static int build_mesh(host *h)
{
    scm_error err;
    if (scm_scene_render(h->scene, h->list, &err) != SCM_OK)
        return fail("render", &err);
    if (scm_mesh_build(h->mesh, h->list, &h->opts, NULL, &err) != SCM_OK)
        return fail("mesh", &err);
    return 0;
}

/* ---- SDL's renderer ------------------------------------------------------ */

static SDL_BlendMode premultiplied(void)
{
    return SDL_ComposeCustomBlendMode(SDL_BLENDFACTOR_ONE, SDL_BLENDFACTOR_ONE_MINUS_SRC_ALPHA,
                                      SDL_BLENDOPERATION_ADD, SDL_BLENDFACTOR_ONE,
                                      SDL_BLENDFACTOR_ONE_MINUS_SRC_ALPHA,
                                      SDL_BLENDOPERATION_ADD);
}

static int sdl_open(host *h, SDL_Window *win)
{
    int i;
    h->ren = SDL_CreateRenderer(win, -1, SDL_RENDERER_ACCELERATED | SDL_RENDERER_TARGETTEXTURE);
    if (h->ren == NULL)
        return 0;
    for (i = 0; i < MAX_LAYERS; i++) {
        h->targets[i] = SDL_CreateTexture(h->ren, SDL_PIXELFORMAT_ABGR8888,
                                          SDL_TEXTUREACCESS_TARGET, h->width, h->height);
        /* a layer holds premultiplied colour (drawn with straight alpha
         * onto transparent black): composited as such */
        if (h->targets[i] == NULL || SDL_SetTextureBlendMode(h->targets[i], premultiplied()))
            return 0;
    }
    return 1;
}

static void sdl_draw(host *h)
{
    const float *xy = scm_mesh_xy(h->mesh);
    const SDL_Color *rgba = (const SDL_Color *)scm_mesh_rgba(h->mesh);
    const uint32_t *idx = scm_mesh_indices(h->mesh);
    int n_vertices = (int)scm_mesh_vertex_count(h->mesh), depth = 0, skipped = 0;
    size_t i;
    SDL_SetRenderTarget(h->ren, NULL);
    SDL_SetRenderDrawBlendMode(h->ren, SDL_BLENDMODE_NONE);
    SDL_SetRenderDrawColor(h->ren, 255, 255, 255, 255);
    SDL_RenderClear(h->ren);
    for (i = 0; i < scm_mesh_batch_count(h->mesh); i++) {
        scm_mesh_batch b = scm_mesh_batch_init();
        scm_mesh_batch_get(h->mesh, i, &b, NULL);
        if (b.kind == SCM_MESH_TRIANGLES) {
            SDL_RenderGeometryRaw(h->ren, NULL, xy, 2 * sizeof(float), rgba, sizeof(SDL_Color),
                                  NULL, 0, n_vertices, idx + b.first_index, (int)b.n_indices, 4);
        } else if (b.kind == SCM_MESH_LAYER_BEGIN && b.offscreen) {
            if (depth >= MAX_LAYERS) {
                skipped++;
                continue;
            }
            SDL_SetRenderTarget(h->ren, h->targets[depth++]);
            SDL_SetRenderDrawColor(h->ren, 0, 0, 0, 0);
            SDL_RenderClear(h->ren);
        } else if (b.kind == SCM_MESH_LAYER_END && b.offscreen) {
            Uint8 a = (Uint8)lrint(b.opacity * 255);
            SDL_Texture *layer;
            if (skipped > 0) {
                skipped--;
                continue;
            }
            layer = h->targets[--depth];
            SDL_SetRenderTarget(h->ren, depth > 0 ? h->targets[depth - 1] : NULL);
            SDL_SetTextureColorMod(layer, a, a, a); /* premultiplied: colour and alpha */
            SDL_SetTextureAlphaMod(layer, a);
            SDL_RenderCopy(h->ren, layer, NULL, NULL);
        }
    }
}

static int sdl_screenshot(host *h, const char *path)
{
    SDL_Surface *s = SDL_CreateRGBSurfaceWithFormat(0, h->width, h->height, 32,
                                                    SDL_PIXELFORMAT_RGBA32);
    int ok = s != NULL &&
             SDL_RenderReadPixels(h->ren, NULL, SDL_PIXELFORMAT_RGBA32, s->pixels, s->pitch) == 0 &&
             SDL_SaveBMP(s, path) == 0;
    SDL_FreeSurface(s);
    return ok;
}

/* ---- OpenGL ES 2 ---------------------------------------------------------- */

static const char mesh_vs[] =
    "attribute vec2 xy; attribute vec4 rgba; uniform vec2 size; varying vec4 colour;\n"
    "void main() { colour = vec4(rgba.rgb * rgba.a, rgba.a);\n"
    "  gl_Position = vec4(2.0 * xy.x / size.x - 1.0, 1.0 - 2.0 * xy.y / size.y, 0.0, 1.0); }\n";
static const char mesh_fs[] =
    "precision mediump float; varying vec4 colour; void main() { gl_FragColor = colour; }\n";
static const char layer_vs[] =
    "attribute vec2 xy; varying vec2 uv;\n"
    "void main() { uv = 0.5 * xy + 0.5; gl_Position = vec4(xy, 0.0, 1.0); }\n";
static const char layer_fs[] =
    "precision mediump float; uniform sampler2D layer; uniform float opacity; varying vec2 uv;\n"
    "void main() { gl_FragColor = texture2D(layer, uv) * opacity; }\n";

static GLuint compile(GLenum kind, const char *text)
{
    GLuint s = glCreateShader(kind);
    GLint ok = 0;
    glShaderSource(s, 1, &text, NULL);
    glCompileShader(s);
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[512];
        glGetShaderInfoLog(s, sizeof log, NULL, log);
        fprintf(stderr, "gpu_host: shader: %s\n", log);
        return 0;
    }
    return s;
}

static GLuint program(const char *vs, const char *fs, const char *attr0, const char *attr1)
{
    GLuint p = glCreateProgram(), v = compile(GL_VERTEX_SHADER, vs),
           f = compile(GL_FRAGMENT_SHADER, fs);
    GLint ok = 0;
    if (v == 0 || f == 0)
        return 0;
    glAttachShader(p, v);
    glAttachShader(p, f);
    glBindAttribLocation(p, 0, attr0);
    if (attr1 != NULL)
        glBindAttribLocation(p, 1, attr1);
    glLinkProgram(p);
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    return ok ? p : 0;
}

static int gl_open(host *h, SDL_Window *win)
{
    int i;
    const char *ext;
    h->gl = SDL_GL_CreateContext(win);
    if (h->gl == NULL)
        return 0;
    ext = (const char *)glGetString(GL_EXTENSIONS);
    if (ext == NULL || strstr(ext, "GL_OES_element_index_uint") == NULL)
        h->short_indices = 1;
    h->mesh_program = program(mesh_vs, mesh_fs, "xy", "rgba");
    h->layer_program = program(layer_vs, layer_fs, "xy", NULL);
    if (h->mesh_program == 0 || h->layer_program == 0)
        return 0;
    h->size_uniform = glGetUniformLocation(h->mesh_program, "size");
    h->opacity_uniform = glGetUniformLocation(h->layer_program, "opacity");
    glGenBuffers(3, h->buffers);
    glGenFramebuffers(MAX_LAYERS, h->fbos);
    glGenTextures(MAX_LAYERS, h->textures);
    for (i = 0; i < MAX_LAYERS; i++) {
        glBindTexture(GL_TEXTURE_2D, h->textures[i]);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, h->width, h->height, 0, GL_RGBA,
                     GL_UNSIGNED_BYTE, NULL);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, h->fbos[i]);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D,
                               h->textures[i], 0);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            return 0;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA); /* the shaders premultiply */
    return 1;
}

/* The mesh program, its attributes from vertex `first` on. */
static void gl_use_mesh(host *h, size_t first)
{
    glUseProgram(h->mesh_program);
    glUniform2f(h->size_uniform, (float)h->width, (float)h->height);
    glBindBuffer(GL_ARRAY_BUFFER, h->buffers[0]);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, (const void *)(first * 2 * sizeof(float)));
    glBindBuffer(GL_ARRAY_BUFFER, h->buffers[1]);
    glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, 0, (const void *)(first * 4));
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
}

/* A batch with 16-bit indices from its first vertex on (GL ES 2's core
 * index type); 0 when it has too many vertices for them. */
static int gl_draw_short(host *h, const scm_mesh_batch *b)
{
    const uint32_t *idx = scm_mesh_indices(h->mesh) + b->first_index;
    size_t i;
    if (b->n_vertices > 65536)
        return 0;
    if (b->n_indices > h->cap_shorts) {
        uint16_t *grown = realloc(h->shorts, b->n_indices * sizeof *grown);
        if (grown == NULL)
            return 0;
        h->shorts = grown;
        h->cap_shorts = b->n_indices;
    }
    for (i = 0; i < b->n_indices; i++)
        h->shorts[i] = (uint16_t)(idx[i] - b->first_vertex);
    gl_use_mesh(h, b->first_vertex);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)(2 * b->n_indices), h->shorts,
                 GL_STREAM_DRAW);
    glDrawElements(GL_TRIANGLES, (GLsizei)b->n_indices, GL_UNSIGNED_SHORT, NULL);
    return 1;
}

static void gl_draw(host *h)
{
    static const float quad[] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
    size_t i, nv = scm_mesh_vertex_count(h->mesh), ni = scm_mesh_index_count(h->mesh);
    int depth = 0, skipped = 0;
    /* the arrays as they are: one upload a frame */
    glBindBuffer(GL_ARRAY_BUFFER, h->buffers[0]);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(8 * nv), scm_mesh_xy(h->mesh), GL_STREAM_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, h->buffers[1]);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(4 * nv), scm_mesh_rgba(h->mesh), GL_STREAM_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, h->buffers[2]);
    if (!h->short_indices)
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)(4 * ni), scm_mesh_indices(h->mesh),
                     GL_STREAM_DRAW);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, h->width, h->height);
    glClearColor(1, 1, 1, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    gl_use_mesh(h, 0);
    for (i = 0; i < scm_mesh_batch_count(h->mesh); i++) {
        scm_mesh_batch b = scm_mesh_batch_init();
        scm_mesh_batch_get(h->mesh, i, &b, NULL);
        if (b.kind == SCM_MESH_TRIANGLES && h->short_indices) {
            if (!gl_draw_short(h, &b))
                fprintf(stderr, "gpu_host: batch %zu: %zu vertices is past 16-bit indices\n", i,
                        b.n_vertices);
        } else if (b.kind == SCM_MESH_TRIANGLES) {
            glDrawElements(GL_TRIANGLES, (GLsizei)b.n_indices, GL_UNSIGNED_INT,
                           (const void *)(b.first_index * sizeof(uint32_t)));
        } else if (b.kind == SCM_MESH_LAYER_BEGIN && b.offscreen) {
            if (depth >= MAX_LAYERS) {
                skipped++;
                continue;
            }
            glBindFramebuffer(GL_FRAMEBUFFER, h->fbos[depth++]);
            glClearColor(0, 0, 0, 0);
            glClear(GL_COLOR_BUFFER_BIT);
        } else if (b.kind == SCM_MESH_LAYER_END && b.offscreen) {
            if (skipped > 0) {
                skipped--;
                continue;
            }
            --depth;
            glBindFramebuffer(GL_FRAMEBUFFER, depth > 0 ? h->fbos[depth - 1] : 0);
            /* the layer, premultiplied, times its opacity */
            glUseProgram(h->layer_program);
            glUniform1f(h->opacity_uniform, (float)b.opacity);
            glBindTexture(GL_TEXTURE_2D, h->textures[depth]);
            glBindBuffer(GL_ARRAY_BUFFER, 0);
            glDisableVertexAttribArray(1);
            glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, quad);
            glDrawArrays(GL_TRIANGLES, 0, 6);
            gl_use_mesh(h, 0);
        }
    }
}

static int gl_screenshot(host *h, const char *path)
{
    SDL_Surface *s = SDL_CreateRGBSurfaceWithFormat(0, h->width, h->height, 32,
                                                    SDL_PIXELFORMAT_RGBA32);
    unsigned char *rows = malloc((size_t)h->width * (size_t)h->height * 4);
    int y, ok = s != NULL && rows != NULL;
    if (ok) {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glReadPixels(0, 0, h->width, h->height, GL_RGBA, GL_UNSIGNED_BYTE, rows);
        for (y = 0; y < h->height; y++) /* GL's rows go up */
            memcpy((unsigned char *)s->pixels + (size_t)y * (size_t)s->pitch,
                   rows + (size_t)(h->height - 1 - y) * (size_t)h->width * 4,
                   (size_t)h->width * 4);
        ok = SDL_SaveBMP(s, path) == 0;
    }
    free(rows);
    SDL_FreeSurface(s);
    return ok;
}

/* ---- the program ---------------------------------------------------------- */

static int parse_args(int argc, char **argv, const char **scene, int *gles, int *w, int *h,
                      int *still, int *shorts, long *frames, const char **shot)
{
    int i;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--renderer") == 0 && i + 1 < argc) {
            i++;
            if (strcmp(argv[i], "sdl") != 0 && strcmp(argv[i], "gles2") != 0)
                return 0;
            *gles = strcmp(argv[i], "gles2") == 0;
        } else if (strcmp(argv[i], "--size") == 0 && i + 1 < argc) {
            if (sscanf(argv[++i], "%dx%d", w, h) != 2 || *w < 64 || *h < 64 || *w > 8192 ||
                *h > 8192)
                return 0;
        } else if (strcmp(argv[i], "--frames") == 0 && i + 1 < argc) {
            *frames = strtol(argv[++i], NULL, 10);
            if (*frames < 1)
                return 0;
        } else if (strcmp(argv[i], "--screenshot") == 0 && i + 1 < argc) {
            *shot = argv[++i];
        } else if (strcmp(argv[i], "--still") == 0) {
            *still = 1;
        } else if (strcmp(argv[i], "--short-indices") == 0) {
            *shorts = 1;
        } else if (argv[i][0] != '-' && *scene == NULL) {
            *scene = argv[i];
        } else {
            return 0;
        }
    }
    return *scene != NULL;
}

static int load(host *h, const char *path)
{
    scm_error err;
    if (scm_file_load(NULL, path, &h->file, &err) != SCM_OK)
        return fail(path, &err);
    h->scene = scm_file_scene(h->file);
    if (scm_display_list_create(NULL, &h->list, &err) != SCM_OK ||
        scm_mesh_create(NULL, &h->mesh, &err) != SCM_OK)
        return fail("create", &err);
    if (scm_scene_render(h->scene, h->list, &err) != SCM_OK)
        return fail("render", &err);
    h->opts = scm_mesh_default_options();
    /* the first frame fitted to the window, kept as the view after */
    if (scm_display_list_fit(h->list, h->width, h->height, MARGIN, h->opts.transform, &err) !=
        SCM_OK)
        return fail("fit", &err);
    return 0;
}

int main(int argc, char **argv)
{
    host h;
    const char *scene = NULL, *shot = NULL;
    int gles = 0, still = 0, go = 1, status = 0;
    long frames = 0, frame = 0;
    Uint64 last;
    SDL_Window *win;
    memset(&h, 0, sizeof h);
    h.width = 800;
    h.height = 600;
    h.dragging = -1;
    if (!parse_args(argc, argv, &scene, &gles, &h.width, &h.height, &still, &h.short_indices,
                    &frames, &shot)) {
        fprintf(stderr, "usage: gpu_host SCENE.json [--renderer sdl|gles2] [--size WxH] "
                        "[--still] [--short-indices] [--frames N] [--screenshot OUT.bmp]\n");
        return 2;
    }
    if (load(&h, scene) != 0)
        return 1;
    if (SDL_Init(SDL_INIT_VIDEO) != 0) {
        fprintf(stderr, "gpu_host: no display: %s\n", SDL_GetError());
        return 3;
    }
    if (gles) {
        SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_ES);
        SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 2);
        SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 0);
    }
    win = SDL_CreateWindow(gles ? "gpu_host gles2" : "gpu_host sdl", SDL_WINDOWPOS_CENTERED,
                           SDL_WINDOWPOS_CENTERED, h.width, h.height,
                           gles ? SDL_WINDOW_OPENGL : 0);
    if (win == NULL || !(gles ? gl_open(&h, win) : sdl_open(&h, win))) {
        fprintf(stderr, "gpu_host: cannot open a %s window: %s\n", gles ? "GL ES 2" : "SDL",
                SDL_GetError());
        SDL_Quit();
        return 3;
    }
    print_window_points(h.scene, h.opts.transform);
    last = SDL_GetPerformanceCounter();
    while (go) {
        SDL_Event e;
        Uint64 now = SDL_GetPerformanceCounter();
        double dt = (double)(now - last) / (double)SDL_GetPerformanceFrequency();
        last = now;
        while (SDL_PollEvent(&e)) {
            if (e.type == SDL_QUIT || (e.type == SDL_KEYDOWN && e.key.keysym.sym == SDLK_ESCAPE))
                go = 0;
            else if (e.type == SDL_MOUSEBUTTONDOWN)
                h.dragging = point_at(&h, e.button.x, e.button.y);
            else if (e.type == SDL_MOUSEBUTTONUP)
                h.dragging = -1;
            else if (e.type == SDL_MOUSEMOTION && h.dragging >= 0)
                drag_to(&h, e.motion.x, e.motion.y);
        }
        if (!still)
            scm_scene_step(h.scene, dt < 1e-3 ? 1e-3 : dt > 0.1 ? 0.1 : dt, NULL);
        if (build_mesh(&h) != 0) {
            status = 1;
            break;
        }
        if (gles)
            gl_draw(&h);
        else
            sdl_draw(&h);
        if (frames > 0 && ++frame >= frames) {
            if (shot != NULL && !(gles ? gl_screenshot(&h, shot) : sdl_screenshot(&h, shot))) {
                fprintf(stderr, "gpu_host: cannot write %s: %s\n", shot, SDL_GetError());
                status = 1;
            }
            go = 0;
        }
        if (gles)
            SDL_GL_SwapWindow(win);
        else
            SDL_RenderPresent(h.ren);
        SDL_Delay(go ? 15 : 0);
    }
    print_window_points(h.scene, h.opts.transform);
    free(h.shorts);
    scm_mesh_destroy(h.mesh);
    scm_display_list_destroy(h.list);
    scm_file_destroy(h.file);
    if (gles)
        SDL_GL_DeleteContext(h.gl);
    else
        SDL_DestroyRenderer(h.ren);
    SDL_DestroyWindow(win);
    SDL_Quit();
    return status;
}

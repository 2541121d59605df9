/* SPDX-License-Identifier: MIT */
/* qshade-peer-osmesa - the llvmpipe peer of `make bench` (sim/bench/bench.sh): sphere-bench's
 * triangles as qshade draws them (`qshade-trade tris`: the front faces after the vertex pass,
 * screen positions on qshade's 1/16 px grid, depth, Gouraud vertex colours, eye normals, base
 * colours), drawn by Mesa's llvmpipe through OSMesa, 320x240 RGBA8, 16-bit depth (qshade's
 * z-buffer is 16-bit; --depth-bits 24, llvmpipe's Z24S8 path, takes about 5 % fewer
 * instructions: Mesa 22.3.6, frames 0 and 1, Gouraud 118.6 against 125.1, Phong 193.3 against
 * 199.3 per covered pixel), one thread. Mesa 22.3: LP_NUM_THREADS=0 rasterizes in the calling
 * thread and starts no thread; 1 starts a rasterizer thread (and a compute pool thread: 3 in
 * all), and the calling thread, all that callgrind's toggle counts, then runs about 11 % of a
 * warm Gouraud frame.
 *
 *   qshade-peer-osmesa TRIS.txt [--img DIR] [--depth-bits 16|24]
 *
 * Models, each the one qshade computes (firmware/include/qshade/light.h):
 *   gouraud  fixed function, glShadeModel(GL_SMOOTH), the vertex colours as given
 *   phong    a GLSL fragment shader: per pixel N = normalize(interpolated normal),
 *            out = clamp(C/255 (ka + kd max(0, N.L)) + ks max(0, N.H)^n) with the
 *            interpolated base colour C and the scene's unit L and H = normalize(L + V)
 * glOrtho to pixel space (w = 1: screen-linear interpolation, as qshade's), depth test on.
 *
 * Under valgrind --tool=callgrind --toggle-collect=peer_frame --dump-after=peer_frame each
 * call of peer_frame (glClear of colour and depth, the draw, glFinish: one whole frame) is one
 * dump. Per model every frame of TRIS.txt is drawn twice: a cold pass (it includes llvmpipe's
 * JIT compiles of the shader, setup and vertex variants) then a warm pass (the figure). Then,
 * not collected: covered pixels by an occlusion query and by reading back, against qshade's.
 * Output on stdout, key=value lines:
 *   renderer=GL_RENDERER   version=GL_VERSION   threads=N depth_bits=B lp_num_threads=V
 *   call=N model=M frame=K pass=cold|warm            (N: the dump's number, from 1)
 *   covered model=M frame=K query=Q readback=R qshade=C tris=N qshade_drawn=D   (D: what qshade's
 *     rasterizer got; N also counts the pieces with no pixel row, which qshade rejects first)
 *   image model=M frame=K both=P only_one=U mean_abs=A max_abs=X   (with --img: against
 *     DIR/qshade-M-K.png over the pixels both cover, per channel in 1/255; the peer's image
 *     goes to DIR/llvmpipe-M-K.png)
 * Exit 1 if the context is not llvmpipe or runs more than one thread. */
#define _POSIX_C_SOURCE 200809L /* setenv */
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <dirent.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image.h"

#if defined(__GNUC__) && !defined(__clang__)
#define NOINL __attribute__((noinline, noipa))
#else
#define NOINL __attribute__((noinline))
#endif

#define MAX_FRAMES 8
#define MAX_DIM 2048

typedef struct { GLfloat pos[3], lit[3], n[3], base[3]; } vtx;
typedef struct { int k; long n, want, qshade_cov; unsigned qshade_drawn; vtx *v; } frame_t;

static int W, H, n_frames;
static frame_t frames[MAX_FRAMES];
static double L[3], Hv[3], ka, kd, ks;
static unsigned shin;

static int read_tris(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    if (!f) { fprintf(stderr, "qshade-peer-osmesa: cannot read %s\n", path); return -1; }
    frame_t *cur = NULL;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#' || line[0] == '\n') continue;
        if (!strncmp(line, "size ", 5)) {
            if (sscanf(line + 5, "%d %d", &W, &H) != 2) goto bad;
        } else if (!strncmp(line, "light ", 6)) {
            if (sscanf(line + 6, "%lf %lf %lf %lf %lf %lf", &L[0], &L[1], &L[2], &Hv[0], &Hv[1], &Hv[2]) != 6) goto bad;
        } else if (!strncmp(line, "material ", 9)) {
            if (sscanf(line + 9, "%lf %lf %lf %u", &ka, &kd, &ks, &shin) != 4) goto bad;
        } else if (!strncmp(line, "frame ", 6)) {
            if (n_frames == MAX_FRAMES) goto bad;
            cur = &frames[n_frames++];
            long nt;
            if (sscanf(line + 6, "%d tris %ld qshade_drawn %u qshade_covered %ld", &cur->k, &nt, &cur->qshade_drawn,
                       &cur->qshade_cov) != 4 || nt < 0 || nt > 1000000)
                goto bad;
            cur->want = nt;
            cur->v = malloc((size_t)(3 * (nt ? nt : 1)) * sizeof *cur->v);
            if (!cur->v) goto bad;
        } else if (line[0] == 't' && line[1] == ' ') {
            if (!cur || cur->n == cur->want) goto bad;
            char *p = line + 2, *e;
            for (int k = 0; k < 3; k++) {
                double d[12];
                for (int j = 0; j < 12; j++, p = e) {
                    d[j] = strtod(p, &e);
                    if (e == p) goto bad;
                }
                vtx *v = &cur->v[3 * cur->n + k];
                /* z = depth / 65535 in (0, 1], larger = nearer: glOrtho(.., -1, 1) gives
                 * z_ndc = -z, so GL_LESS keeps the nearer fragment */
                v->pos[0] = (GLfloat)d[0], v->pos[1] = (GLfloat)d[1], v->pos[2] = (GLfloat)(d[2] / 65535.0);
                for (int c = 0; c < 3; c++) {
                    v->lit[c] = (GLfloat)(d[3 + c] / 255.0);
                    v->n[c] = (GLfloat)d[6 + c];
                    v->base[c] = (GLfloat)(d[9 + c] / 255.0);
                }
            }
            cur->n++;
        } else goto bad;
    }
    fclose(f);
    if (W < 1 || H < 1 || W > MAX_DIM || H > MAX_DIM || !n_frames || shin < 1) {
        fprintf(stderr, "qshade-peer-osmesa: %s: no size, light, material or frame\n", path);
        return -1;
    }
    for (int i = 0; i < n_frames; i++)
        if (frames[i].n != frames[i].want) {
            fprintf(stderr, "qshade-peer-osmesa: %s: frame %d has %ld of %ld triangles\n", path, frames[i].k, frames[i].n,
                    frames[i].want);
            return -1;
        }
    return 0;
bad:
    fprintf(stderr, "qshade-peer-osmesa: %s: malformed line: %.80s", path, line);
    fclose(f);
    return -1;
}

static const char *vs_src =
    "#version 120\n"
    "varying vec3 nrm; varying vec3 base;\n"
    "void main() { gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex; nrm = gl_Normal; base = gl_Color.rgb; }\n";
static const char *fs_src =
    "#version 120\n"
    "uniform vec3 L, H; uniform float ka, kd, ks, shin;\n"
    "varying vec3 nrm; varying vec3 base;\n"
    "void main() {\n"
    "    vec3 N = normalize(nrm);\n"
    "    float diff = ka + kd * max(dot(N, L), 0.0);\n"
    "    float spec = ks * pow(max(dot(N, H), 0.0), shin);\n"
    "    gl_FragColor = vec4(clamp(base * diff + spec, 0.0, 1.0), 1.0);\n"
    "}\n";

static GLuint compile(GLenum kind, const char *src)
{
    GLuint s = glCreateShader(kind);
    GLint ok = 0;
    glShaderSource(s, 1, &src, NULL);
    glCompileShader(s);
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024] = "";
        glGetShaderInfoLog(s, sizeof log, NULL, log);
        fprintf(stderr, "qshade-peer-osmesa: shader: %s\n", log);
        return 0;
    }
    return s;
}

static GLuint phong_program(void)
{
    GLuint v = compile(GL_VERTEX_SHADER, vs_src), f = compile(GL_FRAGMENT_SHADER, fs_src);
    if (!v || !f) return 0;
    GLuint p = glCreateProgram();
    GLint ok = 0;
    glAttachShader(p, v), glAttachShader(p, f);
    glLinkProgram(p);
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) { fprintf(stderr, "qshade-peer-osmesa: program does not link\n"); return 0; }
    glUseProgram(p);
    glUniform3f(glGetUniformLocation(p, "L"), (GLfloat)L[0], (GLfloat)L[1], (GLfloat)L[2]);
    glUniform3f(glGetUniformLocation(p, "H"), (GLfloat)Hv[0], (GLfloat)Hv[1], (GLfloat)Hv[2]);
    glUniform1f(glGetUniformLocation(p, "ka"), (GLfloat)ka);
    glUniform1f(glGetUniformLocation(p, "kd"), (GLfloat)kd);
    glUniform1f(glGetUniformLocation(p, "ks"), (GLfloat)ks);
    glUniform1f(glGetUniformLocation(p, "shin"), (GLfloat)shin);
    glUseProgram(0);
    return p;
}

/* The model's state, set once outside the measured frames (a renderer sets it per draw batch,
 * not per frame). */
static void use_model(int phong, GLuint prog)
{
    glUseProgram(phong ? prog : 0);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    if (phong) glEnableClientState(GL_NORMAL_ARRAY);
    else glDisableClientState(GL_NORMAL_ARRAY);
}

/* One frame: clear, draw every triangle from client arrays (the upload is part of the frame,
 * as qshade's vertex pass is of its), wait for the rasterizer. */
static void frame_draw(const frame_t *f, int phong)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glVertexPointer(3, GL_FLOAT, sizeof(vtx), f->v->pos);
    glColorPointer(3, GL_FLOAT, sizeof(vtx), phong ? f->v->base : f->v->lit);
    if (phong) glNormalPointer(GL_FLOAT, sizeof(vtx), f->v->n);
    glDrawArrays(GL_TRIANGLES, 0, (GLsizei)(3 * f->n));
    glFinish();
}

/* the callgrind unit (--toggle-collect=peer_frame --dump-after=peer_frame) */
void peer_frame(const frame_t *f, int phong);
NOINL void peer_frame(const frame_t *f, int phong)
{
    frame_draw(f, phong);
}

static int count_threads(void)
{
    DIR *d = opendir("/proc/self/task");
    int n = 0;
    for (struct dirent *e; d && (e = readdir(d));)
        n += e->d_name[0] != '.';
    if (d) closedir(d);
    return n;
}

int main(int argc, char **argv)
{
    const char *tris = NULL, *img = NULL;
    int depth_bits = 16;
    for (int i = 1; i < argc; i++) {
        if (i + 1 < argc && !strcmp(argv[i], "--img")) img = argv[++i];
        else if (i + 1 < argc && !strcmp(argv[i], "--depth-bits")) depth_bits = atoi(argv[++i]);
        else if (!tris && argv[i][0] != '-') tris = argv[i];
        else tris = NULL, i = argc;
    }
    if (!tris || (depth_bits != 16 && depth_bits != 24)) {
        fprintf(stderr, "usage: qshade-peer-osmesa TRIS.txt [--img DIR] [--depth-bits 16|24]\n");
        return 2;
    }
    if (read_tris(tris) != 0) return 1;
    /* before the first GL call: one thread, llvmpipe, no shader cache on disk (a cached
     * variant would make the cold pass depend on earlier runs); an explicit setting wins */
    setenv("LP_NUM_THREADS", "0", 0);
    setenv("GALLIUM_DRIVER", "llvmpipe", 0);
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 0);
    uint8_t *buf = calloc((size_t)W * (size_t)H, 4);
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, depth_bits, 0, 0, NULL);
    if (!buf || !ctx || !OSMesaMakeCurrent(ctx, buf, GL_UNSIGNED_BYTE, W, H)) {
        fprintf(stderr, "qshade-peer-osmesa: no OSMesa context\n");
        return 1;
    }
    const char *renderer = (const char *)glGetString(GL_RENDERER);
    if (!renderer || !strstr(renderer, "llvmpipe")) {
        fprintf(stderr, "qshade-peer-osmesa: renderer is %s, not llvmpipe\n", renderer ? renderer : "?");
        return 1;
    }
    GLuint prog = phong_program();
    if (!prog) return 1;
    glViewport(0, 0, W, H);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, W, H, 0, -1, 1); /* pixel space, y down as qshade's; pixel centres at +0.5 */
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glShadeModel(GL_SMOOTH);
    glDisable(GL_LIGHTING);
    glDisable(GL_CULL_FACE); /* the triangles are qshade's front faces already */
    glDisable(GL_DITHER);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glClearColor(0, 0, 0, 1);
    glClearDepth(1.0);

    static const char *const model[2] = {"gouraud", "phong"};
    int call = 0, threads = 0;
    /* model by model, cold pass then warm pass: switching the model recompiles (a gouraud
     * frame after phong frames costs 26x a warm one, as much as a cold one), so nothing comes
     * between the two passes of a model */
    for (int m = 0; m < 2; m++) {
        use_model(m, prog);
        for (int pass = 0; pass < 2; pass++) {
            for (int i = 0; i < n_frames; i++) {
                peer_frame(&frames[i], m);
                printf("call=%d model=%s frame=%d pass=%s\n", ++call, model[m], frames[i].k, pass ? "warm" : "cold");
                int t = count_threads();
                threads = t > threads ? t : threads;
            }
        }
    }
    const char *lpn = getenv("LP_NUM_THREADS"), *version = (const char *)glGetString(GL_VERSION);
    GLint zbits = 0; /* what the context got, not what was asked for */
    glGetIntegerv(GL_DEPTH_BITS, &zbits);
    printf("renderer=%s\nversion=%s\nthreads=%d depth_bits=%d lp_num_threads=%s\n", renderer, version ? version : "?",
           threads, (int)zbits, lpn ? lpn : "");

    /* not collected: coverage and the image check */
    GLuint q;
    glGenQueries(1, &q);
    uint8_t *rgb = malloc((size_t)W * (size_t)H * 3);
    int rc = rgb ? 0 : 1;
    for (int m = 0; m < 2 && rc == 0; m++) {
        use_model(m, prog);
        for (int i = 0; i < n_frames; i++) {
            glBeginQuery(GL_SAMPLES_PASSED, q);
            frame_draw(&frames[i], m);
            glEndQuery(GL_SAMPLES_PASSED);
            GLuint samples = 0;
            glGetQueryObjectuiv(q, GL_QUERY_RESULT, &samples);
            /* OSMesa's buffer is bottom-up: row y of the image is buffer row H-1-y */
            long cov = 0;
            for (int y = 0; y < H; y++)
                for (int x = 0; x < W; x++) {
                    const uint8_t *s = buf + ((size_t)(H - 1 - y) * (size_t)W + (size_t)x) * 4;
                    uint8_t *d = rgb + ((size_t)y * (size_t)W + (size_t)x) * 3;
                    d[0] = s[0], d[1] = s[1], d[2] = s[2];
                    cov += (s[0] | s[1] | s[2]) != 0; /* ambient keeps every covered pixel > 0 */
                }
            printf("covered model=%s frame=%d query=%u readback=%ld qshade=%ld tris=%ld qshade_drawn=%u\n", model[m],
                   frames[i].k, samples, cov, frames[i].qshade_cov, frames[i].n, frames[i].qshade_drawn);
            if (!img) continue;
            char path[1024], err[256];
            snprintf(path, sizeof path, "%s/llvmpipe-%s-%d.png", img, model[m], frames[i].k);
            if (qsim_image_write_rgb8(path, rgb, W, H, err, sizeof err) != 0) {
                fprintf(stderr, "qshade-peer-osmesa: %s\n", err);
                rc = 1;
                break;
            }
            snprintf(path, sizeof path, "%s/qshade-%s-%d.png", img, model[m], frames[i].k);
            uint8_t *ref = NULL;
            int rw = 0, rh = 0;
            if (qsim_image_read_rgb8(path, &ref, &rw, &rh, err, sizeof err) != 0 || rw != W || rh != H) {
                fprintf(stderr, "qshade-peer-osmesa: %s\n", rw || rh ? "qshade image of another size" : err);
                free(ref);
                rc = 1;
                break;
            }
            long both = 0, one = 0;
            double sum = 0;
            int mx = 0;
            for (size_t p = 0; p < (size_t)W * (size_t)H; p++) {
                const uint8_t *a = rgb + 3 * p, *b = ref + 3 * p;
                bool ca = (a[0] | a[1] | a[2]) != 0, cb = (b[0] | b[1] | b[2]) != 0;
                if (ca != cb) one++;
                if (!ca || !cb) continue;
                both++;
                for (int c = 0; c < 3; c++) {
                    int dd = abs((int)a[c] - (int)b[c]);
                    sum += dd;
                    mx = dd > mx ? dd : mx;
                }
            }
            printf("image model=%s frame=%d both=%ld only_one=%ld mean_abs=%.4f max_abs=%d\n", model[m], frames[i].k, both,
                   one, both ? sum / (3.0 * (double)both) : 0.0, mx);
            free(ref);
        }
    }
    free(rgb);
    OSMesaDestroyContext(ctx);
    free(buf);
    for (int i = 0; i < n_frames; i++) free(frames[i].v);
    if (threads > 1) {
        fprintf(stderr, "qshade-peer-osmesa: %d threads (LP_NUM_THREADS=%s): the count would miss work\n", threads,
                lpn ? lpn : "");
        return 1;
    }
    return rc;
}

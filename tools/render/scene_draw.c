/*
 * The GL 1.x drawing of ismpc-render's scene (scene_draw() of scene.h): ground, grid, footsteps,
 * paths, CoM markers and robot.
 *
 * Drawing order: the ground quad (writes depth), then the ground overlays (grid, footsteps,
 * paths) in painter's order with the depth test off, so that they never fight the ground for
 * depth; then the robot and the CoM markers with the depth test on, which hides whatever they
 * stand in front of.
 */
#include "scene.h"
#include "scene_internal.h"

#include <math.h>
#include <string.h>

#include <GL/gl.h>
#include <GL/glu.h>

#define MAX_GRID_LINES 2000     /* minor grid lines per direction */
#define CYLINDER_SLICES 24
#define SPHERE_SLICES 24
#define SPHERE_STACKS 16

/* colours (RGB, 0..1) */
static const float sky_rgb[3] = {0.86f, 0.91f, 0.97f};
static const float ground_rgb[3] = {0.80f, 0.80f, 0.77f};
static const float grid_rgb[3] = {0.68f, 0.68f, 0.65f};
static const float grid_major_rgb[3] = {0.52f, 0.52f, 0.50f};
static const float left_foot_rgb[3] = {0.20f, 0.42f, 0.85f};
static const float right_foot_rgb[3] = {0.85f, 0.22f, 0.20f};
static const float com_rgb[3] = {0.10f, 0.10f, 0.10f};
static const float zmp_rgb[3] = {0.05f, 0.62f, 0.20f};
/* robot bodies alternate between these by depth in the tree */
static const float body_rgb[2][3] = {{0.40f, 0.44f, 0.52f}, {0.95f, 0.56f, 0.16f}};

/* A rigid transform as a column-major 4x4 matrix. */
static void pose_matrix(const double p[3], const double R[9], double m[16])
{
    int r, c;
    for (c = 0; c < 3; c++) {
        for (r = 0; r < 3; r++)
            m[4 * c + r] = R[3 * r + c];
        m[4 * c + 3] = 0.0;
    }
    m[12] = p[0];
    m[13] = p[1];
    m[14] = p[2];
    m[15] = 1.0;
}

static void mix_rgb(const float a[3], const float b[3], double t, float out[3])
{
    int i;
    for (i = 0; i < 3; i++)
        out[i] = (float)((1.0 - t) * a[i] + t * b[i]);
}

static void draw_box(const double size[3])
{
    const double h[3] = {0.5 * size[0], 0.5 * size[1], 0.5 * size[2]};
    int axis, sign, k;
    /* corners of a face in counter-clockwise order seen from outside, over the two other axes */
    static const int around[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    glBegin(GL_QUADS);
    for (axis = 0; axis < 3; axis++) {
        const int b = (axis + 1) % 3, c = (axis + 2) % 3;
        for (sign = -1; sign <= 1; sign += 2) {
            double n[3] = {0, 0, 0};
            n[axis] = sign;
            glNormal3dv(n);
            for (k = 0; k < 4; k++) {
                const int kk = sign > 0 ? k : 3 - k;
                double v[3];
                v[axis] = sign * h[axis];
                v[b] = around[kk][0] * h[b];
                v[c] = around[kk][1] * h[c];
                glVertex3dv(v);
            }
        }
    }
    glEnd();
}

static void draw_cylinder(GLUquadric *quad, double radius, double length)
{
    glPushMatrix();
    glTranslated(0, 0, -0.5 * length);
    gluCylinder(quad, radius, radius, length, CYLINDER_SLICES, 1);
    glPushMatrix();
    glRotated(180.0, 1, 0, 0);
    gluDisk(quad, 0, radius, CYLINDER_SLICES, 1);
    glPopMatrix();
    glTranslated(0, 0, length);
    gluDisk(quad, 0, radius, CYLINDER_SLICES, 1);
    glPopMatrix();
}

static int body_has_shape(const scene_t *scene, int b)
{
    const kin_body_t *body = kin_model_body(scene->model, b);
    int k;
    for (k = 0; k < body->n_geom; k++)
        if (scene_geom_drawn(body, &body->geom[k], scene->collision_geoms))
            return 1;
    return 0;
}

/* Colour index of a body: its ancestors that show a shape, so that the colours alternate along
 * each limb however many shapeless bodies (a hip's yaw and roll links) lie between. */
static int body_shade(const scene_t *scene, int b)
{
    int shade = 0, hops = 0;
    b = kin_model_body(scene->model, b)->parent;
    while (b >= 0 && hops++ < KIN_MAX_BODIES) {
        shade += body_has_shape(scene, b);
        b = kin_model_body(scene->model, b)->parent;
    }
    return shade;
}

static void draw_robot(const scene_t *scene, const scene_pose_t *robot, const double view[16],
                       GLUquadric *quad)
{
    static const float white[3] = {1, 1, 1};
    const int nb = kin_model_num_bodies(scene->model);
    int b, k;
    for (b = 0; b < nb; b++) {
        const kin_body_t *body = kin_model_body(scene->model, b);
        double body_m[16];
        float rgb[3];
        mix_rgb(body_rgb[body_shade(scene, b) % 2], white, robot->fade, rgb);
        glColor3fv(rgb);
        pose_matrix(robot->poses[b].p, robot->poses[b].R, body_m);
        glLoadMatrixd(view);
        glMultMatrixd(body_m);
        for (k = 0; k < body->n_geom; k++) {
            const kin_geom_t *g = &body->geom[k];
            double R[9], geom_m[16];
            if (!scene_geom_drawn(body, g, scene->collision_geoms))
                continue;
            scene_unit_quat_to_R(g->quat, R);
            pose_matrix(g->pos, R, geom_m);
            glPushMatrix();
            glMultMatrixd(geom_m);
            switch (g->type) {
            case KIN_GEOM_BOX:
                draw_box(g->size);
                break;
            case KIN_GEOM_CYLINDER:
                draw_cylinder(quad, g->size[0], g->size[1]);
                break;
            case KIN_GEOM_SPHERE:
                gluSphere(quad, g->size[0], SPHERE_SLICES, SPHERE_STACKS);
                break;
            }
            glPopMatrix();
        }
    }
}

/* The ground's extent: the footsteps and the point looked at, with a border that grows with the
 * camera's distance, so that the side views show ground up to the horizon rather than its edge.
 * It does not depend on the robot, so that a picture without it has the same ground. */
static void ground_extent(const scene_t *scene, const scene_camera_t *cam, double lo[2],
                          double hi[2])
{
    double border = 0;
    int i, k;
    for (i = 0; i < 3; i++)
        border += (cam->eye[i] - cam->target[i]) * (cam->eye[i] - cam->target[i]);
    border = 4.0 * sqrt(border);
    if (border < 8.0)
        border = 8.0;
    for (i = 0; i < 2; i++)
        lo[i] = hi[i] = cam->target[i];
    for (k = 0; k < scene->n_steps; k++) {
        const double xy[2] = {scene->steps[k].x, scene->steps[k].y};
        for (i = 0; i < 2; i++) {
            if (xy[i] < lo[i])
                lo[i] = xy[i];
            if (xy[i] > hi[i])
                hi[i] = xy[i];
        }
    }
    for (i = 0; i < 2; i++) {
        lo[i] -= border;
        hi[i] += border;
    }
}

static void draw_grid(const scene_t *scene, const double lo[2], const double hi[2], double scale)
{
    const double step = scene->grid_step > 0 ? scene->grid_step : 0.1;
    int pass, axis;
    long k;
    /* minor lines first, the metre lines over them */
    for (pass = 0; pass < 2; pass++) {
        glLineWidth((GLfloat)(pass ? 1.5 * scale : 1.0 * scale));
        glColor3fv(pass ? grid_major_rgb : grid_rgb);
        glBegin(GL_LINES);
        for (axis = 0; axis < 2; axis++) {
            const long k0 = (long)ceil(lo[axis] / step), k1 = (long)floor(hi[axis] / step);
            /* a very wide view: metre lines only (the minor ones would be a grey blur) */
            if (!pass && k1 - k0 > MAX_GRID_LINES)
                continue;
            for (k = k0; k <= k1; k++) {
                const double v = (double)k * step;
                const int major = fabs(v - floor(v + 0.5)) < 1e-9;
                if (major != pass)
                    continue;
                if (axis == 0) {
                    glVertex3d(v, lo[1], 0);
                    glVertex3d(v, hi[1], 0);
                } else {
                    glVertex3d(lo[0], v, 0);
                    glVertex3d(hi[0], v, 0);
                }
            }
        }
        glEnd();
    }
}

static void draw_footsteps(const scene_t *scene, double scale)
{
    int k, j;
    for (k = 0; k < scene->n_steps; k++) {
        const scene_footstep_t *s = &scene->steps[k];
        const float *rgb = s->foot == SCENE_FOOT_LEFT ? left_foot_rgb : right_foot_rgb;
        double xy[4][2];
        float fill[3];
        /* stepped on: solid; planned: a light fill with a full-colour outline */
        mix_rgb(rgb, ground_rgb, s->planned ? 0.72 : 0.15, fill);
        scene_footprint_corners(scene, s, xy);
        glColor3fv(fill);
        glBegin(GL_QUADS);
        for (j = 0; j < 4; j++)
            glVertex3d(xy[j][0], xy[j][1], 0);
        glEnd();
        glLineWidth((GLfloat)(1.5 * scale));
        glColor3fv(rgb);
        glBegin(GL_LINE_LOOP);
        for (j = 0; j < 4; j++)
            glVertex3d(xy[j][0], xy[j][1], 0);
        glEnd();
    }
}

/* Lines unlit, spheres lit; the caller's state (lighting on, modelview = V) is left as found. */
static void draw_markers(const scene_t *scene, GLUquadric *quad, double scale)
{
    static const float white[3] = {1, 1, 1};
    int k;
    for (k = 0; k < scene->n_markers; k++) {
        const scene_marker_t *m = &scene->markers[k];
        float rgb[3];
        glDisable(GL_LIGHTING);
        mix_rgb(body_rgb[0], white, m->fade, rgb);
        glColor3fv(rgb);
        glLineWidth((GLfloat)(1.5 * scale));
        glBegin(GL_LINES);
        glVertex3d(m->com[0], m->com[1], m->com[2]);
        glVertex3d(m->com[0], m->com[1], 0);
        glEnd();
        glEnable(GL_LIGHTING);
        mix_rgb(body_rgb[1], white, m->fade, rgb);
        glColor3fv(rgb);
        glPushMatrix();
        glTranslated(m->com[0], m->com[1], m->com[2]);
        gluSphere(quad, scene->marker_radius, SPHERE_SLICES, SPHERE_STACKS);
        glPopMatrix();
    }
}

static void draw_path(const double *xyz, int n, const float rgb[3], double width)
{
    int k;
    if (n < 2)
        return;
    glLineWidth((GLfloat)width);
    glColor3fv(rgb);
    glBegin(GL_LINE_STRIP);
    for (k = 0; k < n; k++)
        glVertex3d(xyz[3 * k], xyz[3 * k + 1], 0);
    glEnd();
}

void scene_draw(const scene_t *scene, const scene_camera_t *cam, int gl_width, int gl_height,
                double line_scale)
{
    static const GLfloat light_dir[4] = {0.35f, -0.55f, 1.0f, 0.0f};  /* w = 0: directional */
    static const GLfloat light_diffuse[4] = {0.72f, 0.72f, 0.72f, 1.0f};
    static const GLfloat light_ambient[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    static const GLfloat scene_ambient[4] = {0.38f, 0.38f, 0.40f, 1.0f};
    double P[16], V[16], lo[2], hi[2];
    GLUquadric *quad;
    int r;

    glViewport(0, 0, gl_width, gl_height);
    glClearColor(sky_rgb[0], sky_rgb[1], sky_rgb[2], 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glShadeModel(GL_SMOOTH);

    scene_camera_matrices(cam, (double)gl_width / (double)gl_height, P, V);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(P);
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(V);

    /* ground: depth written, unlit */
    glDisable(GL_LIGHTING);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    ground_extent(scene, cam, lo, hi);
    glColor3fv(ground_rgb);
    glBegin(GL_QUADS);
    glVertex3d(lo[0], lo[1], 0);
    glVertex3d(hi[0], lo[1], 0);
    glVertex3d(hi[0], hi[1], 0);
    glVertex3d(lo[0], hi[1], 0);
    glEnd();

    /* on the ground, in painter's order */
    glDisable(GL_DEPTH_TEST);
    draw_grid(scene, lo, hi, line_scale);
    draw_footsteps(scene, line_scale);
    draw_path(scene->com_path, scene->n_com, com_rgb, 2.0 * line_scale);
    draw_path(scene->zmp_path, scene->n_zmp, zmp_rgb, 2.0 * line_scale);

    /* the robot: lit, depth-tested */
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_NORMALIZE);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, scene_ambient);
    glLightfv(GL_LIGHT0, GL_POSITION, light_dir);   /* in world coordinates: modelview = V */
    glLightfv(GL_LIGHT0, GL_DIFFUSE, light_diffuse);
    glLightfv(GL_LIGHT0, GL_AMBIENT, light_ambient);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    glEnable(GL_COLOR_MATERIAL);
    quad = gluNewQuadric();
    if (quad) {
        gluQuadricNormals(quad, GLU_SMOOTH);
        for (r = 0; r < scene->n_robots && scene->model; r++)
            draw_robot(scene, &scene->robots[r], V, quad);
        glLoadMatrixd(V);
        if (scene->marker_radius > 0)
            draw_markers(scene, quad, line_scale);
        gluDeleteQuadric(quad);
    }
    glDisable(GL_COLOR_MATERIAL);
    glDisable(GL_LIGHTING);
    glLoadMatrixd(V);
}

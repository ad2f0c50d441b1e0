/*
 * The scene of ismpc-render (see scene.h): camera presets, framing and their matrices, the
 * robot's pose from a state, the bounds of what is drawn. The GL drawing is in scene_draw.c.
 */
#include "scene.h"
#include "scene_internal.h"

#include <float.h>
#include <math.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define DEG (M_PI / 180.0)

/* camera presets: elevation above the ground and azimuth of the eye seen from the target */
#define SIDE_ELEVATION_DEG 10.0
#define THREE_QUARTER_AZIMUTH_DEG (-50.0)
#define THREE_QUARTER_ELEVATION_DEG 24.0
#define PERSPECTIVE_FOVY_DEG 35.0
#define FRAME_MARGIN 1.08        /* the box takes up 1 / 1.08 of the image */
#define MIN_HALF_EXTENT 0.05     /* m, a box is never framed smaller than this */



/* ---- small vector and matrix helpers -------------------------------------------------------- */

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static void normalize3(double v[3])
{
    const double n = sqrt(dot3(v, v));
    if (n > 0) {
        v[0] /= n;
        v[1] /= n;
        v[2] /= n;
    }
}

/* out = R * v, R row-major */
static void rotate(const double R[9], const double v[3], double out[3])
{
    int i;
    for (i = 0; i < 3; i++)
        out[i] = R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
}

/* out = A * B (3x3 row-major) */
static void mat3_mul(const double A[9], const double B[9], double out[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            out[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

/* out = A * B^T (3x3 row-major) */
static void mat3_mul_transposed(const double A[9], const double B[9], double out[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            out[3 * i + j] = A[3 * i] * B[3 * j] + A[3 * i + 1] * B[3 * j + 1] + A[3 * i + 2] * B[3 * j + 2];
}

/* out = A * v (4x4 column-major, v homogeneous) */
static void mat4_apply(const double A[16], const double v[4], double out[4])
{
    int r;
    for (r = 0; r < 4; r++)
        out[r] = A[r] * v[0] + A[4 + r] * v[1] + A[8 + r] * v[2] + A[12 + r] * v[3];
}

void scene_unit_quat_to_R(const double quat[4], double R[9])
{
    double q[4];
    const double n = sqrt(quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3]);
    int i;
    for (i = 0; i < 4; i++)
        q[i] = n > 0 ? quat[i] / n : (i == 0);
    kin_quat_to_R(q, R);
}

/* ---- camera --------------------------------------------------------------------------------- */

int scene_view_parse(const char *name, scene_view_t *view)
{
    if (!strcmp(name, "side"))
        *view = SCENE_VIEW_SIDE;
    else if (!strcmp(name, "top"))
        *view = SCENE_VIEW_TOP;
    else if (!strcmp(name, "three-quarter"))
        *view = SCENE_VIEW_THREE_QUARTER;
    else
        return -1;
    return 0;
}

/* The camera's axes: right, up and back (towards the eye), as in a look-at matrix. */
static void camera_axes(const double eye[3], const double target[3], const double up_hint[3],
                        double right[3], double up[3], double back[3])
{
    double forward[3];
    int i;
    for (i = 0; i < 3; i++)
        forward[i] = target[i] - eye[i];
    normalize3(forward);
    cross3(forward, up_hint, right);
    normalize3(right);
    cross3(right, forward, up);
    for (i = 0; i < 3; i++)
        back[i] = -forward[i];
}

/* The eye's direction from the target (unit), the up hint and the projection of a preset. */
static void view_direction(scene_view_t view, double dir[3], double up_hint[3], int *orthographic)
{
    double az, el;
    up_hint[0] = 0;
    up_hint[1] = 0;
    up_hint[2] = 1;
    *orthographic = 0;
    switch (view) {
    case SCENE_VIEW_TOP:
        dir[0] = 0;
        dir[1] = 0;
        dir[2] = 1;
        up_hint[1] = 1;
        up_hint[2] = 0;
        *orthographic = 1;
        break;
    case SCENE_VIEW_SIDE:
        el = SIDE_ELEVATION_DEG * DEG;
        dir[0] = 0;
        dir[1] = -cos(el);
        dir[2] = sin(el);
        break;
    case SCENE_VIEW_THREE_QUARTER:
    default:
        az = THREE_QUARTER_AZIMUTH_DEG * DEG;
        el = THREE_QUARTER_ELEVATION_DEG * DEG;
        dir[0] = cos(el) * cos(az);
        dir[1] = cos(el) * sin(az);
        dir[2] = sin(el);
        break;
    }
}

/* Framing works on spheres (a shape's bounding sphere, a box corner of radius 0), visited twice:
 * once for their extent along the camera axes (the target is its middle), once for the distance
 * or the orthographic height that keeps each one inside the view. */
typedef void (*sphere_visit_fn)(void *fit, const double centre[3], double radius);
typedef void (*sphere_source_fn)(const void *source, sphere_visit_fn visit, void *fit);

typedef struct {
    double right[3], up[3], back[3];
    int pass;
    long count;
    double lo[3], hi[3];      /* pass 0: extent along right, up, back */
    double mid[3];            /* its middle, along the same axes */
    double tan_x, tan_y, sin_x, sin_y, aspect;
    double distance;          /* pass 1: perspective eye distance needed */
    double half_height;       /* pass 1: orthographic half height needed */
    double front;             /* pass 1: largest a_back + radius (nearest to the eye) */
} fit_t;

static void fit_visit(void *fit_ptr, const double centre[3], double radius)
{
    fit_t *f = fit_ptr;
    const double a[3] = {dot3(centre, f->right), dot3(centre, f->up), dot3(centre, f->back)};
    int i;
    if (f->pass == 0) {
        for (i = 0; i < 3; i++) {
            if (a[i] - radius < f->lo[i])
                f->lo[i] = a[i] - radius;
            if (a[i] + radius > f->hi[i])
                f->hi[i] = a[i] + radius;
        }
        f->count++;
        return;
    }
    {
        const double ar = fabs(a[0] - f->mid[0]), au = fabs(a[1] - f->mid[1]);
        const double ab = a[2] - f->mid[2];
        /* inside the cone of half angle phi: depth >= offset / tan(phi) + radius / sin(phi) */
        const double dx = ab + ar / f->tan_x + radius / f->sin_x;
        const double dy = ab + au / f->tan_y + radius / f->sin_y;
        if (dx > f->distance)
            f->distance = dx;
        if (dy > f->distance)
            f->distance = dy;
        if ((ar + radius) / f->aspect > f->half_height)
            f->half_height = (ar + radius) / f->aspect;
        if (au + radius > f->half_height)
            f->half_height = au + radius;
        if (ab + radius > f->front)
            f->front = ab + radius;
    }
}

static void fit_camera(scene_view_t view, sphere_source_fn source, const void *src,
                       double aspect, double margin, scene_camera_t *cam)
{
    double dir[3], target[3], provisional[3] = {0, 0, 0};
    fit_t f;
    int i;
    memset(cam, 0, sizeof *cam);
    memset(&f, 0, sizeof f);
    view_direction(view, dir, cam->up, &cam->orthographic);
    camera_axes(dir, provisional, cam->up, f.right, f.up, f.back);  /* eye at dir, target 0 */
    for (i = 0; i < 3; i++) {
        f.lo[i] = DBL_MAX;
        f.hi[i] = -DBL_MAX;
    }
    source(src, fit_visit, &f);
    if (f.count == 0) {
        for (i = 0; i < 3; i++) {
            f.lo[i] = -0.5;
            f.hi[i] = 0.5;
        }
    }
    for (i = 0; i < 3; i++) {
        f.mid[i] = 0.5 * (f.lo[i] + f.hi[i]);
        /* never frame less than a few centimetres */
        if (f.hi[i] - f.mid[i] < MIN_HALF_EXTENT) {
            f.lo[i] = f.mid[i] - MIN_HALF_EXTENT;
            f.hi[i] = f.mid[i] + MIN_HALF_EXTENT;
        }
    }
    for (i = 0; i < 3; i++)
        target[i] = f.mid[0] * f.right[i] + f.mid[1] * f.up[i] + f.mid[2] * f.back[i];
    cam->fovy_deg = PERSPECTIVE_FOVY_DEG;
    f.aspect = aspect;
    f.tan_y = tan(0.5 * cam->fovy_deg * DEG) / margin;
    f.tan_x = f.tan_y * aspect;
    f.sin_y = sin(atan(f.tan_y));
    f.sin_x = sin(atan(f.tan_x));
    f.pass = 1;
    f.front = -DBL_MAX;
    if (f.count > 0) {
        source(src, fit_visit, &f);
    } else {
        /* the default box's corners */
        double c[3];
        int corner;
        for (corner = 0; corner < 8; corner++) {
            for (i = 0; i < 3; i++)
                c[i] = ((corner >> i & 1) ? 0.5 : -0.5);
            fit_visit(&f, c, 0.0);
        }
    }
    /* the minimum extent counts as a sphere of that size at the target */
    fit_visit(&f, target, MIN_HALF_EXTENT);
    if (cam->orthographic) {
        const double depth = f.hi[2] - f.lo[2];
        cam->half_height = f.half_height * margin;
        f.distance = f.front + 1.0;
        cam->znear = 0.5;
        cam->zfar = f.distance + depth + 1.0;
    } else {
        const double nearest = f.distance - f.front;
        cam->znear = 0.5 * nearest > 0.01 ? 0.5 * nearest : 0.01;
        /* far enough for the ground's far edge; 24-bit depth keeps ample precision */
        cam->zfar = f.distance + 100.0;
    }
    for (i = 0; i < 3; i++) {
        cam->target[i] = target[i];
        cam->eye[i] = target[i] + f.distance * dir[i];
    }
}

typedef struct {
    double lo[3], hi[3];
} box_t;

static void box_spheres(const void *src, sphere_visit_fn visit, void *fit)
{
    const box_t *b = src;
    double c[3];
    int corner, i;
    for (corner = 0; corner < 8; corner++) {
        for (i = 0; i < 3; i++)
            c[i] = (corner >> i & 1) ? b->hi[i] : b->lo[i];
        visit(fit, c, 0.0);
    }
}

void scene_camera_fit(scene_view_t view, const double lo[3], const double hi[3], double aspect,
                      scene_camera_t *cam)
{
    box_t b;
    memcpy(b.lo, lo, sizeof b.lo);
    memcpy(b.hi, hi, sizeof b.hi);
    fit_camera(view, box_spheres, &b, aspect, FRAME_MARGIN, cam);
}

void scene_camera_matrices(const scene_camera_t *cam, double aspect, double projection[16],
                           double view[16])
{
    double right[3], up[3], back[3];
    const double n = cam->znear, f = cam->zfar;
    int i;
    camera_axes(cam->eye, cam->target, cam->up, right, up, back);
    memset(view, 0, 16 * sizeof *view);
    for (i = 0; i < 3; i++) {
        view[4 * i + 0] = right[i];
        view[4 * i + 1] = up[i];
        view[4 * i + 2] = back[i];
    }
    view[12] = -dot3(right, cam->eye);
    view[13] = -dot3(up, cam->eye);
    view[14] = -dot3(back, cam->eye);
    view[15] = 1.0;

    memset(projection, 0, 16 * sizeof *projection);
    if (cam->orthographic) {
        projection[0] = 1.0 / (cam->half_height * aspect);
        projection[5] = 1.0 / cam->half_height;
        projection[10] = -2.0 / (f - n);
        projection[14] = -(f + n) / (f - n);
        projection[15] = 1.0;
    } else {
        const double cot = 1.0 / tan(0.5 * cam->fovy_deg * DEG);
        projection[0] = cot / aspect;
        projection[5] = cot;
        projection[10] = (f + n) / (n - f);
        projection[11] = -1.0;
        projection[14] = 2.0 * f * n / (n - f);
    }
}

int scene_project(const scene_camera_t *cam, int width, int height, const double p[3],
                  double pixel[2])
{
    double P[16], V[16], world[4], eye[4], clip[4];
    scene_camera_matrices(cam, (double)width / (double)height, P, V);
    world[0] = p[0];
    world[1] = p[1];
    world[2] = p[2];
    world[3] = 1.0;
    mat4_apply(V, world, eye);
    mat4_apply(P, eye, clip);
    if (clip[3] <= 0)
        return -1;
    pixel[0] = 0.5 * (clip[0] / clip[3] + 1.0) * width;
    pixel[1] = 0.5 * (1.0 - clip[1] / clip[3]) * height;
    if (pixel[0] < 0 || pixel[0] >= width || pixel[1] < 0 || pixel[1] >= height)
        return -1;
    return 0;
}

/* ---- the robot's pose ----------------------------------------------------------------------- */

int scene_robot_poses(const kin_model_t *m, int torso_frame, const double torso_pos[3],
                      const double torso_quat[4], const double *q, kin_pose_t *poses)
{
    kin_pose_t base, root_torso, world_torso;
    double offset[3];
    int i;
    if (torso_frame < 0 || torso_frame >= kin_model_num_frames(m))
        return -1;
    for (i = 0; i < 3; i++)
        if (!isfinite(torso_pos[i]))
            return -1;
    for (i = 0; i < 4; i++)
        if (!isfinite(torso_quat[i]))
            return -1;
    for (i = 0; i < kin_model_num_joints(m); i++)
        if (!isfinite(q[i]))
            return -1;
    /* the torso frame relative to the root body at q: FK from an identity base */
    memset(&base, 0, sizeof base);
    base.R[0] = base.R[4] = base.R[8] = 1.0;
    kin_fk(m, &base, q, poses);
    kin_frame_pose(m, poses, torso_frame, &root_torso);
    /* base = world_torso * inverse(root_torso) */
    for (i = 0; i < 3; i++)
        world_torso.p[i] = torso_pos[i];
    scene_unit_quat_to_R(torso_quat, world_torso.R);
    mat3_mul_transposed(world_torso.R, root_torso.R, base.R);
    rotate(base.R, root_torso.p, offset);
    for (i = 0; i < 3; i++)
        base.p[i] = world_torso.p[i] - offset[i];
    kin_fk(m, &base, q, poses);
    return 0;
}

/* Whether geometry @p g of body @p b is drawn (see scene_t.collision_geoms). */
int scene_geom_drawn(const kin_body_t *b, const kin_geom_t *g, int collision_geoms)
{
    int k, has_visual = 0;
    if (collision_geoms)
        return g->collision;
    if (!g->collision)
        return 1;
    for (k = 0; k < b->n_geom; k++)
        has_visual |= !b->geom[k].collision;
    return !has_visual;
}

/* Half extents of a shape's own bounding box. */
static void geom_half_extents(const kin_geom_t *g, double h[3])
{
    switch (g->type) {
    case KIN_GEOM_BOX:
        h[0] = 0.5 * g->size[0];
        h[1] = 0.5 * g->size[1];
        h[2] = 0.5 * g->size[2];
        break;
    case KIN_GEOM_CYLINDER:
        h[0] = h[1] = g->size[0];
        h[2] = 0.5 * g->size[1];
        break;
    case KIN_GEOM_SPHERE:
    default:
        h[0] = h[1] = h[2] = g->size[0];
        break;
    }
}

void scene_robot_bounds(const scene_t *scene, double lo[3], double hi[3])
{
    const int nb = scene->model ? kin_model_num_bodies(scene->model) : 0;
    int r, b, k, i, any = 0;
    for (i = 0; i < 3; i++) {
        lo[i] = DBL_MAX;
        hi[i] = -DBL_MAX;
    }
    for (r = 0; r < scene->n_robots; r++) {
        for (b = 0; b < nb; b++) {
            const kin_body_t *body = kin_model_body(scene->model, b);
            const kin_pose_t *pose = &scene->robots[r].poses[b];
            for (k = 0; k < body->n_geom; k++) {
                const kin_geom_t *g = &body->geom[k];
                double h[3], c[3], radius;
                if (!scene_geom_drawn(body, g, scene->collision_geoms))
                    continue;
                geom_half_extents(g, h);
                radius = sqrt(dot3(h, h));
                rotate(pose->R, g->pos, c);
                for (i = 0; i < 3; i++) {
                    c[i] += pose->p[i];
                    if (c[i] - radius < lo[i])
                        lo[i] = c[i] - radius;
                    if (c[i] + radius > hi[i])
                        hi[i] = c[i] + radius;
                }
                any = 1;
            }
            for (i = 0; i < 3; i++) {
                if (pose->p[i] < lo[i])
                    lo[i] = pose->p[i];
                if (pose->p[i] > hi[i])
                    hi[i] = pose->p[i];
            }
            any = 1;
        }
    }
    if (!any) {
        for (i = 0; i < 3; i++) {
            lo[i] = -0.5;
            hi[i] = 0.5;
        }
    }
    /* the ground below the robot, so that the feet stand on something in the picture */
    if (lo[2] > 0)
        lo[2] = 0;
}

/* Every drawn shape of every robot pose, as spheres whose convex hull holds it: a box's eight
 * corners, a cylinder's two end discs as spheres of its radius, a sphere itself. The framing
 * constraints are linear in a sphere's centre, so meeting them at these spheres meets them for
 * the whole shape. */
static void robot_spheres(const void *src, sphere_visit_fn visit, void *fit)
{
    const scene_t *scene = src;
    const int nb = scene->model ? kin_model_num_bodies(scene->model) : 0;
    int r, b, k, i, n;
    for (r = 0; r < scene->n_robots; r++) {
        for (b = 0; b < nb; b++) {
            const kin_body_t *body = kin_model_body(scene->model, b);
            const kin_pose_t *pose = &scene->robots[r].poses[b];
            for (k = 0; k < body->n_geom; k++) {
                const kin_geom_t *g = &body->geom[k];
                double h[3], Rg[9], R[9], centre[3];
                if (!scene_geom_drawn(body, g, scene->collision_geoms))
                    continue;
                geom_half_extents(g, h);
                scene_unit_quat_to_R(g->quat, Rg);
                mat3_mul(pose->R, Rg, R);
                rotate(pose->R, g->pos, centre);
                for (i = 0; i < 3; i++)
                    centre[i] += pose->p[i];
                if (g->type == KIN_GEOM_SPHERE) {
                    visit(fit, centre, g->size[0]);
                    continue;
                }
                for (n = 0; n < (g->type == KIN_GEOM_BOX ? 8 : 2); n++) {
                    double local[3], world[3];
                    if (g->type == KIN_GEOM_BOX) {
                        for (i = 0; i < 3; i++)
                            local[i] = (n >> i & 1) ? h[i] : -h[i];
                    } else {
                        local[0] = local[1] = 0;
                        local[2] = n ? h[2] : -h[2];
                    }
                    rotate(R, local, world);
                    for (i = 0; i < 3; i++)
                        world[i] += centre[i];
                    visit(fit, world, g->type == KIN_GEOM_BOX ? 0.0 : g->size[0]);
                }
            }
        }
    }
}

void scene_footprint_corners(const scene_t *scene, const scene_footstep_t *s, double xy[4][2])
{
    static const int around[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    const double c = cos(s->theta), sn = sin(s->theta);
    int k;
    for (k = 0; k < 4; k++) {
        const double u = 0.5 * around[k][0] * scene->foot_size[0];
        const double v = 0.5 * around[k][1] * scene->foot_size[1];
        xy[k][0] = s->x + c * u - sn * v;
        xy[k][1] = s->y + sn * u + c * v;
    }
}

/* A scene without robots: what is drawn of the walk instead, i.e. each marker's sphere and the
 * ground point below it, the footprints' corners and the paths' points on the ground. */
static void walk_spheres(const void *src, sphere_visit_fn visit, void *fit)
{
    const scene_t *scene = src;
    const double radius = scene->marker_radius > 0 ? scene->marker_radius : 0.0;
    int k, j;
    for (k = 0; k < scene->n_markers; k++) {
        const double *c = scene->markers[k].com;
        const double ground[3] = {c[0], c[1], 0.0};
        visit(fit, c, radius);
        visit(fit, ground, 0.0);
    }
    for (k = 0; k < scene->n_steps; k++) {
        double xy[4][2];
        scene_footprint_corners(scene, &scene->steps[k], xy);
        for (j = 0; j < 4; j++) {
            const double corner[3] = {xy[j][0], xy[j][1], 0.0};
            visit(fit, corner, 0.0);
        }
    }
    for (k = 0; k < scene->n_com; k++) {
        const double p[3] = {scene->com_path[3 * k], scene->com_path[3 * k + 1], 0.0};
        visit(fit, p, 0.0);
    }
    for (k = 0; k < scene->n_zmp; k++) {
        const double p[3] = {scene->zmp_path[3 * k], scene->zmp_path[3 * k + 1], 0.0};
        visit(fit, p, 0.0);
    }
}

void scene_camera_frame(const scene_t *scene, scene_view_t view, double aspect, double margin,
                        scene_camera_t *cam)
{
    const int robots = scene->model && scene->n_robots > 0;
    fit_camera(view, robots ? robot_spheres : walk_spheres, scene, aspect,
               margin >= 1.0 ? margin : 1.0, cam);
}

void scene_footprint_size(const kin_model_t *m, int sole_frame, const double fallback[2],
                          double size[2])
{
    const kin_frame_t *f;
    const kin_body_t *b;
    double lo[2] = {DBL_MAX, DBL_MAX}, hi[2] = {-DBL_MAX, -DBL_MAX};
    int k, corner, i, any = 0;
    size[0] = fallback[0];
    size[1] = fallback[1];
    if (sole_frame < 0 || sole_frame >= kin_model_num_frames(m))
        return;
    f = kin_model_frame(m, sole_frame);
    b = kin_model_body(m, f->body);
    for (k = 0; k < b->n_geom; k++) {
        const kin_geom_t *g = &b->geom[k];
        double h[3], R[9];
        if (!g->collision)   /* the contact shapes define the footprint */
            continue;
        geom_half_extents(g, h);
        scene_unit_quat_to_R(g->quat, R);
        for (corner = 0; corner < 8; corner++) {
            double local[3], in_body[3], rel[3], in_sole[3];
            for (i = 0; i < 3; i++)
                local[i] = (corner >> i & 1) ? h[i] : -h[i];
            rotate(R, local, in_body);
            for (i = 0; i < 3; i++)
                rel[i] = in_body[i] + g->pos[i] - f->pos[i];
            /* in_sole = f->R^T rel */
            for (i = 0; i < 3; i++)
                in_sole[i] = f->R[i] * rel[0] + f->R[3 + i] * rel[1] + f->R[6 + i] * rel[2];
            for (i = 0; i < 2; i++) {
                if (in_sole[i] < lo[i])
                    lo[i] = in_sole[i];
                if (in_sole[i] > hi[i])
                    hi[i] = in_sole[i];
            }
            any = 1;
        }
    }
    if (any && hi[0] > lo[0] && hi[1] > lo[1]) {
        size[0] = hi[0] - lo[0];
        size[1] = hi[1] - lo[1];
    }
}

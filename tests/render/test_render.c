/*
 * The renderer on known poses (no log): the robot's pose from a state, pictures that are not
 * blank and show the robot where its shapes project, a reference picture within a tolerance
 * (llvmpipe versions differ by a few grey levels: never byte-exact), determinism within one
 * machine, the PNG writer's failure paths, and the real NAO and HRP-4 models when present.
 *
 * `test_render --write-reference FILE` renders the reference picture into FILE instead (after a
 * deliberate change of the scene's look: check the picture by eye, then commit it).
 *
 * Data: RENDER_TEST_DATA (tests/render), ISMPC_MODELS (models/).
 */
#include <check.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <dirent.h>

#include <png.h>

#include "kin_model.h"
#include "render/png_write.h"
#include "render/render.h"
#include "render/scene.h"

#define REF_W 160
#define REF_H 120
#define REF_FILE "reference_three_quarter_160x120.png"
/* tolerance against the reference: mean absolute difference over every R, G, B value, and the
 * share of pixels with a channel differing by more than BIG_DIFF */
#define REF_MEAN_TOL 1.0
#define REF_BIG_DIFF 16
#define REF_BIG_SHARE 0.005
/* a robot pixel differs from the robot-less picture by more than this (sum over R, G, B) */
#define ROBOT_PIXEL_DIFF 30

/* ---- helpers -------------------------------------------------------------------------------- */

static kin_model_t *load(const char *path)
{
    kin_model_t *m = NULL;
    char err[512] = "";
    const kin_status st = kin_model_load(path, &m, err, sizeof err);
    ck_assert_msg(st == KIN_OK, "%s: %s", path, err);
    return m;
}

static int joint(const kin_model_t *m, const char *name)
{
    const int j = kin_model_find_joint(m, name);
    ck_assert_msg(j >= 0, "no joint %s", name);
    return j;
}

/* The test biped with knees bent, feet flat, arms a little forward: torso frame at (x, 0, z). */
static void biped_state(const kin_model_t *m, double x, double q[KIN_MAX_JOINTS],
                        double torso_pos[3], double torso_quat[4])
{
    static const char *const sides[2] = {"l", "r"};
    char name[32];
    int s;
    memset(q, 0, KIN_MAX_JOINTS * sizeof *q);
    for (s = 0; s < 2; s++) {
        const double swing = s ? -0.15 : 0.15;
        snprintf(name, sizeof name, "%s_hip", sides[s]);
        q[joint(m, name)] = -0.35 + swing;
        snprintf(name, sizeof name, "%s_knee", sides[s]);
        q[joint(m, name)] = 0.7;
        snprintf(name, sizeof name, "%s_ankle", sides[s]);
        q[joint(m, name)] = -0.35 - swing;
        snprintf(name, sizeof name, "%s_shoulder", sides[s]);
        q[joint(m, name)] = -0.3 - 2 * swing;
    }
    torso_pos[0] = x;
    torso_pos[1] = 0;
    torso_pos[2] = 0.34;
    /* a small yaw, so that nothing lines up with the pixel grid by accident */
    torso_quat[0] = cos(0.5 * 0.2);
    torso_quat[1] = 0;
    torso_quat[2] = 0;
    torso_quat[3] = sin(0.5 * 0.2);
}

typedef struct {
    kin_model_t *model;
    kin_pose_t poses[KIN_MAX_BODIES];
    scene_pose_t robot;
    scene_footstep_t steps[3];
    double com[6], zmp[6];
    scene_t scene;
} biped_scene_t;

static void biped_scene(biped_scene_t *b)
{
    double q[KIN_MAX_JOINTS], p[3], quat[4];
    char path[1024];
    memset(b, 0, sizeof *b);
    snprintf(path, sizeof path, "%s/biped.urdf", RENDER_TEST_DATA);
    b->model = load(path);
    biped_state(b->model, 0.0, q, p, quat);
    ck_assert_int_eq(scene_robot_poses(b->model, kin_model_find_frame(b->model, "torso"), p, quat,
                                       q, b->poses), 0);
    b->robot.poses = b->poses;
    b->robot.fade = 0;
    b->steps[0] = (scene_footstep_t){SCENE_FOOT_LEFT, 0.0, 0.06, 0.0, 0};
    b->steps[1] = (scene_footstep_t){SCENE_FOOT_RIGHT, 0.12, -0.06, 0.1, 1};
    b->steps[2] = (scene_footstep_t){SCENE_FOOT_LEFT, 0.24, 0.06, 0.2, 1};
    b->com[0] = -0.1; b->com[3] = 0.2; b->com[4] = 0.02;
    b->zmp[0] = -0.1; b->zmp[1] = 0.03; b->zmp[3] = 0.2; b->zmp[4] = -0.03;
    b->scene.model = b->model;
    b->scene.robots = &b->robot;
    b->scene.n_robots = 1;
    b->scene.steps = b->steps;
    b->scene.n_steps = 3;
    b->scene.foot_size[0] = 0.16;
    b->scene.foot_size[1] = 0.08;
    b->scene.com_path = b->com;
    b->scene.n_com = 2;
    b->scene.zmp_path = b->zmp;
    b->scene.n_zmp = 2;
    b->scene.grid_step = 0.1;
}

/* Frame the robot of @p scene for @p view and draw it, into @p rgba [w * h * 4]. */
static void draw(const scene_t *scene, scene_view_t view, int w, int h, int supersample,
                 scene_camera_t *cam, unsigned char *rgba)
{
    render_surface_t *s = NULL;
    char err[256] = "";
    int gw, gh;
    ck_assert_msg(render_begin(w, h, supersample, &s, err, sizeof err) == 0, "%s", err);
    scene_camera_frame(scene, view, (double)w / h, 1.1, cam);
    render_gl_size(s, &gw, &gh);
    scene_draw(scene, cam, gw, gh, render_supersample(s));
    ck_assert_msg(render_read_rgba(s, rgba, err, sizeof err) == 0, "%s", err);
    render_end(s);
}

/* The same camera without the robot. */
static void draw_background(const scene_t *scene, const scene_camera_t *cam, int w, int h,
                            int supersample, unsigned char *rgba)
{
    render_surface_t *s = NULL;
    char err[256] = "";
    scene_t empty = *scene;
    int gw, gh;
    ck_assert_msg(render_begin(w, h, supersample, &s, err, sizeof err) == 0, "%s", err);
    render_gl_size(s, &gw, &gh);
    empty.n_robots = 0;
    scene_draw(&empty, cam, gw, gh, render_supersample(s));
    ck_assert_msg(render_read_rgba(s, rgba, err, sizeof err) == 0, "%s", err);
    render_end(s);
}

static int pixel_diff(const unsigned char *a, const unsigned char *b, int w, int x, int y)
{
    const size_t i = ((size_t)y * (size_t)w + (size_t)x) * 4;
    return abs(a[i] - b[i]) + abs(a[i + 1] - b[i + 1]) + abs(a[i + 2] - b[i + 2]);
}

/* Read an 8-bit RGBA PNG; @return 0, -1 if unreadable. */
static int read_png(const char *path, int *w, int *h, unsigned char **rgba)
{
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path))
        return -1;
    img.format = PNG_FORMAT_RGBA;
    *rgba = malloc(PNG_IMAGE_SIZE(img));
    if (!*rgba || !png_image_finish_read(&img, NULL, *rgba, 0, NULL)) {
        free(*rgba);
        png_image_free(&img);
        return -1;
    }
    *w = (int)img.width;
    *h = (int)img.height;
    return 0;
}

/* Every shape's centre (and every body origin inside a shape, @p origins) must be drawn on a
 * robot pixel: different from the robot-less picture. */
static void check_robot_pixels(const scene_t *scene, const scene_camera_t *cam, int w, int h,
                               const unsigned char *img, const unsigned char *bg, int origins,
                               double min_radius, const char *what)
{
    const kin_model_t *m = scene->model;
    int b, k, checked = 0;
    for (b = 0; b < kin_model_num_bodies(m); b++) {
        const kin_body_t *body = kin_model_body(m, b);
        const kin_pose_t *pose = &scene->robots[0].poses[b];
        double px[2];
        for (k = 0; k < body->n_geom; k++) {
            const kin_geom_t *g = &body->geom[k];
            double c[3];
            int i;
            if (g->collision || (g->type == KIN_GEOM_BOX
                                     ? fmin(fmin(g->size[0], g->size[1]), g->size[2]) / 2
                                     : g->size[0]) < min_radius)
                continue;
            for (i = 0; i < 3; i++)
                c[i] = pose->p[i] + pose->R[3 * i] * g->pos[0] + pose->R[3 * i + 1] * g->pos[1] +
                       pose->R[3 * i + 2] * g->pos[2];
            ck_assert_msg(scene_project(cam, w, h, c, px) == 0, "%s: body %s shape %d off the "
                          "picture", what, body->name, k);
            ck_assert_msg(pixel_diff(img, bg, w, (int)px[0], (int)px[1]) > ROBOT_PIXEL_DIFF,
                          "%s: body %s shape %d centre (%.3f %.3f %.3f) at pixel (%d, %d) is not "
                          "a robot pixel (diff %d)", what, body->name, k, c[0], c[1], c[2],
                          (int)px[0], (int)px[1], pixel_diff(img, bg, w, (int)px[0], (int)px[1]));
            checked++;
        }
        if (origins) {
            ck_assert_msg(scene_project(cam, w, h, pose->p, px) == 0, "%s: %s off the picture",
                          what, body->name);
            ck_assert_msg(pixel_diff(img, bg, w, (int)px[0], (int)px[1]) > ROBOT_PIXEL_DIFF,
                          "%s: body %s origin at pixel (%d, %d) is not a robot pixel", what,
                          body->name, (int)px[0], (int)px[1]);
            checked++;
        }
    }
    ck_assert_msg(checked >= 5, "%s: only %d points checked", what, checked);
}

/* ---- tests ---------------------------------------------------------------------------------- */

START_TEST(test_pose_from_state)
{
    biped_scene_t b;
    double q[KIN_MAX_JOINTS], p[3], quat[4], R[9];
    kin_pose_t torso;
    int frame, i;
    biped_scene(&b);
    frame = kin_model_find_frame(b.model, "torso");
    biped_state(b.model, 0.3, q, p, quat);
    /* a non-unit quaternion is normalised */
    for (i = 0; i < 4; i++)
        quat[i] *= 2.0;
    quat[1] = 0.1;
    ck_assert_int_eq(scene_robot_poses(b.model, frame, p, quat, q, b.poses), 0);
    kin_frame_pose(b.model, b.poses, frame, &torso);
    {
        const double n = sqrt(quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] +
                              quat[3] * quat[3]);
        double u[4];
        for (i = 0; i < 4; i++)
            u[i] = quat[i] / n;
        kin_quat_to_R(u, R);
    }
    for (i = 0; i < 3; i++)
        ck_assert_double_eq_tol(torso.p[i], p[i], 1e-12);
    for (i = 0; i < 9; i++)
        ck_assert_double_eq_tol(torso.R[i], R[i], 1e-12);
    /* the torso frame is 5 cm above the root body's origin, along the torso's z */
    for (i = 0; i < 3; i++)
        ck_assert_double_eq_tol(b.poses[0].p[i], p[i] - 0.05 * R[3 * i + 2], 1e-12);
    /* bad input */
    ck_assert_int_eq(scene_robot_poses(b.model, -1, p, quat, q, b.poses), -1);
    q[0] = NAN;
    ck_assert_int_eq(scene_robot_poses(b.model, frame, p, quat, q, b.poses), -1);
    kin_model_free(b.model);
}
END_TEST

START_TEST(test_robot_where_projected)
{
    static const scene_view_t views[3] = {SCENE_VIEW_THREE_QUARTER, SCENE_VIEW_SIDE,
                                          SCENE_VIEW_TOP};
    static const char *const names[3] = {"three-quarter", "side", "top"};
    const int w = 240, h = 180;
    unsigned char *img = malloc((size_t)w * h * 4), *bg = malloc((size_t)w * h * 4);
    biped_scene_t b;
    int v;
    biped_scene(&b);
    /* robot on the plain ground: the footprints' colours could pass for a lit robot part */
    b.scene.n_steps = b.scene.n_com = b.scene.n_zmp = 0;
    for (v = 0; v < 3; v++) {
        scene_camera_t cam;
        long differ = 0, i;
        int distinct = 0, seen[64] = {0};
        draw(&b.scene, views[v], w, h, 2, &cam, img);
        draw_background(&b.scene, &cam, w, h, 2, bg);
        for (i = 0; i < (long)w * h; i++) {
            const int key = (img[4 * i] >> 6) << 4 | (img[4 * i + 1] >> 6) << 2 | img[4 * i + 2] >> 6;
            differ += pixel_diff(img, bg, w, (int)(i % w), (int)(i / w)) > ROBOT_PIXEL_DIFF;
            if (!seen[key]++)
                distinct++;
        }
        /* not blank: several colour classes, and the robot covers a good part of the frame */
        ck_assert_msg(distinct >= 4, "%s: %d colour classes only", names[v], distinct);
        ck_assert_msg(differ > (long)w * h / 20, "%s: only %ld robot pixels", names[v], differ);
        check_robot_pixels(&b.scene, &cam, w, h, img, bg, 1, 0.0, names[v]);
        /* and the corners are not robot */
        ck_assert_int_le(pixel_diff(img, bg, w, 0, 0), ROBOT_PIXEL_DIFF);
        ck_assert_int_le(pixel_diff(img, bg, w, w - 1, h - 1), ROBOT_PIXEL_DIFF);
    }
    free(img);
    free(bg);
    kin_model_free(b.model);
}
END_TEST

static const char *g_write_reference;  /* --write-reference FILE */

START_TEST(test_reference_picture)
{
    unsigned char *img = malloc(REF_W * REF_H * 4), *ref = NULL;
    char path[1024], err[256];
    biped_scene_t b;
    scene_camera_t cam;
    double sum = 0;
    long big = 0, i;
    int rw, rh, c;
    biped_scene(&b);
    draw(&b.scene, SCENE_VIEW_THREE_QUARTER, REF_W, REF_H, 2, &cam, img);
    if (g_write_reference) {
        ck_assert_msg(render_png_write(g_write_reference, REF_W, REF_H, img, err, sizeof err) == 0,
                      "%s", err);
        fprintf(stderr, "reference written to %s\n", g_write_reference);
    } else {
        snprintf(path, sizeof path, "%s/%s", RENDER_TEST_DATA, REF_FILE);
        ck_assert_msg(read_png(path, &rw, &rh, &ref) == 0, "%s: cannot read", path);
        ck_assert_int_eq(rw, REF_W);
        ck_assert_int_eq(rh, REF_H);
        for (i = 0; i < REF_W * REF_H; i++) {
            int worst = 0;
            for (c = 0; c < 3; c++) {
                const int d = abs(img[4 * i + c] - ref[4 * i + c]);
                sum += d;
                if (d > worst)
                    worst = d;
            }
            big += worst > REF_BIG_DIFF;
        }
        fprintf(stderr, "reference: mean abs diff %.4f grey levels, %ld of %d pixels differ by "
                        "more than %d\n", sum / (3.0 * REF_W * REF_H), big, REF_W * REF_H,
                REF_BIG_DIFF);
        ck_assert_msg(sum / (3.0 * REF_W * REF_H) < REF_MEAN_TOL, "mean abs diff %g",
                      sum / (3.0 * REF_W * REF_H));
        ck_assert_msg(big < REF_BIG_SHARE * REF_W * REF_H, "%ld pixels differ by > %d", big,
                      REF_BIG_DIFF);
    }
    free(ref);
    free(img);
    kin_model_free(b.model);
}
END_TEST

START_TEST(test_deterministic)
{
    const int w = 200, h = 150;
    unsigned char *a = malloc((size_t)w * h * 4), *b2 = malloc((size_t)w * h * 4);
    biped_scene_t b;
    scene_camera_t cam;
    biped_scene(&b);
    draw(&b.scene, SCENE_VIEW_SIDE, w, h, 2, &cam, a);
    draw(&b.scene, SCENE_VIEW_SIDE, w, h, 2, &cam, b2);
    ck_assert_int_eq(memcmp(a, b2, (size_t)w * h * 4), 0);
    free(a);
    free(b2);
    kin_model_free(b.model);
}
END_TEST

/* Names in @p dir other than "." and ".."; @return their count, the first in @p first. */
static int dir_entries(const char *dir, char *first, size_t len)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    first[0] = '\0';
    ck_assert_ptr_nonnull(d);
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        if (n++ == 0)
            snprintf(first, len, "%s", e->d_name);
    }
    closedir(d);
    return n;
}

START_TEST(test_png_writer)
{
    char dir[] = "/tmp/test_render.XXXXXX", path[1200], file[1200], err[512], name[256];
    unsigned char img[4 * 6 * 4], *back = NULL;
    FILE *f;
    int i, w, h;
    for (i = 0; i < (int)sizeof img; i++)
        img[i] = (unsigned char)(i * 7);
    for (i = 3; i < (int)sizeof img; i += 4)
        img[i] = 255;
    ck_assert_ptr_nonnull(mkdtemp(dir));
    /* round trip */
    snprintf(path, sizeof path, "%s/a.png", dir);
    ck_assert_msg(render_png_write(path, 4, 6, img, err, sizeof err) == 0, "%s", err);
    ck_assert_int_eq(read_png(path, &w, &h, &back), 0);
    ck_assert_int_eq(w, 4);
    ck_assert_int_eq(h, 6);
    ck_assert_int_eq(memcmp(back, img, sizeof img), 0);
    free(back);
    ck_assert_int_eq(unlink(path), 0);
    /* a missing directory, a regular file as a directory: errors naming the file, nothing left */
    snprintf(path, sizeof path, "%s/missing/a.png", dir);
    ck_assert_int_eq(render_png_write(path, 4, 6, img, err, sizeof err), -1);
    ck_assert_msg(strstr(err, path) && strstr(err, "No such file"), "%s", err);
    snprintf(file, sizeof file, "%s/plain", dir);
    f = fopen(file, "w");
    ck_assert_ptr_nonnull(f);
    fclose(f);
    snprintf(path, sizeof path, "%s/plain/a.png", dir);
    ck_assert_int_eq(render_png_write(path, 4, 6, img, err, sizeof err), -1);
    ck_assert_msg(strstr(err, path) != NULL, "%s", err);
    /* a directory in the way of the rename: the staged file is removed */
    snprintf(path, sizeof path, "%s/adir.png", dir);
    ck_assert_int_eq(mkdir(path, 0755), 0);
    ck_assert_int_eq(render_png_write(path, 4, 6, img, err, sizeof err), -1);
    ck_assert_msg(strstr(err, path) != NULL, "%s", err);
    ck_assert_int_eq(rmdir(path), 0);
    ck_assert_int_eq(unlink(file), 0);
    ck_assert_msg(dir_entries(dir, name, sizeof name) == 0, "left behind: %s", name);
    ck_assert_int_eq(rmdir(dir), 0);
}
END_TEST

START_TEST(test_bad_surface)
{
    render_surface_t *s = (render_surface_t *)1;
    char err[256];
    ck_assert_int_eq(render_begin(0, 10, 1, &s, err, sizeof err), -1);
    ck_assert_ptr_null(s);
    ck_assert_int_eq(render_begin(10, RENDER_MAX_SIZE + 1, 1, &s, err, sizeof err), -1);
    ck_assert_int_eq(render_begin(10, 10, 0, &s, err, sizeof err), -1);
    ck_assert_msg(strstr(err, "supersampling") != NULL, "%s", err);
    ck_assert_int_eq(render_begin(10, 10, 1, &s, err, sizeof err), 0);
    ck_assert_msg(strstr(render_renderer(s), "llvmpipe") != NULL, "renderer %s",
                  render_renderer(s));
    render_end(s);
}
END_TEST

/* NAO and HRP-4 at their nominal posture, standing on the ground: every shape of at least 1 cm
 * where it projects, from each camera. */
START_TEST(test_real_models)
{
    static const char *const robots[2] = {"nao", "hrp4"};
    static const scene_view_t views[2] = {SCENE_VIEW_THREE_QUARTER, SCENE_VIEW_SIDE};
    const int w = 320, h = 240;
    unsigned char *img = malloc((size_t)w * h * 4), *bg = malloc((size_t)w * h * 4);
    int r, v, tested = 0;
    for (r = 0; r < 2; r++) {
        char path[1024], posture[1024], err[512];
        double q[KIN_MAX_JOINTS] = {0}, quat[4] = {1, 0, 0, 0}, p[3] = {0, 0, 0};
        kin_pose_t poses[KIN_MAX_BODIES], sole, torso;
        scene_pose_t robot;
        scene_t scene;
        kin_model_t *m;
        int torso_frame;
        snprintf(path, sizeof path, "%s/%s/%s.urdf", ISMPC_MODELS, robots[r], robots[r]);
        if (access(path, R_OK) != 0) {
            fprintf(stderr, "test_real_models: %s missing, skipped\n", path);
            continue;
        }
        m = load(path);
        snprintf(posture, sizeof posture, "%s/%s/posture.conf", ISMPC_MODELS, robots[r]);
        if (access(posture, R_OK) == 0)
            ck_assert_msg(kin_posture_load(m, posture, q, err, sizeof err) == KIN_OK, "%s", err);
        torso_frame = kin_model_find_frame(m, "torso");
        ck_assert_msg(torso_frame >= 0, "%s: no torso frame", path);
        /* torso pose that puts the left sole on the ground */
        ck_assert_int_eq(scene_robot_poses(m, torso_frame, p, quat, q, poses), 0);
        kin_frame_pose(m, poses, kin_model_find_frame(m, "l_sole"), &sole);
        kin_frame_pose(m, poses, torso_frame, &torso);
        p[2] = torso.p[2] - sole.p[2];
        kin_R_to_quat(torso.R, quat);
        ck_assert_int_eq(scene_robot_poses(m, torso_frame, p, quat, q, poses), 0);
        memset(&scene, 0, sizeof scene);
        robot.poses = poses;
        robot.fade = 0;
        scene.model = m;
        scene.robots = &robot;
        scene.n_robots = 1;
        scene.grid_step = 0.1;
        for (v = 0; v < 2; v++) {
            scene_camera_t cam;
            char what[64];
            snprintf(what, sizeof what, "%s %s", robots[r], v ? "side" : "three-quarter");
            draw(&scene, views[v], w, h, 2, &cam, img);
            draw_background(&scene, &cam, w, h, 2, bg);
            check_robot_pixels(&scene, &cam, w, h, img, bg, 0, 0.01, what);
        }
        kin_model_free(m);
        tested++;
    }
    if (!tested)
        fprintf(stderr, "test_real_models: no model found under %s\n", ISMPC_MODELS);
    free(img);
    free(bg);
}
END_TEST

static Suite *render_suite(void)
{
    Suite *s = suite_create("render");
    TCase *tc = tcase_create("render");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_pose_from_state);
    tcase_add_test(tc, test_robot_where_projected);
    tcase_add_test(tc, test_reference_picture);
    tcase_add_test(tc, test_deterministic);
    tcase_add_test(tc, test_png_writer);
    tcase_add_test(tc, test_bad_surface);
    tcase_add_test(tc, test_real_models);
    suite_add_tcase(s, tc);
    return s;
}

int main(int argc, char **argv)
{
    SRunner *sr;
    int failed;
    if (argc == 3 && !strcmp(argv[1], "--write-reference")) {
        g_write_reference = argv[2];
    } else if (argc != 1) {
        fprintf(stderr, "usage: %s [--write-reference FILE]\n", argv[0]);
        return 2;
    }
    sr = srunner_create(render_suite());
    /* in-process: sanitizers and valgrind see everything */
    srunner_set_fork_status(sr, CK_NOFORK);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}

/*
 * The robot-side control library (daemons/robotctl): the robot model, the kinematic controller,
 * DCM feedback and foot force control, through their C API only.
 *
 * Fixtures (tests/data/robotctl/): chain.urdf (merging, order, frames: values computed by hand in
 * the comments below), biped.urdf (a small NAO-like biped with a mimic joint, for the IK), and
 * broken files for the error paths. The shipped NAO and HRP-4 models (models/) stand and walk a
 * synthetic CoM shift and swing; their absence is a failure.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "kin_model.h"
#include "kinctl.h"
#include "dcm_feedback.h"
#include "foot_force.h"
#include "alloc_counter.h"

static const double PI = 3.14159265358979323846;
#define DEG (PI / 180.0)

#define DATA(name) ROBOTCTL_TEST_DATA "/" name


/* Small helpers -------------------------------------------------------------------------------- */

static kin_model_t *load_ok(const char *path)
{
    kin_model_t *m = NULL;
    char err[512];
    const kin_status s = kin_model_load(path, &m, err, sizeof err);
    ck_assert_msg(s == KIN_OK, "loading %s: %s (%s)", path, kin_status_str(s), err);
    ck_assert_ptr_nonnull(m);
    return m;
}

static void load_fails(const char *path, kin_status expect, const char *must_contain)
{
    kin_model_t *m = (kin_model_t *)&m; /* must be reset to NULL */
    char err[512] = "";
    const kin_status s = kin_model_load(path, &m, err, sizeof err);
    ck_assert_msg(s == expect, "%s: got %s (%s)", path, kin_status_str(s), err);
    ck_assert_ptr_null(m);
    ck_assert_msg(strstr(err, path) != NULL, "message does not name the file: '%s'", err);
    ck_assert_msg(strstr(err, must_contain) != NULL, "message does not name '%s': '%s'",
                  must_contain, err);
}

static void rot_axis(const double axis[3], double angle, double R[9])
{
    const double n = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    const double x = axis[0] / n, y = axis[1] / n, z = axis[2] / n;
    const double c = cos(angle), s = sin(angle), t = 1.0 - c;
    R[0] = t * x * x + c;
    R[1] = t * x * y - s * z;
    R[2] = t * x * z + s * y;
    R[3] = t * x * y + s * z;
    R[4] = t * y * y + c;
    R[5] = t * y * z - s * x;
    R[6] = t * x * z - s * y;
    R[7] = t * y * z + s * x;
    R[8] = t * z * z + c;
}

static void rot_z(double yaw, double R[9])
{
    const double z[3] = {0.0, 0.0, 1.0};
    rot_axis(z, yaw, R);
}

static void mat_mul(const double A[9], const double B[9], double C[9])
{
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            C[3 * i + j] = 0.0;
            for (k = 0; k < 3; k++)
                C[3 * i + j] += A[3 * i + k] * B[3 * k + j];
        }
}

/* the rotation vector of A B^T for nearby A, B (small-angle vee) */
static void rot_diff(const double A[9], const double B[9], double w[3])
{
    double Bt[9], D[9];
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            Bt[3 * i + j] = B[3 * j + i];
    mat_mul(A, Bt, D);
    w[0] = 0.5 * (D[7] - D[5]);
    w[1] = 0.5 * (D[2] - D[6]);
    w[2] = 0.5 * (D[3] - D[1]);
}

/* angle of the rotation A B^T */
static double rot_angle(const double A[9], const double B[9])
{
    double Bt[9], D[9], c;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            Bt[3 * i + j] = B[3 * j + i];
    mat_mul(A, Bt, D);
    c = 0.5 * (D[0] + D[4] + D[8] - 1.0);
    return acos(c > 1.0 ? 1.0 : c < -1.0 ? -1.0 : c);
}

static double dist3(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

static kin_pose_t pose_identity(void)
{
    kin_pose_t p;
    memset(&p, 0, sizeof p);
    p.R[0] = p.R[4] = p.R[8] = 1.0;
    return p;
}

static void assert_vec3(const double *v, double x, double y, double z, double tol)
{
    ck_assert_double_eq_tol(v[0], x, tol);
    ck_assert_double_eq_tol(v[1], y, tol);
    ck_assert_double_eq_tol(v[2], z, tol);
}

static void assert_mat3(const double *R, const double *E, double tol)
{
    int i;
    for (i = 0; i < 9; i++)
        ck_assert_double_eq_tol(R[i], E[i], tol);
}

static unsigned long rng_state = 12345u;
static double urand(double lo, double hi)
{
    rng_state = rng_state * 6364136223846793005ul + 1442695040888963407ul;
    return lo + (hi - lo) * (double)(rng_state >> 11) / 9007199254740992.0;
}

static int file_exists(const char *path)
{
    FILE *f = fopen(path, "r");
    if (f)
        fclose(f);
    return f != NULL;
}

/* Loader --------------------------------------------------------------------------------------- */

START_TEST(test_chain_order_follows_the_file)
{
    kin_model_t *m = load_ok(DATA("chain.urdf"));
    static const char *bodies[] = {"base", "link_a", "link_b", "slider", "link_m"};
    static const int parents[] = {-1, 0, 1, 0, 0};
    static const char *joints[] = {"z_yaw", "a_pitch", "slide", "mimic_yaw"};
    int i;
    ck_assert_str_eq(kin_model_name(m), "chain");
    ck_assert_int_eq(kin_model_num_bodies(m), 5);
    ck_assert_int_eq(kin_model_num_joints(m), 4);
    ck_assert_int_eq(kin_model_num_frames(m), 9); /* every link */
    /* DFS preorder, siblings in file order (urdfdom's own order is alphabetical: mimic_yaw before
       z_yaw), and slide (declared before a_pitch) after link_a's subtree */
    for (i = 0; i < 5; i++) {
        ck_assert_str_eq(kin_model_body(m, i)->name, bodies[i]);
        ck_assert_int_eq(kin_model_body(m, i)->parent, parents[i]);
        ck_assert_int_eq(kin_model_find_body(m, bodies[i]), i);
    }
    for (i = 0; i < 4; i++) {
        ck_assert_str_eq(kin_model_joint(m, i)->name, joints[i]);
        ck_assert_int_eq(kin_model_joint(m, i)->body, i + 1);
        ck_assert_int_eq(kin_model_find_joint(m, joints[i]), i);
    }
    ck_assert_int_eq(kin_model_find_joint(m, "plate_fixed"), -1); /* fixed: not a joint */
    ck_assert_int_eq(kin_model_find_body(m, "plate"), -1);         /* merged: not a body */
    ck_assert_ptr_null(kin_model_body(m, 5));
    ck_assert_ptr_null(kin_model_joint(m, -1));
    kin_model_free(m);
}
END_TEST

START_TEST(test_chain_joints)
{
    kin_model_t *m = load_ok(DATA("chain.urdf"));
    const kin_joint_t *z = kin_model_joint(m, 0), *s = kin_model_joint(m, 2);
    const kin_joint_t *mj = kin_model_joint(m, 3);
    const double r = sqrt(0.5);
    ck_assert_int_eq(z->prismatic, 0);
    assert_vec3(z->axis, 0, 0, 1, 1e-15);
    ck_assert_double_eq(z->lower, -2.0);
    ck_assert_double_eq(z->upper, 2.0);
    ck_assert_double_eq(z->effort, 10.0);
    ck_assert_double_eq(z->velocity, 5.0);
    ck_assert_int_eq(z->mimic, -1);
    ck_assert_int_eq(s->prismatic, 1);
    ck_assert_double_eq(s->lower, -0.1);
    ck_assert_double_eq(s->velocity, 0.5);
    /* mimic_yaw = -2 z_yaw + 0.1, axis (0 1 1) normalised */
    ck_assert_int_eq(mj->mimic, 0);
    ck_assert_double_eq(mj->mimic_multiplier, -2.0);
    ck_assert_double_eq(mj->mimic_offset, 0.1);
    assert_vec3(mj->axis, 0, r, r, 1e-15);
    kin_model_free(m);
}
END_TEST

START_TEST(test_chain_merged_mass_com_inertia)
{
    kin_model_t *m = load_ok(DATA("chain.urdf"));
    const kin_body_t *base = kin_model_body(m, 0), *b = kin_model_body(m, 2);
    /* base + plate. base: 2 kg at (0 0 0.1), I = diag(0.02 0.03 0.04). plate: frame at (0.1 0 0)
       turned 90 deg about z; 1 kg at (0.1 0 0) in it = (0.1 0.1 0) in base; diag(0.001 0.004
       0.005) turned = diag(0.004 0.001 0.005).
       m = 3, c = (0.1/3, 0.1/3, 0.2/3) = (1/30, 1/30, 1/15).
       base: d = (-1, -1, 1)/30, m(|d|^2 - d d^T): diagonal 2 (3 - 1)/900 = 4/900, off-diagonal
       -2 d_i d_j: xy -2/900, xz +2/900, yz +2/900.
       plate: d = (1, 1, -1)/15: diagonal (3 - 1)/225 = 8/900; xy -4/900, xz +4/900, yz +4/900.
       I = diag(0.024, 0.031, 0.045) + 12/900, xy = -6/900, xz = yz = 6/900. */
    ck_assert_double_eq_tol(base->mass, 3.0, 1e-15);
    assert_vec3(base->com, 1.0 / 30, 1.0 / 30, 1.0 / 15, 1e-15);
    ck_assert_double_eq_tol(base->inertia[0], 0.024 + 12.0 / 900, 1e-15);
    ck_assert_double_eq_tol(base->inertia[1], 0.031 + 12.0 / 900, 1e-15);
    ck_assert_double_eq_tol(base->inertia[2], 0.045 + 12.0 / 900, 1e-15);
    ck_assert_double_eq_tol(base->inertia[3], -6.0 / 900, 1e-15);
    ck_assert_double_eq_tol(base->inertia[4], 6.0 / 900, 1e-15);
    ck_assert_double_eq_tol(base->inertia[5], 6.0 / 900, 1e-15);
    /* link_b + tip (nothing) + weight: 0.4 kg at (0 0 0.125), 0.1 kg at (0 0 0.25) whose inertia
       diag(1 2 3)e-4 is turned 90 deg about x: diag(1 3 2)e-4.
       m = 0.5, c = (0 0 0.15); d = -0.025 and +0.1 along z:
       Ixx = 0.002 + 0.4 * 0.025^2 + 1e-4 + 0.1 * 0.1^2 = 0.00335, Iyy = 0.00355, Izz = 0.0007. */
    ck_assert_double_eq_tol(b->mass, 0.5, 1e-15);
    assert_vec3(b->com, 0, 0, 0.15, 1e-15);
    ck_assert_double_eq_tol(b->inertia[0], 0.00335, 1e-15);
    ck_assert_double_eq_tol(b->inertia[1], 0.00355, 1e-15);
    ck_assert_double_eq_tol(b->inertia[2], 0.0007, 1e-15);
    ck_assert_double_eq_tol(b->inertia[3], 0.0, 1e-15);
    ck_assert_double_eq_tol(b->inertia[4], 0.0, 1e-15);
    ck_assert_double_eq_tol(b->inertia[5], 0.0, 1e-15);
    ck_assert_double_eq_tol(kin_model_total_mass(m), 4.5, 1e-14);
    kin_model_free(m);
}
END_TEST

START_TEST(test_chain_frames_and_origins)
{
    kin_model_t *m = load_ok(DATA("chain.urdf"));
    double Rz90[9], Rx03[9], I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double x[3] = {1, 0, 0};
    const kin_frame_t *f;
    rot_z(PI / 2, Rz90);
    rot_axis(x, 0.3, Rx03);
    /* marker: (0 0.05 0) in the plate, (0.1 0 0) + Rz90 (0 0.05 0) = (0.05 0 0) in base */
    f = kin_model_frame(m, kin_model_find_frame(m, "marker"));
    ck_assert_int_eq(f->body, 0);
    assert_vec3(f->pos, 0.05, 0, 0, 1e-15);
    assert_mat3(f->R, Rz90, 1e-15);
    f = kin_model_frame(m, kin_model_find_frame(m, "plate"));
    ck_assert_int_eq(f->body, 0);
    assert_vec3(f->pos, 0.1, 0, 0, 1e-15);
    f = kin_model_frame(m, kin_model_find_frame(m, "base"));
    ck_assert_int_eq(f->body, 0);
    assert_vec3(f->pos, 0, 0, 0, 1e-300);
    assert_mat3(f->R, I3, 1e-300);
    /* tip and weight, two fixed links down from link_b */
    f = kin_model_frame(m, kin_model_find_frame(m, "tip"));
    ck_assert_int_eq(f->body, 2);
    assert_vec3(f->pos, 0, 0, 0.25, 1e-15);
    f = kin_model_frame(m, kin_model_find_frame(m, "weight"));
    ck_assert_int_eq(f->body, 2);
    assert_vec3(f->pos, 0, 0, 0.25, 1e-15);
    ck_assert_int_eq(kin_model_find_frame(m, "nosuch"), -1);
    /* slider's joint hangs from the merged plate: (0.1 0 0) + Rz90 (0 -0.1 0.02) = (0.2 0 0.02) */
    assert_vec3(kin_model_body(m, 3)->origin_pos, 0.2, 0, 0.02, 1e-15);
    assert_mat3(kin_model_body(m, 3)->origin_R, Rz90, 1e-15);
    assert_vec3(kin_model_body(m, 4)->origin_pos, 0, 0.2, 0, 1e-15);
    assert_mat3(kin_model_body(m, 4)->origin_R, Rx03, 1e-15);
    assert_vec3(kin_model_body(m, 2)->origin_pos, 0, 0, 0.1, 1e-15);
    kin_model_free(m);
}
END_TEST

START_TEST(test_chain_geometries)
{
    kin_model_t *m = load_ok(DATA("chain.urdf"));
    const kin_body_t *base = kin_model_body(m, 0);
    const kin_geom_t *g;
    const double c45 = cos(PI / 4);
    /* base box (collision) + plate cylinder (visual); the plate's mesh visual is skipped */
    ck_assert_int_eq(base->n_geom, 2);
    g = &base->geom[0];
    ck_assert_int_eq(g->type, KIN_GEOM_BOX);
    ck_assert_int_eq(g->collision, 1);
    assert_vec3(g->size, 0.2, 0.3, 0.2, 1e-15);
    assert_vec3(g->pos, 0, 0, 0.1, 1e-15);
    ck_assert_int_eq(g->link_frame, kin_model_find_frame(m, "base"));
    g = &base->geom[1];
    ck_assert_int_eq(g->type, KIN_GEOM_CYLINDER);
    ck_assert_int_eq(g->collision, 0);
    ck_assert_double_eq(g->size[0], 0.05);
    ck_assert_double_eq(g->size[1], 0.02);
    assert_vec3(g->pos, 0.1, 0.1, 0, 1e-15); /* (0.1 0 0) + Rz90 (0.1 0 0) */
    ck_assert_double_eq_tol(g->quat[0], c45, 1e-15);
    ck_assert_double_eq_tol(g->quat[3], c45, 1e-15);
    ck_assert_int_eq(g->link_frame, kin_model_find_frame(m, "plate"));
    ck_assert_int_eq(kin_model_body(m, 1)->n_geom, 1);
    ck_assert_int_eq(kin_model_body(m, 1)->geom[0].type, KIN_GEOM_SPHERE);
    ck_assert_double_eq(kin_model_body(m, 1)->geom[0].size[0], 0.03);
    ck_assert_int_eq(kin_model_body(m, 4)->n_geom, 0);
    kin_model_free(m);
}
END_TEST

START_TEST(test_load_errors_name_file_and_culprit)
{
    kin_model_t *m = (kin_model_t *)&m;
    ck_assert_int_eq(kin_model_load(NULL, &m, NULL, 0), KIN_ERR_ARG);
    ck_assert_int_eq(kin_model_load(DATA("chain.urdf"), NULL, NULL, 0), KIN_ERR_ARG);
    load_fails(DATA("nosuch.urdf"), KIN_ERR_FILE, "cannot open");
    load_fails(DATA("malformed.urdf"), KIN_ERR_FILE, "URDF");
    load_fails(DATA("chain_posture.conf"), KIN_ERR_FILE, "URDF");
    load_fails(DATA("floating.urdf"), KIN_ERR_MODEL, "free_joint");
    load_fails(DATA("planar.urdf"), KIN_ERR_MODEL, "flat_joint");
    load_fails(DATA("massless.urdf"), KIN_ERR_MODEL, "'arm'");
    load_fails(DATA("mesh_collision.urdf"), KIN_ERR_MODEL, "'foot'");
    load_fails(DATA("mimic_unknown.urdf"), KIN_ERR_MODEL, "nosuch_joint");
    /* a NULL message buffer is fine */
    ck_assert_int_eq(kin_model_load(DATA("floating.urdf"), &m, NULL, 0), KIN_ERR_MODEL);
    ck_assert_str_eq(kin_status_str(KIN_ERR_MODEL), "unsupported model");
    kin_model_free(NULL);
}
END_TEST

/* Posture files -------------------------------------------------------------------------------- */

START_TEST(test_posture_file)
{
    kin_model_t *m = load_ok(DATA("chain.urdf"));
    double q[KIN_MAX_JOINTS];
    char err[256];
    ck_assert_int_eq(kin_posture_load(m, DATA("chain_posture.conf"), q, err, sizeof err), KIN_OK);
    ck_assert_double_eq_tol(q[0], 30 * DEG, 1e-15);
    ck_assert_double_eq_tol(q[1], -45 * DEG, 1e-15);
    ck_assert_double_eq_tol(q[2], 0.05, 1e-15); /* prismatic: metres */
    ck_assert_double_eq_tol(q[3], -2 * 30 * DEG + 0.1, 1e-15); /* mimic follows */
    kin_model_free(m);
}
END_TEST

static void posture_fails(kin_model_t *m, const char *path, const char *where, const char *what)
{
    double q[KIN_MAX_JOINTS], sentinel[KIN_MAX_JOINTS];
    char err[256] = "";
    int i;
    for (i = 0; i < KIN_MAX_JOINTS; i++)
        q[i] = sentinel[i] = 1234.5;
    ck_assert_int_eq(kin_posture_load(m, path, q, err, sizeof err), KIN_ERR_FILE);
    ck_assert_msg(strstr(err, where) != NULL, "'%s' does not say '%s'", err, where);
    ck_assert_msg(strstr(err, what) != NULL, "'%s' does not say '%s'", err, what);
    ck_assert(memcmp(q, sentinel, sizeof q) == 0); /* nothing written */
}

START_TEST(test_posture_errors_name_file_and_line)
{
    kin_model_t *m = load_ok(DATA("chain.urdf"));
    double q[KIN_MAX_JOINTS];
    posture_fails(m, DATA("bad_posture_unknown.conf"), "bad_posture_unknown.conf:3:", "'nosuch'");
    posture_fails(m, DATA("bad_posture_nan.conf"), "bad_posture_nan.conf:2:", "not a number");
    posture_fails(m, DATA("bad_posture_limit.conf"), "bad_posture_limit.conf:4:", "outside");
    posture_fails(m, DATA("bad_posture_duplicate.conf"), "bad_posture_duplicate.conf:3:",
                  "twice (first on line 1)");
    posture_fails(m, DATA("bad_posture_mimic.conf"), "bad_posture_mimic.conf:2:", "mimics");
    posture_fails(m, DATA("bad_posture_syntax.conf"), "bad_posture_syntax.conf:1:", "expected");
    posture_fails(m, DATA("nosuch.conf"), "nosuch.conf", "cannot open");
    ck_assert_int_eq(kin_posture_load(m, NULL, q, NULL, 0), KIN_ERR_ARG);
    kin_model_free(m);
}
END_TEST

/* Forward kinematics and Jacobians ------------------------------------------------------------- */

START_TEST(test_fk_by_hand)
{
    kin_model_t *m = load_ok(DATA("chain.urdf"));
    kin_pose_t base = pose_identity(), poses[KIN_MAX_BODIES], tip, sl;
    double q[4] = {PI / 2, PI / 2, 0.05, 0.0}, com[3];
    const double tip_R[9] = {0, 0, -1, 0, -1, 0, -1, 0, 0};
    /* base at (1 2 0.5) turned 90 deg about z. link_a: (1 2 0.7), Rz(180); link_b: (1 2 0.8),
       Rz(180) Ry(90); tip 0.25 along link_b's z: Rz(180) Ry(90) (0 0 0.25) = (-0.25 0 0).
       slider: (0.2 0 0.02) + 0.05 along its x (= base y) in base, turned: (-0.05 0.2 0.02). */
    base.p[0] = 1;
    base.p[1] = 2;
    base.p[2] = 0.5;
    rot_z(PI / 2, base.R);
    kin_fk(m, &base, q, poses);
    kin_frame_pose(m, poses, kin_model_find_frame(m, "tip"), &tip);
    assert_vec3(tip.p, 0.75, 2, 0.8, 1e-15);
    assert_mat3(tip.R, tip_R, 1e-15);
    kin_frame_pose(m, poses, kin_model_find_frame(m, "slider"), &sl);
    assert_vec3(sl.p, 0.95, 2.2, 0.52, 1e-15);
    /* CoM at the zero configuration (every joint 0, the mimic one too):
       sum m c = base 3 (1/30 1/30 1/15) + link_a 0.5 (0 0 0.25) + link_b 0.5 (0 0 0.45)
               + slider 0.3 (0.2 0 0.02) + link_m 0.2 (0.05 0.2 0) = (0.17 0.14 0.556), / 4.5 */
    memset(q, 0, sizeof q);
    base = pose_identity();
    kin_fk(m, &base, q, poses);
    kin_com(m, poses, com);
    assert_vec3(com, 0.17 / 4.5, 0.14 / 4.5, 0.556 / 4.5, 1e-15);
    kin_model_free(m);
}
END_TEST

START_TEST(test_quaternions)
{
    double R[9], q[4], R2[9];
    const double axis[3] = {0.3, -0.5, 0.8};
    rot_axis(axis, 2.5, R);
    kin_R_to_quat(R, q);
    ck_assert(q[0] >= 0.0);
    ck_assert_double_eq_tol(q[0], cos(1.25), 1e-14);
    kin_quat_to_R(q, R2);
    assert_mat3(R2, R, 1e-14);
}
END_TEST

/* A point of the robot (a frame, or the CoM when frame < 0) at a perturbed configuration. */
static void point_at(const kin_model_t *m, const kin_pose_t *base, const double *q, int frame,
                     double p[3], double R[9])
{
    kin_pose_t poses[KIN_MAX_BODIES], fp;
    kin_fk(m, base, q, poses);
    if (frame < 0) {
        kin_com(m, poses, p);
        return;
    }
    kin_frame_pose(m, poses, frame, &fp);
    memcpy(p, fp.p, sizeof fp.p);
    memcpy(R, fp.R, sizeof fp.R);
}

/* Central differences on every generalised velocity: base linear, base angular (world, R <-
   exp(h e_k) R), joints. */
static double jacobian_error(const kin_model_t *m, const kin_pose_t *base, const double *q,
                             int frame)
{
    const int nj = kin_model_num_joints(m), n = 6 + nj, rows = frame < 0 ? 3 : 6;
    static double J[6 * (6 + KIN_MAX_JOINTS)];
    kin_pose_t poses[KIN_MAX_BODIES];
    const double h = 1e-6;
    double worst = 0.0;
    int c, r;
    kin_fk(m, base, q, poses);
    if (frame < 0)
        kin_com_jacobian(m, poses, J);
    else
        kin_frame_jacobian(m, poses, frame, J);
    for (c = 0; c < n; c++) {
        kin_pose_t bp = *base, bm = *base;
        double qp[KIN_MAX_JOINTS], qm[KIN_MAX_JOINTS], pp[3], pm[3], Rp[9], Rm[9], w[3];
        memcpy(qp, q, nj * sizeof *q);
        memcpy(qm, q, nj * sizeof *q);
        if (c < 3) {
            bp.p[c] += h;
            bm.p[c] -= h;
        } else if (c < 6) {
            double axis[3] = {0, 0, 0}, E[9];
            axis[c - 3] = 1.0;
            rot_axis(axis, h, E);
            mat_mul(E, base->R, bp.R);
            rot_axis(axis, -h, E);
            mat_mul(E, base->R, bm.R);
        } else {
            qp[c - 6] += h;
            qm[c - 6] -= h;
        }
        point_at(m, &bp, qp, frame, pp, Rp);
        point_at(m, &bm, qm, frame, pm, Rm);
        for (r = 0; r < 3; r++)
            worst = fmax(worst, fabs((pp[r] - pm[r]) / (2 * h) - J[r * n + c]));
        if (rows == 6) {
            rot_diff(Rp, Rm, w);
            for (r = 0; r < 3; r++)
                worst = fmax(worst, fabs(w[r] / (2 * h) - J[(3 + r) * n + c]));
        }
    }
    return worst;
}

static void random_config(const kin_model_t *m, kin_pose_t *base, double *q)
{
    double axis[3];
    int j;
    for (j = 0; j < 3; j++) {
        base->p[j] = urand(-1, 1);
        axis[j] = urand(-1, 1);
    }
    rot_axis(axis, urand(-3, 3), base->R);
    for (j = 0; j < kin_model_num_joints(m); j++) {
        const kin_joint_t *jt = kin_model_joint(m, j);
        q[j] = urand(fmax(jt->lower, -3.0), fmin(jt->upper, 3.0));
    }
}

static void check_jacobians(const char *path)
{
    kin_model_t *m = load_ok(path);
    int trial, f;
    for (trial = 0; trial < 5; trial++) {
        kin_pose_t base;
        double q[KIN_MAX_JOINTS], e;
        random_config(m, &base, q);
        for (f = 0; f < kin_model_num_frames(m); f++) {
            e = jacobian_error(m, &base, q, f);
            ck_assert_msg(e < 1e-7, "%s frame %s: Jacobian off by %g", path,
                          kin_model_frame(m, f)->name, e);
        }
        e = jacobian_error(m, &base, q, -1);
        ck_assert_msg(e < 1e-7, "%s CoM Jacobian off by %g", path, e);
    }
    kin_model_free(m);
}

START_TEST(test_jacobians_match_finite_differences)
{
    check_jacobians(DATA("chain.urdf"));
    check_jacobians(DATA("biped.urdf"));
}
END_TEST

/* The controller ------------------------------------------------------------------------------- */

typedef struct {
    kin_model_t *m;
    kinctl_t *kc;
    kinctl_config_t cfg;
    double foot[2][3]; /* standing targets */
    double com[3];
    int hyp_l, hyp_r;  /* biped: the mimic pair */
} rig_t;

/* Load @p urdf and @p posture, create a controller, and the standing targets: soles where the
   nominal posture puts them, moved so that they are on z = 0 around the origin, the CoM with
   them. */
static void rig_setup(rig_t *r, const char *urdf, const char *posture, double period)
{
    char err[512];
    kin_pose_t base = pose_identity(), poses[KIN_MAX_BODIES], sole[2];
    double shift[3];
    int k;
    memset(r, 0, sizeof *r);
    r->m = load_ok(urdf);
    kinctl_default_config(&r->cfg);
    r->cfg.model = r->m;
    r->cfg.lsole_frame = "l_sole";
    r->cfg.rsole_frame = "r_sole";
    r->cfg.torso_frame = "torso";
    r->cfg.period = period;
    ck_assert_msg(kin_posture_load(r->m, posture, r->cfg.posture, err, sizeof err) == KIN_OK, "%s",
                  err);
    ck_assert_msg(kinctl_create(&r->cfg, &r->kc, err, sizeof err) == KIN_OK, "%s", err);
    kin_fk(r->m, &base, r->cfg.posture, poses);
    for (k = 0; k < 2; k++)
        kin_frame_pose(r->m, poses, kin_model_find_frame(r->m, k ? "r_sole" : "l_sole"), &sole[k]);
    shift[0] = -0.5 * (sole[0].p[0] + sole[1].p[0]);
    shift[1] = -0.5 * (sole[0].p[1] + sole[1].p[1]);
    shift[2] = -0.5 * (sole[0].p[2] + sole[1].p[2]);
    for (k = 0; k < 3; k++) {
        r->foot[0][k] = sole[0].p[k] + shift[k];
        r->foot[1][k] = sole[1].p[k] + shift[k];
    }
    kin_com(r->m, poses, r->com);
    for (k = 0; k < 3; k++)
        r->com[k] += shift[k];
    r->hyp_l = kin_model_find_joint(r->m, "l_hip_yaw_pitch");
    r->hyp_r = kin_model_find_joint(r->m, "r_hip_yaw_pitch");
}

static void rig_free(rig_t *r)
{
    kinctl_destroy(r->kc);
    kin_model_free(r->m);
}

/* Stand at the targets (no allocation on the way). */
static void rig_stand(rig_t *r)
{
    const double yaw[2] = {0.0, 0.0};
    kinctl_report_t rep;
    kin_status s;
    long allocs;
    alloc_counter_install();
    alloc_count = 0;
    alloc_counting = 1;
    s = kinctl_stand(r->kc, (const double(*)[3])r->foot, yaw, r->com, 0.0, &rep);
    alloc_counting = 0;
    allocs = alloc_count;
    ck_assert_int_eq(s, KIN_OK);
    ck_assert_msg(allocs == 0, "kinctl_stand allocated %ld times", allocs);
    ck_assert(rep.com_error < 1e-5 && rep.foot_error[0] < 1e-5 && rep.foot_error[1] < 1e-5);
}

/* The configuration meets the targets (independently of the report). */
static void check_config_meets(const rig_t *r, const double foot[2][3], const double yaw[2],
                               const double com[3], double tol)
{
    kin_pose_t base, poses[KIN_MAX_BODIES], fp;
    double q[KIN_MAX_JOINTS], c[3], Rz[9];
    int k;
    kinctl_get_config(r->kc, &base, q);
    kin_fk(r->m, &base, q, poses);
    kin_com(r->m, poses, c);
    ck_assert_msg(dist3(c, com) < tol, "CoM off by %g", dist3(c, com));
    for (k = 0; k < 2; k++) {
        kin_frame_pose(r->m, poses, kin_model_find_frame(r->m, k ? "r_sole" : "l_sole"), &fp);
        rot_z(yaw[k], Rz);
        ck_assert_msg(dist3(fp.p, foot[k]) < tol, "sole %d off by %g", k, dist3(fp.p, foot[k]));
        ck_assert_msg(rot_angle(fp.R, Rz) < tol, "sole %d turned by %g", k, rot_angle(fp.R, Rz));
    }
}

/* Every joint inside its limits (with the margin) and within its velocity over one period; the
   mimic joints equal to what their master says. */
static void check_joints(const rig_t *r, const double *q_prev, const double *q, const double *qd,
                         double period)
{
    int j;
    for (j = 0; j < kin_model_num_joints(r->m); j++) {
        const kin_joint_t *jt = kin_model_joint(r->m, j);
        const double margin = r->cfg.limit_margin;
        ck_assert_msg(q[j] >= jt->lower + margin - 1e-9 && q[j] <= jt->upper - margin + 1e-9,
                      "%s = %g outside [%g, %g] + margin", jt->name, q[j], jt->lower, jt->upper);
        ck_assert_msg(fabs(q[j] - q_prev[j]) <= jt->velocity * period * (1 + 1e-9) + 1e-12,
                      "%s moved %g in one period (limit %g)", jt->name, q[j] - q_prev[j],
                      jt->velocity * period);
        if (qd)
            ck_assert_double_eq_tol(qd[j], (q[j] - q_prev[j]) / period, 1e-9);
        if (jt->mimic >= 0)
            ck_assert_double_eq_tol(q[j], jt->mimic_multiplier * q[jt->mimic] + jt->mimic_offset,
                                    1e-15);
    }
}

START_TEST(test_create_rejects_bad_settings)
{
    kin_model_t *m = load_ok(DATA("biped.urdf"));
    kinctl_config_t cfg;
    kinctl_t *kc = (kinctl_t *)&kc;
    char err[256];
    kinctl_default_config(&cfg);
    cfg.model = m;
    cfg.lsole_frame = "l_sole";
    cfg.rsole_frame = "nosuch_sole";
    cfg.torso_frame = "torso";
    ck_assert_int_eq(kinctl_create(&cfg, &kc, err, sizeof err), KIN_ERR_ARG);
    ck_assert_ptr_null(kc);
    ck_assert_msg(strstr(err, "nosuch_sole") != NULL, "%s", err);
    cfg.rsole_frame = "r_sole";
    cfg.period = 0.0;
    ck_assert_int_eq(kinctl_create(&cfg, &kc, err, sizeof err), KIN_ERR_ARG);
    ck_assert_msg(strstr(err, "period") != NULL, "%s", err);
    cfg.period = 0.01;
    cfg.max_iterations = 0;
    ck_assert_int_eq(kinctl_create(&cfg, &kc, err, sizeof err), KIN_ERR_ARG);
    ck_assert_msg(strstr(err, "max_iterations") != NULL, "%s", err);
    cfg.max_iterations = 3;
    cfg.posture[4] = NAN;
    ck_assert_int_eq(kinctl_create(&cfg, &kc, err, sizeof err), KIN_ERR_ARG);
    ck_assert_msg(strstr(err, "posture") != NULL, "%s", err);
    cfg.posture[4] = 0.0;
    ck_assert_int_eq(kinctl_create(&cfg, &kc, err, sizeof err), KIN_OK);
    kinctl_destroy(kc);
    kinctl_destroy(NULL);
    kin_model_free(m);
}
END_TEST

START_TEST(test_stand_reaches_targets)
{
    rig_t r;
    kinctl_report_t rep;
    double foot[2][3], com[3];
    const double yaw[2] = {0.3, 0.3}, zero[2] = {0, 0};
    int k;
    rig_setup(&r, DATA("biped.urdf"), DATA("biped_posture.conf"), 0.01);
    rig_stand(&r);
    check_config_meets(&r, (const double(*)[3])r.foot, zero, r.com, 1e-5);
    /* lower, forward and turned: the whole robot turns, the feet 0.3 rad, the torso with them */
    memcpy(foot, r.foot, sizeof foot);
    memcpy(com, r.com, sizeof com);
    for (k = 0; k < 2; k++) {
        const double x = foot[k][0], y = foot[k][1];
        foot[k][0] = 0.5 + cos(0.3) * x - sin(0.3) * y;
        foot[k][1] = 0.2 + sin(0.3) * x + cos(0.3) * y;
    }
    com[0] = 0.5 + cos(0.3) * r.com[0] - sin(0.3) * r.com[1] + 0.01;
    com[1] = 0.2 + sin(0.3) * r.com[0] + cos(0.3) * r.com[1];
    com[2] -= 0.03;
    ck_assert_int_eq(kinctl_stand(r.kc, (const double(*)[3])foot, yaw, com, 0.3, &rep), KIN_OK);
    ck_assert(rep.iterations > 0);
    ck_assert(rep.torso_rot_error < 1e-4);
    check_config_meets(&r, (const double(*)[3])foot, yaw, com, 1e-5);
    {
        kin_pose_t base;
        double q[KIN_MAX_JOINTS];
        kinctl_get_config(r.kc, &base, q);
        ck_assert_double_eq_tol(q[r.hyp_r], q[r.hyp_l], 1e-15);
    }
    rig_free(&r);
}
END_TEST

START_TEST(test_stand_out_of_reach_fails_and_keeps_the_configuration)
{
    rig_t r;
    kinctl_report_t rep;
    kin_pose_t b0, b1;
    double q0[KIN_MAX_JOINTS], q1[KIN_MAX_JOINTS], com[3], foot[2][3];
    const double yaw[2] = {0, 0};
    rig_setup(&r, DATA("biped.urdf"), DATA("biped_posture.conf"), 0.01);
    rig_stand(&r);
    kinctl_get_config(r.kc, &b0, q0);
    memcpy(com, r.com, sizeof com);
    com[2] += 0.3; /* legs are 0.4 m long */
    ck_assert_int_eq(kinctl_stand(r.kc, (const double(*)[3])r.foot, yaw, com, 0.0, &rep),
                     KIN_ERR_ARG);
    ck_assert(rep.com_error > 1e-3 || rep.foot_error[0] > 1e-3 || rep.foot_error[1] > 1e-3);
    ck_assert(rep.limited_joints > 0);
    memcpy(foot, r.foot, sizeof foot);
    foot[1][1] -= 1.0; /* feet 1 m apart */
    ck_assert_int_eq(kinctl_stand(r.kc, (const double(*)[3])foot, yaw, r.com, 0.0, &rep),
                     KIN_ERR_ARG);
    com[2] = NAN;
    ck_assert_int_eq(kinctl_stand(r.kc, (const double(*)[3])r.foot, yaw, com, 0.0, NULL),
                     KIN_ERR_ARG);
    kinctl_get_config(r.kc, &b1, q1);
    ck_assert(memcmp(&b0, &b1, sizeof b0) == 0);
    ck_assert(memcmp(q0, q1, kin_model_num_joints(r.m) * sizeof *q0) == 0);
    rig_free(&r);
}
END_TEST

static double smooth(double s)
{
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    return 0.5 - 0.5 * cos(PI * s);
}

typedef struct {
    double max_com, max_foot, max_rot, max_torso;
    int ticks, max_iterations, max_limited;
    double t_us[1024];
} run_stats_t;

/* The synthetic motion: from standing, 0.5 s of double support taking the CoM over the left
   sole (80 % of the way to its centre: 1 cm inside it on NAO, whose hip roll limit, -21.7 deg,
   keeps the CoM from the centre with the torso upright), then 0.5 s on the left foot swinging
   the right one 4 cm forward with a 2 cm high arc (a 4 cm arc in 0.5 s asks NAO's knee for more
   than its 6.4 rad/s), all at @p period. Checks the joints every tick; the errors go to @p st. */
static void run_shift_and_swing(rig_t *r, double period, run_stats_t *st, int count_allocations)
{
    const int nj = kin_model_num_joints(r->m);
    const int n_shift = (int)lround(0.5 / period), n_swing = n_shift;
    double q_prev[KIN_MAX_JOINTS], q[KIN_MAX_JOINTS], qd[KIN_MAX_JOINTS];
    kin_pose_t base;
    kinctl_ref_t ref;
    int i;
    memset(st, 0, sizeof *st);
    memset(&ref, 0, sizeof ref);
    memcpy(ref.foot_pos, r->foot, sizeof ref.foot_pos);
    kinctl_get_config(r->kc, &base, q_prev);
    for (i = 1; i <= n_shift + n_swing; i++) {
        kinctl_report_t rep;
        struct timespec t0, t1;
        long allocs;
        kin_status status;
        int k;
        if (i <= n_shift) {
            const double s = smooth((double)i / n_shift);
            ref.support = KINCTL_SUPPORT_DOUBLE;
            for (k = 0; k < 2; k++)
                ref.com[k] = r->com[k] + s * 0.8 * (r->foot[0][k] - r->com[k]);
            ref.com[2] = r->com[2];
        } else {
            const double s = (double)(i - n_shift) / n_swing;
            ref.support = KINCTL_SUPPORT_LEFT;
            ref.foot_pos[1][0] = r->foot[1][0] + 0.04 * smooth(s);
            ref.foot_pos[1][2] = r->foot[1][2] + 0.02 * sin(PI * s);
        }
        /* no Check assertion while counting: they allocate */
        alloc_count = 0;
        alloc_counting = count_allocations;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        status = kinctl_step(r->kc, &ref, q, qd, &rep);
        clock_gettime(CLOCK_MONOTONIC, &t1);
        alloc_counting = 0;
        allocs = alloc_count;
        ck_assert_int_eq(status, KIN_OK);
        ck_assert_msg(allocs == 0, "kinctl_step allocated %ld times", allocs);
        if (st->ticks < 1024)
            st->t_us[st->ticks] = 1e6 * (double)(t1.tv_sec - t0.tv_sec) +
                                  1e-3 * (double)(t1.tv_nsec - t0.tv_nsec);
        st->ticks++;
        check_joints(r, q_prev, q, qd, period);
        {
            kin_pose_t b;
            double qc[KIN_MAX_JOINTS];
            kinctl_get_config(r->kc, &b, qc);
            ck_assert(memcmp(qc, q, nj * sizeof *q) == 0);
        }
        st->max_com = fmax(st->max_com, rep.com_error);
        st->max_foot = fmax(st->max_foot, fmax(rep.foot_error[0], rep.foot_error[1]));
        st->max_rot = fmax(st->max_rot, fmax(rep.foot_rot_error[0], rep.foot_rot_error[1]));
        st->max_torso = fmax(st->max_torso, rep.torso_rot_error);
        if (rep.iterations > st->max_iterations)
            st->max_iterations = rep.iterations;
        if (rep.limited_joints > st->max_limited)
            st->max_limited = rep.limited_joints;
        memcpy(q_prev, q, nj * sizeof *q);
    }
    {
        const double yaw[2] = {0, 0};
        check_config_meets(r, (const double(*)[3])ref.foot_pos, yaw, ref.com, 1e-3);
    }
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static void print_stats(const char *name, double period, run_stats_t *st)
{
    const int n = st->ticks < 1024 ? st->ticks : 1024;
    qsort(st->t_us, n, sizeof *st->t_us, cmp_double);
    printf("kinctl %s (period %g s, %d ticks): kinctl_step min %.1f us, median %.1f us, p99 %.1f "
           "us, max %.1f us; max errors: CoM %.2g m, sole %.2g m, sole rot %.2g rad, torso %.2g "
           "rad; max iterations %d, max limited joints %d\n",
           name, period, st->ticks, st->t_us[0], st->t_us[n / 2], st->t_us[(n * 99) / 100],
           st->t_us[n - 1], st->max_com, st->max_foot, st->max_rot, st->max_torso,
           st->max_iterations, st->max_limited);
    fflush(stdout);
}

START_TEST(test_step_tracks_shift_and_swing)
{
    rig_t r;
    run_stats_t st;
    kin_model_t *m = NULL;
    long allocs;
    alloc_counter_install();
    /* the counter counts: loading allocates */
    alloc_count = 0;
    alloc_counting = 1;
    kin_model_load(DATA("biped.urdf"), &m, NULL, 0);
    alloc_counting = 0;
    allocs = alloc_count;
    ck_assert_int_gt(allocs, 0);
    kin_model_free(m);
    rig_setup(&r, DATA("biped.urdf"), DATA("biped_posture.conf"), 0.01);
    rig_stand(&r);
    run_shift_and_swing(&r, 0.01, &st, 1);
    print_stats("biped fixture", 0.01, &st);
    ck_assert_msg(st.max_com < 1e-3 && st.max_foot < 1e-3 && st.max_rot < 1e-3,
                  "errors: CoM %g, sole %g, sole rot %g", st.max_com, st.max_foot, st.max_rot);
    ck_assert(st.max_torso < 1e-2);
    rig_free(&r);
}
END_TEST

START_TEST(test_step_holds_joint_limits)
{
    rig_t r;
    kinctl_ref_t ref;
    kinctl_report_t rep;
    kin_pose_t base;
    double q_prev[KIN_MAX_JOINTS], q[KIN_MAX_JOINTS];
    int i, knee[2];
    rig_setup(&r, DATA("biped.urdf"), DATA("biped_posture.conf"), 0.01);
    rig_stand(&r);
    knee[0] = kin_model_find_joint(r.m, "l_knee_pitch");
    knee[1] = kin_model_find_joint(r.m, "r_knee_pitch");
    memset(&ref, 0, sizeof ref);
    memcpy(ref.foot_pos, r.foot, sizeof ref.foot_pos);
    memcpy(ref.com, r.com, sizeof ref.com);
    ref.support = KINCTL_SUPPORT_DOUBLE;
    kinctl_get_config(r.kc, &base, q_prev);

    /* a CoM jump of 3 cm: the velocity limits spread it over several ticks */
    ref.com[0] += 0.03;
    ck_assert_int_eq(kinctl_step(r.kc, &ref, q, NULL, &rep), KIN_OK);
    check_joints(&r, q_prev, q, NULL, 0.01);
    ck_assert(rep.limited_joints > 0);
    ck_assert(rep.com_error > 1e-3);
    memcpy(q_prev, q, sizeof q);
    for (i = 0; i < 50; i++) {
        ck_assert_int_eq(kinctl_step(r.kc, &ref, q, NULL, &rep), KIN_OK);
        check_joints(&r, q_prev, q, NULL, 0.01);
        memcpy(q_prev, q, sizeof q);
    }
    ck_assert_msg(rep.com_error < 1e-5, "CoM error %g", rep.com_error);
    ck_assert_int_eq(rep.limited_joints, 0);

    /* the CoM rising out of reach: the knees stop at their lower limit (0.2 rad + margin), the
       report says so, the feet stay put */
    ref.com[0] -= 0.03;
    for (i = 0; i < 100; i++) {
        ref.com[2] += 0.002;
        ck_assert_int_eq(kinctl_step(r.kc, &ref, q, NULL, &rep), KIN_OK);
        check_joints(&r, q_prev, q, NULL, 0.01);
        memcpy(q_prev, q, sizeof q);
    }
    for (i = 0; i < 2; i++)
        ck_assert_double_eq_tol(q[knee[i]], kin_model_joint(r.m, knee[i])->lower +
                                                r.cfg.limit_margin, 1e-12);
    ck_assert_int_ge(rep.limited_joints, 2);
    ck_assert(rep.com_error > 0.05);
    ck_assert_msg(rep.foot_error[0] < 2e-3 && rep.foot_error[1] < 2e-3, "feet moved %g %g",
                  rep.foot_error[0], rep.foot_error[1]);

    /* back within reach: the knees leave the limit and the error vanishes */
    ref.com[2] = r.com[2];
    for (i = 0; i < 100; i++) {
        ck_assert_int_eq(kinctl_step(r.kc, &ref, q, NULL, &rep), KIN_OK);
        check_joints(&r, q_prev, q, NULL, 0.01);
        memcpy(q_prev, q, sizeof q);
    }
    ck_assert_msg(rep.com_error < 1e-5, "CoM error %g", rep.com_error);
    rig_free(&r);
}
END_TEST

START_TEST(test_step_rejects_bad_references)
{
    rig_t r;
    kinctl_ref_t ref;
    kin_pose_t b0, b1;
    double q0[KIN_MAX_JOINTS], q1[KIN_MAX_JOINTS], q[KIN_MAX_JOINTS];
    rig_setup(&r, DATA("biped.urdf"), DATA("biped_posture.conf"), 0.01);
    rig_stand(&r);
    kinctl_get_config(r.kc, &b0, q0);
    memset(&ref, 0, sizeof ref);
    memcpy(ref.foot_pos, r.foot, sizeof ref.foot_pos);
    memcpy(ref.com, r.com, sizeof ref.com);
    ref.foot_vel[1][2] = INFINITY;
    ck_assert_int_eq(kinctl_step(r.kc, &ref, q, NULL, NULL), KIN_ERR_ARG);
    ref.foot_vel[1][2] = 0.0;
    ref.torso_yaw = NAN;
    ck_assert_int_eq(kinctl_step(r.kc, &ref, q, NULL, NULL), KIN_ERR_ARG);
    ref.torso_yaw = 0.0;
    ref.support = 7;
    ck_assert_int_eq(kinctl_step(r.kc, &ref, q, NULL, NULL), KIN_ERR_ARG);
    ck_assert_int_eq(kinctl_step(r.kc, NULL, q, NULL, NULL), KIN_ERR_ARG);
    kinctl_get_config(r.kc, &b1, q1);
    ck_assert(memcmp(&b0, &b1, sizeof b0) == 0);
    ck_assert(memcmp(q0, q1, kin_model_num_joints(r.m) * sizeof *q0) == 0);
    rig_free(&r);
}
END_TEST

START_TEST(test_set_config_follows_mimics)
{
    rig_t r;
    kin_pose_t base = pose_identity(), b;
    double q[KIN_MAX_JOINTS] = {0}, q2[KIN_MAX_JOINTS];
    rig_setup(&r, DATA("biped.urdf"), DATA("biped_posture.conf"), 0.01);
    base.p[2] = 0.4;
    q[r.hyp_l] = -0.2;
    q[r.hyp_r] = 0.5; /* overridden: it mimics hyp_l */
    ck_assert_int_eq(kinctl_set_config(r.kc, &base, q), KIN_OK);
    kinctl_get_config(r.kc, &b, q2);
    ck_assert_double_eq(q2[r.hyp_r], -0.2);
    ck_assert_double_eq(b.p[2], 0.4);
    base.R[0] = 2.0; /* not a rotation */
    ck_assert_int_eq(kinctl_set_config(r.kc, &base, q), KIN_ERR_ARG);
    rig_free(&r);
}
END_TEST

/* The shipped models --------------------------------------------------------------------------- */

static void check_robot(const char *robot, double period)
{
    char urdf[512], posture[512];
    rig_t r;
    run_stats_t st;
    snprintf(urdf, sizeof urdf, "%s/models/%s/%s.urdf", ISMPC_SOURCE_DIR, robot, robot);
    snprintf(posture, sizeof posture, "%s/models/%s/posture.conf", ISMPC_SOURCE_DIR, robot);
    ck_assert_msg(file_exists(urdf), "%s is missing", urdf);
    ck_assert_msg(file_exists(posture), "%s is missing", posture);
    alloc_counter_install();
    rig_setup(&r, urdf, posture, period);
    rig_stand(&r);
    check_config_meets(&r, (const double(*)[3])r.foot, (const double[2]){0, 0}, r.com, 1e-5);
    run_shift_and_swing(&r, period, &st, 1);
    print_stats(robot, period, &st);
    ck_assert_msg(st.max_com < 1e-3 && st.max_foot < 1e-3 && st.max_rot < 1e-3,
                  "%s errors: CoM %g, sole %g, sole rot %g", robot, st.max_com, st.max_foot,
                  st.max_rot);
    rig_free(&r);
}

START_TEST(test_nao)
{
    check_robot("nao", 0.01);
}
END_TEST

START_TEST(test_hrp4)
{
    check_robot("hrp4", 0.005);
}
END_TEST

START_TEST(test_nao_mimic)
{
    char urdf[512];
    kin_model_t *m;
    int l, rj;
    snprintf(urdf, sizeof urdf, "%s/models/nao/nao.urdf", ISMPC_SOURCE_DIR);
    m = load_ok(urdf);
    l = kin_model_find_joint(m, "LHipYawPitch");
    rj = kin_model_find_joint(m, "RHipYawPitch");
    ck_assert_int_ge(l, 0);
    ck_assert_int_ge(rj, 0);
    ck_assert_int_eq(kin_model_joint(m, rj)->mimic, l);
    ck_assert_int_ge(kin_model_find_frame(m, "l_sole"), 0);
    ck_assert_int_ge(kin_model_find_frame(m, "r_sole"), 0);
    ck_assert_int_ge(kin_model_find_frame(m, "torso"), 0);
    kin_model_free(m);
}
END_TEST


/* DCM feedback (dcm_feedback.h) -------------------------------------------------------------- */

static dcm_feedback_config_t df_config(void)
{
    dcm_feedback_config_t c;
    c.period = 0.01;
    c.omega = 6.1;     /* 1/s, NAO */
    c.gain = 2.0;
    c.max_shift = 0.02;  /* m */
    c.max_offset = 0.05; /* m */
    c.filter_tc = 0.0;
    return c;
}

/* The robot on its CoM reference (plan: standing at 0), so the measured DCM error is the
   offset's own DCM, plus a disturbance of 5 mm over the first 0.1 s: the offset's LIP, unstable
   alone, is stabilised by the feedback (poles -omega and -omega (gain - 1)) and returns to 0. */
START_TEST(test_dcm_feedback_takes_a_disturbance)
{
    const dcm_feedback_config_t c = df_config();
    dcm_feedback_t df = {{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}};
    const double w = c.omega, d = 0.005;
    double peak = 0.0;
    int k, a;
    for (k = 0; k < 300; k++) {
        double err[2];
        for (a = 0; a < 2; a++)
            err[a] = df.offset[a] + df.offset_vel[a] / w + (k < 10 ? (a ? -d : d) : 0.0);
        dcm_feedback_update(&df, &c, err, 1);
        peak = fmax(peak, fabs(df.offset[0]));
        ck_assert_double_lt(fabs(df.shift[0]), c.max_shift);
        ck_assert_double_eq_tol(df.shift[1], -df.shift[0], 1e-15);
        if (k == 0)
            ck_assert_double_eq_tol(df.shift[0], c.gain * d, 1e-15);
    }
    ck_assert_double_gt(peak, 1e-4); /* the reference did move */
    for (a = 0; a < 2; a++) { /* 3 s: back at rest */
        ck_assert_double_lt(fabs(df.offset[a]), 1e-6);
        ck_assert_double_lt(fabs(df.offset_vel[a]), 1e-5);
    }
}
END_TEST

/* Inactive (the plan stands), with the filter on: a large measured error is ignored, and an offset
   left from walking returns to zero. */
START_TEST(test_dcm_feedback_inactive_returns_home)
{
    dcm_feedback_config_t c = df_config();
    dcm_feedback_t df = {{0.004, -0.003}, {0.01, 0.0}, {0.0, 0.0}, {0.0, 0.0}};
    const double big[2] = {0.05, 0.05};
    int k, a;
    c.filter_tc = 0.05;
    for (k = 0; k < 400; k++) {
        dcm_feedback_update(&df, &c, big, 0);
        for (a = 0; a < 2; a++)
            ck_assert_double_le(fabs(df.offset[a]), 0.01);
    }
    for (a = 0; a < 2; a++) {
        ck_assert_double_lt(fabs(df.offset[a]), 1e-6);
        ck_assert_double_lt(fabs(df.offset_vel[a]), 1e-5);
    }
}
END_TEST

START_TEST(test_dcm_feedback_bounds_and_bad_settings)
{
    dcm_feedback_config_t c = df_config();
    dcm_feedback_t df = {{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}};
    const double big[2] = {1.0, -1.0}, nan_err[2] = {NAN, 0.0};
    int k;
    ck_assert_int_eq(dcm_feedback_check(&c), 0);
    for (k = 0; k < 200; k++) {
        dcm_feedback_update(&df, &c, big, 1);
        ck_assert_double_eq(df.shift[0], c.max_shift);
        ck_assert_double_eq(df.shift[1], -c.max_shift);
        ck_assert_double_le(fabs(df.offset[0]), c.max_offset);
        ck_assert_double_le(fabs(df.offset[1]), c.max_offset);
    }
    {
        const dcm_feedback_t before = df;
        dcm_feedback_update(&df, &c, nan_err, 1);
        ck_assert_mem_eq(&df, &before, sizeof df);
    }
    c.period = 0.0;
    ck_assert_int_eq(dcm_feedback_check(&c), -1);
    c = df_config();
    c.omega = NAN;
    ck_assert_int_eq(dcm_feedback_check(&c), -2);
    c = df_config();
    c.gain = -1.0;
    ck_assert_int_eq(dcm_feedback_check(&c), -3);
    c = df_config();
    c.max_shift = 0.0;
    ck_assert_int_eq(dcm_feedback_check(&c), -4);
    c = df_config();
    c.max_offset = INFINITY;
    ck_assert_int_eq(dcm_feedback_check(&c), -5);
    c = df_config();
    c.filter_tc = -0.01;
    ck_assert_int_eq(dcm_feedback_check(&c), -6);
}
END_TEST

/* Foot force difference control (foot_force.h) ------------------------------------------------ */

static foot_force_config_t ff_config(void)
{
    foot_force_config_t c;
    c.period = 0.01;
    c.time_constant = 0.04;
    c.stiffness = 1e5;   /* N/m */
    c.max_offset = 5e-3; /* m */
    c.zmp_half[0] = c.zmp_half[1] = 0.015;
    return c;
}

START_TEST(test_foot_force_share)
{
    const foot_force_config_t c = ff_config();
    const double feet[2][3] = {{0.0, 0.05, 0.0}, {0.0, -0.05, 0.0}};
    const double yaw0[2] = {0.0, 0.0};
    const double on_left[2] = {0.01, 0.06}, on_right[2] = {-0.014, -0.036}, mid[2] = {0.0, 0.0};
    const double near_right[2] = {0.0, -0.035 + 0.0025}; /* 2.5 mm off the right region */
    ck_assert_double_eq_tol(foot_force_left_share(&c, on_left, feet, yaw0), 1.0, 1e-15);
    ck_assert_double_eq_tol(foot_force_left_share(&c, on_right, feet, yaw0), 0.0, 1e-15);
    ck_assert_double_eq_tol(foot_force_left_share(&c, mid, feet, yaw0), 0.5, 1e-15);
    /* d_r = 2.5 mm, d_l = 0.035 + 0.0325 = 67.5 mm by hand */
    ck_assert_double_eq_tol(foot_force_left_share(&c, near_right, feet, yaw0), 0.0025 / 0.07, 1e-12);
    {
        /* the regions turn with the soles: 25 mm ahead of the left sole's centre is inside a
           region 30 mm long and 10 mm wide at yaw 0, outside it at yaw 90 deg */
        foot_force_config_t narrow = c;
        const double ahead[2] = {0.025, 0.05}, yaw90[2] = {PI / 2, 0.0};
        narrow.zmp_half[0] = 0.03;
        narrow.zmp_half[1] = 0.01;
        ck_assert_double_eq_tol(foot_force_left_share(&narrow, ahead, feet, yaw0), 1.0, 1e-15);
        ck_assert(foot_force_left_share(&narrow, ahead, feet, yaw90) < 1.0);
    }
    {
        const double same[2][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
        ck_assert_double_eq_tol(foot_force_left_share(&c, mid, same, yaw0), 0.5, 1e-15);
    }
}
END_TEST

/* A two-spring plant: raising the left sole by z with the right down moves stiffness z / 2 of
   load from left to right; the total stays the weight. */
static void ff_plant(const foot_force_config_t *c, double weight, double left0, double z,
                     double f[2])
{
    f[0] = left0 - 0.5 * c->stiffness * z;
    f[1] = weight - f[0];
}

static foot_force_input_t ff_input(int phase, int sole, double share, const double f[2])
{
    foot_force_input_t in;
    in.phase = phase;
    in.sole = sole;
    in.swing_in_contact = 0;
    in.left_share = share;
    in.force_z[0] = f[0];
    in.force_z[1] = f[1];
    return in;
}

START_TEST(test_foot_force_unloads_the_sole_that_lifts)
{
    const foot_force_config_t c = ff_config();
    const double weight = 52.0, left0 = 14.0, share = 0.1;
    foot_force_t ff = {{0.0, 0.0}, 0.5};
    foot_force_input_t in;
    double f[2], e_prev = 0.0;
    int k;
    ck_assert_int_eq(foot_force_check(&c), 0);
    for (k = 0; k < 40; k++) {
        ff_plant(&c, weight, left0, ff.offset[0], f);
        const double e = f[0] - share * weight;
        if (k > 0) /* the excess decays by 1 - T / tau every tick, as the header says */
            ck_assert_double_eq_tol(e, e_prev * (1.0 - c.period / c.time_constant), 1e-9);
        e_prev = e;
        in = ff_input(FOOT_FORCE_DOUBLE, 0, share, f);
        foot_force_update(&ff, &c, &in);
    }
    ff_plant(&c, weight, left0, ff.offset[0], f);
    ck_assert_double_eq_tol(f[0], share * weight, 1e-3);
    ck_assert(ff.left_share == share);
    ck_assert(ff.offset[0] > 0.0 && ff.offset[1] == 0.0);
    {
        /* applied: the left sole raised */
        double feet[2][3] = {{0.0, 0.05, 0.0}, {0.0, -0.05, 0.0}};
        foot_force_apply(&ff, feet);
        ck_assert(feet[0][2] == ff.offset[0] && feet[1][2] == 0.0);
    }
    {
        /* single support: held while the swing sole still touches, then it decays */
        const double held = ff.offset[0], lifted[2] = {0.0, weight};
        in = ff_input(FOOT_FORCE_SINGLE, 0, 0.0, lifted);
        in.swing_in_contact = 1;
        foot_force_update(&ff, &c, &in);
        ck_assert(ff.offset[0] == held);
        in.swing_in_contact = 0;
        foot_force_update(&ff, &c, &in);
        ck_assert_double_eq_tol(ff.offset[0], held * (1.0 - c.period / c.time_constant), 1e-15);
        /* standing: both decay */
        ff.offset[1] = 1e-4;
        in = ff_input(FOOT_FORCE_STANDING, -1, 0.5, lifted);
        foot_force_update(&ff, &c, &in);
        ck_assert_double_eq_tol(ff.offset[1], 1e-4 * (1.0 - c.period / c.time_constant), 1e-15);
    }
}
END_TEST

START_TEST(test_foot_force_never_presses_a_sole_down)
{
    const foot_force_config_t c = ff_config();
    foot_force_t ff = {{0.0, 0.0}, 0.5};
    /* the sole about to lift carries less than its share: nothing moves */
    const double light[2] = {5.0, 47.0};
    foot_force_input_t in = ff_input(FOOT_FORCE_DOUBLE, 0, 0.5, light);
    foot_force_update(&ff, &c, &in);
    ck_assert(ff.offset[0] == 0.0 && ff.offset[1] == 0.0);
    /* the other sole's old offset decays meanwhile */
    ff.offset[1] = 1e-4;
    foot_force_update(&ff, &c, &in);
    ck_assert(ff.offset[0] == 0.0);
    ck_assert_double_eq_tol(ff.offset[1], 1e-4 * (1.0 - c.period / c.time_constant), 1e-15);
}
END_TEST

START_TEST(test_foot_force_bounds_and_bad_settings)
{
    foot_force_config_t c = ff_config();
    foot_force_t ff = {{0.0, 0.0}, 0.5};
    const double all_left[2] = {52.0, 0.0}, bad[2] = {NAN, 10.0};
    foot_force_input_t in = ff_input(FOOT_FORCE_DOUBLE, 0, 0.0, all_left);
    int k;
    for (k = 0; k < 1000; k++) /* asked for what the offset cannot reach: it stops at the bound */
        foot_force_update(&ff, &c, &in);
    ck_assert(ff.offset[0] == c.max_offset);
    in = ff_input(FOOT_FORCE_DOUBLE, 1, 0.0, bad); /* a non-finite force changes nothing */
    foot_force_update(&ff, &c, &in);
    in = ff_input(FOOT_FORCE_DOUBLE, 2, 0.0, all_left); /* nor a sole out of range */
    foot_force_update(&ff, &c, &in);
    ck_assert(ff.offset[0] == c.max_offset && ff.offset[1] == 0.0);
    c.period = 0.0;
    ck_assert_int_eq(foot_force_check(&c), -1);
    c = ff_config();
    c.time_constant = -1.0;
    ck_assert_int_eq(foot_force_check(&c), -2);
    c = ff_config();
    c.stiffness = NAN;
    ck_assert_int_eq(foot_force_check(&c), -3);
    c = ff_config();
    c.max_offset = 0.0;
    ck_assert_int_eq(foot_force_check(&c), -4);
    c = ff_config();
    c.zmp_half[1] = 0.0;
    ck_assert_int_eq(foot_force_check(&c), -5);
    ck_assert_int_eq(foot_force_check(NULL), -1);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("robotctl");
    TCase *model = tcase_create("model");
    TCase *ctl = tcase_create("controller");
    TCase *robots = tcase_create("robots");
    SRunner *sr;
    int failed;
    tcase_add_test(model, test_chain_order_follows_the_file);
    tcase_add_test(model, test_chain_joints);
    tcase_add_test(model, test_chain_merged_mass_com_inertia);
    tcase_add_test(model, test_chain_frames_and_origins);
    tcase_add_test(model, test_chain_geometries);
    tcase_add_test(model, test_load_errors_name_file_and_culprit);
    tcase_add_test(model, test_posture_file);
    tcase_add_test(model, test_posture_errors_name_file_and_line);
    tcase_add_test(model, test_fk_by_hand);
    tcase_add_test(model, test_quaternions);
    tcase_add_test(model, test_jacobians_match_finite_differences);
    tcase_add_test(ctl, test_create_rejects_bad_settings);
    tcase_add_test(ctl, test_stand_reaches_targets);
    tcase_add_test(ctl, test_stand_out_of_reach_fails_and_keeps_the_configuration);
    tcase_add_test(ctl, test_step_tracks_shift_and_swing);
    tcase_add_test(ctl, test_step_holds_joint_limits);
    tcase_add_test(ctl, test_step_rejects_bad_references);
    tcase_add_test(ctl, test_set_config_follows_mimics);
    tcase_add_test(ctl, test_foot_force_share);
    tcase_add_test(ctl, test_foot_force_unloads_the_sole_that_lifts);
    tcase_add_test(ctl, test_foot_force_never_presses_a_sole_down);
    tcase_add_test(ctl, test_foot_force_bounds_and_bad_settings);
    tcase_add_test(ctl, test_dcm_feedback_takes_a_disturbance);
    tcase_add_test(ctl, test_dcm_feedback_inactive_returns_home);
    tcase_add_test(ctl, test_dcm_feedback_bounds_and_bad_settings);
    tcase_add_test(robots, test_nao_mimic);
    tcase_add_test(robots, test_nao);
    tcase_add_test(robots, test_hrp4);
    suite_add_tcase(s, model);
    suite_add_tcase(s, ctl);
    suite_add_tcase(s, robots);
    sr = srunner_create(s);
    srunner_set_fork_status(sr, CK_NOFORK);
    srunner_run_all(sr, CK_VERBOSE);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}

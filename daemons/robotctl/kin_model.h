/**
 * @file kin_model.h
 * @brief A robot's rigid-body tree loaded from URDF: bodies, joints, frames, forward kinematics,
 *        CoM and Jacobians. C API over a C++17 implementation (urdfdom + Eigen).
 *
 * Loading merges every link attached through a fixed joint into its parent (mass, CoM and inertia
 * combined, geometries and the link's frame carried over), so that a body is a set of links that
 * move together, and a joint is a movable (revolute, continuous or prismatic) URDF joint. Bodies
 * come in depth-first order from the root (a parent before its children, children in the order of
 * the URDF file); joint i is the joint above body i + 1, so that the joint order is fixed by the
 * model file and used by every joint array (robot_state_t.q, ...).
 *
 * Frames: every URDF link's own frame (merged or not) is a named frame on its body, so that
 * "l_sole" or "torso" can be asked for after merging.
 *
 * Geometry: box, cylinder and sphere shapes are kept (collision ones first, then visual ones, link
 * by link); meshes are skipped, and a link whose <collision> shapes are all meshes is
 * KIN_ERR_MODEL (a physics plant would silently lose its contacts).
 *
 * Conventions: SI units, world z up; poses as a position and a 3x3 rotation matrix, row-major
 * (R[3*i + j]); quaternions w, x, y, z (urdfdom's are x, y, z, w: converted on load); joint
 * values q in the model's joint order. Nothing prints, exits or keeps globals; kin_model_load()
 * is the only call that allocates. A loaded model is read-only, so one model may serve several
 * users (the physics plant and the controller).
 */
#ifndef KIN_MODEL_H
#define KIN_MODEL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define KIN_MAX_JOINTS 40 /**< = robot_state_t's joint arrays */
#define KIN_MAX_BODIES (KIN_MAX_JOINTS + 1)
#define KIN_MAX_GEOMS 16  /**< per body, after merging */
#define KIN_MAX_FRAMES 96 /**< named link frames */
#define KIN_NAME_LEN 64

/** Return codes (0 = ok). */
typedef enum {
    KIN_OK = 0,
    KIN_ERR_FILE = 1,   /**< the file cannot be read or is not URDF urdfdom accepts */
    KIN_ERR_MODEL = 2,  /**< a model we do not support (floating/planar joint inside the tree, too
                             many joints or geoms, a body with no mass, a mesh-only link, ...) */
    KIN_ERR_ARG = 3,    /**< bad argument (unknown name, NULL, NaN) */
    KIN_ERR_MEMORY = 4
} kin_status;

/** @return a short English text for @p s. */
const char *kin_status_str(kin_status s);

typedef enum { KIN_GEOM_BOX = 0, KIN_GEOM_CYLINDER = 1, KIN_GEOM_SPHERE = 2 } kin_geom_type;

/** One primitive shape in a body's frame. */
typedef struct {
    kin_geom_type type;
    double size[3];  /**< m; box: x, y, z lengths; cylinder: radius, length (along its z); sphere:
                          radius */
    double pos[3];   /**< m, centre in the body frame */
    double quat[4];  /**< orientation in the body frame, w x y z */
    int collision;   /**< 1: a URDF <collision> shape, 0: a <visual> one */
    int link_frame;  /**< index of the frame (URDF link) it came from */
} kin_geom_t;

/** A rigid body: a URDF link and everything fixed to it. Its frame is that link's frame. */
typedef struct {
    char name[KIN_NAME_LEN];  /**< the surviving link's name */
    int parent;               /**< parent body index, -1 for the root */
    double mass;              /**< kg, merged */
    double com[3];            /**< m, merged CoM in the body frame */
    double inertia[6];        /**< kg m^2 about com, body axes: xx, yy, zz, xy, xz, yz */
    double origin_pos[3];     /**< m, this body's frame in the parent body's frame at joint value
                                   0 (the joint's origin, through any merged fixed links) */
    double origin_R[9];       /**< its rotation, row-major */
    int n_geom;
    kin_geom_t geom[KIN_MAX_GEOMS];
} kin_body_t;

/** A movable joint between body i + 1 and its parent. */
typedef struct {
    char name[KIN_NAME_LEN];
    int body;          /**< the child body (= joint index + 1) */
    int prismatic;     /**< 0 revolute/continuous, 1 prismatic */
    double axis[3];    /**< unit axis in the child body frame (= the joint frame) */
    double lower, upper;  /**< rad or m; continuous: -inf, +inf */
    double effort;        /**< N m or N, > 0 */
    double velocity;      /**< rad/s or m/s, > 0 */
    int mimic;            /**< index of the joint this one mimics, -1 none */
    double mimic_multiplier, mimic_offset;  /**< q = multiplier * q[mimic] + offset */
} kin_joint_t;

/** A named frame (a URDF link's frame) on a body. */
typedef struct {
    char name[KIN_NAME_LEN];
    int body;
    double pos[3];  /**< m, in the body frame */
    double R[9];    /**< rotation in the body frame, row-major */
} kin_frame_t;

/** A pose in the world: position and row-major rotation matrix. */
typedef struct {
    double p[3];
    double R[9];
} kin_pose_t;

typedef struct kin_model kin_model_t;

/**
 * Load and merge @p urdf_path.
 * urdfdom's console messages are captured into @p err instead of printed: console_bridge's
 * process-wide output handler is swapped during the parse, so do not load from two threads at
 * once.
 * @param[out] model  the model (kin_model_free() it); NULL on error
 * @param[out] err    what is wrong, naming the file and the link or joint (may be NULL)
 * @return KIN_ERR_FILE (missing, not XML, not URDF urdfdom accepts), KIN_ERR_MODEL (see
 *         kin_status), KIN_ERR_ARG (NULL path or @p model), KIN_ERR_MEMORY.
 */
kin_status kin_model_load(const char *urdf_path, kin_model_t **model, char *err, size_t errlen);

/** Free a model (NULL is fine). */
void kin_model_free(kin_model_t *model);

/** @return the robot's name (URDF <robot name>). */
const char *kin_model_name(const kin_model_t *m);
int kin_model_num_bodies(const kin_model_t *m);
int kin_model_num_joints(const kin_model_t *m);
int kin_model_num_frames(const kin_model_t *m);
const kin_body_t *kin_model_body(const kin_model_t *m, int i);
const kin_joint_t *kin_model_joint(const kin_model_t *m, int i);
const kin_frame_t *kin_model_frame(const kin_model_t *m, int i);
/** @return the index of the joint / body / frame called @p name, -1 if none. */
int kin_model_find_joint(const kin_model_t *m, const char *name);
int kin_model_find_body(const kin_model_t *m, const char *name);
int kin_model_find_frame(const kin_model_t *m, const char *name);
/** @return kg, the sum of all link masses. */
double kin_model_total_mass(const kin_model_t *m);

/**
 * Forward kinematics: every body's world pose for the root (floating base) at @p base and joint
 * values @p q [num_joints]. Mimic joints take their value from @p q like the others: keeping
 * them at multiplier * q[mimic] + offset is the caller's job (kin_posture_load() and kinctl do).
 * @param[out] poses  [num_bodies]
 */
void kin_fk(const kin_model_t *m, const kin_pose_t *base, const double *q, kin_pose_t *poses);

/** World pose of frame @p frame from body poses @p poses (kin_fk()). */
void kin_frame_pose(const kin_model_t *m, const kin_pose_t *poses, int frame, kin_pose_t *out);

/** @param[out] com  [3] m, the whole robot's CoM in the world from body poses @p poses. */
void kin_com(const kin_model_t *m, const kin_pose_t *poses, double com[3]);

/**
 * Jacobians over the generalised velocity v = (base linear velocity [3], world frame; base
 * angular velocity [3], world frame; joint velocities [num_joints]), n = 6 + num_joints columns,
 * row-major.
 *
 * kin_frame_jacobian(): 6 x n, rows = linear velocity of the frame's origin (world), then its
 * angular velocity (world). kin_com_jacobian(): 3 x n, the CoM's linear velocity.
 */
void kin_frame_jacobian(const kin_model_t *m, const kin_pose_t *poses, int frame, double *J);
void kin_com_jacobian(const kin_model_t *m, const kin_pose_t *poses, double *J);

/**
 * A posture file (models/<robot>/posture.conf): 'JointName = value' lines, value in degrees
 * (prismatic: metres), '#' comments; joints not listed are 0.
 * Mimic joints follow their master (a listed one must agree with it).
 * @param[out] q    [num_joints] rad; untouched on error
 * @param[out] err  file:line and what is wrong (unknown joint, not a number, outside the
 *                  joint's limits, listed twice)
 * @return KIN_ERR_FILE for a file that cannot be read or is wrong, KIN_ERR_ARG for NULL
 *         arguments.
 */
kin_status kin_posture_load(const kin_model_t *m, const char *path, double *q, char *err,
                            size_t errlen);

/** Rotation helpers (row-major 3x3, quaternions w x y z). */
void kin_quat_to_R(const double quat[4], double R[9]);
void kin_R_to_quat(const double R[9], double quat[4]);

#ifdef __cplusplus
}
#endif

#endif

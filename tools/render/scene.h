/**
 * @file scene.h
 * @brief What ismpc-render draws: the ground with a grid, the robot's URDF shapes at one or more
 *        poses (a stroboscopic composite draws earlier poses lighter), the footsteps as
 *        rectangles coloured by foot, the CoM and measured ZMP paths as lines on the ground, seen
 *        from a camera preset that frames the robot. Without a robot (a log with no joint
 *        states), CoM markers stand in for its poses and the camera frames the walk instead.
 *
 * Drawing uses GL 1.x and GLU only, in the context render.h provides. The camera matrices are
 * computed here (not by gluPerspective/gluLookAt) and loaded into GL, so that scene_project()
 * gives the pixel a world point lands on, exactly as drawn.
 *
 * Conventions: world z up, metres, poses as kin_pose_t (row-major rotations); quaternions
 * w, x, y, z; 4x4 matrices column-major (GL order); image pixels counted from the top left.
 */
#ifndef ISMPC_SCENE_H
#define ISMPC_SCENE_H

#include "kin_model.h"

/** Camera presets. The robot walks along +x. */
typedef enum {
    SCENE_VIEW_SIDE = 0,          /**< from the robot's right (-y), slightly above, x to the right */
    SCENE_VIEW_TOP = 1,           /**< straight down, orthographic, x right, y up */
    SCENE_VIEW_THREE_QUARTER = 2  /**< from the front right and above */
} scene_view_t;

typedef struct {
    double eye[3];        /**< m, camera position */
    double target[3];     /**< m, point looked at */
    double up[3];         /**< up direction (need not be orthogonal to the view direction) */
    int orthographic;     /**< 1: parallel projection (half_height), 0: perspective (fovy_deg) */
    double fovy_deg;      /**< deg, vertical field of view */
    double half_height;   /**< m, half the visible height at any depth (orthographic) */
    double znear, zfar;   /**< m, clipping distances, 0 < znear < zfar */
} scene_camera_t;

/** Foot codes, equal to plan_t's FOOT_LEFT / FOOT_RIGHT. */
#define SCENE_FOOT_LEFT 1
#define SCENE_FOOT_RIGHT 2

typedef struct {
    int foot;       /**< SCENE_FOOT_* */
    double x, y;    /**< m, sole centre on the ground */
    double theta;   /**< rad, yaw */
    int planned;    /**< 1: still ahead (drawn lighter), 0: stepped on */
} scene_footstep_t;

/** The robot at one pose. */
typedef struct {
    const kin_pose_t *poses;  /**< [num_bodies] body poses in the world (kin_fk()) */
    double fade;              /**< 0: full colour .. 1: white (earlier poses of a composite) */
} scene_pose_t;

/** The CoM at one pose, drawn where no robot is: a sphere with a vertical line to the ground. */
typedef struct {
    double com[3];  /**< m, the sphere's centre */
    double fade;    /**< 0: full colour .. 1: white, as scene_pose_t.fade */
} scene_marker_t;

typedef struct {
    const kin_model_t *model;
    int collision_geoms;           /**< 1: draw <collision> shapes; 0: <visual> ones, or a body's
                                        collision shapes where it has no visual one */
    const scene_pose_t *robots;    /**< [n_robots], drawn in this order */
    int n_robots;
    const scene_footstep_t *steps; /**< [n_steps] */
    int n_steps;
    double foot_size[2];           /**< m, footprint length (along the foot) and width */
    const double *com_path;        /**< [3 * n_com] m, drawn projected on the ground */
    int n_com;
    const double *zmp_path;        /**< [3 * n_zmp] m */
    int n_zmp;
    double grid_step;              /**< m, grid line spacing (a heavier line every metre) */
    const scene_marker_t *markers; /**< [n_markers], drawn in this order, with or without robots */
    int n_markers;
    double marker_radius;          /**< m, the markers' sphere radius */
} scene_t;

/** @return 0 and the preset for "side", "top" or "three-quarter"; -1 for any other name. */
int scene_view_parse(const char *name, scene_view_t *view);

/** Axis-aligned box around every robot pose's shapes (and the ground point below them). */
void scene_robot_bounds(const scene_t *scene, double lo[3], double hi[3]);

/**
 * A camera for @p view that shows the box lo..hi whole in an image of aspect @p aspect
 * (width / height), with a small margin.
 */
void scene_camera_fit(scene_view_t view, const double lo[3], const double hi[3], double aspect,
                      scene_camera_t *cam);

/**
 * A camera for @p view that frames every shape of the scene's robot poses, which take up
 * 1 / @p margin (>= 1) of the image's height or width; aspect = width / height. A scene without
 * robots (n_robots = 0 or no model) frames its markers with the ground below them, footsteps and
 * paths instead; one with none of those, a 1 m box around the origin.
 */
void scene_camera_frame(const scene_t *scene, scene_view_t view, double aspect, double margin,
                        scene_camera_t *cam);

/** The projection and view matrices (column-major, GL order) for an image of aspect @p aspect. */
void scene_camera_matrices(const scene_camera_t *cam, double aspect, double projection[16],
                           double view[16]);

/**
 * Where world point @p p lands in a @p width x @p height image.
 * @param[out] pixel  x from the left, y from the top, in pixels (pixel (i, j) covers
 *                    [i, i+1) x [j, j+1))
 * @return 0 if it lies in front of the camera and inside the image, -1 otherwise
 */
int scene_project(const scene_camera_t *cam, int width, int height, const double p[3],
                  double pixel[2]);

/**
 * Body poses from a measured state: the torso frame's world pose (@p torso_pos, @p torso_quat
 * w x y z, normalised here) and joint values @p q [num_joints]. The floating base is the torso's
 * pose times the inverse of the torso frame's pose relative to the root body at @p q.
 * @param[out] poses  [num_bodies]
 * @return 0, or -1 if @p torso_frame is not a frame of the model or an input is not finite
 */
int scene_robot_poses(const kin_model_t *m, int torso_frame, const double torso_pos[3],
                      const double torso_quat[4], const double *q, kin_pose_t *poses);

/**
 * Footprint size from the shapes of the body carrying sole frame @p sole_frame, measured in that
 * frame's x-y plane. Falls back to @p fallback where the body has no shape.
 * @param[out] size  [2] m, length and width
 */
void scene_footprint_size(const kin_model_t *m, int sole_frame, const double fallback[2],
                          double size[2]);

/**
 * Draw @p scene seen by @p cam into the current GL context, whose framebuffer is
 * @p gl_width x @p gl_height pixels; line widths are multiplied by @p line_scale (the
 * supersampling factor).
 */
void scene_draw(const scene_t *scene, const scene_camera_t *cam, int gl_width, int gl_height,
                double line_scale);

#endif

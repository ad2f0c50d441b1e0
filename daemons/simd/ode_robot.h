/**
 * @file ode_robot.h
 * @brief The robot as ODE rigid bodies: built from a kin_model at a given configuration, joint
 *        position servos as ODE velocity motors, and the link frames and joint values read back.
 *        C++ (ODE), used by plant_ode.cpp only.
 *
 * Mapping (notes/ecosystem.md 2.4):
 *   - one ODE body per kin_model body (fixed links already merged), placed at its CoM (ODE needs
 *     the body origin there): position = link frame pose * CoM offset, rotation = the link
 *     frame's; its collision geoms are attached with offsets relative to the CoM
 *     (dGeomSetOffsetPosition/Quaternion, body frame);
 *   - one hinge (revolute) or slider (prismatic) per joint, attached (child, parent) so that
 *     ODE's angle grows as the URDF joint value does; axis and anchor in world coordinates at
 *     creation. ODE's angle is 0 at creation, so q = q0 + angle, where q0 is the configuration
 *     the robot was built in; the stops are the URDF limits shifted by q0;
 *   - the geoms are in no space: the plant collides each one with the ground itself, in a fixed
 *     order (deterministic; no robot self-collision).
 */
#ifndef ODE_ROBOT_H
#define ODE_ROBOT_H

#include <cstddef>

#include <ode/ode.h>

#include "kin_model.h"

/** Most collision geoms of the whole robot. */
#define ODE_ROBOT_MAX_GEOMS (KIN_MAX_BODIES * KIN_MAX_GEOMS)

struct OdeRobot {
    const kin_model_t *model = nullptr;
    dWorldID world = nullptr;
    int num_bodies = 0, num_joints = 0;
    dBodyID body[KIN_MAX_BODIES] = {};
    dJointID joint[KIN_MAX_JOINTS] = {};
    double q0[KIN_MAX_JOINTS] = {};        /* rad or m, the configuration at creation */
    double q[KIN_MAX_JOINTS] = {};         /* last ode_robot_read_joints(), unwrapped */
    double qd[KIN_MAX_JOINTS] = {};
    double angle_prev[KIN_MAX_JOINTS] = {}; /* ODE's (wrapped) hinge angle at that read */
    int turns[KIN_MAX_JOINTS] = {};         /* whole turns ODE's angle has wrapped by */
    int num_geoms = 0;
    dGeomID geom[ODE_ROBOT_MAX_GEOMS] = {};
    int geom_body[ODE_ROBOT_MAX_GEOMS] = {};
};

/**
 * Create @p r's bodies, joints and geoms in @p world for the root (floating base) at @p base and
 * joint values @p q (the robot shifted by @p lift [3] m afterwards, e.g. to pre-load its contact
 * springs).
 * @return 0, or -1 with @p err naming the body or joint at fault (r is then freed).
 */
int ode_robot_build(OdeRobot *r, dWorldID world, const kin_model_t *model, const kin_pose_t *base,
                    const double *q, const double lift[3], char *err, size_t errlen);

/** Destroy the geoms (bodies and joints die with the world); @p r may be half built. */
void ode_robot_free(OdeRobot *r);

/** Update r->q and r->qd from ODE (angles unwrapped across +-pi from the previous read). */
void ode_robot_read_joints(OdeRobot *r);

/**
 * Position servos: for every joint dParamVel = clamp(qd_ff + kp (q_target - q), +-velocity
 * limit) and dParamFMax = its effort limit, from r->q (read it first). The velocity motor makes
 * the coming step move the joint by h * dParamVel (within the effort limit), so the tracking
 * error shrinks by (1 - h kp) per step.
 * @param q_target [num_joints] rad or m, the target now (at the start of the coming step)
 * @param qd_ff    [num_joints] rad/s or m/s, the target's mean velocity over the step
 * @param kp       1/s
 */
void ode_robot_servo(OdeRobot *r, const double *q_target, const double *qd_ff, double kp);

/** @param[out] pose  the world pose of body @p i's link frame (the ODE body is at its CoM). */
void ode_robot_link_pose(const OdeRobot *r, int i, kin_pose_t *pose);

/** @param[out] poses [num_bodies] every body's link-frame pose. */
void ode_robot_link_poses(const OdeRobot *r, kin_pose_t *poses);

/** @param[out] com, com_vel [3]: the mass-weighted CoM and its velocity (m, m/s). */
void ode_robot_com(const OdeRobot *r, double com[3], double com_vel[3]);

/** @return 1 if every body's position, orientation and velocities are finite. */
int ode_robot_finite(const OdeRobot *r);

#endif

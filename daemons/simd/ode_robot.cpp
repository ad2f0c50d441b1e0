// The robot as ODE bodies, joints and geoms (see ode_robot.h for the mapping).
#include "ode_robot.h"

#include <cmath>
#include <cstdio>
#include <cstring>

namespace {

// row-major 3x3 (kin) -> ODE's 3x4 row-major dMatrix3
void to_ode_R(const double R[9], dMatrix3 out)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            out[4 * i + j] = R[3 * i + j];
        out[4 * i + 3] = 0.0;
    }
}

void mat_vec(const double R[9], const double v[3], double out[3])
{
    for (int i = 0; i < 3; i++)
        out[i] = R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
}

// leading principal minors of the symmetric inertia (xx, yy, zz, xy, xz, yz) all > 0
bool positive_definite(const double I[6])
{
    const double xx = I[0], yy = I[1], zz = I[2], xy = I[3], xz = I[4], yz = I[5];
    const double m2 = xx * yy - xy * xy;
    const double m3 = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz);
    return xx > 0.0 && m2 > 0.0 && m3 > 0.0;
}

int make_geoms(OdeRobot *r, int b, char *err, size_t errlen)
{
    const kin_body_t *kb = kin_model_body(r->model, b);
    for (int k = 0; k < kb->n_geom; k++) {
        const kin_geom_t *g = &kb->geom[k];
        dGeomID id = nullptr;
        if (!g->collision)
            continue;
        if (r->num_geoms >= ODE_ROBOT_MAX_GEOMS) {
            if (err && errlen)
                std::snprintf(err, errlen, "body %s: more than %d collision geoms in the robot",
                              kb->name, ODE_ROBOT_MAX_GEOMS);
            return -1;
        }
        switch (g->type) {
        case KIN_GEOM_BOX: id = dCreateBox(nullptr, g->size[0], g->size[1], g->size[2]); break;
        case KIN_GEOM_CYLINDER: id = dCreateCylinder(nullptr, g->size[0], g->size[1]); break;
        case KIN_GEOM_SPHERE: id = dCreateSphere(nullptr, g->size[0]); break;
        }
        if (!id) {
            if (err && errlen)
                std::snprintf(err, errlen, "body %s: unknown geometry type %d", kb->name,
                              (int)g->type);
            return -1;
        }
        dGeomSetBody(id, r->body[b]);
        // the body's axes are the link frame's, its origin the CoM
        dGeomSetOffsetPosition(id, g->pos[0] - kb->com[0], g->pos[1] - kb->com[1],
                               g->pos[2] - kb->com[2]);
        dQuaternion quat = {g->quat[0], g->quat[1], g->quat[2], g->quat[3]};
        dGeomSetOffsetQuaternion(id, quat);
        r->geom[r->num_geoms] = id;
        r->geom_body[r->num_geoms] = b;
        r->num_geoms++;
    }
    return 0;
}

int make_body(OdeRobot *r, int b, const kin_pose_t *pose, const double lift[3], char *err,
              size_t errlen)
{
    const kin_body_t *kb = kin_model_body(r->model, b);
    if (!(kb->mass > 0.0) || !positive_definite(kb->inertia)) {
        if (err && errlen)
            std::snprintf(err, errlen, "body %s: mass %g kg or its inertia is not positive "
                                       "(definite): ODE needs both", kb->name, kb->mass);
        return -1;
    }
    dBodyID id = dBodyCreate(r->world);
    r->body[b] = id;
    dMass m;
    dMassSetParameters(&m, kb->mass, 0.0, 0.0, 0.0, kb->inertia[0], kb->inertia[1], kb->inertia[2],
                       kb->inertia[3], kb->inertia[4], kb->inertia[5]);
    dBodySetMass(id, &m);
    double c[3];
    mat_vec(pose->R, kb->com, c);
    dBodySetPosition(id, pose->p[0] + c[0] + lift[0], pose->p[1] + c[1] + lift[1],
                     pose->p[2] + c[2] + lift[2]);
    dMatrix3 R;
    to_ode_R(pose->R, R);
    dBodySetRotation(id, R);
    return make_geoms(r, b, err, errlen);
}

void make_joint(OdeRobot *r, int i, const kin_pose_t *poses, const double lift[3], double q0)
{
    const kin_joint_t *kj = kin_model_joint(r->model, i);
    const int child = kj->body, parent = kin_model_body(r->model, child)->parent;
    const kin_pose_t *pc = &poses[child];
    double axis[3];
    dJointID id;
    mat_vec(pc->R, kj->axis, axis);
    // attached (child, parent): ODE's angle is then the child's rotation relative to the parent
    // about the axis, i.e. the URDF joint value minus its value at creation
    if (kj->prismatic) {
        id = dJointCreateSlider(r->world, nullptr);
        dJointAttach(id, r->body[child], r->body[parent]);
        dJointSetSliderAxis(id, axis[0], axis[1], axis[2]);
    } else {
        id = dJointCreateHinge(r->world, nullptr);
        dJointAttach(id, r->body[child], r->body[parent]);
        dJointSetHingeAnchor(id, pc->p[0] + lift[0], pc->p[1] + lift[1], pc->p[2] + lift[2]);
        dJointSetHingeAxis(id, axis[0], axis[1], axis[2]);
    }
    r->joint[i] = id;
    r->q0[i] = q0;
    r->q[i] = q0;
    r->qd[i] = 0.0;
    r->angle_prev[i] = 0.0;
    r->turns[i] = 0;

    // stops at the limits, in ODE's angle (= q - q0); a hinge's must lie in [-pi, pi]
    double lo = kj->lower - q0, hi = kj->upper - q0;
    if (!kj->prismatic) {
        lo = std::isfinite(lo) && lo > -M_PI ? lo : -dInfinity;
        hi = std::isfinite(hi) && hi < M_PI ? hi : dInfinity;
        dJointSetHingeParam(id, dParamLoStop, lo);
        dJointSetHingeParam(id, dParamHiStop, hi);
    } else {
        dJointSetSliderParam(id, dParamLoStop, std::isfinite(lo) ? lo : -dInfinity);
        dJointSetSliderParam(id, dParamHiStop, std::isfinite(hi) ? hi : dInfinity);
    }
}

} // namespace

int ode_robot_build(OdeRobot *r, dWorldID world, const kin_model_t *model, const kin_pose_t *base,
                    const double *q, const double lift[3], char *err, size_t errlen)
{
    kin_pose_t poses[KIN_MAX_BODIES];
    *r = OdeRobot();
    r->model = model;
    r->world = world;
    r->num_bodies = kin_model_num_bodies(model);
    r->num_joints = kin_model_num_joints(model);
    kin_fk(model, base, q, poses);
    for (int b = 0; b < r->num_bodies; b++) {
        if (make_body(r, b, &poses[b], lift, err, errlen) != 0) {
            ode_robot_free(r);
            return -1;
        }
    }
    for (int i = 0; i < r->num_joints; i++)
        make_joint(r, i, poses, lift, q[i]);
    return 0;
}

void ode_robot_free(OdeRobot *r)
{
    for (int k = 0; k < r->num_geoms; k++)
        if (r->geom[k])
            dGeomDestroy(r->geom[k]);
    r->num_geoms = 0;
    // bodies and joints belong to the world: dWorldDestroy() takes them
    for (int b = 0; b < KIN_MAX_BODIES; b++)
        r->body[b] = nullptr;
    for (int i = 0; i < KIN_MAX_JOINTS; i++)
        r->joint[i] = nullptr;
}

void ode_robot_read_joints(OdeRobot *r)
{
    for (int i = 0; i < r->num_joints; i++) {
        if (kin_model_joint(r->model, i)->prismatic) {
            r->q[i] = r->q0[i] + dJointGetSliderPosition(r->joint[i]);
            r->qd[i] = dJointGetSliderPositionRate(r->joint[i]);
            continue;
        }
        const double a = dJointGetHingeAngle(r->joint[i]), d = a - r->angle_prev[i];
        if (d > M_PI)
            r->turns[i]--;
        else if (d < -M_PI)
            r->turns[i]++;
        r->angle_prev[i] = a;
        r->q[i] = r->q0[i] + a + 2.0 * M_PI * r->turns[i];
        r->qd[i] = dJointGetHingeAngleRate(r->joint[i]);
    }
}

void ode_robot_servo(OdeRobot *r, const double *q_target, const double *qd_ff, double kp)
{
    for (int i = 0; i < r->num_joints; i++) {
        const kin_joint_t *kj = kin_model_joint(r->model, i);
        double v = qd_ff[i] + kp * (q_target[i] - r->q[i]);
        if (v > kj->velocity)
            v = kj->velocity;
        else if (v < -kj->velocity)
            v = -kj->velocity;
        if (kj->prismatic) {
            dJointSetSliderParam(r->joint[i], dParamVel, v);
            dJointSetSliderParam(r->joint[i], dParamFMax, kj->effort);
        } else {
            dJointSetHingeParam(r->joint[i], dParamVel, v);
            dJointSetHingeParam(r->joint[i], dParamFMax, kj->effort);
        }
    }
}

void ode_robot_link_pose(const OdeRobot *r, int i, kin_pose_t *pose)
{
    const kin_body_t *kb = kin_model_body(r->model, i);
    const dReal *p = dBodyGetPosition(r->body[i]);
    const dReal *R = dBodyGetRotation(r->body[i]);
    double c[3];
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            pose->R[3 * a + b] = R[4 * a + b];
    mat_vec(pose->R, kb->com, c);
    for (int a = 0; a < 3; a++)
        pose->p[a] = p[a] - c[a];
}

void ode_robot_link_poses(const OdeRobot *r, kin_pose_t *poses)
{
    for (int b = 0; b < r->num_bodies; b++)
        ode_robot_link_pose(r, b, &poses[b]);
}

void ode_robot_com(const OdeRobot *r, double com[3], double com_vel[3])
{
    double m_sum = 0.0;
    for (int a = 0; a < 3; a++)
        com[a] = com_vel[a] = 0.0;
    for (int b = 0; b < r->num_bodies; b++) {
        const double m = kin_model_body(r->model, b)->mass;
        const dReal *p = dBodyGetPosition(r->body[b]);
        const dReal *v = dBodyGetLinearVel(r->body[b]);
        for (int a = 0; a < 3; a++) {
            com[a] += m * p[a];
            com_vel[a] += m * v[a];
        }
        m_sum += m;
    }
    for (int a = 0; a < 3; a++) {
        com[a] /= m_sum;
        com_vel[a] /= m_sum;
    }
}

int ode_robot_finite(const OdeRobot *r)
{
    for (int b = 0; b < r->num_bodies; b++) {
        const dReal *v[4] = {dBodyGetPosition(r->body[b]), dBodyGetQuaternion(r->body[b]),
                             dBodyGetLinearVel(r->body[b]), dBodyGetAngularVel(r->body[b])};
        for (int k = 0; k < 4; k++)
            for (int a = 0; a < (k == 1 ? 4 : 3); a++)
                if (!std::isfinite(v[k][a]))
                    return 0;
    }
    return 1;
}

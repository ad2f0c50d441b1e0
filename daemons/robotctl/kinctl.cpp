/*
 * The kinematic controller (kinctl.h): weighted damped least squares over the floating base and
 * the independent joints, a few Newton iterations per control tick.
 *
 * Task rows (18), world frame:  0-2 CoM position, 3-8 left sole (position, orientation),
 *                               9-14 right sole, 15-17 torso orientation.
 * Variables (6 + independent joints): base linear velocity, base angular velocity (world), then
 *                               one column per joint that mimics nobody; a mimic joint's column is
 *                               added to its master's with the multiplier.
 *
 * One Newton iteration solves, with S = diag(sqrt(task weights)), J~ = S J, e~ = S e,
 *
 *     min_dv |J~ dv - e~|^2 + lambda^2 (dv - b)^T W (dv - b)
 *     dv = b + W^-1 J~^T (J~ W^-1 J~^T + lambda^2 I)^-1 (e~ - J~ b)        (18 x 18 LDLT)
 *
 * lambda^2 = damping^2 + |e~|^2 / 2: error-dependent damping (Sugihara's Levenberg-Marquardt IK,
 * 2011), tiny once on target, large when a target is out of reach or the legs are near straight,
 * so that the steps stay bounded. b pulls the joints towards this tick's posture target
 * q0 + posture_gain T (q_nom - q0), scaled by damping^2 / lambda^2: on target it acts in the
 * tasks' null space only, and it fades while the error is large, so that an unreachable target is
 * approached as closely as the tasks allow instead of being balanced against the posture. W = 1,
 * up to 10 for a joint moving (as on the last tick) into its last 0.1 rad before a limit.
 *
 * Limits: within a tick a joint stays in [max(lower + margin, q0 - v T), min(upper - margin,
 * q0 + v T)]. A joint that the step takes past a position limit within its reach, or past the
 * bound it is already at, is fixed there (its column leaves the solve, its step moves to the
 * right-hand side) and the iteration is solved again, so that the others take over; it stays
 * fixed for the rest of the tick. The step is then scaled as a whole into the remaining bounds
 * (velocity limits): its direction, hence the task-space direction of the motion, is kept.
 * Clamping joints one by one instead would make the step a poor direction and, out of reach,
 * chatter from tick to tick.
 *
 * Line search: a step is kept only if it lowers |e~|^2 (or meets the tolerance); otherwise it is
 * halved, up to kLineSearchSteps times, then the tick stops. So the error never grows within a
 * tick for a fixed target.
 *
 * All work memory is in struct kinctl (fixed maximum sizes), so nothing allocates after
 * kinctl_create().
 */
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>

#include "kin_internal.h"
#include "kinctl.h"

using namespace kin_internal;

namespace {

constexpr int kRows = 18;
constexpr int kRowCom = 0;
constexpr int kRowFoot[2] = {3, 9};
constexpr int kRowTorso = 15;
constexpr int kMaxVars = 6 + KIN_MAX_JOINTS;

/* kinctl_stand(): iteration bound, step bounds per iteration, what "standing" means */
constexpr int kStandIterations = 300;
constexpr double kStandMaxJointStep = 0.2;  /* rad (m) */
constexpr double kStandMaxBaseStep = 0.05;  /* m and rad */
constexpr double kStandPosTol = 1e-3;       /* m */
constexpr double kStandRotTol = 1e-3;       /* rad */

/* halvings of a step that does not reduce the error before giving up */
constexpr int kLineSearchSteps = 5;

/* joints stiffen in W over the last kLimitBand before a limit, up to 1 + kLimitStiffness */
constexpr double kLimitBand = 0.1;
constexpr double kLimitStiffness = 9.0;

using TaskJac = Eigen::Matrix<double, kRows, Eigen::Dynamic, Eigen::RowMajor, kRows, kMaxVars>;
using VarVec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxVars, 1>;
using TaskVec = Eigen::Matrix<double, kRows, 1>;
using TaskMat = Eigen::Matrix<double, kRows, kRows>;

/* a configuration of the robot */
struct Config {
    kin_pose_t base;
    double q[KIN_MAX_JOINTS];
};

/* what the tasks ask for */
struct Targets {
    Vec3 com;
    Vec3 foot_p[2];
    Mat3 foot_R[2];
    Mat3 torso_R;
    double w_foot[2];
};

/* the task errors at a configuration */
struct Errors {
    double com;
    double foot[2];
    double foot_rot[2];
    double torso;
    double merit;  /* weighted squared error |S e|^2 */
    double largest() const
    {
        return std::max({com, foot[0], foot[1], foot_rot[0], foot_rot[1], torso});
    }
};

bool finite_n(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!std::isfinite(v[i]))
            return false;
    return true;
}

}  // namespace

struct kinctl {
    kinctl_config_t cfg;
    const kin_model_t *m;
    int nj;
    int nvar;
    int foot_frame[2];
    int torso_frame;
    int var_of[KIN_MAX_JOINTS];      /* the variable that moves joint j (its master's if mimic) */
    double mult_of[KIN_MAX_JOINTS];  /* dq_j = mult_of[j] dv[var_of[j]] */
    int joint_of_var[kMaxVars];      /* for variables >= 6: the independent joint */
    double var_lo[kMaxVars], var_hi[kMaxVars];  /* position bounds, margin included */
    double var_vel[kMaxVars];                   /* velocity limit */
    double posture[KIN_MAX_JOINTS];

    Config cur;
    double q_prev[KIN_MAX_JOINTS];   /* at the previous tick, for qd_des */
    double dir_prev[kMaxVars];       /* sign of the last tick's motion per variable */

    /* per-solve work */
    Config trial;
    Config candidate;
    kin_pose_t poses[KIN_MAX_BODIES];
    double jbuf[6 * (6 + KIN_MAX_JOINTS)];
    double tick_lo[kMaxVars], tick_hi[kMaxVars];
    double q_bias[kMaxVars];
    bool locked[kMaxVars];
    double lock_at[kMaxVars];  /* the bound a locked joint is held at */
    double lock_dv[kMaxVars];
    int n_locked;
    TaskVec sw;  /* sqrt of each row's weight */
    TaskVec e;   /* weighted error */
    TaskJac J;   /* weighted Jacobian */
    TaskJac Jf;  /* free columns of J */
    TaskJac JfWinv;
    TaskMat A;
    Eigen::LDLT<TaskMat> ldlt;
    TaskVec rhs, y;
    VarVec dv, winv, bias;
};

namespace {

double var_value(const kinctl &kc, const Config &c, int v)
{
    return c.q[kc.joint_of_var[v]];
}

/* Write full-Jacobian rows [r0, r0 + nrows) as task rows from @p row, compressed onto the
   variables (mimic columns added to their master's). */
void compress_rows(kinctl &kc, const double *full, int r0, int nrows, int row)
{
    const int n = 6 + kc.nj;
    for (int r = 0; r < nrows; r++) {
        const double *src = full + (r0 + r) * n;
        for (int c = 0; c < 6; c++)
            kc.J(row + r, c) = src[c];
        for (int c = 6; c < kc.nvar; c++)
            kc.J(row + r, c) = 0.0;
        for (int j = 0; j < kc.nj; j++)
            kc.J(row + r, kc.var_of[j]) += kc.mult_of[j] * src[6 + j];
    }
}

/* FK at @p c (into kc.poses) and the task errors (weighted into kc.e). */
Errors evaluate(kinctl &kc, const Config &c, const Targets &t)
{
    const kin_model_t *m = kc.m;
    Errors err;
    kin_fk(m, &c.base, c.q, kc.poses);

    double com[3];
    kin_com(m, kc.poses, com);
    const Vec3 ec = t.com - vec3(com);
    kc.e.segment<3>(kRowCom) = ec;
    err.com = ec.norm();
    kc.sw.segment<3>(kRowCom).setConstant(std::sqrt(kc.cfg.w_com));

    for (int k = 0; k < 2; k++) {
        kin_pose_t fp;
        kin_frame_pose(m, kc.poses, kc.foot_frame[k], &fp);
        const Vec3 ep = t.foot_p[k] - vec3(fp.p);
        const Vec3 er = rot_log(t.foot_R[k] * mat3(fp.R).transpose());
        kc.e.segment<3>(kRowFoot[k]) = ep;
        kc.e.segment<3>(kRowFoot[k] + 3) = er;
        err.foot[k] = ep.norm();
        err.foot_rot[k] = er.norm();
        kc.sw.segment<6>(kRowFoot[k]).setConstant(std::sqrt(t.w_foot[k]));
    }

    kin_pose_t tp;
    kin_frame_pose(m, kc.poses, kc.torso_frame, &tp);
    const Vec3 et = rot_log(t.torso_R * mat3(tp.R).transpose());
    kc.e.segment<3>(kRowTorso) = et;
    err.torso = et.norm();
    kc.sw.segment<3>(kRowTorso).setConstant(std::sqrt(kc.cfg.w_torso));

    kc.e.array() *= kc.sw.array();
    err.merit = kc.e.squaredNorm();
    return err;
}

/* The weighted task Jacobian (kc.J) at the configuration last evaluated. */
void task_jacobian(kinctl &kc)
{
    kin_com_jacobian(kc.m, kc.poses, kc.jbuf);
    compress_rows(kc, kc.jbuf, 0, 3, kRowCom);
    for (int k = 0; k < 2; k++) {
        kin_frame_jacobian(kc.m, kc.poses, kc.foot_frame[k], kc.jbuf);
        compress_rows(kc, kc.jbuf, 0, 6, kRowFoot[k]);
    }
    kin_frame_jacobian(kc.m, kc.poses, kc.torso_frame, kc.jbuf);
    compress_rows(kc, kc.jbuf, 3, 3, kRowTorso);
    kc.J.array().colwise() *= kc.sw.array();
}

/* W^-1 per variable: joints stiffen when moving (as on the last tick) into their last
   kLimitBand. */
void set_weights(kinctl &kc, const Config &c)
{
    for (int v = 0; v < 6; v++)
        kc.winv[v] = 1.0;
    for (int v = 6; v < kc.nvar; v++) {
        const double q = var_value(kc, c, v);
        double d;
        if (kc.dir_prev[v] > 0.0)
            d = kc.var_hi[v] - q;
        else if (kc.dir_prev[v] < 0.0)
            d = q - kc.var_lo[v];
        else
            d = std::min(kc.var_hi[v] - q, q - kc.var_lo[v]);
        double w = 1.0;
        if (d < kLimitBand) {
            const double s = 1.0 - std::max(d, 0.0) / kLimitBand;
            w += kLimitStiffness * s * s;
        }
        kc.winv[v] = 1.0 / w;
    }
}

/* This tick's bounds from @p c: position bounds intersected with what the velocity limits allow
   (@p period 0: no velocity limit). A joint outside its position bounds moves back at full
   speed. */
void set_tick_bounds(kinctl &kc, const Config &c, double period)
{
    for (int v = 6; v < kc.nvar; v++) {
        const double q0 = var_value(kc, c, v);
        double lo = kc.var_lo[v], hi = kc.var_hi[v];
        if (period > 0.0) {
            const double reach = kc.var_vel[v] * period;
            lo = std::max(lo, q0 - reach);
            hi = std::min(hi, q0 + reach);
            if (lo > hi) {
                lo = hi = q0 > kc.var_hi[v] ? q0 - reach : q0 + reach;
            }
        }
        kc.tick_lo[v] = lo;
        kc.tick_hi[v] = hi;
    }
}

/* mimic joints follow their master */
void apply_mimics(const kinctl &kc, double *q)
{
    for (int j = 0; j < kc.nj; j++) {
        const kin_joint_t *jt = kin_model_joint(kc.m, j);
        if (jt->mimic >= 0)
            q[j] = jt->mimic_multiplier * q[jt->mimic] + jt->mimic_offset;
    }
}

void clear_locks(kinctl &kc)
{
    std::fill(kc.locked, kc.locked + kc.nvar, false);
    kc.n_locked = 0;
}

/* The Newton step from @p c (errors and Jacobian in kc.e, kc.J) into kc.dv, bounded by
   @p max_joint_step / @p max_base_step (0: unbounded). */
void solve_step(kinctl &kc, const Config &c, double damping2, double max_joint_step,
                double max_base_step)
{
    const int n = kc.nvar;
    for (int v = 0; v < 6; v++)
        kc.bias[v] = 0.0;
    for (int v = 6; v < n; v++) {
        kc.bias[v] = kc.q_bias[v] - var_value(kc, c, v);
        if (kc.locked[v])
            kc.lock_dv[v] = kc.lock_at[v] - var_value(kc, c, v);
    }
    /* the total damping, and the bias scaled by its share of it (it fades while the error is
       large, so that an unreachable target is approached as closely as the tasks allow rather
       than balanced against the posture) */
    const double lambda2 = damping2 + 0.5 * kc.e.squaredNorm();
    if (lambda2 > 0.0)
        kc.bias *= damping2 / lambda2;

    /* Solve; a joint that the step takes past a position limit it can reach (within this
       tick's velocity bound, or kinctl_stand()'s step bound), or past the bound it is already
       at, is fixed there and the rest solved again (at most once per joint), so that the others
       take over. */
    const double reach = max_joint_step > 0.0 ? max_joint_step
                                              : std::numeric_limits<double>::infinity();
    for (int pass = 0; pass <= n; pass++) {
        kc.rhs = kc.e;
        kc.Jf = kc.J;
        for (int v = 0; v < n; v++) {
            if (kc.locked[v]) {
                kc.rhs.noalias() -= kc.J.col(v) * kc.lock_dv[v];
                kc.Jf.col(v).setZero();
            } else {
                kc.rhs.noalias() -= kc.J.col(v) * kc.bias[v];
            }
        }
        kc.JfWinv.noalias() = kc.Jf * kc.winv.asDiagonal();
        kc.A.noalias() = kc.JfWinv * kc.Jf.transpose();
        kc.A.diagonal().array() += lambda2 + 1e-12;
        kc.ldlt.compute(kc.A);
        kc.y = kc.ldlt.solve(kc.rhs);
        kc.dv.noalias() = kc.JfWinv.transpose() * kc.y;
        bool locked_one = false;
        for (int v = 0; v < n; v++) {
            if (kc.locked[v]) {
                kc.dv[v] = kc.lock_dv[v];
                continue;
            }
            kc.dv[v] += kc.bias[v];
            if (v < 6)
                continue;
            const double q = var_value(kc, c, v);
            const double q_new = q + kc.dv[v];
            double limit;
            bool at_limit;
            if (q_new > kc.tick_hi[v]) {
                limit = kc.tick_hi[v];
                at_limit = kc.tick_hi[v] == kc.var_hi[v];
            } else if (q_new < kc.tick_lo[v]) {
                limit = kc.tick_lo[v];
                at_limit = kc.tick_lo[v] == kc.var_lo[v];
            } else {
                continue;
            }
            const bool there = std::fabs(limit - q) < 1e-12;
            if (!there && !(at_limit && std::fabs(limit - q) <= reach))
                continue;
            kc.locked[v] = true;
            kc.lock_at[v] = limit;
            kc.lock_dv[v] = limit - q;
            kc.n_locked++;
            locked_one = true;
        }
        if (!locked_one)
            break;
    }

    /* The step scaled as a whole into this tick's bounds (velocity limits, and a position limit
       still out of reach) and into the step bounds: the direction, hence the task-space
       direction of the motion, is kept. Scaling towards 0 keeps every joint inside. */
    double scale = 1.0;
    for (int v = 6; v < n; v++) {
        const double q = var_value(kc, c, v), d = kc.dv[v];
        /* (a joint outside the bounds, after kinctl_set_config(), is clamped back in) */
        if (q + d > kc.tick_hi[v] && q < kc.tick_hi[v])
            scale = std::min(scale, (kc.tick_hi[v] - q) / d);
        else if (q + d < kc.tick_lo[v] && q > kc.tick_lo[v])
            scale = std::min(scale, (kc.tick_lo[v] - q) / d);
        if (max_joint_step > 0.0 && std::fabs(d) > max_joint_step)
            scale = std::min(scale, max_joint_step / std::fabs(d));
    }
    if (max_base_step > 0.0) {
        const double lin = kc.dv.segment<3>(0).norm(), ang = kc.dv.segment<3>(3).norm();
        if (lin > max_base_step)
            scale = std::min(scale, max_base_step / lin);
        if (ang > max_base_step)
            scale = std::min(scale, max_base_step / ang);
    }
    kc.dv *= scale;
}

/* @p to = @p from moved by @p s kc.dv, joints kept inside this tick's bounds. */
void apply_step(const kinctl &kc, const Config &from, double s, Config &to)
{
    store3(vec3(from.base.p) + s * kc.dv.segment<3>(0), to.base.p);
    store_mat3(rot_exp(s * kc.dv.segment<3>(3)) * mat3(from.base.R), to.base.R);
    std::copy(from.q, from.q + kc.nj, to.q);
    for (int v = 6; v < kc.nvar; v++) {
        double &q = to.q[kc.joint_of_var[v]];
        q = std::min(std::max(q + s * kc.dv[v], kc.tick_lo[v]), kc.tick_hi[v]);
    }
    apply_mimics(kc, to.q);
}

/* One iteration from @p c with errors @p err (kc.poses, kc.e evaluated at c): the Newton step,
   then a backtracking line search on the weighted task error, so that the error never grows
   within a tick (no chattering between two compromises when a target is out of reach).
   @return false if no step helps (c and err unchanged). */
bool iterate(kinctl &kc, Config &c, Errors &err, const Targets &t, double damping2,
             double max_joint_step, double max_base_step)
{
    set_weights(kc, c);
    task_jacobian(kc);
    solve_step(kc, c, damping2, max_joint_step, max_base_step);
    double s = 1.0;
    for (int tries = 0; tries < kLineSearchSteps; tries++, s *= 0.5) {
        apply_step(kc, c, s, kc.candidate);
        const Errors e = evaluate(kc, kc.candidate, t);
        if (e.merit < err.merit || e.largest() <= kc.cfg.tolerance) {
            c = kc.candidate;
            err = e;
            return true;
        }
    }
    err = evaluate(kc, c, t); /* back to c's poses and errors */
    return false;
}

void fill_report(kinctl_report_t *rep, int iterations, const Errors &err, int limited)
{
    if (!rep)
        return;
    rep->iterations = iterations;
    rep->com_error = err.com;
    for (int k = 0; k < 2; k++) {
        rep->foot_error[k] = err.foot[k];
        rep->foot_rot_error[k] = err.foot_rot[k];
    }
    rep->torso_rot_error = err.torso;
    rep->limited_joints = limited;
}

void set_targets(Targets &t, const double com[3], const double foot_pos[2][3],
                 const double foot_yaw[2], double torso_yaw)
{
    t.com = vec3(com);
    for (int k = 0; k < 2; k++) {
        t.foot_p[k] = vec3(foot_pos[k]);
        t.foot_R[k] = rot_z(foot_yaw[k]);
    }
    t.torso_R = rot_z(torso_yaw);
}

kin_status check_config(const kinctl_config_t *cfg, char *err, size_t errlen)
{
#define KINCTL_REQUIRE(cond, ...)                                                                 \
    do {                                                                                          \
        if (!(cond)) {                                                                            \
            set_err(err, errlen, __VA_ARGS__);                                                    \
            return KIN_ERR_ARG;                                                                   \
        }                                                                                         \
    } while (0)
    KINCTL_REQUIRE(cfg->model, "kinctl: model is NULL");
    KINCTL_REQUIRE(cfg->lsole_frame && cfg->rsole_frame && cfg->torso_frame,
                   "kinctl: lsole_frame, rsole_frame and torso_frame must be set");
    KINCTL_REQUIRE(std::isfinite(cfg->period) && cfg->period > 0.0,
                   "kinctl: period = %g s must be > 0", cfg->period);
    KINCTL_REQUIRE(std::isfinite(cfg->damping) && cfg->damping >= 0.0,
                   "kinctl: damping = %g must be >= 0", cfg->damping);
    KINCTL_REQUIRE(std::isfinite(cfg->w_com) && cfg->w_com > 0.0, "kinctl: w_com = %g must be > 0",
                   cfg->w_com);
    KINCTL_REQUIRE(std::isfinite(cfg->w_support_foot) && cfg->w_support_foot > 0.0,
                   "kinctl: w_support_foot = %g must be > 0", cfg->w_support_foot);
    KINCTL_REQUIRE(std::isfinite(cfg->w_swing_foot) && cfg->w_swing_foot > 0.0,
                   "kinctl: w_swing_foot = %g must be > 0", cfg->w_swing_foot);
    KINCTL_REQUIRE(std::isfinite(cfg->w_torso) && cfg->w_torso > 0.0,
                   "kinctl: w_torso = %g must be > 0", cfg->w_torso);
    KINCTL_REQUIRE(std::isfinite(cfg->posture_gain) && cfg->posture_gain >= 0.0,
                   "kinctl: posture_gain = %g 1/s must be >= 0", cfg->posture_gain);
    KINCTL_REQUIRE(std::isfinite(cfg->limit_margin) && cfg->limit_margin >= 0.0,
                   "kinctl: limit_margin = %g must be >= 0", cfg->limit_margin);
    KINCTL_REQUIRE(cfg->max_iterations >= 1, "kinctl: max_iterations = %d must be >= 1",
                   cfg->max_iterations);
    KINCTL_REQUIRE(std::isfinite(cfg->tolerance) && cfg->tolerance > 0.0,
                   "kinctl: tolerance = %g must be > 0", cfg->tolerance);
    const kin_model_t *m = cfg->model;
    KINCTL_REQUIRE(kin_model_find_frame(m, cfg->lsole_frame) >= 0,
                   "kinctl: lsole_frame '%s' is not a frame of '%s'", cfg->lsole_frame,
                   kin_model_name(m));
    KINCTL_REQUIRE(kin_model_find_frame(m, cfg->rsole_frame) >= 0,
                   "kinctl: rsole_frame '%s' is not a frame of '%s'", cfg->rsole_frame,
                   kin_model_name(m));
    KINCTL_REQUIRE(kin_model_find_frame(m, cfg->torso_frame) >= 0,
                   "kinctl: torso_frame '%s' is not a frame of '%s'", cfg->torso_frame,
                   kin_model_name(m));
    KINCTL_REQUIRE(kin_model_find_frame(m, cfg->lsole_frame) !=
                       kin_model_find_frame(m, cfg->rsole_frame),
                   "kinctl: lsole_frame and rsole_frame are the same frame '%s'", cfg->lsole_frame);
    for (int j = 0; j < kin_model_num_joints(m); j++)
        KINCTL_REQUIRE(std::isfinite(cfg->posture[j]), "kinctl: posture[%d] (%s) is not finite", j,
                       kin_model_joint(m, j)->name);
#undef KINCTL_REQUIRE
    return KIN_OK;
}

void setup(kinctl &kc, const kinctl_config_t *cfg)
{
    kc.cfg = *cfg;
    kc.m = cfg->model;
    kc.nj = kin_model_num_joints(kc.m);
    kc.foot_frame[0] = kin_model_find_frame(kc.m, cfg->lsole_frame);
    kc.foot_frame[1] = kin_model_find_frame(kc.m, cfg->rsole_frame);
    kc.torso_frame = kin_model_find_frame(kc.m, cfg->torso_frame);
    /* the frame names may not outlive the call */
    kc.cfg.lsole_frame = kin_model_frame(kc.m, kc.foot_frame[0])->name;
    kc.cfg.rsole_frame = kin_model_frame(kc.m, kc.foot_frame[1])->name;
    kc.cfg.torso_frame = kin_model_frame(kc.m, kc.torso_frame)->name;

    const double inf = std::numeric_limits<double>::infinity();
    kc.nvar = 6;
    for (int j = 0; j < kc.nj; j++) {
        if (kin_model_joint(kc.m, j)->mimic >= 0)
            continue;
        const kin_joint_t *jt = kin_model_joint(kc.m, j);
        const int v = kc.nvar++;
        kc.var_of[j] = v;
        kc.mult_of[j] = 1.0;
        kc.joint_of_var[v] = j;
        kc.var_lo[v] = jt->lower;
        kc.var_hi[v] = jt->upper;
        kc.var_vel[v] = jt->velocity;
    }
    for (int v = 0; v < 6; v++) {
        kc.joint_of_var[v] = -1;
        kc.var_lo[v] = -inf;
        kc.var_hi[v] = inf;
        kc.var_vel[v] = inf;
    }
    /* a mimic joint's limits bound its master through q = multiplier q_master + offset */
    for (int j = 0; j < kc.nj; j++) {
        const kin_joint_t *jt = kin_model_joint(kc.m, j);
        if (jt->mimic < 0)
            continue;
        const int v = kc.var_of[jt->mimic];
        const double k = jt->mimic_multiplier;
        kc.var_of[j] = v;
        kc.mult_of[j] = k;
        if (k != 0.0) {
            double lo = (jt->lower - jt->mimic_offset) / k, hi = (jt->upper - jt->mimic_offset) / k;
            if (k < 0.0)
                std::swap(lo, hi);
            kc.var_lo[v] = std::max(kc.var_lo[v], lo);
            kc.var_hi[v] = std::min(kc.var_hi[v], hi);
            kc.var_vel[v] = std::min(kc.var_vel[v], jt->velocity / std::fabs(k));
        }
    }
    /* the margin; an interval narrower than twice the margin shrinks to its middle */
    for (int v = 6; v < kc.nvar; v++) {
        double lo = kc.var_lo[v] + cfg->limit_margin, hi = kc.var_hi[v] - cfg->limit_margin;
        if (lo > hi)
            lo = hi = 0.5 * (kc.var_lo[v] + kc.var_hi[v]);
        kc.var_lo[v] = lo;
        kc.var_hi[v] = hi;
    }

    std::copy(cfg->posture, cfg->posture + kc.nj, kc.posture);
    apply_mimics(kc, kc.posture);
    std::memset(&kc.cur.base, 0, sizeof kc.cur.base);
    kc.cur.base.R[0] = kc.cur.base.R[4] = kc.cur.base.R[8] = 1.0;
    std::copy(kc.posture, kc.posture + kc.nj, kc.cur.q);
    std::copy(kc.cur.q, kc.cur.q + kc.nj, kc.q_prev);
    std::fill(kc.dir_prev, kc.dir_prev + kMaxVars, 0.0);
    kc.J.resize(kRows, kc.nvar);
    kc.Jf.resize(kRows, kc.nvar);
    kc.JfWinv.resize(kRows, kc.nvar);
    kc.dv.resize(kc.nvar);
    kc.winv.resize(kc.nvar);
    kc.bias.resize(kc.nvar);
}

/* Stand: see kinctl.h. */
kin_status stand(kinctl &kc, const double foot_pos[2][3], const double foot_yaw[2],
                 const double com[3], double torso_yaw, kinctl_report_t *rep)
{
    Targets t;
    set_targets(t, com, foot_pos, foot_yaw, torso_yaw);
    t.w_foot[0] = t.w_foot[1] = kc.cfg.w_support_foot;

    /* start: the nominal posture inside the bounds, the base placed so that the soles' midpoint
       and mean yaw are at the targets' */
    Config &c = kc.trial;
    std::copy(kc.posture, kc.posture + kc.nj, c.q);
    for (int v = 6; v < kc.nvar; v++) {
        double &q = c.q[kc.joint_of_var[v]];
        q = std::min(std::max(q, kc.var_lo[v]), kc.var_hi[v]);
    }
    apply_mimics(kc, c.q);
    std::memset(&c.base, 0, sizeof c.base);
    c.base.R[0] = c.base.R[4] = c.base.R[8] = 1.0;
    kin_fk(kc.m, &c.base, c.q, kc.poses);
    Vec3 mid = Vec3::Zero();
    double yaw_now = 0.0;
    for (int k = 0; k < 2; k++) {
        kin_pose_t fp;
        kin_frame_pose(kc.m, kc.poses, kc.foot_frame[k], &fp);
        mid += 0.5 * vec3(fp.p);
        yaw_now += 0.5 * std::atan2(fp.R[3], fp.R[0]);
    }
    const Mat3 turn = rot_z(std::atan2(std::sin(foot_yaw[0]) + std::sin(foot_yaw[1]),
                                       std::cos(foot_yaw[0]) + std::cos(foot_yaw[1])) -
                            yaw_now);
    const Vec3 mid_target = 0.5 * (t.foot_p[0] + t.foot_p[1]);
    store3(mid_target - turn * mid, c.base.p);
    store_mat3(turn, c.base.R);

    /* Newton to convergence, biased towards the nominal posture, position limits only */
    for (int v = 6; v < kc.nvar; v++)
        kc.q_bias[v] = kc.posture[kc.joint_of_var[v]];
    set_tick_bounds(kc, c, 0.0);
    std::fill(kc.dir_prev, kc.dir_prev + kMaxVars, 0.0);
    const double damping2 = kc.cfg.damping * kc.cfg.damping;
    Errors err = evaluate(kc, c, t);
    int it = 0;
    while (it < kStandIterations && err.largest() > kc.cfg.tolerance) {
        clear_locks(kc);
        it++;
        if (!iterate(kc, c, err, t, damping2, kStandMaxJointStep, kStandMaxBaseStep))
            break;
    }
    store_mat3(rot_normalise(mat3(c.base.R)), c.base.R);
    err = evaluate(kc, c, t);
    int limited = 0;
    for (int v = 6; v < kc.nvar; v++) {
        const double q = var_value(kc, c, v);
        if (q <= kc.var_lo[v] + 1e-9 || q >= kc.var_hi[v] - 1e-9)
            limited++;
    }
    fill_report(rep, it, err, limited);
    const bool ok = err.com <= kStandPosTol && err.foot[0] <= kStandPosTol &&
                    err.foot[1] <= kStandPosTol && err.foot_rot[0] <= kStandRotTol &&
                    err.foot_rot[1] <= kStandRotTol && std::isfinite(err.largest());
    if (!ok)
        return KIN_ERR_ARG;
    kc.cur = c;
    std::copy(c.q, c.q + kc.nj, kc.q_prev);
    return KIN_OK;
}

kin_status step(kinctl &kc, const kinctl_ref_t *ref, double *q_des, double *qd_des,
                kinctl_report_t *rep)
{
    Targets t;
    set_targets(t, ref->com, ref->foot_pos, ref->foot_yaw, ref->torso_yaw);
    const double ws = kc.cfg.w_support_foot, wf = kc.cfg.w_swing_foot;
    t.w_foot[0] = ref->support == KINCTL_SUPPORT_RIGHT ? wf : ws;
    t.w_foot[1] = ref->support == KINCTL_SUPPORT_LEFT ? wf : ws;

    Config &c = kc.trial;
    c = kc.cur;
    const double T = kc.cfg.period;
    const double pull = std::min(1.0, kc.cfg.posture_gain * T);
    for (int v = 6; v < kc.nvar; v++) {
        const int j = kc.joint_of_var[v];
        kc.q_bias[v] = c.q[j] + pull * (kc.posture[j] - c.q[j]);
    }
    set_tick_bounds(kc, c, T);
    clear_locks(kc);
    const double damping2 = kc.cfg.damping * kc.cfg.damping;
    Errors err = evaluate(kc, c, t);
    int it = 0;
    /* at least one iteration, so that the posture pull acts every tick */
    do {
        it++;
        if (!iterate(kc, c, err, t, damping2, 0.0, 0.0))
            break;
    } while (it < kc.cfg.max_iterations && err.largest() > kc.cfg.tolerance);
    store_mat3(rot_normalise(mat3(c.base.R)), c.base.R);

    if (!finite_n(c.base.p, 3) || !finite_n(c.base.R, 9) || !finite_n(c.q, kc.nj))
        return KIN_ERR_ARG; /* the solve broke down: keep the configuration */

    for (int v = 6; v < kc.nvar; v++) {
        const int j = kc.joint_of_var[v];
        const double d = c.q[j] - kc.cur.q[j];
        kc.dir_prev[v] = d > 1e-12 ? 1.0 : d < -1e-12 ? -1.0 : 0.0;
    }
    std::copy(kc.cur.q, kc.cur.q + kc.nj, kc.q_prev);
    kc.cur = c;
    if (q_des)
        std::copy(c.q, c.q + kc.nj, q_des);
    if (qd_des)
        for (int j = 0; j < kc.nj; j++)
            qd_des[j] = (c.q[j] - kc.q_prev[j]) / T;
    int limited = 0;
    for (int v = 6; v < kc.nvar; v++) {
        const double q = var_value(kc, c, v);
        if (std::fabs(q - kc.tick_lo[v]) < 1e-12 || std::fabs(q - kc.tick_hi[v]) < 1e-12)
            limited++;
    }
    fill_report(rep, it, err, limited);
    return KIN_OK;
}

bool ref_finite(const kinctl_ref_t *r)
{
    return finite_n(r->com, 3) && finite_n(r->com_vel, 3) && finite_n(&r->foot_pos[0][0], 6) &&
           finite_n(&r->foot_vel[0][0], 6) && finite_n(r->foot_yaw, 2) &&
           finite_n(r->foot_yaw_rate, 2) && std::isfinite(r->torso_yaw);
}

}  // namespace

/* ---------------------------------------------------------------------------------------------- */

extern "C" {

void kinctl_default_config(kinctl_config_t *cfg)
{
    if (!cfg)
        return;
    std::memset(cfg, 0, sizeof *cfg);
    cfg->period = 0.01;
    cfg->damping = 1e-3;
    cfg->w_com = 10.0;
    cfg->w_support_foot = 1000.0;
    cfg->w_swing_foot = 10.0;
    cfg->w_torso = 1.0;
    cfg->posture_gain = 1.0;
    cfg->limit_margin = 0.02;
    cfg->max_iterations = 4;
    cfg->tolerance = 1e-5;
}

kin_status kinctl_create(const kinctl_config_t *cfg, kinctl_t **kc, char *err, size_t errlen)
{
    set_err(err, errlen, "%s", "");
    if (!kc) {
        set_err(err, errlen, "kinctl: kc is NULL");
        return KIN_ERR_ARG;
    }
    *kc = nullptr;
    if (!cfg) {
        set_err(err, errlen, "kinctl: cfg is NULL");
        return KIN_ERR_ARG;
    }
    try {
        const kin_status s = check_config(cfg, err, errlen);
        if (s != KIN_OK)
            return s;
        kinctl *k = new kinctl();
        setup(*k, cfg);
        *kc = k;
        return KIN_OK;
    } catch (const std::bad_alloc &) {
        set_err(err, errlen, "kinctl: out of memory");
        return KIN_ERR_MEMORY;
    } catch (...) {
        set_err(err, errlen, "kinctl: unexpected error");
        return KIN_ERR_MEMORY;
    }
}

void kinctl_destroy(kinctl_t *kc)
{
    delete kc;
}

kin_status kinctl_stand(kinctl_t *kc, const double foot_pos[2][3], const double foot_yaw[2],
                        const double com[3], double torso_yaw, kinctl_report_t *rep)
{
    if (!kc || !foot_pos || !foot_yaw || !com)
        return KIN_ERR_ARG;
    if (!finite_n(&foot_pos[0][0], 6) || !finite_n(foot_yaw, 2) || !finite_n(com, 3) ||
        !std::isfinite(torso_yaw))
        return KIN_ERR_ARG;
    try {
        return stand(*kc, foot_pos, foot_yaw, com, torso_yaw, rep);
    } catch (...) {
        return KIN_ERR_ARG;
    }
}

kin_status kinctl_step(kinctl_t *kc, const kinctl_ref_t *ref, double *q_des, double *qd_des,
                       kinctl_report_t *rep)
{
    if (!kc || !ref || !q_des)
        return KIN_ERR_ARG;
    if (!ref_finite(ref) || ref->support < KINCTL_SUPPORT_DOUBLE ||
        ref->support > KINCTL_SUPPORT_RIGHT)
        return KIN_ERR_ARG;
    try {
        return step(*kc, ref, q_des, qd_des, rep);
    } catch (...) {
        return KIN_ERR_ARG;
    }
}

void kinctl_get_config(const kinctl_t *kc, kin_pose_t *base, double *q)
{
    if (!kc)
        return;
    if (base)
        *base = kc->cur.base;
    if (q)
        std::copy(kc->cur.q, kc->cur.q + kc->nj, q);
}

kin_status kinctl_set_config(kinctl_t *kc, const kin_pose_t *base, const double *q)
{
    if (!kc || !base || !q)
        return KIN_ERR_ARG;
    if (!finite_n(base->p, 3) || !finite_n(base->R, 9) || !finite_n(q, kc->nj))
        return KIN_ERR_ARG;
    const Mat3 R = mat3(base->R);
    if (!((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-6) ||
        !(R.determinant() > 0.0))
        return KIN_ERR_ARG;
    kc->cur.base = *base;
    store_mat3(rot_normalise(R), kc->cur.base.R);
    std::copy(q, q + kc->nj, kc->cur.q);
    apply_mimics(*kc, kc->cur.q);
    std::copy(kc->cur.q, kc->cur.q + kc->nj, kc->q_prev);
    std::fill(kc->dir_prev, kc->dir_prev + kMaxVars, 0.0);
    return KIN_OK;
}

}  // extern "C"

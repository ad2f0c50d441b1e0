/**
 * @file ode_targets.h
 * @brief The joint servo targets over one control period of the ODE plant: a cubic (Hermite)
 *        from the last period's end (position and velocity) to kinctl's q_des(t_{k+1}).
 *        C++, used by plant_ode.cpp only.
 *
 * kinctl gives positions at the control ticks only. Joined by straight lines, the robot would
 * move at each period's mean velocity and reach t_{k+1} with the velocity of the middle of the
 * period, a T / 2 behind: with ismpcd's closed loop (each MPC solve starts from the measured CoM
 * position and velocity) the measured CoM velocity would show only about half of the
 * acceleration the plan asked for, every tick. So each period is a cubic that starts where (and
 * as fast as) the last one ended and ends at q_des with the velocity extrapolated from the last
 * two mean velocities, v_end = v_mean + (v_mean - v_mean_prev) / 2 (a smooth trajectory's end
 * velocity, to second order).
 *
 * ODE's velocity motors move a joint at one velocity over a physics step, so the velocity the
 * robot has at t_{k+1} is the target's mean over the last physics step, h / 2 behind its end
 * slope: the end slope is chosen so that this mean is v_end.
 *
 * Without a fresh plan the targets stand still at the last q_des.
 */
#ifndef ODE_TARGETS_H
#define ODE_TARGETS_H

#include "kin_model.h"

struct OdeTargets {
    int n = 0;                          /* joints */
    double T = 0.0;                     /* s, control period */
    double last_step = 0.0;             /* the last physics step's share of the period, h / T */
    double q0[KIN_MAX_JOINTS] = {};     /* start of the period: position, velocity */
    double v0[KIN_MAX_JOINTS] = {};
    double q1[KIN_MAX_JOINTS] = {};     /* its end: position, slope */
    double v1[KIN_MAX_JOINTS] = {};
    double v_mean[KIN_MAX_JOINTS] = {}; /* the last period's mean velocity */
    int fresh = 0;                      /* a plan set this period's end */
};

/**
 * Stand still at @p q [n] (create, reset).
 * @param T          s, the control period
 * @param last_step  h / T, the physics step's share of it, in (0, 1]
 */
void ode_targets_hold(OdeTargets *t, int n, double T, double last_step, const double *q);

/** The coming period ends at @p q_des [n]. */
void ode_targets_set(OdeTargets *t, const double *q_des);

/** Before the period: without a fresh target, stand still at the last one. */
void ode_targets_begin(OdeTargets *t);

/** @param[out] q [n] the targets at @p s in [0, 1] of the period. */
void ode_targets_at(const OdeTargets *t, double s, double *q);

/** After the period: its end is where the next one starts. */
void ode_targets_end(OdeTargets *t);

#endif

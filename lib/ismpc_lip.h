/**
 * @file ismpc_lip.h
 * @brief Linear inverted pendulum with dynamic extension, eq. (4), and DCM coordinates (8)-(11).
 *
 * One axis at a time (the sagittal and coronal dynamics are identical and decoupled). The state
 * is s = (x_c, xdot_c, x_z): CoM position (m), CoM velocity (m/s), ZMP position (m); the input is
 * the ZMP velocity xdot_z (m/s), piecewise constant over each sampling interval.
 */
#ifndef ISMPC_LIP_H
#define ISMPC_LIP_H

#include "ismpc_export.h"
#include "ismpc_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Discretised LIP for one sampling interval. */
typedef struct {
    double eta;   /**< 1/s, sqrt(g / h_c) */
    double delta; /**< s, sampling interval */
    double A[9];  /**< exact state-transition matrix over delta, row-major 3x3 */
    double B[3];  /**< exact input vector over delta */
    double lambda;/**< exp(-eta * delta) */
} ismpc_lip_t;

/** Compute the exact discretisation of (4) at @p delta. @return ISMPC_ERR_ARG unless eta, delta > 0. */
ISMPC_EXPORT ismpc_status ismpc_lip_init(ismpc_lip_t *lip, double eta, double delta);

/**
 * Exact evolution of (4) over @p dt from @p s with constant ZMP velocity @p zmp_velocity and an
 * extra constant CoM acceleration @p accel (m/s^2, e.g. push force / mass; 0 for the pure LIP).
 * @param s    [3] state (x_c, xdot_c, x_z)
 * @param out  [3] state after dt (may alias s)
 * @param acc  if not NULL, the CoM acceleration at the end of the interval (m/s^2)
 */
ISMPC_EXPORT void ismpc_lip_evolve(double eta, const double s[3], double zmp_velocity,
                                   double accel, double dt, double out[3], double *acc);

/** One sampling interval with the precomputed matrices: out = A s + B u (out may alias s). */
ISMPC_EXPORT void ismpc_lip_step(const ismpc_lip_t *lip, const double s[3], double zmp_velocity,
                                 double out[3]);

/** DCM (unstable component), eq. (9): x_u = x_c + xdot_c / eta. */
ISMPC_EXPORT double ismpc_lip_dcm(double eta, double com, double com_velocity);

/** Stable component, eq. (8): x_s = x_c - xdot_c / eta. */
ISMPC_EXPORT double ismpc_lip_stable_component(double eta, double com, double com_velocity);

/**
 * Stable initialisation of the DCM for a piecewise-linear ZMP, eq. (14), for a ZMP-velocity
 * sequence that is zero after @p n samples:
 * x_u^k = x_z^k + (1 - e^{-eta delta}) / eta * sum_{i<n} e^{-i eta delta} zdot[i].
 */
ISMPC_EXPORT double ismpc_lip_stable_dcm(const ismpc_lip_t *lip, double zmp, const double *zmp_velocity,
                                         int n);

/**
 * Terminal DCM, eq. (15): x_u^{k+C} = x_z^{k+C} + (1 - e^{-eta delta}) / eta * e^{C eta delta}
 * * sum_{i>=C} e^{-i eta delta} zdot[i], for a sequence that is zero after @p n samples.
 * @param zmp  x_z^k; x_z^{k+C} is computed from it and the first C velocities.
 */
ISMPC_EXPORT double ismpc_lip_terminal_dcm(const ismpc_lip_t *lip, double zmp, const double *zmp_velocity,
                                           int n, int C);

#ifdef __cplusplus
}
#endif

#endif

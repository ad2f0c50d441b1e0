#include "ismpc_lip.h"

#include <math.h>

ismpc_status ismpc_lip_init(ismpc_lip_t *lip, double eta, double delta)
{
    double ch, sh;
    if (!lip || !(eta > 0.0) || !(delta > 0.0) || !isfinite(eta) || !isfinite(delta))
        return ISMPC_ERR_ARG;
    ch = cosh(eta * delta);
    sh = sinh(eta * delta);
    lip->eta = eta;
    lip->delta = delta;
    lip->lambda = exp(-eta * delta);
    /* Columns from ismpc_lip_evolve() applied to unit states and the unit input. */
    lip->A[0] = ch;       lip->A[1] = sh / eta; lip->A[2] = 1.0 - ch;
    lip->A[3] = eta * sh; lip->A[4] = ch;       lip->A[5] = -eta * sh;
    lip->A[6] = 0.0;      lip->A[7] = 0.0;      lip->A[8] = 1.0;
    lip->B[0] = delta - sh / eta;
    lip->B[1] = 1.0 - ch;
    lip->B[2] = delta;
    return ISMPC_OK;
}

void ismpc_lip_evolve(double eta, const double s[3], double zmp_velocity, double accel, double dt,
                      double out[3], double *acc)
{
    /* With e = x_c - x_z + accel / eta^2 and constant xdot_z, (4) gives e'' = eta^2 e. */
    const double ch = cosh(eta * dt), sh = sinh(eta * dt);
    const double e0 = s[0] - s[2] + accel / (eta * eta);
    const double de0 = s[1] - zmp_velocity;
    const double e = e0 * ch + de0 * sh / eta;
    const double de = e0 * eta * sh + de0 * ch;
    const double zmp = s[2] + zmp_velocity * dt;
    if (acc)
        *acc = eta * eta * e;
    out[0] = zmp + e - accel / (eta * eta);
    out[1] = zmp_velocity + de;
    out[2] = zmp;
}

void ismpc_lip_step(const ismpc_lip_t *lip, const double s[3], double zmp_velocity, double out[3])
{
    const double *A = lip->A;
    double r0 = A[0] * s[0] + A[1] * s[1] + A[2] * s[2] + lip->B[0] * zmp_velocity;
    double r1 = A[3] * s[0] + A[4] * s[1] + A[5] * s[2] + lip->B[1] * zmp_velocity;
    double r2 = s[2] + lip->B[2] * zmp_velocity;
    out[0] = r0;
    out[1] = r1;
    out[2] = r2;
}

double ismpc_lip_dcm(double eta, double com, double com_velocity)
{
    return com + com_velocity / eta; /* eq. (9) */
}

double ismpc_lip_stable_component(double eta, double com, double com_velocity)
{
    return com - com_velocity / eta; /* eq. (8) */
}

double ismpc_lip_stable_dcm(const ismpc_lip_t *lip, double zmp, const double *zmp_velocity, int n)
{
    /* eq. (14) */
    double sum = 0.0, w = 1.0;
    int i;
    for (i = 0; i < n; i++) {
        sum += w * zmp_velocity[i];
        w *= lip->lambda;
    }
    return zmp + (1.0 - lip->lambda) / lip->eta * sum;
}

double ismpc_lip_terminal_dcm(const ismpc_lip_t *lip, double zmp, const double *zmp_velocity, int n,
                              int C)
{
    /* eq. (15): e^{C eta delta} sum_{i>=C} e^{-i eta delta} zdot_i = sum_{i>=C} lambda^{i-C} zdot_i */
    double zmp_end = zmp, sum = 0.0, w = 1.0;
    int i;
    for (i = 0; i < C && i < n; i++)
        zmp_end += lip->delta * zmp_velocity[i];
    for (i = C; i < n; i++) {
        sum += w * zmp_velocity[i];
        w *= lip->lambda;
    }
    return zmp_end + (1.0 - lip->lambda) / lip->eta * sum;
}

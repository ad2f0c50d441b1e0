/*
 * Private to daemons/robotctl: the model's storage and the small rotation helpers that the model
 * and the controller share. C++17 only; the public API is kin_model.h / kinctl.h.
 */
#ifndef KIN_INTERNAL_H
#define KIN_INTERNAL_H

#include <Eigen/Dense>

#include <cstdarg>
#include <cstdio>

#include "kin_model.h"

/* Fixed-capacity storage: kin_model_load() is the only allocation. */
struct kin_model {
    char name[KIN_NAME_LEN];
    int n_bodies;
    int n_joints;
    int n_frames;
    double total_mass;  /* kg */
    kin_body_t body[KIN_MAX_BODIES];
    kin_joint_t joint[KIN_MAX_JOINTS];
    kin_frame_t frame[KIN_MAX_FRAMES];
};

namespace kin_internal {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using Mat3RowMap = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;
using Mat3RowCMap = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;

inline Vec3 vec3(const double v[3])
{
    return Vec3(v[0], v[1], v[2]);
}

inline void store3(const Vec3 &v, double out[3])
{
    out[0] = v.x();
    out[1] = v.y();
    out[2] = v.z();
}

inline Mat3 mat3(const double R[9])
{
    return Mat3RowCMap(R);
}

inline void store_mat3(const Mat3 &R, double out[9])
{
    Mat3RowMap map(out);
    map = R;
}

inline Mat3 rot_z(double yaw)
{
    return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
}

/* exp of a rotation vector (axis * angle) */
inline Mat3 rot_exp(const Vec3 &w)
{
    const double angle = w.norm();
    if (angle < 1e-300)
        return Mat3::Identity();
    return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

/* log of a rotation: the rotation vector, angle in [0, pi] (through the quaternion: robust near
   0 and near pi) */
inline Vec3 rot_log(const Mat3 &R)
{
    const Eigen::AngleAxisd aa(R);
    return aa.angle() * aa.axis();
}

/* The nearest rotation to R (drift of accumulated products) through its quaternion. */
inline Mat3 rot_normalise(const Mat3 &R)
{
    Eigen::Quaterniond q(R);
    q.normalize();
    return q.toRotationMatrix();
}

/* snprintf into a caller's buffer that may be NULL or empty */
inline void set_err(char *err, size_t errlen, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
inline void set_err(char *err, size_t errlen, const char *fmt, ...)
{
    if (!err || errlen == 0)
        return;
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

}  // namespace kin_internal

#endif

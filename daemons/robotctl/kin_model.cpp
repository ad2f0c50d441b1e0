/*
 * The robot model: urdfdom loader with fixed-link merging, forward kinematics, CoM, Jacobians and
 * the posture file (kin_model.h).
 *
 * Loading walks the URDF tree from the root. A body is a link with every link hanging below it
 * through fixed joints; each movable joint below any of those links starts a child body. Bodies
 * are numbered in DFS preorder, a body's child joints taken in the order their <joint> elements
 * appear in the file: urdfdom builds its tree by iterating a std::map, so its child_joints are in
 * alphabetical order, and we read the file order with tinyxml.
 *
 * Geometry: box, cylinder and sphere shapes are kept; meshes are skipped (no mesh loader here, and
 * the physics needs primitives). A link whose <collision> shapes are all meshes is an error (the
 * plant would silently lose its contacts); a mesh <visual> is dropped without a word.
 */
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "kin_internal.h"
#include "kin_model.h"

using namespace kin_internal;

namespace {

/* Collects urdfdom's console_bridge messages during a parse instead of printing them. */
class CaptureOutput : public console_bridge::OutputHandler {
public:
    CaptureOutput() { console_bridge::useOutputHandler(this); }
    ~CaptureOutput() override { console_bridge::restorePreviousOutputHandler(); }
    CaptureOutput(const CaptureOutput &) = delete;
    CaptureOutput &operator=(const CaptureOutput &) = delete;

    void log(const std::string &text, console_bridge::LogLevel level, const char *, int) override
    {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty())
            first_error = text;
    }
    std::string first_error;
};

void pose_of(const urdf::Pose &pose, Vec3 &p, Mat3 &R)
{
    p = Vec3(pose.position.x, pose.position.y, pose.position.z);
    /* urdfdom keeps x, y, z, w */
    Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
    if (!(q.norm() > 0.0))
        q = Eigen::Quaterniond::Identity();
    R = q.normalized().toRotationMatrix();
}

bool copy_name(char dst[KIN_NAME_LEN], const std::string &src)
{
    if (src.size() >= KIN_NAME_LEN)
        return false;
    std::memcpy(dst, src.c_str(), src.size() + 1);
    return true;
}

/* A link of the body being built, placed in the body's frame. */
struct PlacedLink {
    urdf::LinkConstSharedPtr link;
    Vec3 p;
    Mat3 R;
};

/* A movable joint below the body being built; its parent link's pose in the body frame. */
struct ChildJoint {
    urdf::JointConstSharedPtr joint;
    Vec3 p;
    Mat3 R;
};

/* One <inertial> placed in the body frame. */
struct PointInertia {
    double mass;
    Vec3 com;
    Mat3 inertia;  /* about com, body axes */
};

class Loader {
public:
    Loader(kin_model &m, const char *path, char *err, size_t errlen)
        : m_(m), path_(path), err_(err), errlen_(errlen)
    {
    }

    kin_status run();

private:
    kin_status read_file_order();
    int file_order(const std::string &joint) const;
    kin_status add_body(const urdf::LinkConstSharedPtr &link, int parent, const Vec3 &origin_p,
                        const Mat3 &origin_R, const urdf::JointConstSharedPtr &joint);
    kin_status add_joint(const urdf::Joint &j, int body);
    kin_status add_link_parts(const PlacedLink &pl, int body, std::vector<PointInertia> &masses);
    kin_status add_geom(const urdf::Geometry *g, const urdf::Pose &origin, const PlacedLink &pl,
                        int body, int frame, int collision, bool *kept);
    kin_status resolve_mimics();
    kin_status fail(kin_status s, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

    kin_model &m_;
    const char *path_;
    char *err_;
    size_t errlen_;
    urdf::ModelInterfaceSharedPtr urdf_;
    std::map<std::string, int> order_;
    std::vector<std::string> mimic_of_;  /* per joint, the mimicked joint's name ("" none) */
};

kin_status Loader::fail(kin_status s, const char *fmt, ...)
{
    if (err_ && errlen_ > 0) {
        char msg[512];
        va_list ap;
        va_start(ap, fmt);
        std::vsnprintf(msg, sizeof msg, fmt, ap);
        va_end(ap);
        set_err(err_, errlen_, "%s: %s", path_, msg);
    }
    return s;
}

kin_status Loader::read_file_order()
{
    TiXmlDocument doc;
    if (!doc.LoadFile(path_))
        return fail(KIN_ERR_FILE, "not XML: %s (line %d)", doc.ErrorDesc(), doc.ErrorRow());
    const TiXmlElement *robot = doc.FirstChildElement("robot");
    if (!robot)
        return fail(KIN_ERR_FILE, "no <robot> element");
    int n = 0;
    for (const TiXmlElement *j = robot->FirstChildElement("joint"); j;
         j = j->NextSiblingElement("joint")) {
        const char *name = j->Attribute("name");
        if (name)
            order_.emplace(name, n++);
    }
    return KIN_OK;
}

int Loader::file_order(const std::string &joint) const
{
    const auto it = order_.find(joint);
    return it == order_.end() ? std::numeric_limits<int>::max() : it->second;
}

kin_status Loader::run()
{
    {
        std::FILE *f = std::fopen(path_, "r");
        if (!f)
            return fail(KIN_ERR_FILE, "cannot open: %s", std::strerror(errno));
        std::fclose(f);
    }
    {
        CaptureOutput capture;
        urdf_ = urdf::parseURDFFile(path_);
        if (!urdf_)
            return fail(KIN_ERR_FILE, "not a URDF urdfdom accepts: %s",
                        capture.first_error.empty() ? "(no message)" : capture.first_error.c_str());
    }
    kin_status s = read_file_order();
    if (s != KIN_OK)
        return s;
    if (!copy_name(m_.name, urdf_->getName()))
        return fail(KIN_ERR_MODEL, "robot name longer than %d characters", KIN_NAME_LEN - 1);
    const urdf::LinkConstSharedPtr root = urdf_->getRoot();
    if (!root)
        return fail(KIN_ERR_MODEL, "no root link");
    s = add_body(root, -1, Vec3::Zero(), Mat3::Identity(), nullptr);
    if (s != KIN_OK)
        return s;
    s = resolve_mimics();
    if (s != KIN_OK)
        return s;
    m_.total_mass = 0.0;
    for (int b = 0; b < m_.n_bodies; b++)
        m_.total_mass += m_.body[b].mass;
    return KIN_OK;
}

kin_status Loader::add_body(const urdf::LinkConstSharedPtr &link, int parent, const Vec3 &origin_p,
                            const Mat3 &origin_R, const urdf::JointConstSharedPtr &joint)
{
    if (m_.n_bodies >= KIN_MAX_BODIES)
        return fail(KIN_ERR_MODEL, "more than %d movable joints (at link '%s')", KIN_MAX_JOINTS,
                    link->name.c_str());
    const int b = m_.n_bodies++;
    kin_body_t &body = m_.body[b];
    if (!copy_name(body.name, link->name))
        return fail(KIN_ERR_MODEL, "link name '%s' longer than %d characters", link->name.c_str(),
                    KIN_NAME_LEN - 1);
    body.parent = parent;
    store3(origin_p, body.origin_pos);
    store_mat3(origin_R, body.origin_R);
    if (joint) {
        const kin_status s = add_joint(*joint, b);
        if (s != KIN_OK)
            return s;
    }

    /* the links of this body: DFS through fixed joints, in file order */
    std::vector<PointInertia> masses;
    std::vector<ChildJoint> children;
    std::vector<PlacedLink> stack{{link, Vec3::Zero(), Mat3::Identity()}};
    while (!stack.empty()) {
        const PlacedLink pl = stack.back();
        stack.pop_back();
        kin_status s = add_link_parts(pl, b, masses);
        if (s != KIN_OK)
            return s;
        std::vector<urdf::JointConstSharedPtr> below(pl.link->child_joints.begin(),
                                                     pl.link->child_joints.end());
        std::stable_sort(below.begin(), below.end(),
                         [this](const urdf::JointConstSharedPtr &a,
                                const urdf::JointConstSharedPtr &c) {
                             return file_order(a->name) < file_order(c->name);
                         });
        /* pushed in reverse so that the first in the file is visited first */
        for (auto it = below.rbegin(); it != below.rend(); ++it) {
            const urdf::Joint &j = **it;
            switch (j.type) {
            case urdf::Joint::FIXED: {
                const urdf::LinkConstSharedPtr child = urdf_->getLink(j.child_link_name);
                if (!child)
                    return fail(KIN_ERR_MODEL, "joint '%s': no child link", j.name.c_str());
                Vec3 jp;
                Mat3 jR;
                pose_of(j.parent_to_joint_origin_transform, jp, jR);
                stack.push_back({child, pl.p + pl.R * jp, pl.R * jR});
                break;
            }
            case urdf::Joint::REVOLUTE:
            case urdf::Joint::CONTINUOUS:
            case urdf::Joint::PRISMATIC:
                children.push_back({*it, pl.p, pl.R});
                break;
            case urdf::Joint::FLOATING:
                return fail(KIN_ERR_MODEL,
                            "joint '%s' is floating: only the root link may be free (revolute, "
                            "continuous, prismatic and fixed joints are supported)",
                            j.name.c_str());
            case urdf::Joint::PLANAR:
                return fail(KIN_ERR_MODEL,
                            "joint '%s' is planar (revolute, continuous, prismatic and fixed "
                            "joints are supported)",
                            j.name.c_str());
            default:
                return fail(KIN_ERR_MODEL, "joint '%s' has an unknown type", j.name.c_str());
            }
        }
    }

    /* merged mass, CoM and inertia (parallel-axis theorem about the merged CoM) */
    double mass = 0.0;
    Vec3 mc = Vec3::Zero();
    for (const PointInertia &pi : masses) {
        mass += pi.mass;
        mc += pi.mass * pi.com;
    }
    if (!(mass > 0.0))
        return fail(KIN_ERR_MODEL,
                    "body '%s' has no mass (no <inertial> with mass > 0 in the link or the links "
                    "fixed to it)",
                    body.name);
    const Vec3 com = mc / mass;
    Mat3 inertia = Mat3::Zero();
    for (const PointInertia &pi : masses) {
        const Vec3 d = pi.com - com;
        inertia += pi.inertia + pi.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
    }
    body.mass = mass;
    store3(com, body.com);
    body.inertia[0] = inertia(0, 0);
    body.inertia[1] = inertia(1, 1);
    body.inertia[2] = inertia(2, 2);
    body.inertia[3] = inertia(0, 1);
    body.inertia[4] = inertia(0, 2);
    body.inertia[5] = inertia(1, 2);

    std::stable_sort(children.begin(), children.end(),
                     [this](const ChildJoint &a, const ChildJoint &c) {
                         return file_order(a.joint->name) < file_order(c.joint->name);
                     });
    for (const ChildJoint &c : children) {
        const urdf::LinkConstSharedPtr child = urdf_->getLink(c.joint->child_link_name);
        if (!child)
            return fail(KIN_ERR_MODEL, "joint '%s': no child link", c.joint->name.c_str());
        Vec3 jp;
        Mat3 jR;
        pose_of(c.joint->parent_to_joint_origin_transform, jp, jR);
        const kin_status s = add_body(child, b, c.p + c.R * jp, c.R * jR, c.joint);
        if (s != KIN_OK)
            return s;
    }
    return KIN_OK;
}

kin_status Loader::add_joint(const urdf::Joint &j, int body)
{
    const int i = body - 1;
    kin_joint_t &kj = m_.joint[i];
    m_.n_joints = body;
    if (!copy_name(kj.name, j.name))
        return fail(KIN_ERR_MODEL, "joint name '%s' longer than %d characters", j.name.c_str(),
                    KIN_NAME_LEN - 1);
    kj.body = body;
    kj.prismatic = j.type == urdf::Joint::PRISMATIC;
    const Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
    const double norm = axis.norm();
    if (!(norm > 1e-9) || !std::isfinite(norm))
        return fail(KIN_ERR_MODEL, "joint '%s': zero or invalid axis", j.name.c_str());
    store3(axis / norm, kj.axis);
    if (!j.limits)
        return fail(KIN_ERR_MODEL, "joint '%s': no <limit> (effort and velocity are needed)",
                    j.name.c_str());
    if (j.type == urdf::Joint::CONTINUOUS) {
        kj.lower = -std::numeric_limits<double>::infinity();
        kj.upper = std::numeric_limits<double>::infinity();
    } else {
        kj.lower = j.limits->lower;
        kj.upper = j.limits->upper;
        if (!(kj.lower < kj.upper) || !std::isfinite(kj.lower) || !std::isfinite(kj.upper))
            return fail(KIN_ERR_MODEL, "joint '%s': limits [%g, %g] are not an interval",
                        j.name.c_str(), kj.lower, kj.upper);
    }
    kj.effort = j.limits->effort;
    kj.velocity = j.limits->velocity;
    if (!(kj.effort > 0.0) || !std::isfinite(kj.effort))
        return fail(KIN_ERR_MODEL, "joint '%s': effort limit %g is not > 0", j.name.c_str(),
                    kj.effort);
    if (!(kj.velocity > 0.0) || !std::isfinite(kj.velocity))
        return fail(KIN_ERR_MODEL, "joint '%s': velocity limit %g is not > 0", j.name.c_str(),
                    kj.velocity);
    kj.mimic = -1;
    kj.mimic_multiplier = 1.0;
    kj.mimic_offset = 0.0;
    mimic_of_.resize(i + 1);
    if (j.mimic) {
        mimic_of_[i] = j.mimic->joint_name;
        kj.mimic_multiplier = j.mimic->multiplier;
        kj.mimic_offset = j.mimic->offset;
        if (!std::isfinite(kj.mimic_multiplier) || !std::isfinite(kj.mimic_offset))
            return fail(KIN_ERR_MODEL, "joint '%s': invalid <mimic>", j.name.c_str());
    }
    return KIN_OK;
}

kin_status Loader::add_link_parts(const PlacedLink &pl, int body, std::vector<PointInertia> &masses)
{
    const urdf::Link &link = *pl.link;
    if (m_.n_frames >= KIN_MAX_FRAMES)
        return fail(KIN_ERR_MODEL, "more than %d links (at '%s')", KIN_MAX_FRAMES,
                    link.name.c_str());
    const int f = m_.n_frames++;
    kin_frame_t &frame = m_.frame[f];
    if (!copy_name(frame.name, link.name))
        return fail(KIN_ERR_MODEL, "link name '%s' longer than %d characters", link.name.c_str(),
                    KIN_NAME_LEN - 1);
    frame.body = body;
    store3(pl.p, frame.pos);
    store_mat3(pl.R, frame.R);

    if (link.inertial) {
        const urdf::Inertial &in = *link.inertial;
        if (!std::isfinite(in.mass) || in.mass < 0.0)
            return fail(KIN_ERR_MODEL, "link '%s': mass %g", link.name.c_str(), in.mass);
        Vec3 ip;
        Mat3 iR;
        pose_of(in.origin, ip, iR);
        Mat3 I;
        I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
        if (!I.allFinite())
            return fail(KIN_ERR_MODEL, "link '%s': inertia is not finite", link.name.c_str());
        const Mat3 R = pl.R * iR;
        masses.push_back({in.mass, pl.p + pl.R * ip, R * I * R.transpose()});
    }

    bool kept = false;
    for (const urdf::CollisionSharedPtr &c : link.collision_array) {
        if (!c || !c->geometry)
            continue;
        const kin_status s = add_geom(c->geometry.get(), c->origin, pl, body, f, 1, &kept);
        if (s != KIN_OK)
            return s;
    }
    if (!link.collision_array.empty() && !kept)
        return fail(KIN_ERR_MODEL,
                    "link '%s': its <collision> shapes are all meshes (only box, cylinder and "
                    "sphere are supported)",
                    link.name.c_str());
    for (const urdf::VisualSharedPtr &v : link.visual_array) {
        if (!v || !v->geometry)
            continue;
        const kin_status s = add_geom(v->geometry.get(), v->origin, pl, body, f, 0, &kept);
        if (s != KIN_OK)
            return s;
    }
    return KIN_OK;
}

kin_status Loader::add_geom(const urdf::Geometry *g, const urdf::Pose &origin, const PlacedLink &pl,
                            int body, int frame, int collision, bool *kept)
{
    kin_geom_t geom;
    std::memset(&geom, 0, sizeof geom);
    switch (g->type) {
    case urdf::Geometry::BOX: {
        const urdf::Box *box = static_cast<const urdf::Box *>(g);
        geom.type = KIN_GEOM_BOX;
        geom.size[0] = box->dim.x;
        geom.size[1] = box->dim.y;
        geom.size[2] = box->dim.z;
        break;
    }
    case urdf::Geometry::CYLINDER: {
        const urdf::Cylinder *cyl = static_cast<const urdf::Cylinder *>(g);
        geom.type = KIN_GEOM_CYLINDER;
        geom.size[0] = cyl->radius;
        geom.size[1] = cyl->length;
        break;
    }
    case urdf::Geometry::SPHERE:
        geom.type = KIN_GEOM_SPHERE;
        geom.size[0] = static_cast<const urdf::Sphere *>(g)->radius;
        break;
    default:
        return KIN_OK; /* a mesh: skipped (see the top of the file) */
    }
    kin_body_t &b = m_.body[body];
    if (b.n_geom >= KIN_MAX_GEOMS)
        return fail(KIN_ERR_MODEL, "body '%s': more than %d shapes after merging", b.name,
                    KIN_MAX_GEOMS);
    Vec3 gp;
    Mat3 gR;
    pose_of(origin, gp, gR);
    store3(pl.p + pl.R * gp, geom.pos);
    double R[9];
    store_mat3(pl.R * gR, R);
    kin_R_to_quat(R, geom.quat);
    geom.collision = collision;
    geom.link_frame = frame;
    b.geom[b.n_geom++] = geom;
    *kept = true;
    return KIN_OK;
}

kin_status Loader::resolve_mimics()
{
    for (int i = 0; i < m_.n_joints; i++) {
        if (mimic_of_[i].empty())
            continue;
        kin_joint_t &j = m_.joint[i];
        int master = -1;
        for (int k = 0; k < m_.n_joints; k++)
            if (mimic_of_[i] == m_.joint[k].name)
                master = k;
        if (master < 0)
            return fail(KIN_ERR_MODEL, "joint '%s' mimics '%s', which is not a movable joint",
                        j.name, mimic_of_[i].c_str());
        if (master == i || !mimic_of_[master].empty())
            return fail(KIN_ERR_MODEL,
                        "joint '%s' mimics '%s', which is itself a mimic joint (chains are not "
                        "supported)",
                        j.name, mimic_of_[i].c_str());
        j.mimic = master;
    }
    return KIN_OK;
}

}  // namespace

/* ---------------------------------------------------------------------------------------------- */

extern "C" {

const char *kin_status_str(kin_status s)
{
    switch (s) {
    case KIN_OK:
        return "ok";
    case KIN_ERR_FILE:
        return "cannot read the file";
    case KIN_ERR_MODEL:
        return "unsupported model";
    case KIN_ERR_ARG:
        return "bad argument";
    case KIN_ERR_MEMORY:
        return "out of memory";
    }
    return "unknown status";
}

kin_status kin_model_load(const char *urdf_path, kin_model_t **model, char *err, size_t errlen)
{
    set_err(err, errlen, "%s", "");
    if (!model)
        return KIN_ERR_ARG;
    *model = nullptr;
    if (!urdf_path) {
        set_err(err, errlen, "no URDF path");
        return KIN_ERR_ARG;
    }
    try {
        std::unique_ptr<kin_model> m(new kin_model());
        Loader loader(*m, urdf_path, err, errlen);
        const kin_status s = loader.run();
        if (s != KIN_OK)
            return s;
        *model = m.release();
        return KIN_OK;
    } catch (const std::bad_alloc &) {
        set_err(err, errlen, "%s: out of memory", urdf_path);
        return KIN_ERR_MEMORY;
    } catch (const std::exception &e) {
        set_err(err, errlen, "%s: %s", urdf_path, e.what());
        return KIN_ERR_FILE;
    } catch (...) {
        set_err(err, errlen, "%s: unexpected error while loading", urdf_path);
        return KIN_ERR_FILE;
    }
}

void kin_model_free(kin_model_t *model)
{
    delete model;
}

const char *kin_model_name(const kin_model_t *m)
{
    return m ? m->name : "";
}

int kin_model_num_bodies(const kin_model_t *m)
{
    return m ? m->n_bodies : 0;
}

int kin_model_num_joints(const kin_model_t *m)
{
    return m ? m->n_joints : 0;
}

int kin_model_num_frames(const kin_model_t *m)
{
    return m ? m->n_frames : 0;
}

const kin_body_t *kin_model_body(const kin_model_t *m, int i)
{
    return m && i >= 0 && i < m->n_bodies ? &m->body[i] : nullptr;
}

const kin_joint_t *kin_model_joint(const kin_model_t *m, int i)
{
    return m && i >= 0 && i < m->n_joints ? &m->joint[i] : nullptr;
}

const kin_frame_t *kin_model_frame(const kin_model_t *m, int i)
{
    return m && i >= 0 && i < m->n_frames ? &m->frame[i] : nullptr;
}

int kin_model_find_joint(const kin_model_t *m, const char *name)
{
    if (!m || !name)
        return -1;
    for (int i = 0; i < m->n_joints; i++)
        if (std::strcmp(m->joint[i].name, name) == 0)
            return i;
    return -1;
}

int kin_model_find_body(const kin_model_t *m, const char *name)
{
    if (!m || !name)
        return -1;
    for (int i = 0; i < m->n_bodies; i++)
        if (std::strcmp(m->body[i].name, name) == 0)
            return i;
    return -1;
}

int kin_model_find_frame(const kin_model_t *m, const char *name)
{
    if (!m || !name)
        return -1;
    for (int i = 0; i < m->n_frames; i++)
        if (std::strcmp(m->frame[i].name, name) == 0)
            return i;
    return -1;
}

double kin_model_total_mass(const kin_model_t *m)
{
    return m ? m->total_mass : 0.0;
}


/* Kinematics --------------------------------------------------------------------------------- */

void kin_fk(const kin_model_t *m, const kin_pose_t *base, const double *q, kin_pose_t *poses)
{
    poses[0] = *base;
    for (int i = 1; i < m->n_bodies; i++) {
        const kin_body_t &b = m->body[i];
        const kin_joint_t &j = m->joint[i - 1];
        const kin_pose_t &parent = poses[b.parent];
        const Mat3 Rp = mat3(parent.R);
        const Mat3 R0 = Rp * mat3(b.origin_R);
        Vec3 p = vec3(parent.p) + Rp * vec3(b.origin_pos);
        const Vec3 axis = vec3(j.axis);
        const double qi = q[i - 1];
        if (j.prismatic) {
            p += R0 * (qi * axis);
            store_mat3(R0, poses[i].R);
        } else {
            store_mat3(R0 * Eigen::AngleAxisd(qi, axis).toRotationMatrix(), poses[i].R);
        }
        store3(p, poses[i].p);
    }
}

void kin_frame_pose(const kin_model_t *m, const kin_pose_t *poses, int frame, kin_pose_t *out)
{
    const kin_frame_t &f = m->frame[frame];
    const kin_pose_t &b = poses[f.body];
    const Mat3 Rb = mat3(b.R);
    store3(vec3(b.p) + Rb * vec3(f.pos), out->p);
    store_mat3(Rb * mat3(f.R), out->R);
}

void kin_com(const kin_model_t *m, const kin_pose_t *poses, double com[3])
{
    Vec3 mc = Vec3::Zero();
    for (int i = 0; i < m->n_bodies; i++) {
        const kin_body_t &b = m->body[i];
        mc += b.mass * (vec3(poses[i].p) + mat3(poses[i].R) * vec3(b.com));
    }
    store3(mc / m->total_mass, com);
}

namespace {

/* Columns of the base and of the joints above @p body for a point @p p moving with it:
   linear rows into J[0..2], angular into J[3..5] (when angular). */
void point_jacobian(const kin_model_t *m, const kin_pose_t *poses, int body, const Vec3 &p,
                    bool angular, double *J)
{
    const int n = 6 + m->n_joints;
    const int rows = angular ? 6 : 3;
    std::fill(J, J + rows * n, 0.0);
    const Vec3 r0 = p - vec3(poses[0].p);
    for (int k = 0; k < 3; k++) {
        J[k * n + k] = 1.0;
        if (angular)
            J[(3 + k) * n + 3 + k] = 1.0;
    }
    /* v += w x r0 = -[r0]x w */
    J[0 * n + 4] = r0.z();
    J[0 * n + 5] = -r0.y();
    J[1 * n + 3] = -r0.z();
    J[1 * n + 5] = r0.x();
    J[2 * n + 3] = r0.y();
    J[2 * n + 4] = -r0.x();
    for (int b = body; b > 0; b = m->body[b].parent) {
        const kin_joint_t &j = m->joint[b - 1];
        const int c = 6 + b - 1;
        const Vec3 a = mat3(poses[b].R) * vec3(j.axis);
        const Vec3 lin = j.prismatic ? a : Vec3(a.cross(p - vec3(poses[b].p)));
        for (int k = 0; k < 3; k++) {
            J[k * n + c] = lin[k];
            if (angular && !j.prismatic)
                J[(3 + k) * n + c] = a[k];
        }
    }
}

}  // namespace

void kin_frame_jacobian(const kin_model_t *m, const kin_pose_t *poses, int frame, double *J)
{
    kin_pose_t fp;
    kin_frame_pose(m, poses, frame, &fp);
    point_jacobian(m, poses, m->frame[frame].body, vec3(fp.p), true, J);
}

void kin_com_jacobian(const kin_model_t *m, const kin_pose_t *poses, double *J)
{
    /* Per joint: axis x (mass-weighted CoM of the subtree below it - joint origin) / total mass.
       Subtree sums accumulate from the leaves: bodies are in DFS preorder, a child after its
       parent. */
    const int n = 6 + m->n_joints;
    Vec3 sub_mc[KIN_MAX_BODIES];
    double sub_m[KIN_MAX_BODIES];
    for (int i = 0; i < m->n_bodies; i++) {
        const kin_body_t &b = m->body[i];
        sub_m[i] = b.mass;
        sub_mc[i] = b.mass * (vec3(poses[i].p) + mat3(poses[i].R) * vec3(b.com));
    }
    for (int i = m->n_bodies - 1; i > 0; i--) {
        sub_m[m->body[i].parent] += sub_m[i];
        sub_mc[m->body[i].parent] += sub_mc[i];
    }
    const double M = m->total_mass;
    const Vec3 com = sub_mc[0] / M;
    point_jacobian(m, poses, 0, com, false, J);
    for (int i = 1; i < m->n_bodies; i++) {
        const kin_joint_t &j = m->joint[i - 1];
        const Vec3 a = mat3(poses[i].R) * vec3(j.axis);
        const Vec3 col = j.prismatic ? Vec3(a * (sub_m[i] / M))
                                     : Vec3(a.cross(sub_mc[i] - sub_m[i] * vec3(poses[i].p)) / M);
        for (int k = 0; k < 3; k++)
            J[k * n + 6 + i - 1] = col[k];
    }
}

/* Rotations ---------------------------------------------------------------------------------- */

void kin_quat_to_R(const double quat[4], double R[9])
{
    Eigen::Quaterniond q(quat[0], quat[1], quat[2], quat[3]);
    const double norm = q.norm();
    if (!(norm > 0.0))
        q = Eigen::Quaterniond::Identity();
    store_mat3(q.normalized().toRotationMatrix(), R);
}

void kin_R_to_quat(const double R[9], double quat[4])
{
    Eigen::Quaterniond q(mat3(R));
    q.normalize();
    if (q.w() < 0.0)
        q.coeffs() = -q.coeffs(); /* one of the two: w >= 0 */
    quat[0] = q.w();
    quat[1] = q.x();
    quat[2] = q.y();
    quat[3] = q.z();
}

/* Posture file ------------------------------------------------------------------------------- */

namespace {

char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    char *e = s + std::strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' || e[-1] == '\n'))
        *--e = '\0';
    return s;
}

const double kRadToDeg = 180.0 / 3.14159265358979323846;

/* a joint value in the file's unit (degrees, or metres for prismatic joints) */
double in_file_unit(const kin_joint_t &j, double v)
{
    return j.prismatic ? v : v * kRadToDeg;
}

const char *file_unit(const kin_joint_t &j)
{
    return j.prismatic ? "m" : "deg";
}

}  // namespace

kin_status kin_posture_load(const kin_model_t *m, const char *path, double *q, char *err,
                            size_t errlen)
{
    set_err(err, errlen, "%s", "");
    if (!m || !path || !q) {
        set_err(err, errlen, "kin_posture_load: NULL argument");
        return KIN_ERR_ARG;
    }
    std::FILE *f = std::fopen(path, "r");
    if (!f) {
        set_err(err, errlen, "%s: cannot open: %s", path, std::strerror(errno));
        return KIN_ERR_FILE;
    }
    double value[KIN_MAX_JOINTS] = {0.0};
    int line_of[KIN_MAX_JOINTS] = {0}; /* 0: not listed */
    char buf[512];
    int line = 0;
    kin_status s = KIN_OK;
    while (s == KIN_OK && std::fgets(buf, sizeof buf, f)) {
        line++;
        if (!std::strchr(buf, '\n') && !std::feof(f)) {
            set_err(err, errlen, "%s:%d: line longer than %d characters", path, line,
                    (int)sizeof buf - 2);
            s = KIN_ERR_FILE;
            break;
        }
        char *hash = std::strchr(buf, '#');
        if (hash)
            *hash = '\0';
        char *text = trim(buf);
        if (*text == '\0')
            continue;
        char *eq = std::strchr(text, '=');
        if (!eq) {
            set_err(err, errlen, "%s:%d: expected 'JointName = value', got '%s'", path, line, text);
            s = KIN_ERR_FILE;
            break;
        }
        *eq = '\0';
        const char *name = trim(text);
        const char *num = trim(eq + 1);
        const int j = kin_model_find_joint(m, name);
        if (j < 0) {
            set_err(err, errlen, "%s:%d: unknown joint '%s' (model '%s')", path, line, name,
                    m->name);
            s = KIN_ERR_FILE;
            break;
        }
        char *end = nullptr;
        errno = 0;
        const double v = std::strtod(num, &end);
        if (end == num || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
            set_err(err, errlen, "%s:%d: joint '%s': '%s' is not a number", path, line, name, num);
            s = KIN_ERR_FILE;
            break;
        }
        if (line_of[j]) {
            set_err(err, errlen, "%s:%d: joint '%s' listed twice (first on line %d)", path, line,
                    name, line_of[j]);
            s = KIN_ERR_FILE;
            break;
        }
        const kin_joint_t &jt = m->joint[j];
        const double qv = jt.prismatic ? v : v / kRadToDeg;
        /* the limits as written in the URDF, with room for the rounding of a value in degrees */
        const double slack = 1e-9 * (1.0 + std::fabs(qv));
        if (qv < jt.lower - slack || qv > jt.upper + slack) {
            set_err(err, errlen, "%s:%d: joint '%s' = %g %s is outside its limits [%g, %g] %s",
                    path, line, name, v, file_unit(jt), in_file_unit(jt, jt.lower),
                    in_file_unit(jt, jt.upper), file_unit(jt));
            s = KIN_ERR_FILE;
            break;
        }
        value[j] = std::min(std::max(qv, jt.lower), jt.upper);
        line_of[j] = line;
    }
    if (s == KIN_OK && std::ferror(f)) {
        set_err(err, errlen, "%s: read error", path);
        s = KIN_ERR_FILE;
    }
    std::fclose(f);
    if (s != KIN_OK)
        return s;
    /* mimic joints follow their master; listed, they must agree with it */
    for (int j = 0; j < m->n_joints; j++) {
        const kin_joint_t &jt = m->joint[j];
        if (jt.mimic < 0)
            continue;
        const kin_joint_t &master = m->joint[jt.mimic];
        const double expect = jt.mimic_multiplier * value[jt.mimic] + jt.mimic_offset;
        if (line_of[j] && std::fabs(value[j] - expect) > 1e-6) {
            set_err(err, errlen, "%s:%d: joint '%s' mimics '%s': its value must be %g %s", path,
                    line_of[j], jt.name, master.name, in_file_unit(jt, expect), file_unit(jt));
            return KIN_ERR_FILE;
        }
        if (expect < jt.lower - 1e-9 || expect > jt.upper + 1e-9) {
            char where[32] = "";
            if (line_of[jt.mimic])
                std::snprintf(where, sizeof where, ":%d", line_of[jt.mimic]);
            set_err(err, errlen,
                    "%s%s: joint '%s' = %g %s makes '%s' (which mimics it) %g %s, outside its "
                    "limits [%g, %g] %s",
                    path, where, master.name, in_file_unit(master, value[jt.mimic]),
                    file_unit(master), jt.name, in_file_unit(jt, expect), file_unit(jt),
                    in_file_unit(jt, jt.lower), in_file_unit(jt, jt.upper), file_unit(jt));
            return KIN_ERR_FILE;
        }
        value[j] = std::min(std::max(expect, jt.lower), jt.upper);
    }
    std::copy(value, value + m->n_joints, q);
    return KIN_OK;
}

}  // extern "C"

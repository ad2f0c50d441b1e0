/**
 * @file ode_contact.h
 * @brief Robot-ground contacts for the ODE plant: collision with the ground plane, soft contact
 *        joints, their feedback, and what is measured from it over a control period (ZMP, force
 *        on each sole, which links touched). C++ (ODE), used by plant_ode.cpp only.
 *
 * Every physics step: ode_contacts_collide() (each robot geom against the ground, at most
 * ODE_CONTACTS_PER_GEOM points, a contact joint with a feedback slot each) -> dWorldStep ->
 * ode_contacts_collect() (read the feedback, then empty the joint group: the joints die there).
 * The measured quantities are averages over the steps since ode_contacts_begin_period().
 */
#ifndef ODE_CONTACT_H
#define ODE_CONTACT_H

#include <ode/ode.h>

#include "ode_robot.h"

#define ODE_CONTACTS_PER_GEOM 4 /* a box sole on a plane: its 4 corners */
#define ODE_CONTACTS_MAX (ODE_ROBOT_MAX_GEOMS * ODE_CONTACTS_PER_GEOM)

/** Contact surface: friction coefficient and the soft normal (ERP, CFM of a spring-damper). */
struct OdeContactSurface {
    double mu;  /* Coulomb friction (friction pyramid, dContactApprox1) */
    double erp; /* = h kp / (h kp + kd) per contact point */
    double cfm; /* = 1 / (h kp + kd) */
};

struct OdeContacts {
    dJointGroupID group = nullptr;
    int foot_body[2] = {-1, -1}; /* body index of the left [0] and right [1] sole */

    /* this step's contact joints */
    int n = 0;
    dJointFeedback fb[ODE_CONTACTS_MAX];
    double pos[ODE_CONTACTS_MAX][3];
    int body[ODE_CONTACTS_MAX];

    /* sums over the period's steps */
    int steps = 0;
    double sum_fz = 0.0;           /* N, sum of the vertical contact forces, over the steps */
    double sum_fz_pos[3] = {};     /* N m: sum of f_z,i p_i */
    double sum_foot[2][3] = {};    /* N, contact force on each sole */
    int other_body = -1;           /* a body other than the soles touched the ground (first seen) */
};

/** Create the contact joint group. @return 0, -1 on failure. */
int ode_contacts_init(OdeContacts *c, const int foot_body[2]);

void ode_contacts_free(OdeContacts *c);

/** Collide every geom of @p r with @p ground; one contact joint per point, in a fixed order. */
void ode_contacts_collide(OdeContacts *c, const OdeRobot *r, dGeomID ground,
                          const OdeContactSurface *surface);

/** After the step: add the contact forces to the period's sums; empty the joint group. */
void ode_contacts_collect(OdeContacts *c);

/** Clear the period's sums (other_body included). */
void ode_contacts_begin_period(OdeContacts *c);

/**
 * The period's averages.
 * @param[out] zmp         [3] m, sum p_i f_z,i / sum f_z,i over every contact point and step
 *                         (unchanged when nothing touched)
 * @param[out] foot_force  [2][3] N, mean force of the ground on each sole
 * @param[out] fz_total    N, mean total vertical force
 * @return 1 if any contact force was seen, else 0
 */
int ode_contacts_period(const OdeContacts *c, double zmp[3], double foot_force[2][3],
                        double *fz_total);

#endif

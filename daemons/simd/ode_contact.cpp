// Robot-ground contacts and what they measure (see ode_contact.h).
#include "ode_contact.h"

#include <cstring>

int ode_contacts_init(OdeContacts *c, const int foot_body[2])
{
    c->group = dJointGroupCreate(0);
    c->foot_body[0] = foot_body[0];
    c->foot_body[1] = foot_body[1];
    c->n = 0;
    ode_contacts_begin_period(c);
    return c->group ? 0 : -1;
}

void ode_contacts_free(OdeContacts *c)
{
    if (c->group)
        dJointGroupDestroy(c->group);
    c->group = nullptr;
    c->n = 0;
}

void ode_contacts_collide(OdeContacts *c, const OdeRobot *r, dGeomID ground,
                          const OdeContactSurface *surface)
{
    dContactGeom cg[ODE_CONTACTS_PER_GEOM];
    c->n = 0;
    for (int g = 0; g < r->num_geoms; g++) {
        const int found = dCollide(r->geom[g], ground, ODE_CONTACTS_PER_GEOM, cg, sizeof cg[0]);
        const int b = r->geom_body[g];
        for (int k = 0; k < found && c->n < ODE_CONTACTS_MAX; k++) {
            dContact contact;
            std::memset(&contact, 0, sizeof contact);
            // friction pyramid scaled by the normal force (without Approx1 mu is a force
            // limit); the normal as a spring-damper through soft ERP/CFM
            contact.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
            contact.surface.mu = surface->mu;
            contact.surface.soft_erp = surface->erp;
            contact.surface.soft_cfm = surface->cfm;
            contact.geom = cg[k];
            dJointID j = dJointCreateContact(r->world, c->group, &contact);
            // the robot body first: the feedback's f1 is then the ground's force on it
            dJointAttach(j, r->body[b], nullptr);
            dJointSetFeedback(j, &c->fb[c->n]);
            for (int a = 0; a < 3; a++)
                c->pos[c->n][a] = cg[k].pos[a];
            c->body[c->n] = b;
            c->n++;
        }
    }
}

void ode_contacts_collect(OdeContacts *c)
{
    for (int k = 0; k < c->n; k++) {
        const dReal *f = c->fb[k].f1;
        const int b = c->body[k];
        const double fz = f[2];
        c->sum_fz += fz;
        for (int a = 0; a < 3; a++)
            c->sum_fz_pos[a] += fz * c->pos[k][a];
        if (b == c->foot_body[0] || b == c->foot_body[1]) {
            const int side = b == c->foot_body[0] ? 0 : 1;
            for (int a = 0; a < 3; a++)
                c->sum_foot[side][a] += f[a];
        } else if (c->other_body < 0) {
            c->other_body = b;
        }
    }
    c->steps++;
    dJointGroupEmpty(c->group);
    c->n = 0;
}

void ode_contacts_begin_period(OdeContacts *c)
{
    c->steps = 0;
    c->sum_fz = 0.0;
    for (int a = 0; a < 3; a++) {
        c->sum_fz_pos[a] = 0.0;
        c->sum_foot[0][a] = c->sum_foot[1][a] = 0.0;
    }
    c->other_body = -1;
}

int ode_contacts_period(const OdeContacts *c, double zmp[3], double foot_force[2][3],
                        double *fz_total)
{
    const double n = c->steps > 0 ? (double)c->steps : 1.0;
    for (int s = 0; s < 2; s++)
        for (int a = 0; a < 3; a++)
            foot_force[s][a] = c->sum_foot[s][a] / n;
    *fz_total = c->sum_fz / n;
    if (!(c->sum_fz > 0.0))
        return 0;
    for (int a = 0; a < 3; a++)
        zmp[a] = c->sum_fz_pos[a] / c->sum_fz;
    return 1;
}

/* Shared by scene.c and scene_draw.c, not by the scene's users. */
#ifndef RENDER_SCENE_INTERNAL_H
#define RENDER_SCENE_INTERNAL_H

#include "scene.h"

/* Whether geometry @p g of body @p b is drawn (see scene_t.collision_geoms). */
int scene_geom_drawn(const kin_body_t *b, const kin_geom_t *g, int collision_geoms);

/* The four ground corners (x, y, m) of footstep @p s's footprint. */
void scene_footprint_corners(const scene_t *scene, const scene_footstep_t *s, double xy[4][2]);

/* A rotation matrix (row-major) from a quaternion (w, x, y, z) normalised first; identity for 0. */
void scene_unit_quat_to_R(const double quat[4], double R[9]);

#endif

/* The plants simd can run: add a plant by listing its ops here (and its file in CMakeLists.txt). */
#include "simd_plant.h"

#include <stdio.h>
#include <string.h>

#ifndef ISMPC_SOURCE_DIR
#define ISMPC_SOURCE_DIR "."
#endif

static const simd_plant_ops_t *const plants[] = {&simd_plant_lip, &simd_plant_ode};

#define NUM_PLANTS ((int)(sizeof plants / sizeof plants[0]))

const simd_plant_ops_t *simd_plant_find(const char *name)
{
    int i;
    if (!name)
        return NULL;
    for (i = 0; i < NUM_PLANTS; i++)
        if (strcmp(plants[i]->name, name) == 0)
            return plants[i];
    return NULL;
}

const char *simd_plant_names(void)
{
    static char names[128];
    int i;
    if (names[0] == '\0') {
        for (i = 0; i < NUM_PLANTS; i++) {
            if (i > 0)
                strncat(names, " | ", sizeof names - strlen(names) - 1);
            strncat(names, plants[i]->name, sizeof names - strlen(names) - 1);
        }
    }
    return names;
}

const simd_plant_ops_t *simd_plant_at(int i)
{
    return (i >= 0 && i < NUM_PLANTS) ? plants[i] : NULL;
}

int simd_plant_physics(const simd_plant_ops_t *ops, const void *plant, simd_plant_physics_t *out)
{
    memset(out, 0, sizeof *out);
    if (ops == &simd_plant_ode && plant) {
        simd_plant_ode_physics(plant, out);
        return 1;
    }
    return 0;
}

const char *simd_plant_model_file(const char *robot, const char *file, char *buf, size_t len)
{
    const int n = snprintf(buf, len, "%s/models/%s/%s", ISMPC_SOURCE_DIR, robot, file);
    return (n < 0 || (size_t)n >= len) ? NULL : buf;
}

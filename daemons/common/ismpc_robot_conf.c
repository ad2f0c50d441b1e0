#include "ismpc_robot_conf.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc_errmsg.h"
#include "ismpc_file.h"
#include "ismpc_number.h"

#ifndef ISMPC_MODELS_DIR
#define ISMPC_MODELS_DIR "models"
#endif

#define KEY(type, field, lo, hi) {#field, offsetof(type, field), lo, hi}

const ismpc_conf_key_t ismpc_robot_figure_keys[] = {
    KEY(ismpc_robot_figures_t, sole_length, 0.01, 1.0),
    KEY(ismpc_robot_figures_t, sole_width, 0.01, 1.0),
    KEY(ismpc_robot_figures_t, vx_max, 0.0, 5.0),
    KEY(ismpc_robot_figures_t, vy_max, 0.0, 5.0),
    KEY(ismpc_robot_figures_t, omega_max, 0.0, 10.0),
};
const int ismpc_robot_figure_key_count =
    (int)(sizeof ismpc_robot_figure_keys / sizeof ismpc_robot_figure_keys[0]);

const ismpc_conf_key_t ismpc_generator_keys[] = {
    KEY(ismpc_generator_conf_t, observer_gain, 1e-6, 1.0),
};
const int ismpc_generator_key_count = (int)(sizeof ismpc_generator_keys / sizeof ismpc_generator_keys[0]);

const ismpc_conf_key_t ismpc_stabilizer_keys[] = {
    KEY(ismpc_stabilizer_conf_t, servo_gain, 1.0, 1e6),
    KEY(ismpc_stabilizer_conf_t, com_integrator, 0.0, 1.0),
    KEY(ismpc_stabilizer_conf_t, com_integrator_dcm, 0.0, 1.0),
    KEY(ismpc_stabilizer_conf_t, foot_force_tc, 0.0, 10.0),
    KEY(ismpc_stabilizer_conf_t, dcm_feedback, 0.0, 100.0),
    KEY(ismpc_stabilizer_conf_t, dcm_feedback_max, 1e-4, 0.2),
    KEY(ismpc_stabilizer_conf_t, dcm_feedback_filter, 0.0, 10.0),
};
const int ismpc_stabilizer_key_count = (int)(sizeof ismpc_stabilizer_keys / sizeof ismpc_stabilizer_keys[0]);

const char *ismpc_models_dir(void)
{
    const char *env = getenv("ISMPC_MODELS_DIR");
    return env && *env ? env : ISMPC_MODELS_DIR;
}

const char *ismpc_robot_file(const char *models_dir, const char *robot, const char *file,
                             char *buf, size_t len)
{
    int n;
    if (!models_dir)
        models_dir = ismpc_models_dir();
    n = snprintf(buf, len, "%s/%s/%s", models_dir, robot, file);
    return n >= 0 && (size_t)n < len ? buf : NULL;
}

static const ismpc_conf_key_t *find_key(const ismpc_conf_subject_t *subjects, int n_subjects,
                                        const char *key, size_t key_len, void **base)
{
    int s, k;
    for (s = 0; s < n_subjects; s++)
        for (k = 0; k < subjects[s].n_keys; k++) {
            const ismpc_conf_key_t *c = &subjects[s].keys[k];
            if (strlen(c->key) == key_len && !strncmp(c->key, key, key_len)) {
                *base = subjects[s].base;
                return c;
            }
        }
    return NULL;
}

static int is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\r';
}

int ismpc_conf_route(const char *text, const char *source, const ismpc_conf_subject_t *subjects,
                     int n_subjects, char *rest, size_t rest_len, char *err, size_t errlen)
{
    const char *line = text;
    size_t out = 0;
    int line_no = 0;
    if (!text || !rest || rest_len < strlen(text) + 1) {
        ismpc_errmsg(err, errlen, "%s: internal error: no room to route the configuration", source);
        return -1;
    }
    while (*line) {
        const char *eol = strchr(line, '\n');
        const size_t len = eol ? (size_t)(eol - line) : strlen(line);
        const char *k = line, *end = line + len, *eq, *v, *hash;
        const ismpc_conf_key_t *key;
        void *base = NULL;
        size_t key_len;
        line_no++;
        while (k < end && is_space(*k))
            k++;
        hash = memchr(k, '#', (size_t)(end - k));
        eq = memchr(k, '=', (size_t)((hash ? hash : end) - k));
        key_len = 0;
        if (eq) {
            const char *ke = eq;
            while (ke > k && is_space(ke[-1]))
                ke--;
            key_len = (size_t)(ke - k);
        }
        key = eq ? find_key(subjects, n_subjects, k, key_len, &base) : NULL;
        if (key) {
            char value[128];
            const char *ve = hash ? hash : end;
            double x;
            v = eq + 1;
            while (v < ve && is_space(*v))
                v++;
            while (ve > v && is_space(ve[-1]))
                ve--;
            if ((size_t)(ve - v) >= sizeof value) {
                ismpc_errmsg(err, errlen, "%s:%d: key '%s': value too long", source, line_no,
                    key->key);
                return -1;
            }
            memcpy(value, v, (size_t)(ve - v));
            value[ve - v] = '\0';
            if (ismpc_number_double(value, &x) != 0) {
                ismpc_errmsg(err, errlen, "%s:%d: key '%s': '%s' is not a number", source, line_no,
                    key->key, value);
                return -1;
            }
            if (x < key->lo || x > key->hi) {
                ismpc_errmsg(err, errlen, "%s:%d: key '%s': %g is outside [%g, %g]", source,
                    line_no, key->key, x, key->lo, key->hi);
                return -1;
            }
            if (base)
                memcpy((char *)base + key->offset, &x, sizeof x);
        } else {
            memcpy(rest + out, line, len);
            out += len;
        }
        if (eol)
            rest[out++] = '\n';
        line = eol ? eol + 1 : end;
    }
    rest[out] = '\0';
    return 0;
}

void ismpc_conf_unset(const ismpc_conf_key_t *keys, int n_keys, void *base)
{
    int k;
    const double unset = NAN;
    for (k = 0; k < n_keys; k++)
        memcpy((char *)base + keys[k].offset, &unset, sizeof unset);
}

int ismpc_conf_check_set(const ismpc_conf_key_t *keys, int n_keys, const void *base,
                         const char *file, char *err, size_t errlen)
{
    int k;
    for (k = 0; k < n_keys; k++) {
        double x;
        memcpy(&x, (const char *)base + keys[k].offset, sizeof x);
        if (isnan(x)) {
            ismpc_errmsg(err, errlen, "%s: key '%s' is not set (every robot gives it)", file,
                keys[k].key);
            return -1;
        }
    }
    return 0;
}

int ismpc_conf_apply_file(const char *path, ismpc_params_t *p, const ismpc_conf_subject_t *subjects,
                          int n_subjects, char *err, size_t errlen)
{
    char *text = ismpc_file_read_regular(path, ISMPC_CONF_MAX_BYTES, err, errlen);
    char *rest;
    int rc = -1;
    if (!text)
        return -1;
    rest = malloc(strlen(text) + 1);
    if (!rest) {
        ismpc_errmsg(err, errlen, "%s: out of memory", path);
    } else if (ismpc_conf_route(text, path, subjects, n_subjects, rest, strlen(text) + 1, err,
                                errlen) == 0 &&
               ismpc_scenario_parse_params(p, rest, path, err, errlen) == ISMPC_OK) {
        rc = 0;
    }
    free(rest);
    free(text);
    return rc;
}

int ismpc_conf_apply_robot(const char *models_dir, const char *robot, const char *const *files,
                           int n_files, const char *config, ismpc_params_t *p,
                           const ismpc_conf_subject_t *subjects, int n_subjects, char *err,
                           size_t errlen)
{
    char path[1024], why[400];
    int i;
    for (i = 0; i < n_files; i++) {
        if (!ismpc_robot_file(models_dir, robot, files[i], path, sizeof path)) {
            ismpc_errmsg(err, errlen, "--models %s: path too long", models_dir ? models_dir : "");
            return -1;
        }
        if (ismpc_conf_apply_file(path, p, subjects, n_subjects, why, sizeof why) != 0) {
            ismpc_errmsg(err, errlen, "robot configuration: %s", why);
            return -1;
        }
    }
    if (config && ismpc_conf_apply_file(config, p, subjects, n_subjects, why, sizeof why) != 0) {
        ismpc_errmsg(err, errlen, "--config: %s", why);
        return -1;
    }
    return 0;
}

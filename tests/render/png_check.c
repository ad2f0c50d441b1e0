/*
 * What a picture of ismpc-render holds, for the CLI tests: its size, how many distinct colours
 * (a blank picture has one; sky and ground alone give a handful), and how many pixels are of the
 * CoM markers' orange (--no-robot) or of the robot's, which no footstep, path, grid or ground
 * colour comes near (scene.c's colours: red and orange differ in green, orange and the ground in
 * blue).
 *
 * usage: png_check FILE.png
 * Prints "W H colours N orange M" on stdout. Exit: 0 read, 2 unreadable.
 *
 * usage: png_check --diff A.png B.png
 * Compares two pictures of the same size: prints "differ N max D" (N pixels whose R, G or B
 * differ, D the largest difference of a channel). Exit: 0 compared, 1 sizes differ, 2 unreadable.
 */
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define HASH_SIZE 65536  /* distinct colours counted up to this many */

static int is_orange(const unsigned char *p)
{
    const int r = p[0], g = p[1], b = p[2];
    return r > 120 && 100 * g > 35 * r && 100 * g < 85 * r && 2 * b < g;
}

/* @return RGBA pixels (free()), NULL (reported) */
static unsigned char *read_rgba(const char *path, png_image *img)
{
    unsigned char *rgba;
    memset(img, 0, sizeof *img);
    img->version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(img, path)) {
        fprintf(stderr, "png_check: %s: %s\n", path, img->message);
        return NULL;
    }
    img->format = PNG_FORMAT_RGBA;
    rgba = malloc(PNG_IMAGE_SIZE(*img));
    if (!rgba || !png_image_finish_read(img, NULL, rgba, 0, NULL)) {
        fprintf(stderr, "png_check: %s: %s\n", path, rgba ? img->message : "out of memory");
        free(rgba);
        png_image_free(img);
        return NULL;
    }
    return rgba;
}

static int diff(const char *a_path, const char *b_path)
{
    png_image a, b;
    unsigned char *pa = read_rgba(a_path, &a), *pb = pa ? read_rgba(b_path, &b) : NULL;
    size_t i, n, differ = 0;
    int k, worst = 0, rc = 0;
    if (!pa || !pb) {
        free(pa);
        return 2;
    }
    if (a.width != b.width || a.height != b.height) {
        fprintf(stderr, "png_check: %s is %ux%u, %s %ux%u\n", a_path, a.width, a.height, b_path,
                b.width, b.height);
        rc = 1;
    } else {
        n = (size_t)a.width * (size_t)a.height;
        for (i = 0; i < n; i++) {
            int d = 0;
            for (k = 0; k < 3; k++) {
                const int e = abs((int)pa[4 * i + k] - (int)pb[4 * i + k]);
                d = e > d ? e : d;
            }
            differ += d > 0;
            worst = d > worst ? d : worst;
        }
        printf("differ %zu max %d\n", differ, worst);
    }
    free(pa);
    free(pb);
    return rc;
}

int main(int argc, char **argv)
{
    static unsigned int seen[HASH_SIZE];  /* colour + 1, 0 empty */
    png_image img;
    unsigned char *rgba;
    size_t i, n, colours = 0, orange = 0;
    if (argc == 4 && !strcmp(argv[1], "--diff"))
        return diff(argv[2], argv[3]);
    if (argc != 2) {
        fprintf(stderr, "usage: png_check FILE.png | png_check --diff A.png B.png\n");
        return 2;
    }
    rgba = read_rgba(argv[1], &img);
    if (!rgba)
        return 2;
    n = (size_t)img.width * (size_t)img.height;
    for (i = 0; i < n; i++) {
        const unsigned char *p = rgba + 4 * i;
        const unsigned int key = ((unsigned int)p[0] << 16 | (unsigned int)p[1] << 8 | p[2]) + 1;
        size_t h = (key * 2654435761u) % HASH_SIZE, probes = 0;
        while (seen[h] && seen[h] != key && probes++ < HASH_SIZE)
            h = (h + 1) % HASH_SIZE;
        if (!seen[h]) {
            seen[h] = key;
            colours++;
        }
        orange += is_orange(p);
    }
    printf("%u %u colours %zu orange %zu\n", img.width, img.height, colours, orange);
    free(rgba);
    return 0;
}

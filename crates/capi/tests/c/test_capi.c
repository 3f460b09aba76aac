/* The C library from C (run by crates/capi/tests/c_library.rs): every model
 * of DRONEGEN_MODELS, in double and float, at the points of the reference
 * file the Rust test writes; each result (f, the non-zeros of A and B
 * scattered by their patterns, x_next, F, G) compared bit for bit with the
 * typed Rust API's, and bad input checked to return its status and a
 * message. Exits non-zero naming model, precision, function, point and
 * entry of the first difference. */

#include "dronegen.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *data_path;
static FILE *data;
static int failures;
static unsigned points_compared;

static void read_exact(void *out, size_t bytes)
{
    if (fread(out, 1, bytes, data) != bytes) {
        fprintf(stderr, "%s: truncated\n", data_path);
        exit(2);
    }
}

/* Reads one section's header and parameters; returns its point count. */
static unsigned section(const char *name, size_t size, size_t nx, size_t nu, size_t np, double *params)
{
    char field[32];
    uint32_t head[5];
    read_exact(field, sizeof field);
    read_exact(head, sizeof head);
    if (strncmp(field, name, sizeof field) != 0 || head[0] != size || head[2] != nx || head[3] != nu
        || head[4] != np) {
        fprintf(stderr, "%s: section `%.32s` (%u-byte, nx %u, nu %u, np %u) where %s (%u-byte, nx %u, nu %u, np %u) "
                        "was expected: the header and the Rust registry differ\n",
                data_path, field, (unsigned)head[0], (unsigned)head[2], (unsigned)head[3], (unsigned)head[4],
                name, (unsigned)size, (unsigned)nx, (unsigned)nu, (unsigned)np);
        exit(2);
    }
    read_exact(params, np * sizeof(double));
    return head[1];
}

static double value_at(const void *values, size_t i, size_t size)
{
    if (size == sizeof(double)) {
        double v;
        memcpy(&v, (const char *)values + i * size, size);
        return v;
    } else {
        float v;
        memcpy(&v, (const char *)values + i * size, size);
        return v;
    }
}

/* `got` against `want`, `n` values of `size` bytes, bit for bit. */
static void same(const char *model, size_t size, const char *function, unsigned point, const void *got,
                 const void *want, size_t n)
{
    size_t i;
    if (memcmp(got, want, n * size) == 0) {
        return;
    }
    for (i = 0; i < n; ++i) {
        if (memcmp((const char *)got + i * size, (const char *)want + i * size, size) != 0) {
            break;
        }
    }
    if (++failures <= 20) {
        fprintf(stderr, "%s %s: %s at point %u, entry %u: C %.17g, Rust %.17g\n", model,
                size == sizeof(double) ? "double" : "float", function, point, (unsigned)i,
                value_at(got, i, size), value_at(want, i, size));
    }
}

/* `status` is `expected`, and a failure left a message. */
static void expect(const char *model, const char *what, DronegenStatus status, DronegenStatus expected)
{
    if (status != expected) {
        fprintf(stderr, "%s: %s returned status %d, expected %d (%s)\n", model, what, (int)status,
                (int)expected, dronegen_last_error());
        ++failures;
    } else if (expected != DRONEGEN_OK && dronegen_last_error()[0] == '\0') {
        fprintf(stderr, "%s: %s left no message\n", model, what);
        ++failures;
    }
}

/* The dense column-major matrix of the non-zeros `nz` at `pattern`. */
static void scatter(const void *nz, DronegenSparsity pattern, void *dense, size_t size)
{
    size_t col, k;
    memset(dense, 0, pattern.rows * pattern.cols * size);
    for (col = 0; col < pattern.cols; ++col) {
        for (k = pattern.colind[col]; k < pattern.colind[col + 1]; ++k) {
            memcpy((char *)dense + (pattern.row[k] + pattern.rows * col) * size, (const char *)nz + k * size, size);
        }
    }
}

/* One model in one precision: `real` the scalar, `T` the handle type,
 * `sfx` the functions' suffix (empty or _f32). */
#define TEST_PRECISION(name, Type, NAME, real, T, sfx)                                                               \
    static void test_##name##sfx(void)                                                                               \
    {                                                                                                                \
        enum { NX = DRONEGEN_##NAME##_NX, NU = DRONEGEN_##NAME##_NU, NP = DRONEGEN_##NAME##_NP };                   \
        enum { ANZ = DRONEGEN_##NAME##_A_NNZ, BNZ = DRONEGEN_##NAME##_B_NNZ };                                     \
        const DronegenSparsity a_pattern = dronegen_##name##_a_sparsity();                                         \
        const DronegenSparsity b_pattern = dronegen_##name##_b_sparsity();                                         \
        double params[NP], bad[NP];                                                                                  \
        char msg[256];                                                                                               \
        DronegenStatus status = DRONEGEN_PANIC;                                                                      \
        T *model, *defaults;                                                                                         \
        size_t m_index = 0;                                                                                          \
        real x0[NX], u0[NU], dt0 = 0;                                                                                \
        real x[NX], u[NU], dt, f[NX], a[NX * NX], b[NX * NU], x_next[NX], F[NX * NX], G[NX * NU];                \
        real want_f[NX], want_a[NX * NX], want_b[NX * NU], want_x_next[NX], want_F[NX * NX], want_G[NX * NU];     \
        real a_nz[ANZ], b_nz[BNZ];                                                                                   \
        unsigned k, points = section(#name, sizeof(real), NX, NU, NP, params);                                      \
        if (a_pattern.rows != NX || a_pattern.cols != NX || a_pattern.nnz != ANZ || b_pattern.rows != NX           \
            || b_pattern.cols != NU || b_pattern.nnz != BNZ) {                                                       \
            fprintf(stderr, "%s: the sparsity patterns do not have the header's sizes\n", #name);                   \
            ++failures;                                                                                              \
            return;                                                                                                  \
        }                                                                                                            \
        model = dronegen_##name##_new##sfx(params, NP, &status, msg, sizeof msg);                                   \
        if (model == NULL) {                                                                                         \
            fprintf(stderr, "%s: new refused the reference parameters: %s\n", #name, msg);                          \
            exit(1);                                                                                                 \
        }                                                                                                            \
        for (k = 0; k < points; ++k) {                                                                               \
            read_exact(x, sizeof x);                                                                                 \
            read_exact(u, sizeof u);                                                                                 \
            read_exact(&dt, sizeof dt);                                                                              \
            read_exact(want_f, sizeof want_f);                                                                       \
            read_exact(want_a, sizeof want_a);                                                                       \
            read_exact(want_b, sizeof want_b);                                                                       \
            read_exact(want_x_next, sizeof want_x_next);                                                             \
            read_exact(want_F, sizeof want_F);                                                                       \
            read_exact(want_G, sizeof want_G);                                                                       \
            expect(#name, "dynamics", dronegen_##name##_dynamics##sfx(model, x, NX, u, NU, f, NX), DRONEGEN_OK);   \
            same(#name, sizeof(real), "f", k, f, want_f, NX);                                                        \
            expect(#name, "jacobians_into",                                                                         \
                   dronegen_##name##_jacobians_into##sfx(model, x, NX, u, NU, a_nz, ANZ, b_nz, BNZ), DRONEGEN_OK); \
            scatter(a_nz, a_pattern, a, sizeof(real));                                                               \
            scatter(b_nz, b_pattern, b, sizeof(real));                                                               \
            same(#name, sizeof(real), "A", k, a, want_a, NX * NX);                                                   \
            same(#name, sizeof(real), "B", k, b, want_b, NX * NU);                                                   \
            expect(#name, "step_and_jacobians",                                                                     \
                   dronegen_##name##_step_and_jacobians##sfx(model, x, NX, u, NU, dt, x_next, NX, F, NX * NX, G,    \
                                                             NX * NU),                                               \
                   DRONEGEN_OK);                                                                                     \
            same(#name, sizeof(real), "x_next", k, x_next, want_x_next, NX);                                         \
            same(#name, sizeof(real), "F", k, F, want_F, NX * NX);                                                   \
            same(#name, sizeof(real), "G", k, G, want_G, NX * NU);                                                   \
            if (k == 0) {                                                                                            \
                /* A step in place: x_next is x. */                                                                  \
                memcpy(x0, x, sizeof x);                                                                             \
                memcpy(u0, u, sizeof u);                                                                             \
                dt0 = dt;                                                                                            \
                expect(#name, "step in place",                                                                      \
                       dronegen_##name##_step_and_jacobians##sfx(model, x, NX, u, NU, dt, x, NX, F, NX * NX, G,     \
                                                                 NX * NU),                                           \
                       DRONEGEN_OK);                                                                                 \
                same(#name, sizeof(real), "x_next in place", k, x, want_x_next, NX);                                 \
            }                                                                                                        \
            ++points_compared;                                                                                       \
        }                                                                                                            \
        /* Bad input: each call returns its status and a message. */                                                 \
        memcpy(x, x0, sizeof x);                                                                                     \
        expect(#name, "dynamics of a null model", dronegen_##name##_dynamics##sfx(NULL, x, NX, u0, NU, f, NX),     \
               DRONEGEN_NULL_POINTER);                                                                               \
        expect(#name, "dynamics of a null x", dronegen_##name##_dynamics##sfx(model, NULL, NX, u0, NU, f, NX),     \
               DRONEGEN_NULL_POINTER);                                                                               \
        expect(#name, "dynamics into a null xdot",                                                                  \
               dronegen_##name##_dynamics##sfx(model, x, NX, u0, NU, NULL, NX), DRONEGEN_NULL_POINTER);             \
        expect(#name, "dynamics of a short x", dronegen_##name##_dynamics##sfx(model, x, NX - 1, u0, NU, f, NX),   \
               DRONEGEN_BAD_LENGTH);                                                                                 \
        expect(#name, "dynamics of a long u", dronegen_##name##_dynamics##sfx(model, x, NX, u0, NU + 1, f, NX),    \
               DRONEGEN_BAD_LENGTH);                                                                                 \
        expect(#name, "jacobians_into a short a_nz",                                                                \
               dronegen_##name##_jacobians_into##sfx(model, x, NX, u0, NU, a_nz, ANZ - 1, b_nz, BNZ),               \
               DRONEGEN_BAD_LENGTH);                                                                                 \
        expect(#name, "a step of dt = 0",                                                                           \
               dronegen_##name##_step_and_jacobians##sfx(model, x, NX, u0, NU, 0, x_next, NX, F, NX * NX, G,        \
                                                         NX * NU),                                                   \
               DRONEGEN_INVALID_INPUT);                                                                              \
        expect(#name, "a step into a short G",                                                                      \
               dronegen_##name##_step_and_jacobians##sfx(model, x, NX, u0, NU, dt0, x_next, NX, F, NX * NX, G,      \
                                                         NX * NU - 1),                                               \
               DRONEGEN_BAD_LENGTH);                                                                                 \
        x[NX - 1] = (real)NAN;                                                                                       \
        expect(#name, "dynamics of a NaN state", dronegen_##name##_dynamics##sfx(model, x, NX, u0, NU, f, NX),     \
               DRONEGEN_INVALID_INPUT);                                                                              \
        expect(#name, "jacobians_into of a NaN state",                                                              \
               dronegen_##name##_jacobians_into##sfx(model, x, NX, u0, NU, a_nz, ANZ, b_nz, BNZ),                   \
               DRONEGEN_INVALID_INPUT);                                                                              \
        dronegen_##name##_free##sfx(model);                                                                         \
        dronegen_##name##_free##sfx(NULL);                                                                          \
        /* The defaults: NULL and 0, or the array dronegen_MODEL_default_params writes. */                          \
        defaults = dronegen_##name##_new##sfx(NULL, 0, &status, msg, sizeof msg);                                  \
        expect(#name, "new with the defaults", status, DRONEGEN_OK);                                                 \
        expect(#name, "default_params", dronegen_##name##_default_params(bad, NP), DRONEGEN_OK);                    \
        model = dronegen_##name##_new##sfx(bad, NP, &status, msg, sizeof msg);                                      \
        expect(#name, "new from default_params", status, DRONEGEN_OK);                                               \
        if (defaults != NULL && model != NULL) {                                                                     \
            expect(#name, "dynamics (defaults)", dronegen_##name##_dynamics##sfx(defaults, x0, NX, u0, NU, f, NX), \
                   DRONEGEN_OK);                                                                                     \
            expect(#name, "dynamics (default_params)",                                                              \
                   dronegen_##name##_dynamics##sfx(model, x0, NX, u0, NU, want_f, NX), DRONEGEN_OK);                \
            same(#name, sizeof(real), "f with the defaults", 0, f, want_f, NX);                                      \
        }                                                                                                            \
        dronegen_##name##_free##sfx(defaults);                                                                      \
        dronegen_##name##_free##sfx(model);                                                                         \
        expect(#name, "default_params into a short array", dronegen_##name##_default_params(bad, NP - 1),          \
               DRONEGEN_BAD_LENGTH);                                                                                 \
        /* Parameters: a short array, a null one, a negative mass, an unknown name, a short message buffer. */     \
        model = dronegen_##name##_new##sfx(params, NP - 1, &status, msg, sizeof msg);                               \
        expect(#name, "new from a short array", status, DRONEGEN_BAD_LENGTH);                                       \
        if (model != NULL || strstr(msg, "params_len") == NULL) {                                                    \
            fprintf(stderr, "%s: new from a short array: handle %p, message `%s`\n", #name, (void *)model, msg);    \
            ++failures;                                                                                              \
        }                                                                                                            \
        model = dronegen_##name##_new##sfx(NULL, NP, &status, NULL, 0);                                             \
        expect(#name, "new from a null array", status, DRONEGEN_NULL_POINTER);                                      \
        expect(#name, "param_index of m", dronegen_##name##_param_index("m", &m_index), DRONEGEN_OK);              \
        memcpy(bad, params, sizeof params);                                                                          \
        bad[m_index] = -1.0;                                                                                         \
        model = dronegen_##name##_new##sfx(bad, NP, &status, msg, sizeof msg);                                      \
        expect(#name, "new with a negative mass", status, DRONEGEN_INVALID_PARAMETER);                              \
        if (model != NULL || strstr(msg, "`m`") == NULL) {                                                           \
            fprintf(stderr, "%s: new with m = -1: handle %p, message `%s`\n", #name, (void *)model, msg);           \
            ++failures;                                                                                              \
        }                                                                                                            \
        model = dronegen_##name##_new##sfx(bad, NP, &status, msg, 8);                                               \
        if (model != NULL || strlen(msg) != 7) {                                                                     \
            fprintf(stderr, "%s: an 8-byte message buffer holds `%s`, not 7 bytes and the NUL\n", #name, msg);     \
            ++failures;                                                                                              \
        }                                                                                                            \
        expect(#name, "param_index of an unknown name", dronegen_##name##_param_index("no_such", &m_index),        \
               DRONEGEN_UNKNOWN_PARAMETER);                                                                          \
        expect(#name, "param_index into a null index", dronegen_##name##_param_index("m", NULL),                   \
               DRONEGEN_NULL_POINTER);                                                                               \
    }

#define TEST_MODEL(name, Type, NAME)                                                                                 \
    TEST_PRECISION(name, Type, NAME, double, Dronegen##Type, )                                                      \
    TEST_PRECISION(name, Type, NAME, float, Dronegen##Type##F32, _f32)
DRONEGEN_MODELS(TEST_MODEL)

#define CALL_MODEL(name, Type, NAME)                                                                                 \
    test_##name();                                                                                                   \
    test_##name##_f32();                                                                                             \
    ++models;
int main(int argc, char **argv)
{
    int models = 0;
    if (argc != 2) {
        fprintf(stderr, "usage: %s REFERENCE_FILE\n", argv[0]);
        return 2;
    }
    data_path = argv[1];
    data = fopen(data_path, "rb");
    if (data == NULL) {
        perror(data_path);
        return 2;
    }
    DRONEGEN_MODELS(CALL_MODEL)
    if (fgetc(data) != EOF) {
        fprintf(stderr, "%s: more sections than DRONEGEN_MODELS has models\n", data_path);
        ++failures;
    }
    fclose(data);
    if (failures != 0) {
        fprintf(stderr, "%d failures\n", failures);
        return 1;
    }
    printf("%d models x 2 precisions x %u points: f, A, B, x_next, F, G bit for bit; bad input refused\n", models,
           points_compared / (2u * (unsigned)models));
    return 0;
}

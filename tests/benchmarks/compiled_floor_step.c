/* The compiled floor of one Radau IIA step's arithmetic for one case of the spectral-pressure
 * scheme: the three stages' balances (Phi, G, F), the LU factorisations of gamma M - h J and
 * lambda M - h J, their back-substitutions, one simplified-Newton iteration's algebra and the
 * Jacobian (M, J): the arithmetic of GalerkinBalances.balances and balance_jacobian
 * (plugins/spectral_pressure/balances.py) and of BalanceRadau._factorise and _newton
 * (bendoframe/solver/balance_radau.py), for parallel walls and the equal-angles law.
 *
 *     step DATA ROUNDS CALLS
 *
 * DATA is written by compiled_floor.py: the degree-N constants, one real state's stage values,
 * its matrices and Python's results. Prints "check NAME relative-difference" against Python,
 * then "time NAME microseconds" (CPU time per call, median of ROUNDS rounds of CALLS calls).
 * Compiled with -DHAVE_LAPACK it also times LAPACK's dgetrf/zgetrf/dgetrs/zgetrs. One stage's
 * balances are in compiled_floor_balance.h (real and complex). Matrices are row-major; the
 * equation numbers are the supplement's (Bradley, Box, Hewitt & Vella 2019).
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define K 3      /* stages */
#define MAXN 64  /* n = N + 3 unknowns at most */
#define MAXQ 256 /* quadrature points at most */

typedef double complex cplx;

static struct {
    int N, Q, n;
    double *p_maps, *powers, *h_tests, *test_z, *cubic_ends, *table, *support_rhs, *h0_ends;
    double *scalars; /* mobility, nu, h, gamma, Re lambda, Im lambda */
    double *a_inv, *to_eigen, *from_eigen, *differential, *y_n, *Y, *phi_n, *mass, *force_y;
    double *py_phi, *py_frame, *py_force, *py_dz;
    double *test, *Dq, *I4q, *int4_end, *c_maps, *py_phi_y, *py_force_y; /* the Jacobian's */
} c;

/* work shared by the timed parts */
static double phis[K][MAXN], frames[K][MAXN][2], forces[K][MAXN], dZ[K][MAXN];
static double jac_phi_y[MAXN * MAXN], jac_force_y[MAXN * MAXN]; /* d Phi/dy, dF/dy */
static double real_m[MAXN * MAXN], lu_r[MAXN * MAXN];
static cplx cplx_m[MAXN * MAXN], lu_c[MAXN * MAXN];
static int piv_r[MAXN], piv_c[MAXN];
static double rhs_r[MAXN];
static cplx rhs_c[MAXN];
static volatile double sink;

static double *read_array(FILE *f, const char *name, int size) {
    char got[64];
    int n;
    if (fscanf(f, "%63s %d", got, &n) != 2 || strcmp(got, name) != 0 || n != size) {
        fprintf(stderr, "data: expected %s of %d values, found %s\n", name, size, got);
        exit(1);
    }
    double *a = malloc(sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++)
        if (fscanf(f, "%lf", &a[i]) != 1) { fprintf(stderr, "data: %s is short\n", name); exit(1); }
    return a;
}

static void read_case(const char *path) {
    FILE *f = fopen(path, "r");
    if (!f) { perror(path); exit(1); }
    if (fscanf(f, "N %d Q %d", &c.N, &c.Q) != 2) { fprintf(stderr, "data: no N, Q\n"); exit(1); }
    int N1 = c.N + 1, Q = c.Q, n = c.n = c.N + 3;
    if (n > MAXN || Q > MAXQ) { fprintf(stderr, "data: N or Q too large\n"); exit(1); }
    c.p_maps = read_array(f, "p_maps", (2 * Q + 6) * N1);
    c.powers = read_array(f, "powers", Q * 4);
    c.h_tests = read_array(f, "h_tests", Q * 3 * N1);
    c.test_z = read_array(f, "test_z", Q * N1);
    c.cubic_ends = read_array(f, "cubic_ends", 16);
    c.table = read_array(f, "table", 32 * 32);
    c.support_rhs = read_array(f, "support_rhs", 4);
    c.h0_ends = read_array(f, "h0_ends", 4);
    c.scalars = read_array(f, "scalars", 6);
    c.a_inv = read_array(f, "a_inv", 9);
    c.to_eigen = read_array(f, "to_eigen", 9);
    c.from_eigen = read_array(f, "from_eigen", 9);
    c.differential = read_array(f, "differential", n);
    c.y_n = read_array(f, "y_n", n);
    c.Y = read_array(f, "Y", K * n);
    c.phi_n = read_array(f, "phi_n", n);
    c.mass = read_array(f, "mass", n * n);
    c.force_y = read_array(f, "force_y", n * n);
    c.py_phi = read_array(f, "py_phi", K * n);
    c.py_frame = read_array(f, "py_frame", K * N1 * 2);
    c.py_force = read_array(f, "py_force", K * n);
    c.py_dz = read_array(f, "py_dz", K * n);
    c.test = read_array(f, "test", Q * N1);
    c.Dq = read_array(f, "Dq", Q * N1);
    c.I4q = read_array(f, "I4q", Q * N1);
    c.int4_end = read_array(f, "int4_end", 4 * N1);
    c.c_maps = read_array(f, "c_maps", (Q + 4) * 4);
    c.py_phi_y = read_array(f, "py_phi_y", n * n);
    c.py_force_y = read_array(f, "py_force_y", n * n);
    fclose(f);
}

#define SCALAR double
#define SOLVE4 solve4
#define SUPPORT support
#define BALANCE balance
#define MAGNITUDE fabs
#include "compiled_floor_balance.h"
#undef SCALAR
#undef SOLVE4
#undef SUPPORT
#undef BALANCE
#undef MAGNITUDE
#define SCALAR cplx
#define SOLVE4 solve4_cplx
#define SUPPORT support_cplx
#define BALANCE balance_cplx
#define MAGNITUDE(x) fabs(creal(x))
#include "compiled_floor_balance.h"

static void stage_balances(void) {
    for (int k = 0; k < K; k++) balance(c.Y + k * c.n, phis[k], frames[k], forces[k], NULL);
}

/* d Phi/dy and dF/dy at y, as balance_jacobian: the pressure columns from the affine map
 * p -> h at fixed menisci (h = h_p p + ...), the menisci's columns by complex step. */
static void jacobian(const double *y) {
    const int N = c.N, N1 = N + 1, Q = c.Q, n = c.n;
    const double xm = y[N + 1], xp = y[N + 2], length = xp - xm, inv = 1.0 / length;
    const double l4 = length * length * length * length, mobility = c.scalars[0], nu = c.scalars[1];
    double A[4][4], drop[4][4], A_inv[4][4], strip[2 * MAXQ + 4], phi[MAXN], force[MAXN], frame[MAXN][2];
    static double c_p[4][MAXN], h_p[MAXQ][MAXN], flux_p[MAXQ][MAXN], ends_p[4][MAXN];
    balance(y, phi, frame, force, strip);  /* h, p_z at z_q and the ends in this state */
    const double *h = strip, *p_z = strip + Q, *ends = strip + 2 * Q;
    /* the cubic's response to p: c_p = -l^4 system^-1 drop int4_end (eq. S16) */
    support(xm, xp, A, drop);
    for (int col = 0; col < 4; col++) {
        double M[4][4], e[4] = {0.0, 0.0, 0.0, 0.0}, x[4];
        memcpy(M, A, sizeof M);
        e[col] = 1.0;
        solve4(M, e, x);
        for (int i = 0; i < 4; i++) A_inv[i][col] = x[i];
    }
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < N1; j++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++) s += drop[i][k] * c.int4_end[k * N1 + j];
            c_p[i][j] = -l4 * s;
        }
    for (int j = 0; j < N1; j++) {
        double col[4];
        for (int i = 0; i < 4; i++) col[i] = A_inv[i][0] * c_p[0][j] + A_inv[i][1] * c_p[1][j] + A_inv[i][2] * c_p[2][j] + A_inv[i][3] * c_p[3][j];
        for (int i = 0; i < 4; i++) c_p[i][j] = col[i];
    }
    /* h_p = l^4 I4 + the cubic's values at z_q; (h, h_x) at the ends: ends_p */
    for (int q = 0; q < Q + 4; q++)
        for (int j = 0; j < N1; j++) {
            const double *cm = c.c_maps + q * 4;
            const double cubic = cm[0] * c_p[0][j] + cm[1] * c_p[1][j] + cm[2] * c_p[2][j] + cm[3] * c_p[3][j];
            if (q < Q) h_p[q][j] = l4 * c.I4q[q * N1 + j] + cubic;
            else ends_p[q - Q][j] = (cubic + l4 * c.p_maps[(2 * Q + q - Q) * N1 + j]) * ((q - Q) % 2 ? inv : 1.0);
        }
    /* the flux's response: d(h^3 p_z)/dp = 3 h^2 p_z h_p + h^3 D */
    for (int q = 0; q < Q; q++) {
        const double h2 = h[q] * h[q], a = 3.0 * h2 * p_z[q], b = h2 * h[q];
        for (int j = 0; j < N1; j++) flux_p[q][j] = a * h_p[q][j] + b * c.Dq[q * N1 + j];
    }
    memset(jac_phi_y, 0, sizeof(double) * n * n);
    memset(jac_force_y, 0, sizeof(double) * n * n);
    for (int q = 0; q < Q; q++)  /* l test^T h_p and -(mobility / l) test_z^T flux_p */
        for (int i = 0; i < N1; i++) {
            const double ti = length * c.test[q * N1 + i], tzi = -mobility * inv * c.test_z[q * N1 + i];
            for (int j = 0; j < N1; j++) {
                jac_phi_y[i * n + j] += ti * h_p[q][j];
                jac_force_y[i * n + j] += tzi * flux_p[q][j];
            }
        }
    /* the end rows' pressure columns: e_j - d(-nu/h)/dh dh/dp, the law's slope nu / h^2 */
    for (int j = 0; j < N1; j++) {
        jac_force_y[(N + 1) * n + j] = -nu / (ends[0] * ends[0]) * ends_p[0][j] + (j == 0);
        jac_force_y[(N + 2) * n + j] = -nu / (ends[2] * ends[2]) * ends_p[2][j] + (j == N);
    }
    /* the menisci's columns: one complex-step evaluation each (exact to round-off) */
    const double step = 1e-30;
    for (int col = N + 1; col <= N + 2; col++) {
        cplx yc[MAXN], phi_c[MAXN], force_c[MAXN], frame_c[MAXN][2];
        for (int i = 0; i < n; i++) yc[i] = y[i];
        yc[col] = CMPLX(y[col], step);
        balance_cplx(yc, phi_c, frame_c, force_c, NULL);
        for (int i = 0; i < n; i++) {
            jac_phi_y[i * n + col] = cimag(phi_c[i]) / step;
            jac_force_y[i * n + col] = cimag(force_c[i]) / step;
        }
    }
    sink += jac_phi_y[0];
}

static void jacobian_at_y_n(void) { jacobian(c.y_n); }

/* x[j] -= l y[j] in real arithmetic: C99's complex product checks for infinities (a call to
 * __muldc3 per product at -O2), which LAPACK's Fortran does not. */
static void cmul_sub(cplx *x, cplx l, const cplx *y, int m) {
    const double lr = creal(l), li = cimag(l);
    double *xd = (double *)x;
    const double *yd = (const double *)y;
    for (int j = 0; j < m; j++) {
        const double yr = yd[2 * j], yi = yd[2 * j + 1];
        xd[2 * j] -= lr * yr - li * yi;
        xd[2 * j + 1] -= lr * yi + li * yr;
    }
}

/* In-place LU with partial pivoting, P A = L U (L unit lower), real and complex. */
static void lu_real(double *a, int n, int *piv) {
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++) if (fabs(a[i * n + k]) > fabs(a[p * n + k])) p = i;
        piv[k] = p;
        if (p != k) for (int j = 0; j < n; j++) { double t = a[k * n + j]; a[k * n + j] = a[p * n + j]; a[p * n + j] = t; }
        const double inv = 1.0 / a[k * n + k];
        for (int i = k + 1; i < n; i++) {
            const double l = a[i * n + k] *= inv;
            for (int j = k + 1; j < n; j++) a[i * n + j] -= l * a[k * n + j];
        }
    }
}

static void lu_cplx(cplx *a, int n, int *piv) {
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)  /* LAPACK's pivot measure |Re| + |Im| */
            if (fabs(creal(a[i * n + k])) + fabs(cimag(a[i * n + k])) > fabs(creal(a[p * n + k])) + fabs(cimag(a[p * n + k]))) p = i;
        piv[k] = p;
        if (p != k) for (int j = 0; j < n; j++) { cplx t = a[k * n + j]; a[k * n + j] = a[p * n + j]; a[p * n + j] = t; }
        const cplx inv = 1.0 / a[k * n + k];
        for (int i = k + 1; i < n; i++) {
            const cplx l = a[i * n + k] *= inv;
            cmul_sub(a + i * n + k + 1, l, a + k * n + k + 1, n - k - 1);
        }
    }
}

/* b <- A^-1 b from the LU: the row swaps, then the two triangular solves. */
static void solve_real(const double *a, int n, const int *piv, double *b) {
    for (int k = 0; k < n; k++) if (piv[k] != k) { double t = b[k]; b[k] = b[piv[k]]; b[piv[k]] = t; }
    for (int i = 1; i < n; i++) for (int j = 0; j < i; j++) b[i] -= a[i * n + j] * b[j];
    for (int i = n - 1; i >= 0; i--) {
        for (int j = i + 1; j < n; j++) b[i] -= a[i * n + j] * b[j];
        b[i] /= a[i * n + i];
    }
}

static void solve_cplx(const cplx *a, int n, const int *piv, cplx *b) {
    for (int k = 0; k < n; k++) if (piv[k] != k) { cplx t = b[k]; b[k] = b[piv[k]]; b[piv[k]] = t; }
    for (int j = 0; j < n - 1; j++) {  /* column by column: b[i] -= a[i][j] b[j], i > j */
        const double br = creal(b[j]), bi = cimag(b[j]);
        for (int i = j + 1; i < n; i++) {
            const double ar = creal(a[i * n + j]), ai = cimag(a[i * n + j]);
            b[i] -= CMPLX(ar * br - ai * bi, ar * bi + ai * br);
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        double sr = creal(b[i]), si = cimag(b[i]);
        for (int j = i + 1; j < n; j++) {
            const double ar = creal(a[i * n + j]), ai = cimag(a[i * n + j]), br = creal(b[j]), bi = cimag(b[j]);
            sr -= ar * br - ai * bi;
            si -= ar * bi + ai * br;
        }
        b[i] = CMPLX(sr, si) / a[i * n + i];
    }
}

/* gamma M - h J and lambda M - h J (the eigenvalues of A^-1 split the 3n Newton system). */
static void form_matrices(void) {
    const double h = c.scalars[2], gamma = c.scalars[3];
    const cplx lambda = CMPLX(c.scalars[4], c.scalars[5]);
    for (int i = 0; i < c.n * c.n; i++) {
        real_m[i] = gamma * c.mass[i] - h * c.force_y[i];
        cplx_m[i] = lambda * c.mass[i] - h * c.force_y[i];
    }
}

static void factorise_real(void) { memcpy(lu_r, real_m, sizeof(double) * c.n * c.n); lu_real(lu_r, c.n, piv_r); sink += lu_r[0]; }
static void factorise_cplx(void) { memcpy(lu_c, cplx_m, sizeof(cplx) * c.n * c.n); lu_cplx(lu_c, c.n, piv_c); sink += creal(lu_c[0]); }
static void back_real(void) { for (int i = 0; i < c.n; i++) rhs_r[i] = c.phi_n[i];
    solve_real(lu_r, c.n, piv_r, rhs_r); sink += rhs_r[0]; }
static void back_cplx(void) { for (int i = 0; i < c.n; i++) rhs_c[i] = c.phi_n[i];
    solve_cplx(lu_c, c.n, piv_c, rhs_c); sink += creal(rhs_c[0]); }

/* One Newton iteration's algebra from the stage balances: the collocation residuals
 * A^-1 (Phi(Y) - Phi(y_n)) + G(Y_i) (A^-1 Z)_i - h F(Y_i) (F alone on the algebraic rows),
 * to the eigenbasis of A^-1, the real and the complex solve, and back to the stages' dZ. */
static void newton_algebra(void) {
    const int n = c.n, N = c.N;
    const double h = c.scalars[2];
    double r[K][MAXN], t[K][MAXN], az[K][2];
    for (int k = 0; k < K; k++)  /* (A^-1 Z)_k in the frame's columns x_-, x_+ */
        for (int a = 0; a < 2; a++) {
            az[k][a] = 0.0;
            for (int j = 0; j < K; j++) az[k][a] += c.a_inv[k * 3 + j] * (c.Y[j * n + N + 1 + a] - c.y_n[N + 1 + a]);
        }
    for (int k = 0; k < K; k++)
        for (int i = 0; i < n; i++) {
            double s = 0.0;
            for (int j = 0; j < K; j++) s += c.a_inv[k * 3 + j] * (phis[j][i] - c.phi_n[i]);
            if (i <= N) s += frames[k][i][0] * az[k][0] + frames[k][i][1] * az[k][1];
            r[k][i] = s * c.differential[i] - h * forces[k][i];
        }
    for (int k = 0; k < K; k++)
        for (int i = 0; i < n; i++) t[k][i] = c.to_eigen[k * 3] * r[0][i] + c.to_eigen[k * 3 + 1] * r[1][i] + c.to_eigen[k * 3 + 2] * r[2][i];
    for (int i = 0; i < n; i++) { rhs_r[i] = -t[0][i]; rhs_c[i] = CMPLX(-t[1][i], -t[2][i]); }
    solve_real(lu_r, n, piv_r, rhs_r);
    solve_cplx(lu_c, n, piv_c, rhs_c);
    for (int k = 0; k < K; k++)
        for (int i = 0; i < n; i++)
            dZ[k][i] = c.from_eigen[k * 3] * rhs_r[i] + c.from_eigen[k * 3 + 1] * creal(rhs_c[i]) + c.from_eigen[k * 3 + 2] * cimag(rhs_c[i]);
    sink += dZ[0][0];
}

static void newton_iteration(void) { stage_balances(); newton_algebra(); }

#ifdef HAVE_LAPACK
/* LAPACK's Fortran interface (column-major: the transposed matrix is factorised, and the
 * solves take trans = 'T', which costs the same). */
extern void dgetrf_(const int *, const int *, double *, const int *, int *, int *);
extern void zgetrf_(const int *, const int *, cplx *, const int *, int *, int *);
extern void dgetrs_(const char *, const int *, const int *, const double *, const int *, const int *, double *, const int *, int *, size_t);
extern void zgetrs_(const char *, const int *, const int *, const cplx *, const int *, const int *, cplx *, const int *, int *, size_t);
static double la_r[MAXN * MAXN], la_b[MAXN];
static cplx la_c[MAXN * MAXN], la_bc[MAXN];
static int la_pr[MAXN], la_pc[MAXN];
static void lapack_lu_real(void) { int info; memcpy(la_r, real_m, sizeof(double) * c.n * c.n); dgetrf_(&c.n, &c.n, la_r, &c.n, la_pr, &info); sink += la_r[0]; }
static void lapack_lu_cplx(void) { int info; memcpy(la_c, cplx_m, sizeof(cplx) * c.n * c.n); zgetrf_(&c.n, &c.n, la_c, &c.n, la_pc, &info); sink += creal(la_c[0]); }
static void lapack_back_real(void) { int info, one = 1; for (int i = 0; i < c.n; i++) la_b[i] = c.phi_n[i];
    dgetrs_("T", &c.n, &one, la_r, &c.n, la_pr, la_b, &c.n, &info, 1); sink += la_b[0]; }
static void lapack_back_cplx(void) { int info, one = 1; for (int i = 0; i < c.n; i++) la_bc[i] = c.phi_n[i];
    zgetrs_("T", &c.n, &one, la_c, &c.n, la_pc, la_bc, &c.n, &info, 1); sink += creal(la_bc[0]); }
#endif

static double cpu_seconds(void) {
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int by_value(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median over `rounds` rounds of the CPU time per call of `part`, in microseconds. */
static void time_part(const char *name, void (*part)(void), int rounds, int calls) {
    double per_call[64];
    if (rounds > 64) rounds = 64;
    for (int r = 0; r < rounds; r++) {
        double start = cpu_seconds();
        for (int i = 0; i < calls; i++) part();
        per_call[r] = (cpu_seconds() - start) / calls * 1e6;
    }
    qsort(per_call, (size_t)rounds, sizeof(double), by_value);
    printf("time %s %.4f\n", name, per_call[rounds / 2]);
}

/* max |a - b| / max |scale| over `size` values */
static double relative_to(const double *a, const double *b, const double *scale, int size) {
    double diff = 0.0, largest = 0.0;
    for (int i = 0; i < size; i++) {
        if (fabs(a[i] - b[i]) > diff) diff = fabs(a[i] - b[i]);
        if (fabs(scale[i]) > largest) largest = fabs(scale[i]);
    }
    return diff / largest;
}

static double relative(const double *a, const double *b, int size) { return relative_to(a, b, b, size); }

/* The compiled results against Python's: the balances, and dZ of one Newton iteration. */
static void check(void) {
    const int n = c.n, N1 = c.N + 1;
    double flat[K * MAXN], flat_frame[K * MAXN * 2];
    stage_balances();
    for (int k = 0; k < K; k++) memcpy(flat + k * n, phis[k], sizeof(double) * n);
    printf("check phi %.3e\n", relative(flat, c.py_phi, K * n));
    for (int k = 0; k < K; k++) memcpy(flat + k * n, forces[k], sizeof(double) * n);
    printf("check force %.3e\n", relative(flat, c.py_force, K * n));
    for (int k = 0; k < K; k++) memcpy(flat_frame + k * N1 * 2, frames[k], sizeof(double) * N1 * 2);
    printf("check frame %.3e\n", relative(flat_frame, c.py_frame, K * N1 * 2));
    /* dZ from these balances, relative to the stages' increments Z (the residual is a small
     * difference of masses, so dZ carries the balances' round-off times |Phi| / |dPhi|) */
    double Z[K * MAXN];
    factorise_real();
    factorise_cplx();
    newton_algebra();
    for (int k = 0; k < K; k++)
        for (int i = 0; i < n; i++) Z[k * n + i] = c.Y[k * n + i] - c.y_n[i];
    for (int k = 0; k < K; k++) memcpy(flat + k * n, dZ[k], sizeof(double) * n);
    printf("check dZ/Z %.3e\n", relative_to(flat, c.py_dz, Z, K * n));
    /* the algebra alone, from Python's balances: differs by the solves' condition x eps */
    for (int k = 0; k < K; k++) {
        memcpy(phis[k], c.py_phi + k * n, sizeof(double) * n);
        memcpy(forces[k], c.py_force + k * n, sizeof(double) * n);
        memcpy(frames[k], c.py_frame + k * N1 * 2, sizeof(double) * N1 * 2);
    }
    newton_algebra();
    for (int k = 0; k < K; k++) memcpy(flat + k * n, dZ[k], sizeof(double) * n);
    printf("check dZ %.3e\n", relative(flat, c.py_dz, K * n));
    jacobian(c.y_n);
    printf("check phi_y %.3e\n", relative(jac_phi_y, c.py_phi_y, n * n));
    printf("check force_y %.3e\n", relative(jac_force_y, c.py_force_y, n * n));
#ifdef HAVE_LAPACK
    double mine[MAXN];
    for (int i = 0; i < n; i++) mine[i] = c.phi_n[i];
    lapack_lu_real();
    lapack_back_real();
    solve_real(lu_r, n, piv_r, mine);
    printf("check lapack_solve %.3e\n", relative(mine, la_b, n));
#endif
}

int main(int argc, char **argv) {
    if (argc != 4) { fprintf(stderr, "usage: %s DATA ROUNDS CALLS\n", argv[0]); return 2; }
    read_case(argv[1]);
    const int rounds = atoi(argv[2]), calls = atoi(argv[3]);
    form_matrices();
    check();
    time_part("balances", stage_balances, rounds, calls);
    time_part("lu_real", factorise_real, rounds, calls);
    time_part("lu_complex", factorise_cplx, rounds, calls);
    time_part("solve_real", back_real, rounds, calls);  /* with the copy of the right side */
    time_part("solve_complex", back_cplx, rounds, calls);
    factorise_real();
    factorise_cplx();
    time_part("algebra", newton_algebra, rounds, calls);
    time_part("iteration", newton_iteration, rounds, calls);
    time_part("jacobian", jacobian_at_y_n, rounds, calls);
#ifdef HAVE_LAPACK
    time_part("lapack_lu_real", lapack_lu_real, rounds, calls);
    time_part("lapack_lu_complex", lapack_lu_cplx, rounds, calls);
    time_part("lapack_solve_real", lapack_back_real, rounds, calls);
    time_part("lapack_solve_complex", lapack_back_cplx, rounds, calls);
#endif
    printf("sink %g\n", (double)sink);
    return 0;
}

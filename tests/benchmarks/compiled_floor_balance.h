/* One stage's balances of the spectral-pressure scheme, for compiled_floor_step.c, which
 * includes this twice: with SCALAR double (the stages) and with SCALAR complex (the Jacobian's
 * complex-step columns in x_-, x_+, as balance_jacobian takes them). SOLVE4, SUPPORT and
 * BALANCE name the functions of each kind; MAGNITUDE is the pivot's measure. */

/* x = A^-1 b for the support's 4 x 4 system, Gaussian elimination with partial pivoting. */
static void SOLVE4(SCALAR A[4][4], SCALAR b[4], SCALAR x[4]) {
    for (int k = 0; k < 4; k++) {
        int p = k;
        for (int i = k + 1; i < 4; i++) if (MAGNITUDE(A[i][k]) > MAGNITUDE(A[p][k])) p = i;
        if (p != k) {
            for (int j = 0; j < 4; j++) { SCALAR t = A[k][j]; A[k][j] = A[p][j]; A[p][j] = t; }
            SCALAR t = b[k]; b[k] = b[p]; b[p] = t;
        }
        for (int i = k + 1; i < 4; i++) {
            SCALAR l = A[i][k] / A[k][k];
            for (int j = k + 1; j < 4; j++) A[i][j] -= l * A[k][j];
            b[i] -= l * b[k];
        }
    }
    for (int i = 3; i >= 0; i--) {
        SCALAR s = b[i];
        for (int j = i + 1; j < 4; j++) s -= A[i][j] * x[j];
        x[i] = s / A[i][i];
    }
}

/* The support's conditions transported to the menisci (eq. S16), system c = rhs - l^4 drop
 * (I4 .. I4_zzz)(1): one product of the 32 monomials d^j l^-m (d = -x_-, 1 - x_+) with the
 * rows table (support_rows.py). */
static void SUPPORT(SCALAR xm, SCALAR xp, SCALAR A[4][4], SCALAR drop[4][4]) {
    const SCALAR inv = 1.0 / (xp - xm);
    SCALAR mono[32], out[32];
    for (int e = 0; e < 2; e++) {
        SCALAR d = e == 0 ? -xm : 1.0 - xp, dj = 1.0;
        for (int j = 0; j < 4; j++, dj *= d) {
            SCALAR im = 1.0;
            for (int m = 0; m < 4; m++, im *= inv) mono[e * 16 + j * 4 + m] = dj * im;
        }
    }
    for (int o = 0; o < 32; o++) {
        SCALAR s = 0.0;
        for (int i = 0; i < 32; i++) s += mono[i] * c.table[i * 32 + o];
        out[o] = s;
    }
    memcpy(A, out, 16 * sizeof(SCALAR));
    memcpy(drop, out + 16, 16 * sizeof(SCALAR));
}

/* One stage's (Phi, G's columns x_-, x_+, F) at the state y = (p_0 .. p_N, x_-, x_+); if
 * `strip` is not NULL, also h and p_z at the quadrature points and (h, h_x) at x_-, x_+. */
static void BALANCE(const SCALAR *y, SCALAR *phi, SCALAR (*frame)[2], SCALAR *force, SCALAR *strip) {
    const int N = c.N, N1 = N + 1, Q = c.Q, M = 2 * Q + 6;
    const SCALAR xm = y[N + 1], xp = y[N + 2], length = xp - xm, inv = 1.0 / length;
    const SCALAR l4 = length * length * length * length;
    const double mobility = c.scalars[0], nu = c.scalars[1];
    SCALAR A[4][4], drop[4][4], rhs[4], cubic[4], ends[4];
    SUPPORT(xm, xp, A, drop);
    /* p -> I4[p], p_z at the quadrature points, then (0, 0, I4, I4_z, I4_zz, I4_zzz) at z = 1 */
    SCALAR mapped[2 * MAXQ + 6];
    for (int r = 0; r < M; r++) {
        SCALAR s = 0.0;
        for (int j = 0; j < N1; j++) s += c.p_maps[r * N1 + j] * y[j];
        mapped[r] = s;
    }
    /* the cubic c0 + c1 z + c2 z^2 + c3 z^3 of the deflection on the drop */
    for (int i = 0; i < 4; i++) {
        SCALAR s = 0.0;
        for (int k = 0; k < 4; k++) s += drop[i][k] * mapped[2 * Q + 2 + k];
        rhs[i] = c.support_rhs[i] - l4 * s;
    }
    SOLVE4(A, rhs, cubic);
    /* h = h0 + l^4 I4[p] + the cubic at z_q (parallel walls: h0 constant) */
    SCALAR h[MAXQ];
    for (int q = 0; q < Q; q++) {
        SCALAR s = l4 * mapped[q];
        for (int k = 0; k < 4; k++) s += c.powers[q * 4 + k] * cubic[k];
        h[q] = s + c.h0_ends[0];
    }
    /* (h, h_x) at x_- and at x_+ */
    for (int i = 0; i < 4; i++) {
        SCALAR s = 0.0;
        for (int k = 0; k < 4; k++) s += c.cubic_ends[i * 4 + k] * cubic[k];
        ends[i] = s;
    }
    ends[2] += l4 * mapped[2 * Q + 2];
    ends[3] += l4 * mapped[2 * Q + 3];
    ends[1] *= inv;
    ends[3] *= inv;
    for (int i = 0; i < 4; i++) ends[i] += c.h0_ends[i];
    /* the tested masses l int L_j h dz and the frame weights int (1 - z) L_j' h, int z L_j' h
     * (the Galerkin mass balance, eq. S26), and the tested flux: -q = h^3 p_z / (3 |nu| l)
     * (eq. S13) against L_j' */
    SCALAR tested[3 * MAXN];
    for (int r = 0; r < 3 * N1; r++) tested[r] = 0.0;
    for (int j = 0; j < N1; j++) force[j] = 0.0;
    for (int q = 0; q < Q; q++) {
        const SCALAR hq = h[q], flux = mobility * inv * hq * hq * hq * mapped[Q + q];
        const double *tests = c.h_tests + q * 3 * N1, *tz = c.test_z + q * N1;
        for (int r = 0; r < 3 * N1; r++) tested[r] += hq * tests[r];
        for (int j = 0; j < N1; j++) force[j] -= flux * tz[j];
    }
    for (int j = 0; j < N1; j++) {
        phi[j] = length * tested[j];
        frame[j][0] = tested[N1 + j];
        frame[j][1] = tested[2 * N1 + j];
    }
    /* the end rows: p_end minus the wetting law's pressure -nu / h (eq. S17), algebraic */
    phi[N + 1] = phi[N + 2] = 0.0;
    force[N + 1] = y[0] + nu / ends[0];
    force[N + 2] = y[N] + nu / ends[2];
    if (strip) {
        memcpy(strip, h, Q * sizeof(SCALAR));
        memcpy(strip + Q, mapped + Q, Q * sizeof(SCALAR));
        memcpy(strip + 2 * Q, ends, 4 * sizeof(SCALAR));
    }
}

#define _POSIX_C_SOURCE 199309L
/* An experiment for issue 23's sweep goal: planetary4's right-hand side written by hand with the
 * planet family as loops over its 4 members (the same expressions per member, coefficients indexed
 * by the planet, the members' states contiguous), against the generated flat one. Checks that both
 * agree (to round-off: the association differs) on 1000 random states, then times both. The
 * constants' indices are the generated file's of 2026-12-17: if a regenerate renumbers them, the
 * check's difference shows it. Run by benchmarks/family_rhs/run.py; the planetary sets' emission
 * as family loops is the work this measures the gain of (docs/performance.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "planetary4.c"  /* generated/planetary4, on the include path */

#define NP 4
typedef struct {
    double ry[NP], rx[NP], sx[NP], sy[NP], rxF[NP], ryF[NP], sxF[NP], syF[NP];
    double a[NP], b[NP], cc[NP], d[NP], e[NP], f[NP]; /* c12.., c16.., c3.., c7.., c22.., c27.. */
} fam;

static void family(const double *c, fam *F) {
    const int ry[] = {37, 48, 52, 56}, rx[] = {40, 49, 53, 57}, sx[] = {69, 80, 84, 88}, sy[] = {70, 81, 85, 89};
    const int rxF[] = {45, 50, 54, 58}, ryF[] = {46, 51, 55, 59}, sxF[] = {78, 82, 86, 90}, syF[] = {79, 83, 87, 91};
    for (int n = 0; n < NP; ++n) {
        F->ry[n] = c[ry[n]]; F->rx[n] = c[rx[n]]; F->sx[n] = c[sx[n]]; F->sy[n] = c[sy[n]];
        F->rxF[n] = c[rxF[n]]; F->ryF[n] = c[ryF[n]]; F->sxF[n] = c[sxF[n]]; F->syF[n] = c[syF[n]];
        F->a[n] = c[12 + n]; F->b[n] = c[16 + n]; F->cc[n] = c[3 + n]; F->d[n] = c[7 + n];
        F->e[n] = c[22 + n]; F->f[n] = c[27 + n];
    }
}

static inline double dz(double d, double B) { return d > B ? d - B : (d < -B ? d + B : 0.0); }

static void rhs_fam(const double *restrict X, const double *restrict u, const double *restrict c, const fam *restrict F, double *restrict dX)
{
    const double x_c = X[0], y_c = X[1], u_c = X[2], x_r = X[3], y_r = X[4], u_r = X[5], x_s = X[6], y_s = X[7], u_s = X[8];
    const double *zeta = X + 9, *eta = X + 13, *up = X + 17;
    const double x_c_dot = X[21], y_c_dot = X[22], u_c_dot = X[23], x_r_dot = X[24], y_r_dot = X[25], u_r_dot = X[26];
    const double x_s_dot = X[27], y_s_dot = X[28], u_s_dot = X[29];
    const double *zeta_dot = X + 30, *eta_dot = X + 34, *up_dot = X + 38;
    double Fr[NP], Fs[NP], vr[NP], kr[NP], G[NP];
    for (int i = 0; i < 21; ++i) dX[i] = X[21 + i];
#pragma GCC ivdep
    for (int n = 0; n < NP; ++n) {
        const double dr = ((F->ry[n] * y_r + c[38] * zeta[n]) + (c[39] * eta[n] + F->rx[n] * x_r)) + (u_r - up[n]);
        const double v = ((F->ry[n] * y_r_dot + c[38] * zeta_dot[n]) + (c[39] * eta_dot[n] + F->rx[n] * x_r_dot)) + (u_r_dot - up_dot[n]);
        const double k = u[4 + n] * dz(dr, c[43]);
        vr[n] = v; kr[n] = k; Fr[n] = c[41] * v + k;
        const double ds = ((F->sx[n] * x_s + F->sy[n] * y_s) + (c[71] * eta[n] + c[72] * zeta[n])) + (up[n] + u_s);
        const double w = ((F->sx[n] * x_s_dot + F->sy[n] * y_s_dot) + (c[71] * eta_dot[n] + c[72] * zeta_dot[n])) + (up_dot[n] + u_s_dot);
        const double ks = u[n] * dz(ds, c[75]);
        Fs[n] = c[73] * w + ks; G[n] = c[94] * w - ks;
    }
    double s21 = 0, s22 = 0, s23 = 0, s24 = 0, s25 = 0, s26 = 0, s27 = 0, s28 = 0, s29 = 0;
    for (int n = 0; n < NP; ++n) {
        s21 += (F->a[n] * zeta_dot[n] + F->b[n] * eta_dot[n]) + (F->cc[n] * zeta[n] + F->d[n] * eta[n]);
        s22 += (F->a[n] * eta_dot[n] + F->e[n] * zeta[n]) + (F->f[n] * zeta_dot[n] + F->cc[n] * eta[n]);
        s23 += c[31] * eta[n] + c[34] * eta_dot[n];
        s24 += F->rxF[n] * Fr[n]; s25 += F->ryF[n] * Fr[n];
        s26 += c[64] * vr[n] - kr[n];
        s27 += F->sxF[n] * Fs[n]; s28 += F->syF[n] * Fs[n]; s29 += G[n];
    }
    dX[21] = c[20] * (((c[0] * u_c + c[11] * u_c_dot) + (c[1] * x_c + c[2] * x_c_dot)) + s21);
    dX[22] = c[20] * (((c[1] * y_c + c[2] * y_c_dot) + (c[21] * u_c + c[26] * u_c_dot)) + s22);
    dX[23] = c[36] * (((c[0] * x_c + c[11] * x_c_dot) + (c[21] * y_c + c[26] * y_c_dot)) + ((c[32] * u_c + c[33] * u_c_dot) + c[35]) + s23);
    dX[24] = c[62] * ((c[60] * x_r + c[61] * x_r_dot) + s24);
    dX[25] = c[62] * ((c[60] * y_r + c[61] * y_r_dot) + s25);
    dX[26] = c[66] * ((c[63] * u_r_dot + c[65] * u_r) + s26);
    dX[27] = c[92] * ((c[67] * x_s + c[68] * x_s_dot) + s27);
    dX[28] = c[92] * ((c[67] * y_s + c[68] * y_s_dot) + s28);
    dX[29] = c[97] * ((c[93] * u_s_dot + (c[95] * u_s + c[96])) + s29);
    const double cse42 = c[31] * u_c + c[34] * u_c_dot;
    for (int n = 0; n < NP; ++n) {
        dX[30 + n] = c[100] * (((F->a[n] * x_c_dot + F->e[n] * y_c) + (F->f[n] * y_c_dot + F->cc[n] * x_c)) + (c[98] * zeta[n] + c[99] * zeta_dot[n]) + (c[47] * Fr[n] + c[77] * Fs[n]));
        dX[34 + n] = c[100] * (((F->a[n] * y_c_dot + F->b[n] * x_c_dot) + (F->cc[n] * y_c + F->d[n] * x_c)) + (c[98] * eta[n] + c[99] * eta_dot[n]) + (c[44] * Fr[n] + c[76] * Fs[n]) + cse42);
        dX[38 + n] = c[102] * (c[101] * up_dot[n] + G[n] + Fr[n]);
    }
}

static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }

int main(int argc, char **argv) {
    double p[41], c[PLANETARY4_N_CONSTANTS], u[8], X[42], d1[42], d2[42];
    if (argc < 2) return 2;
    FILE *f = fopen(argv[1], "r");
    if (!f) return 2;
    for (int i = 0; i < 41; ++i) if (fscanf(f, "%lf", &p[i]) != 1) return 1;
    fclose(f);
    planetary4_constants(p, c);
    fam F; family(c, &F);
    srand(1);
    double worst = 0;
    for (int t = 0; t < 1000; ++t) {
        for (int i = 0; i < 8; ++i) u[i] = 5e8 * (0.9 + 0.2 * rand() / (double)RAND_MAX);
        for (int i = 0; i < 42; ++i) X[i] = (i < 21 ? 1e-5 : 1e-2) * (2.0 * rand() / RAND_MAX - 1);
        planetary4_rhs_c(X, u, c, d1); rhs_fam(X, u, c, &F, d2);
        double scale = 0, diff = 0;
        for (int i = 0; i < 42; ++i) { scale = fmax(scale, fabs(d1[i])); diff = fmax(diff, fabs(d1[i] - d2[i])); }
        worst = fmax(worst, diff / scale);
    }
    printf("largest difference / largest entry: %.2e\n", worst);
    const long R = 2000000;
    for (int rep = 0; rep < 3; ++rep) {
        double t0 = now();
        for (long r = 0; r < R; ++r) { planetary4_rhs_c(X, u, c, d1); X[r % 42] += 1e-20 * d1[(r + 7) % 42]; }
        double t1 = now();
        for (long r = 0; r < R; ++r) { rhs_fam(X, u, c, &F, d2); X[r % 42] += 1e-20 * d2[(r + 7) % 42]; }
        double t2 = now();
        printf("generated rhs %.1f ns, family loops %.1f ns: %.2fx\n", (t1 - t0) / R * 1e9, (t2 - t1) / R * 1e9, (t1 - t0) / (t2 - t1));
    }
    return 0;
}

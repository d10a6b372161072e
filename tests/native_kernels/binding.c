/* binding.c: a test-only C API over the native kernels (fmus/native/), for tests/test_native_kernels.py.
 *
 * Each k_* function takes flat arrays and file paths (the formats the FMUs read), so that ctypes can call
 * the kernels without knowing their structs, and the tests can compare them with their Python twins in
 * python/coulombfmu/physics/ on random inputs. Nothing here computes physics itself: every line builds a
 * kernel's input or copies its output.
 */
#include "numerics/numerics.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "physics/afm.h"
#include "physics/airless_body.h"
#include "physics/body_gravity.h"
#include "physics/body_models.h"
#include "physics/charging.h"
#include "physics/cw.h"
#include "numerics/dop853.h"
#include "control/eglider.h"
#include "physics/field_force.h"
#include "physics/field_grid.h"
#include "physics/interaction.h"
#include "io/json.h"
#include "physics/kepler.h"
#include "runtime/model.h"
#include "physics/msm.h"
#include "physics/periodic_orbits.h"
#include "physics/plasma.h"
#include "io/pyformat.h"
#include "numerics/radau.h"
#include "physics/relative_motion.h"
#include "physics/rigid_body.h"
#include "numerics/rotations.h"
#include "physics/spherical_harmonics.h"

#define API __attribute__((visibility("default")))
#define MAX_N 8

/* body_gravity.c's model setup needs the glue's helpers; the binding never calls it */
Status model_fail(Instance *inst, const char *fmt, ...) { (void)inst; (void)fmt; return STATUS_ERROR; }
void *model_alloc(Instance *inst, size_t count, size_t size) { (void)inst; return calloc(count, size); }
int variable_reference(const char *name) { (void)name; return -1; }
void model_event(Instance *inst, const char *fmt, ...) { (void)inst; (void)fmt; }

static void to_matrix(const double *flat, double M[3][3]) {
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) M[i][j] = flat[3 * i + j];
}

static void from_matrix(const double M[3][3], double *flat) {
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) flat[3 * i + j] = M[i][j];
}

/* -- orbits -------------------------------------------------------------------------------------------- */

API void k_kepler(double M, double e, double out[3]) {
    out[0] = kepler_eccentric_anomaly(M, e);
    out[1] = kepler_true_anomaly(M, e);
    out[2] = kepler_mean_from_true(out[1], e);
}

API void k_cw(double n, double t, double *Phi, double *Gamma) {
    double P[6][6], G[6][3];
    cw_stm(n, t, P);
    cw_forced_response(n, t, G);
    memcpy(Phi, P, sizeof P);
    memcpy(Gamma, G, sizeof G);
}

API void k_rotating_frame_acceleration(const double r[3], const double v[3], double d, double w, double w_dot,
                                       double mu, const double accel[3], double out[3]) {
    rotating_frame_acceleration(r, v, d, w, w_dot, mu, accel, out);
}

API void k_hill_inertial(const double r[3], const double v[3], double theta, double omega, double out[12]) {
    hill_to_inertial(r, v, theta, omega, out, out + 3);
    inertial_to_hill(r, v, theta, omega, out + 6, out + 9);
}

API void k_chief(double mu, double n, double e, double M0, double t, double out[10]) {
    ChiefOrbit c;
    chief_init(&c, mu, n, e, M0);
    chief_anomaly_rates(&c, t, &out[0], &out[1], &out[2], &out[3]);
    chief_state_from_anomaly(&c, out[0], out[1], out[2], &out[4], &out[7]);
}

/* -- rigid body ------------------------------------------------------------------------------------------ */

typedef struct {
    double J[3][3], J_inv[3][3], L[3];
} AttitudeCtx;

static void attitude_f(double t, const double *y, double *dy, void *ctx) {
    const AttitudeCtx *a = ctx;
    (void)t;
    attitude_rhs(y, a->J, a->J_inv, a->L, dy);
}

/* y (7: q, omega) after `calls` communication steps of t_end / calls, the step size carried between them;
 * stats: accepted steps, evaluations, the next proposed step */
API int k_attitude_dop853(const double J[9], const double L[3], double y[7], double t_end, int calls, double rtol,
                          double atol, double stats[3]) {
    AttitudeCtx a;
    to_matrix(J, a.J);
    inverse_3x3(a.J, a.J_inv);
    memcpy(a.L, L, sizeof a.L);
    double atols[7];
    for (int i = 0; i < 7; i++) atols[i] = atol;
    Dop853 I;
    dop853_init(&I, 7, rtol, atols);
    char why[256];
    double h = t_end / calls;
    for (int k = 0; k < calls; k++)
        if (dop853_integrate(&I, attitude_f, &a, k * h, y, (k + 1) * h, why, sizeof why) != 0) return -1;
    stats[0] = (double)I.steps;
    stats[1] = (double)I.evaluations;
    stats[2] = I.h;
    return 0;
}

API void k_attitude_rhs(const double y[7], const double J[9], const double L[3], double dy[7]) {
    double Jm[3][3], Ji[3][3];
    to_matrix(J, Jm);
    inverse_3x3(Jm, Ji);
    attitude_rhs(y, Jm, Ji, L, dy);
}

API void k_gravity_gradient(const double R[3], double mu, const double J[9], double G[9], double T[3]) {
    double Jm[3][3], Gm[3][3];
    to_matrix(J, Jm);
    gravity_gradient_tensor(R, mu, Gm);
    gravity_gradient_torque(Gm, Jm, T);
    from_matrix(Gm, G);
}

API double k_inverse3(const double A[9], double out[9]) {
    double Am[3][3], Om[3][3];
    to_matrix(A, Am);
    double det = inverse_3x3(Am, Om);
    from_matrix(Om, out);
    return det;
}

API void k_dcm(const double q[4], double C[9]) {
    double Cm[3][3];
    dcm_from_quaternion(q, Cm);
    from_matrix(Cm, C);
}

/* -- electrostatics ----------------------------------------------------------------------------------- */

static int load_bodies(int n, const char **paths, BodyModel *bodies, char *why, size_t size) {
    memset(bodies, 0, sizeof(BodyModel) * (size_t)n);
    for (int b = 0; b < n; b++)
        if (load_body_model(NULL, paths[b], &bodies[b], why, size) != 0) return -1;
    return 0;
}

static void free_bodies(int n, BodyModel *bodies) {
    for (int b = 0; b < n; b++) body_model_free(&bodies[b]);
}

API int k_point_charges(int n, const double *C_S, int mutual, const double *r, const double *V, double debye,
                        int law, double *F, double *Q, char *why, size_t size) {
    return point_charges_evaluate(C_S, n, mutual, r, V, debye, law, (double (*)[3])F, Q, why, size);
}

API int k_msm(int n, const char **paths, const double *r, const double *C_BW, const double *V, double lam, int law,
              int solver, double *F, double *L, double *Q, double *dipole, char *why, size_t size) {
    BodyModel bodies[MAX_N];
    Msm m;
    memset(&m, 0, sizeof m);
    int rc = load_bodies(n, paths, bodies, why, size);
    if (rc == 0) rc = msm_setup(&m, bodies, n, solver != MSM_FIRST_ORDER, why, size);
    if (rc == 0)
        rc = msm_evaluate(&m, r, (const double (*)[3][3])C_BW, V, lam, law, solver, (double (*)[3])F,
                          (double (*)[3])L, Q, (double (*)[3])dipole, why, size);
    msm_free(&m);
    free_bodies(n, bodies);
    return rc;
}

API int k_afm(int n, const char **paths, const double *r, const double *C_BW, const double *V, int order, double *F,
              double *L, double *Q, double *dipole, double *C_S, char *why, size_t size) {
    BodyModel bodies[MAX_N];
    Susceptibilities sus[MAX_N];
    int rc = load_bodies(n, paths, bodies, why, size);
    for (int b = 0; rc == 0 && b < n; b++) {
        rc = afm_susceptibilities(&bodies[b], &sus[b], why, size);
        C_S[b] = sus[b].C_S;
    }
    if (rc == 0)
        afm_evaluate(sus, n, r, (const double (*)[3][3])C_BW, V, order, (double (*)[3])F, (double (*)[3])L, Q,
                     (double (*)[3])dipole);
    free_bodies(n, bodies);
    return rc;
}

/* -- plasma and charging -------------------------------------------------------------------------------- */

/* collector: model, radius, cuboid a b c, wire radius, wire length, flow factor */
static Collector collector_of(const double c[8]) {
    Collector col = {(int)c[0], c[1], {c[2], c[3], c[4]}, c[5], c[6], c[7]};
    return col;
}

/* out: the current, and the Debye length of the environment */
API int k_plasma_current(const char *environment, const double col[8], double V, int sunlit, double debye,
                         double out[2], char *why, size_t size) {
    Environment env;
    if (load_environment(NULL, environment, 1.0, &env, why, size) != 0) return -1;
    Collector c = collector_of(col);
    out[1] = debye_length(&env);
    out[0] = plasma_current(V, &env, &c, sunlit, debye > 0 ? debye : out[1]);
    return 0;
}

/* emitter: I_max, P_max, ion mass, response time; out: V, I_plasma, I_beam, saturated */
API int k_propagate_potential(const char *environment, const double col[8], double C, const double emitter[4],
                              int mode, double command, int sunlit, double debye, double V0, double h, double out[4],
                              char *why, size_t size) {
    Environment env;
    if (load_environment(NULL, environment, 1.0, &env, why, size) != 0) return -1;
    Collector c = collector_of(col);
    Emitter em = {emitter[0], emitter[1], emitter[2], emitter[3]};
    ChargingStep s;
    if (propagate_potential(V0, h, 0, &env, &c, C, &em, mode, command, sunlit, debye, &s, why, size) != 0) return -1;
    out[0] = s.V;
    out[1] = s.I_plasma;
    out[2] = s.I_beam;
    out[3] = s.saturated;
    return 0;
}

/* -- airless body ---------------------------------------------------------------------------------------- */

API int k_sh_gravity(const char *path, double mu, int degree, const double r[3], double g[3], double G[9], char *why,
                     size_t size) {
    GravityField *f = malloc(sizeof *f);
    if (!f) return -1;
    int rc = sh_load_field(NULL, path, mu, degree, f, why, size);
    if (rc == 0) {
        double Gm[3][3];
        sh_gravity(f, r, g, Gm);
        from_matrix(Gm, G);
        sh_release(f);
    }
    free(f);
    return rc;
}

API int k_rotating_body_gravity(const char *path, double mu, int degree, double rate, const double axis[3],
                                double angle0, double t, double nu, const double r[3], double g[3], double G[9],
                                char *why, size_t size) {
    RotatingBodyGravity *b = malloc(sizeof *b);
    if (!b) return -1;
    int rc = sh_load_field(NULL, path, mu, degree, &b->field, why, size);
    if (rc == 0) {
        b->rate = rate;
        memcpy(b->axis, axis, sizeof b->axis);
        b->angle0 = angle0;
        double Gm[3][3];
        rotating_body_gravity(b, t, nu, r, g, Gm);
        from_matrix(Gm, G);
        sh_release(&b->field);
    }
    free(b);
    return rc;
}

/* phi, E, G_e in RIC from a grid file */
API int k_sheath_field(const char *path, double decay, const double r[3], double out[13], char *why, size_t size) {
    FieldGrid g;
    memset(&g, 0, sizeof g);
    if (field_grid_load(NULL, path, decay, &g, why, size) != 0) return -1;
    double Gm[3][3];
    sheath_field(&g, r, &out[0], &out[1], Gm);
    from_matrix(Gm, &out[4]);
    field_grid_free(&g);
    return 0;
}

API void k_yukawa(const double r[3], double phi_s, double R, double lam, double out[13]) {
    double Gm[3][3];
    yukawa_sheath(r, phi_s, R, lam, &out[0], &out[1], Gm);
    from_matrix(Gm, &out[4]);
}

API void k_point_mass(const double r[3], double mu, double out[12]) {
    double Gm[3][3];
    point_mass_gravity(r, mu, out, Gm);
    from_matrix(Gm, &out[3]);
}

API int k_sunlit(const double r[3], double radius) { return sunlit_ric(r, radius); }

API double k_shadow_indicator(const double r[3], double radius) { return shadow_indicator(r, radius); }

API int k_next_eclipse(double t, double start, double duration, double period, double *next) {
    return next_eclipse_boundary(t, start, duration, period, next);
}

API void k_cw_rhs(double n, const double X[6], const double a[3], double dX[6]) { cw_rhs(n, X, a, dX); }

API void k_heliocentric(double a, double e, double M0, double mu_sun, double t, double out[4]) {
    HeliocentricOrbit o = {a, e, M0, mu_sun};
    heliocentric_state(&o, t, &out[0], &out[1], &out[2], &out[3]);
}

API void k_body_fixed_dcm(double t, double nu, double rate, const double axis[3], double angle0, double C[9]) {
    double Cm[3][3];
    body_fixed_dcm(t, nu, rate, axis, angle0, Cm);
    from_matrix(Cm, C);
}

/* -- field force ----------------------------------------------------------------------------------------- */

/* method 1 from the charges (n: positions 3n in B, charges) in E, G_e at the CM; out: F (W), L (B), Q, S_q */
API void k_moments_force_torque(int n, const double *positions, const double *charges, const double E[3],
                                const double G[9], const double C_BW[9], double out[10]) {
    ChargeMoments m;
    double Gm[3][3], Cm[3][3];
    charge_moments(positions, charges, n, &m);
    to_matrix(G, Gm);
    to_matrix(C_BW, Cm);
    moments_force_torque(&m, E, Gm, Cm, out, out + 3);
    out[6] = m.Q;
    memcpy(out + 7, m.q, sizeof m.q);
}

static void grid_field(const double p[3], double E[3], void *ctx) { sheath_E(ctx, p, E); }

/* method 2 in the field of a grid file (RIC) */
API int k_parts_force_torque(int n, const double *positions, const double *charges, const double r[3],
                             const double C_BW[9], const char *grid, double decay, double out[6], char *why,
                             size_t size) {
    FieldGrid g;
    memset(&g, 0, sizeof g);
    if (field_grid_load(NULL, grid, decay, &g, why, size) != 0) return -1;
    double Cm[3][3];
    to_matrix(C_BW, Cm);
    parts_force_torque(positions, charges, n, r, Cm, grid_field, &g, out, out + 3);
    field_grid_free(&g);
    return 0;
}

API void k_eglider_electrodes(double Q, double q1, double q2, double arm, double positions[12], double charges[4]) {
    eglider_electrodes(Q, q1, q2, arm, positions, charges);
}

/* -- control laws -------------------------------------------------------------------------------------------- */

/* params: mass, inertia, arm, Q0, target 3, kp 3, ki 3, kd 3, integral_limit, Q_max, q_max, deadband (20);
 * out: accelerations 3, Q, q1, q2, saturated */
API int k_eglider(const double err[3], const double err_dot[3], const double integral[3], const double s[2],
                  double theta, const double E[2], const double G[4], const double params[20], double out[7]) {
    EGliderParams p;
    p.mass = params[0];
    p.inertia = params[1];
    p.arm = params[2];
    p.Q0 = params[3];
    for (int i = 0; i < 3; i++) {
        p.target[i] = params[4 + i];
        p.kp[i] = params[7 + i];
        p.ki[i] = params[10 + i];
        p.kd[i] = params[13 + i];
    }
    p.integral_limit = params[16];
    p.Q_max = params[17];
    p.q_max = params[18];
    p.deadband = params[19];
    eglider_accelerations(err, err_dot, integral, &p, out);
    const double Gm[2][2] = {{G[0], G[1]}, {G[2], G[3]}};
    int sat;
    if (eglider_charges(out, s, theta, E, Gm, &p, &out[3], &out[4], &out[5], &sat) != 0) return -1;
    out[6] = sat;
    return 0;
}

/* out: V1, V2, Q12, saturated */
API void k_tether_potentials(const double r1[3], const double v1[3], const double r2[3], const double v2[3],
                             const double p[10], double out[4]) {
    int sat;
    tether_potentials(r1, v1, r2, v2, p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], &out[0], &out[1],
                      &out[2], &sat);
    out[3] = sat;
}

API void k_split_charge_product(double Q12, double radius1, double radius2, double V_max, double out[3]) {
    int sat;
    split_charge_product(Q12, radius1, radius2, V_max, &out[0], &out[1], &sat);
    out[2] = sat;
}

/* -- text ---------------------------------------------------------------------------------------------------- */

API void k_repr(double x, char *buf, size_t size) { py_repr_double(x, buf, size); }

API void k_fmt_g(double x, int precision, char *buf) { fmt_g(buf, x, precision); }

API double k_parse_double(const char *text, int *consumed) {
    char *end;
    double x = parse_double(text, &end);
    *consumed = (int)(end - text);
    return x;
}

/* 0 and the text of the first error, as Python's json module words it */
API int k_json_error(const char *text, char *why, size_t size) {
    JsonValue *v = json_parse(text, why, size);
    if (v) {
        json_free(v);
        return 1;
    }
    return 0;
}

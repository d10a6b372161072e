/* charging.c: see charging.h; the same operations in the same order as physics/charging.py. */
#include "numerics/numerics.h"

#include "physics/charging.h"
#include "io/pyformat.h"
#include "numerics/radau.h"

#define EXPONENTIAL_PATH_SAMPLES 24
#define SHORT_PATH_V 100.0

double beam_limit(double V, const Emitter *em) { return V == 0 ? em->I_max : fmin(em->I_max, em->P_max / fabs(V)); }

double limit_beam(double I_wanted, double V, const Emitter *em, int *clipped) {
    double lim = beam_limit(V, em);
    double I = I_wanted < -lim ? -lim : I_wanted;     /* max(I_wanted, -lim) */
    I = I > lim ? lim : I;                            /* min(.., lim) */
    *clipped = I != I_wanted;
    return I;
}

double potential_control_beam(double V_cmd, double V, double Ip, double C, const Emitter *em, int *clipped) {
    return limit_beam(-Ip + C * (V_cmd - V) / em->response_time, V, em, clipped);
}

double charging_rhs(double V, const Environment *env, const Collector *col, double C, const Emitter *em, int mode,
                    double command, int sunlit, double debye, double *I_beam, int *saturated) {
    double Ip = plasma_current(V, env, col, sunlit, debye), Ib = 0.0;
    int sat = 0;
    if (mode == CHARGING_CURRENT) Ib = limit_beam(command, V, em, &sat);
    else if (mode == CHARGING_POTENTIAL) Ib = potential_control_beam(command, V, Ip, C, em, &sat);
    if (I_beam) *I_beam = Ib;
    if (saturated) *saturated = sat;
    return (Ip + Ib) / C;
}

/* the exact step of the unsaturated potential loop: 1 with (V, I_plasma) at its end, 0 if the emitter
 * would saturate on the way (checked at 1, 3 or 24 points of the path, the end first) */
static int exponential_step(double V0, double h, const Environment *env, const Collector *col, double C,
                            const Emitter *em, double V_cmd, int sunlit, double debye, double *V_out, double *Ip_out) {
    double decay = exp(-h / em->response_time);
    double V_end = V_cmd + (V0 - V_cmd) * decay;
    double span = fabs(V_end - V0);
    int n = span <= 1e-12 * fmax(1.0, fabs(V0)) ? 1 : (span <= SHORT_PATH_V ? 3 : EXPONENTIAL_PATH_SAMPLES);
    for (int i = 0; i < n; i++) {
        double s = n == 1 ? 1.0 : (i < n - 1 ? 1.0 + i * (-1.0 / (n - 1)) : 0.0);  /* np.linspace(1, 0, n) */
        double V = s == 1.0 ? V_end : V0 + s * (V_end - V0);
        double Ip = plasma_current(V, env, col, sunlit, debye);
        double wanted = -Ip + C * (V_cmd - V) / em->response_time;
        if (fabs(wanted) > beam_limit(V, em) * (1.0 - 1e-9)) return 0;
        if (i == 0) *Ip_out = Ip;
    }
    *V_out = V_end;
    return 1;
}

typedef struct {
    const Environment *env;
    const Collector *col;
    const Emitter *em;
    double C, command, debye;
    int mode, sunlit;
} ChargingArgs;

static double charging_derivative(double V, void *ctx) {
    const ChargingArgs *a = ctx;
    return charging_rhs(V, a->env, a->col, a->C, a->em, a->mode, a->command, a->sunlit, a->debye, NULL, NULL);
}

#define EDGE CHARGING_EDGE

typedef struct {
    ScalarRhs f;
    void *ctx;
    double side;
} OneSide;

static double on_side(double v, void *ctx) {
    const OneSide *s = ctx;
    return s->f(v * s->side > 0 ? v : s->side * EDGE, s->ctx);
}

/* V(h) of V' = f(V), f jumping at V = 0, by Radau: the twin of charging.py across_zero (its docstring) */
static int across_zero(Radau5Scalar *R, ScalarRhs f, void *ctx, double *V_io, double h, char *why, size_t why_size) {
    double V0 = *V_io, side = V0 > 0 ? 1.0 : V0 < 0 ? -1.0 : 0.0;
    if (side == 0.0) {
        if (f(EDGE, ctx) > 0) side = 1.0;
        else if (f(-EDGE, ctx) < 0) side = -1.0;
        else {
            *V_io = 0.0;                                 /* both sides push toward 0: it stays */
            return 0;
        }
    }
    OneSide s = {f, ctx, side};
    double V = V0;
    if (radau_integrate(R, on_side, &s, &V, h, why, why_size) != 0) return -1;
    if (V * side >= 0) {
        *V_io = V;
        return 0;
    }
    double past = V / f(side * EDGE, ctx);             /* time past 0 at the edge's constant rate */
    double other = -side;
    if (f(other * EDGE, ctx) * other > 0) {
        OneSide o = {f, ctx, other};
        double W = 0.0;
        if (radau_integrate(R, on_side, &o, &W, past < h ? past : h, why, why_size) != 0) return -1;
        *V_io = W;
        return 0;
    }
    *V_io = 0.0;
    return 0;
}

int propagate_potential(double V0, double h, long max_steps, const Environment *env, const Collector *col, double C,
                        const Emitter *em, int mode, double command, int sunlit, double debye, ChargingStep *out,
                        char *why, size_t why_size) {
    if (mode == CHARGING_POTENTIAL) {
        double V, Ip;
        if (exponential_step(V0, h, env, col, C, em, command, sunlit, debye, &V, &Ip)) {
            out->V = V;
            out->I_plasma = Ip;
            out->I_beam = potential_control_beam(command, V, Ip, C, em, &out->saturated);
            return 0;
        }
    }
    ChargingArgs a = {env, col, em, C, command, debye, mode, sunlit};
    Radau5Scalar R;
    radau_init(&R, 1e-10, 1e-7);
    R.max_steps = max_steps;
    double V = V0;
    char reason[256];
    if (across_zero(&R, charging_derivative, &a, &V, h, reason, sizeof reason) != 0) {
        text_set(why, why_size, "charging integration failed: %s", reason);
        return -1;
    }
    charging_rhs(V, env, col, C, em, mode, command, sunlit, debye, &out->I_beam, &out->saturated);
    out->V = V;
    out->I_plasma = plasma_current(V, env, col, sunlit, debye);
    return 0;
}

double beam_mass_flow(double I_beam, const Emitter *em) {
    double m = I_beam < 0 ? em->ion_mass : ELECTRON_MASS;
    return fabs(I_beam) * m / ELEMENTARY_CHARGE;
}

/* instance.h: what the FMI 2.0 glue (fmi2_glue.c) and the FMI 3.0 glue (fmi3_glue.c) share, written once
 * (instance.c): an instance's values, its checks and messages, and the work behind each call -- initialization,
 * a step with its restore, the outputs recomputed after a set, the Model Exchange evaluations. Neither the
 * models nor this file know which standard calls them; a glue checks the call sequence of its standard, turns
 * its arguments into these calls and its statuses into its own (Status has the numbers of fmi2Status and
 * fmi3Status, fmi2OK = fmi3OK = 0 ... Fatal = 4).
 *
 * Every message names the call (`call`, as the glue passes it: "fmi2DoStep", "fmi3DoStep") and goes out through
 * the instance's Standard, which knows its standard's logger.
 */
#ifndef COULOMBFMU_INSTANCE_H
#define COULOMBFMU_INSTANCE_H

#include "runtime/model.h"

/* what differs between the standards in the shared code: names in messages, and the logger */
typedef struct Standard {
    const char *version;                 /* "FMI 2.0", in messages */
    const char *prefix;                  /* "fmi2": function names in messages ("fmi2ExitInitializationMode") */
    const char *me_sequence;             /* the section of the Model Exchange call sequence ("3.2.3") */
    const char *type_names[4];           /* VarType as the standard names it: Real / Float64, ... */
    /* send one message (the instance's name and logger are in inst) */
    void (*send)(const Instance *inst, Status status, const char *category, const char *text);
} Standard;

/* -- logging ------------------------------------------------------------------------------------------- */

/* The LogCategories of modelDescription.xml (packaging/model_description.py LOG_CATEGORIES), by the bit an
 * instance keeps for each: a message at OK goes out as logEvents, every other one in the category of its
 * status. "logAll" names them all. */
enum { LOG_EVENTS, LOG_WARNING, LOG_DISCARD, LOG_ERROR, LOG_FATAL, N_LOG_CATEGORIES };
extern const char *const LOG_CATEGORY[N_LOG_CATEGORIES];
#define LOG_ALL ((1u << N_LOG_CATEGORIES) - 1u)
/* loggingOn = false at instantiation: what went wrong or needs attention, not the events */
#define LOG_STATUS (LOG_ALL & ~(1u << LOG_EVENTS))

const char *log_category(Status status);

/* "<Model> '<instance>': " + message, at the given status (sent if its category is on; errors always) */
void log_labelled(Instance *inst, Status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* SetDebugLogging: the categories named (none: all), on or off; 0 and an error naming the unknown one */
int set_log_categories(Instance *inst, int on, size_t n, const char *const categories[], const char *call);

/* -- lifecycle ------------------------------------------------------------------------------------------ */

/* A new instance with start values, phase instantiated, or NULL (out of memory: nothing allocated is left). The
 * glue then sets its logger fields and the resource folder (resource_dir, a file system path: the glue converts
 * its standard's form; resource_uri, what the host gave, for messages). */
Instance *instance_new(const Standard *standard, const char *name, int model_exchange, int logging_on);
void instance_free(Instance *inst);

/* the instance itself is broken (memory exhausted): STATUS_FATAL logged, and only FreeInstance from now on */
Status instance_fatal(Instance *inst, const char *call);

/* Reset: start values, instantiated */
void instance_reset(Instance *inst);

/* ExitInitializationMode: parameter checks, model_initialize, initial outputs; the phase becomes stepMode /
 * stepComplete (Co-Simulation) or eventMode (Model Exchange), or error */
Status instance_exit_initialization(Instance *inst, const char *call);

/* -- values ---------------------------------------------------------------------------------------------- */

const char *type_name(const Instance *inst, VarType t);

/* Are the outputs functions of the present inputs (recomputed by model_evaluate after a set)? */
int outputs_follow_inputs(const Instance *inst);

/* Before a get that asks for an output (wants_output): provisional outputs in initialization mode; after a set,
 * the outputs recomputed. 0 (an error logged) if they cannot be computed. */
int outputs_ready(Instance *inst, int wants_output, const char *call);

/* may variable vr be set now? 0 and an error naming it if not */
int settable(Instance *inst, int vr, const char *call);

/* after values were set: outputs stale; a parameter among them (any_parameter) rebuilds the provisional setup */
void after_set(Instance *inst, int any_parameter);

/* a String value for variable vr, copied (at most MAX_STRING characters: else an error); 0 on failure */
#define MAX_STRING 65536
int string_fits(Instance *inst, int vr, const char *value, const char *call);
int set_string(Instance *inst, int vr, const char *value, const char *call);

/* "a = nan, b = inf" of the non-finite Real values of one causality; 0 if all finite */
int non_finite(Instance *inst, Causality causality, char *buf, size_t size);

/* -- Co-Simulation ----------------------------------------------------------------------------------------- */

/* DoStep's checks and the step: STATUS_ERROR (a wrong communication point or step size: nothing changed),
 * STATUS_DISCARD (the step failed: state and outputs kept, phase stepFailed), STATUS_OK */
Status instance_do_step(Instance *inst, double t, double h);

/* -- Model Exchange ------------------------------------------------------------------------------------------- */

#define N_STATES (model_info.continuous ? model_info.continuous->n_states : 0)
#define N_INDICATORS (model_info.continuous ? model_info.continuous->n_event_indicators : 0)

/* an array argument of `n` values where the FMU has `expected`: 1, or 0 and an error */
int sized(Instance *inst, const char *call, const void *array, size_t n, int expected, const char *what);

Status me_update_discrete_states(Instance *inst, EventUpdate *ev, const char *call);
Status me_set_time(Instance *inst, double time, const char *call);
Status me_set_states(Instance *inst, const double *x, size_t nx, const char *call);
Status me_derivatives(Instance *inst, double *dx, size_t nx, const char *call);
Status me_event_indicators(Instance *inst, double *z, size_t nz, const char *call);
Status me_states(Instance *inst, double *x, size_t nx, const char *call);
Status me_nominals(Instance *inst, double *nominal, size_t nx, const char *call);

/* -- FMU state (fmu_state.c behind them) --------------------------------------------------------------------- */

Status state_get(Instance *inst, void **state, const char *call);
Status state_set(Instance *inst, const void *state, const char *call);
Status state_serialize(Instance *inst, const void *state, unsigned char *out, size_t size, const char *call);
Status state_deserialize(Instance *inst, const unsigned char *bytes, size_t size, void **state, const char *call);

#endif

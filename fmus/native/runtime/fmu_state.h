/* fmu_state.h: fmi2GetFMUstate / fmi2SetFMUstate / serialization of an instance.
 *
 * A state is everything that decides what the instance does next: the phase and time, every value
 * (parameters, inputs, outputs, strings) and the model's ModelState (plain data). What a model builds
 * from its parameters (its setup: body models, factored matrices) is not copied: restoring a state
 * whose parameters differ from the instance's current setup rebuilds the setup from them first.
 */
#ifndef COULOMBFMU_FMU_STATE_H
#define COULOMBFMU_FMU_STATE_H

#include <stddef.h>

#include "runtime/model.h"

typedef struct FmuState FmuState;

/* (instance.c) every parameter of `values` outside its range, "p = v unit is invalid: valid range is R;
 * ..." into buf; the number of them. The check of fmi2ExitInitializationMode. */
int parameter_problems_in(const Values *values, char *buf, size_t size);

/* (instance.c) model_release, and the glue's note that no provisional setup is kept */
void release_setup(Instance *inst);

/* capture into `reuse` (a state this instance returned before) or a new state; NULL if out of memory */
FmuState *fmu_state_capture(Instance *inst, FmuState *reuse);

/* make the instance what the state describes; STATUS_ERROR with inst->message on failure */
Status fmu_state_restore(Instance *inst, const FmuState *s);

void fmu_state_free(FmuState *s);

size_t fmu_state_serialized_size(const FmuState *s);
void fmu_state_serialize(const FmuState *s, unsigned char *out);

/* NULL with inst->message if the bytes are not a state of this FMU: not a state, damaged (checksum), another
 * FMU (GUID) or build (sizes), truncated, or holding values the FMU refuses (phase, times, parameters) */
FmuState *fmu_state_deserialize(Instance *inst, const unsigned char *bytes, size_t size);

#endif

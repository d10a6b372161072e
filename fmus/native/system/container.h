/* container.h: a system FMU -- an SSP system's components linked into one FMI 2.0 Co-Simulation FMU.
 *
 * The system is a model of the glue like any other (runtime/model.h): the glue does everything FMI for
 * the system's own variables, and container.c is its model. Its parameters are the components'
 * parameters under their SSP names ("craft1.r0[1]", start values from the .ssv files), its outputs every
 * component output under its SSP name ("craft1.r[1]"); its step runs the components as the project's
 * master (python/coulombfmu/cosim/master.py) does, with the same calls in the same order, so that the
 * results are the master's bit for bit.
 *
 * Each component model is compiled in with the FMI 2.0 standard's own mechanism: its sources are
 * compiled with FMI2_FUNCTION_PREFIX (OrbitalPropagator_fmi2DoStep, ...), and every other external
 * name of its model and glue renamed by a generated header (components/<Model>/names.h), so that nine
 * models' model_step, model_info and glues live in one library. The kernels below the runtime layer
 * (numerics, physics, ...) are shared, as they are the same sources. `coulombfmu build` generates
 * system_table.c: the component models' FMI functions, the components, their parameters, connections
 * and outputs, the stepping order, the algorithm (python/coulombfmu/packaging/system_fmu.py).
 */
#ifndef COULOMBFMU_CONTAINER_H
#define COULOMBFMU_CONTAINER_H

#include "fmi2/fmi2Functions.h"
#include "runtime/model.h"

/* one component model's FMI functions (its prefixed fmi2* functions, linked in) */
typedef struct {
    const char *model_name;
    const char *guid;
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2SetupExperimentTYPE *setup_experiment;
    fmi2EnterInitializationModeTYPE *enter_initialization_mode;
    fmi2ExitInitializationModeTYPE *exit_initialization_mode;
    fmi2ResetTYPE *reset;
    fmi2SetRealTYPE *set_real;
    fmi2GetRealTYPE *get_real;
    fmi2SetIntegerTYPE *set_integer;
    fmi2GetIntegerTYPE *get_integer;
    fmi2SetBooleanTYPE *set_boolean;
    fmi2GetBooleanTYPE *get_boolean;
    fmi2SetStringTYPE *set_string;
    fmi2DoStepTYPE *do_step;
    fmi2GetFMUstateTYPE *get_fmu_state;
    fmi2SetFMUstateTYPE *set_fmu_state;
    fmi2FreeFMUstateTYPE *free_fmu_state;
    fmi2SerializedFMUstateSizeTYPE *serialized_fmu_state_size;
    fmi2SerializeFMUstateTYPE *serialize_fmu_state;
    fmi2DeSerializeFMUstateTYPE *deserialize_fmu_state;
} ComponentModel;

/* a value passed between the system and a component: the component's value reference and type, and the
 * system's value reference it comes from (a parameter; for an input, the source component's output) */
typedef struct {
    VarType type;
    fmi2ValueReference vr;
    int system_vr;
} Binding;

/* one ssd:Component. Its outputs are system outputs with consecutive value references, in the order
 * of the component's own (Real ones from real_output_first, Integer and Boolean ones likewise). */
typedef struct {
    const char *name;                      /* the SSP element name: "craft1" */
    const ComponentModel *model;
    int n_parameters;                      /* every parameter of the component, set in initialization mode */
    const Binding *parameters;
    int n_real_inputs;                     /* the connected Real inputs, set before each step (one fmi2SetReal) */
    const fmi2ValueReference *real_input_vrs;
    const int *real_input_sources;         /* system value references of the source outputs */
    int n_discrete_inputs;                 /* connected Integer and Boolean inputs */
    const Binding *discrete_inputs;
    int n_real_outputs, real_output_first;
    const fmi2ValueReference *real_output_vrs;
    int n_integer_outputs, integer_output_first;
    const fmi2ValueReference *integer_output_vrs;
    int n_boolean_outputs, boolean_output_first;
    const fmi2ValueReference *boolean_output_vrs;
} ComponentSpec;

typedef struct {
    const char *name;                      /* the SSP system's name */
    int n_components;
    const ComponentSpec *components;       /* in the .ssd's order (Jacobi's order) */
    const int *order;                      /* the master's Gauss-Seidel order: the dependency order */
    int jacobi;                            /* 1: Jacobi, 0: Gauss-Seidel */
    int step_vr;                           /* the system parameter "step": the components' communication step */
} SystemSpec;

extern const SystemSpec system_spec;       /* generated: system_table.c */
extern const OwnedInstances container_owned;

#endif

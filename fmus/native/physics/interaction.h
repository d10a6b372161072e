/* interaction.h: the point-charge model of N bodies and the geometry checks of the expansion models; twin of
 * physics/interaction.py (PointChargeModel, check_separation) and electrostatics.point_charge_forces. */
#ifndef COULOMBFMU_INTERACTION_H
#define COULOMBFMU_INTERACTION_H

#include <stddef.h>

#include "physics/body_models.h"

#define EXPANSION_LIMIT "the point-charge and AFM models expand each body's charge about its centre, valid only " \
                        "outside its bounding sphere (use model 2, MSM)"

/* bodies a and b (1-based) at distance d within the sum of their bounding radii: the refusal */
void separation_message(int a, int b, double d, double limit, const char *reason, char *why, size_t why_size);

/* every pair's bounding spheres apart (point charges, AFM): 0, or -1 with the message */
int check_separation(const BodyModel *models, int n, const double *r, char *why, size_t why_size);

/* point charges q = C_S V (or, with mutual, the one-sphere-per-body elastance solved), forces of the
 * shielded law summed pairwise; F (n x 3) in W; 0, or -1 with why */
int point_charges_evaluate(const double *C_S, int n, int mutual, const double *r, const double *V, double debye,
                           int law, double (*F)[3], double *Q, char *why, size_t why_size);

#endif

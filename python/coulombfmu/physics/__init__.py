"""Pure physics functions: SI units, numpy arrays, no FMI.

Frame-suffixed names follow Basilisk: ``r_BH_H`` is the position of body B
relative to the Hill-frame origin H, resolved in H; ``q_BN`` is the
scalar-first quaternion of the rotation from N to B.

Modules:

- ``kepler``          Kepler's equation (seed 002 Appendix A2)
- ``cw``              Clohessy-Wiltshire-Hill closed-form solution (seed 004 Eq. 5)
- ``relative_motion`` nonlinear relative motion, circular/eccentric chief, inertial (seed 002 Eq. 4.12-4.18, seed 004 Eq. 34-38)
- ``srp``             cannonball solar radiation pressure (seed 004 Eq. 36)
- ``rotations``       quaternions and direction cosine matrices (seed 002 Appendix A1)
- ``rigid_body``      Euler's equations and gravity-gradient torque (seed 002 Eq. 4.22-4.23, 4.44)
- ``electrostatics``  point charges with Debye shielding (seed 004 Eq. 1-2, 5; seed 001 Eq. 1)
- ``msm``             Multi-Sphere Method elastance, charges, forces, torques (seed 000 Eq. 31-35)
- ``body_models``     sphere models as data, Surface-MSM generators, method-of-moments capacitance
- ``afm``             Appropriate Fidelity Measures and susceptibilities (seed 000 Eq. 6-59)
- ``interaction``     N-body electrostatics at the three fidelity levels (used by ElectrostaticForce)
"""

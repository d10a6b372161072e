"""Paper analyses built on ``coulombfmu.physics`` (equilibria, periodic orbits, Floquet, AFM accuracy)."""

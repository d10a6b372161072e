"""Physical constants, SI units, one place for the whole package."""

#: Earth's gravitational parameter [m^3/s^2] (EGM96 / WGS-84 value).
MU_EARTH = 3.986004418e14

#: Radius of a geosynchronous orbit [m], the reference orbit of seeds 001 and 004.
R_GEO = 42_164_137.0

#: Speed of light in vacuum [m/s] (exact).
SPEED_OF_LIGHT = 299_792_458.0

#: Solar flux at 1 AU [W/m^2], the value used in seed 004 Eq. 36.
SOLAR_FLUX_1AU = 1372.5398

#: Obliquity of the ecliptic used for the seed 004 Eq. 36 sun direction [deg].
OBLIQUITY_DEG = 23.4

#: Coulomb constant k_c = 1/(4 pi eps0) [N m^2/C^2] (seed 001 Eq. 1, seed 004 Eq. 2).
K_COULOMB = 8.9875517923e9

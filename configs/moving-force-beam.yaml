# One constant axle load crossing a uniform simply supported beam, no rail, no ballast: the
# classical moving-force problem with a closed-form solution (Fryba 1972, ch. 1). vtb's tests
# check this case against the series at speed parameters alpha = v / (2 f1 L) from 0.05 to 1.5.
# Beam: the mid-section of the paper's bridge (A = 1.911 m^2, I = 2.563 m^4), f1 = 6.42 Hz,
# 1 % Rayleigh damping. (Undamped, --set bridge.damping_ratio=0, the beam rings forever after the
# exit and the maximum over a long tail becomes a beat of modes 1 and 3 whose height depends on
# Newmark's period error: compare over the passage plus one period then, see
# tests/test_moving_force.py.)
name: moving-force-beam
description: One 100 kN axle at 100 km/h over a uniform 30 m simply supported beam
vehicle:
  model: moving_force
  axles:
    - {load_kN: 100, distance: 0.0}
bridge:
  span: 30.0
  E_MPa: 25187
  density: 2500
  segments:
    - {length: 30.0, area: 1.911, inertia: 2.563}
  damping_ratio: 0.01   # EN 1991-2 Table 6.6: prestressed concrete, span >= 20 m
model:
  element_size: 1.0
analysis:
  speed_kmh: 100
  dt: 1.0e-3
  tail: 0.5

# a fraction for a count
# expect: expected a whole number, got 2.5
# key: rail.count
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
  damping_ratio: 0.01
analysis:
  speed_kmh: 100
  dt: 1.0e-3
rail: {area: 8.63e-3, inertia: 3.95e-5, count: 2.5}

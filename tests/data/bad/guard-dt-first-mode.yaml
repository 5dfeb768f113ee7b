# dt gives under 4 steps per period of the first bending mode
# expect: steps per period of the first bending mode f_1 = 6.416 Hz
# key: analysis.dt
# stage: guards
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
  damping_ratio: 0.0
analysis:
  speed_kmh: 100
  dt: 0.05

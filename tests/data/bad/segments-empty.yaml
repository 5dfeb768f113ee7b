# no segments
# expect: expected at least 1 item, got an empty list
# key: bridge.segments
vehicle:
  model: moving_force
  axles:
    - {load_kN: 100, distance: 0.0}
bridge:
  span: 30.0
  E_MPa: 25187
  density: 2500
  segments: []
  damping_ratio: 0.01
analysis:
  speed_kmh: 100
  dt: 1.0e-3

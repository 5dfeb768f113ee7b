# a number for a list item that is a section
# expect: expected a mapping (section), got 30.0
# key: bridge.segments.0
vehicle:
  model: moving_force
  axles:
    - {load_kN: 100, distance: 0.0}
bridge:
  span: 30.0
  E_MPa: 25187
  density: 2500
  segments:
    - 30.0
  damping_ratio: 0.01
analysis:
  speed_kmh: 100
  dt: 1.0e-3

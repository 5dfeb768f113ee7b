# neither the segment nor the bridge has E
# expect: segment 0 has no E and bridge.E is not given
# key: bridge.segments.0.E
vehicle:
  model: moving_force
  axles:
    - {load_kN: 100, distance: 0.0}
bridge:
  span: 30.0
  density: 2500
  segments:
    - {length: 30.0, area: 1.911, inertia: 2.563}
  damping_ratio: 0.01
analysis:
  speed_kmh: 100
  dt: 1.0e-3

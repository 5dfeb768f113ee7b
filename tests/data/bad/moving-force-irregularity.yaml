# an irregularity under constant forces
# expect: expected 'none' for a moving_force vehicle
# key: irregularity.type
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
irregularity: {type: harmonic, amplitude_left: 0.01, amplitude_right: 0.01, wavelength: 1.0}

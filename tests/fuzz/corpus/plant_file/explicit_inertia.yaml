parameters:
  reflected_inertia_kgm2: [0.01, 0.01, 0.002]
  gravity_mps2: 0

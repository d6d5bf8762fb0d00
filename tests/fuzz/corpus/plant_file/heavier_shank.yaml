parameters:
  masses_kg: [2.262, 1.34, 1.34]   # shank 1.74 kg + 30 %

name: all
robot: paper.yaml
models: [exact, reduced]
controllers: [{name: lqr, type: lqr}, {name: pp, type: pp, saturation: 12}]
scenarios: [{name: a}, {name: b, x0: {pitch: 0.1}}]
roa:
  models: [reduced, exact]
  map_models: [exact]
  scenario: b
  criterion: {pitch: 0.002, pitch_rate: 0.02, v: 0.03, heading_rate: 0.04, duration: 5, fall_pitch: 1}
  rays: [{v: 2}, {pitch: 1, pitch_rate: -3}]
  tolerance: 0.01
  certify: true
  slices: [{axes: [v, pitch], box: [-1, 1, -0.2, 0.2], grid: 5, rays: 3}, {axes: [pitch, pitch_rate]}]
  volume: {box: {v: 0.4, pitch: 0.2}, samples: 7, seed: 9, confidence: 0.9}
robustness: {vary: "com_height=+-0.01,chassis_mass=1.13..3.13", max_boxes: 99}

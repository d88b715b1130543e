name: x
robot: paper.yaml
set: {chassis_mass: [1.2]}
models: [paper]
controllers: [{type: lqr}]

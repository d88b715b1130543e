name: x
robot: /dev/zero
models: [paper]
controllers: [{type: lqr}]

name: x
robot: "paper.yaml\0.txt"
models: [paper]
controllers: [{type: lqr}]

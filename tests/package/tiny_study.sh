# Sourced by the package tests: write_tiny_study FILE SOURCE_DIR writes the small study they run
# through an installed twip (a 0.2 s LQR run on the reduced model, its report drawn).
write_tiny_study() {
  cat >"$1" <<STUDY
name: tiny
robot: $2/models/paper.yaml
models: [reduced]
controllers: [{name: lqr, type: lqr, control_dt: 0.002}]
scenarios: [{name: tilt, x0: {pitch: 0.1}, duration: 0.2, sample_dt: 0.01}]
STUDY
}

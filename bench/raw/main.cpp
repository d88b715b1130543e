// twip_raw_mujoco: the raw MuJoCo loop (raw_mujoco.hpp) as a process of its own, for the
// whole-process comparison with `twip simulate` (docs/performance.md, issue 28):
//   build/twip_raw_mujoco [DURATION_S [CONTROL_DT_S [OUT.csv]]]   (defaults 110, 0.001)
// The default LQR (Bryson weights, designed on `reduced`) from pitch 0.1 rad; every 10 ms the
// state is kept, and written as CSV (t and the six states, shortest round-trip numbers) when
// OUT.csv is given. Prints the steps, the loop's CPU time and the final pitch.
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "raw_mujoco.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/models/models.hpp"

namespace {

void write_csv(const twip::bench::RawMujocoRun& run, const char* path) {
  std::FILE* out = std::fopen(path, "w");
  if (!out) {
    std::fprintf(stderr, "twip_raw_mujoco: cannot write %s\n", path);
    std::exit(2);
  }
  std::fputs("t,s,v,pitch,pitch_rate,heading,heading_rate\n", out);
  char line[512];
  for (size_t i = 0; i < run.t_s.size(); ++i) {
    char* p = std::to_chars(line, line + sizeof line, run.t_s[i]).ptr;
    for (int j = 0; j < 6; ++j) {
      *p++ = ',';
      p = std::to_chars(p, line + sizeof line, run.y[i][j]).ptr;
    }
    *p++ = '\n';
    std::fwrite(line, 1, static_cast<size_t>(p - line), out);
  }
  std::fclose(out);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace twip;
  bench::RawMujocoSpec spec;
  spec.duration_s = argc > 1 ? std::atof(argv[1]) : 110.0;
  spec.control_dt_s = argc > 2 ? std::atof(argv[2]) : 1e-3;
  spec.initial_state[kPitch] = 0.1;
  ControllerSpec lqr;
  lqr.type = "lqr";
  spec.K = build_controller(lqr, make_plant("reduced", spec.params)->linearize(), "raw")
               ->linear_part(0.0)
               ->compensator.D;
  const bench::RawMujocoRun run = bench::run_raw_mujoco(spec);
  if (argc > 3) write_csv(run, argv[3]);
  std::printf("steps %ld, loop CPU %.4f s, final pitch %.9g rad\n", run.steps, run.cpu_s,
              run.y.back()[kPitch]);
  return 0;
}

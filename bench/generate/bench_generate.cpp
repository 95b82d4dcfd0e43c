// Generation (SPEC 5 steps 1-8) and arm IK (step 9) of a three-minute piece,
// both hands, at 60 fps (10,800 frames per hand), on synthetic predicted
// curves with a peak about every 0.5 s. Prints the best of several runs.
//
//   bench_generate [seconds=180] [fps=60] [runs=20]
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "midimotion/core/rng.h"
#include "midimotion/generate/bvh_arms.h"
#include "midimotion/generate/generator.h"
#include "midimotion/generate/ik.h"

namespace mg = midimotion::generate;
namespace core = midimotion::core;

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 180.0;
  const double fps = argc > 2 ? std::atof(argv[2]) : 60.0;
  const int runs = argc > 3 ? std::atoi(argv[3]) : 20;
  const auto n = static_cast<Eigen::Index>(seconds * fps);

  mg::HandGenerationJob job;
  job.curves.fps = fps;
  job.curves.peak = core::Vector::Zero(n);
  core::Rng rng(1);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / fps;
    job.curves.peak[i] = 0.5 + 0.45 * std::sin(2 * 3.14159265358979 * 2.0 * t) * (0.8 + 0.2 * std::sin(t));
  }
  job.curves.mu_m = core::Vector::Constant(n, 0.2);
  job.curves.sigma_m = core::Vector::Constant(n, 0.03);
  job.curves.mu_v = core::Vector::Constant(n, 0.0025);
  job.curves.sigma_v = core::Vector::Constant(n, 0.0005);
  job.limits = {1.5, 20.0, 0.6, core::Vec3(0.25, -0.2, 0.3)};
  job.params.fps = fps;
  job.params.speed = 0;

  // A Blender-like rig: left arm along +X, right along -X, facing -Y.
  mg::ArmRig rigs[2];
  for (int s = 0; s < 2; ++s) {
    const double sx = s == 0 ? 1.0 : -1.0;
    const core::Vec3 sh(sx * 0.18, 0, 1.4), el(sx * 0.49, 0.02, 1.4), wr(sx * 0.78, 0, 1.4), tip(sx * 0.88, 0, 1.4);
    rigs[s].upper_arm = mg::rest_bone(sh, el);
    rigs[s].forearm = mg::rest_bone(el, wr);
    rigs[s].hand = mg::rest_bone(wr, tip);
  }
  mg::BodyFrame body = mg::body_frame_from_shoulders(core::Vec3(0.18, 0, 1.4), core::Vec3(-0.18, 0, 1.4),
                                                     core::Vec3::UnitZ());

  double best_gen = 1e9, best_ik = 1e9, best_cpu = 1e9;
  int peaks = 0, unreachable = 0;
  for (int r = 0; r < runs; ++r) {
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    mg::HandMotion hands[2];
    for (int h = 0; h < 2; ++h) {
      job.hand = h;
      job.params.seed = static_cast<std::uint64_t>(r + 1);
      job.limits.centre.x() = h == 0 ? 0.25 : -0.25;
      hands[h] = mg::generate_hand(job);
    }
    const auto t1 = std::chrono::steady_clock::now();
    unreachable = 0;
    for (int h = 0; h < 2; ++h) {
      const core::Positions targets = mg::body_to_armature(hands[h].positions, body);
      mg::ArmSolveOptions opt;
      opt.pose_matrices = false;  // what the add-on asks for: rotations only
      const auto sol = mg::solve_arm(rigs[h], targets, core::RowMatrix(), opt);
      unreachable += sol.unreachable;
    }
    const auto t2 = std::chrono::steady_clock::now();
    best_cpu = std::min(best_cpu, 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    best_gen = std::min(best_gen, std::chrono::duration<double, std::milli>(t1 - t0).count());
    best_ik = std::min(best_ik, std::chrono::duration<double, std::milli>(t2 - t1).count());
    peaks = hands[0].report.peaks + hands[1].report.peaks;
  }
  std::printf("piece %.0f s at %.0f fps: %lld frames per hand, %d peaks, %d unreachable\n", seconds, fps,
              static_cast<long long>(n), peaks, unreachable);
  std::printf("generate (both hands): %.2f ms\nIK (both arms, quaternion + Euler per bone): %.2f ms\n"
              "total: %.2f ms wall, %.2f ms CPU (best of %d; CPU time is what counts on a busy machine)\n",
              best_gen, best_ik, best_gen + best_ik, best_cpu, runs);
  return 0;
}

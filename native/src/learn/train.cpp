#include "midimotion/learn/train.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "midimotion/core/error.h"
#include "midimotion/core/rng.h"
#include "midimotion/learn/peak_context.h"
#include "midimotion/learn/scg.h"
#include "midimotion/learn/trees.h"

namespace midimotion::learn {

namespace {

// The training set of one network, gathered from the valid frames.
struct Job {
  int hand = 0;          // 0 left, 1 right
  bool spatial = false;  // spatial (41 -> 4) or temporal (22 -> 1)
  core::RowMatrix x, t;
  Network* net = nullptr;
  TreeEnsemble* trees = nullptr;  // the temporal job of learn.peak_model 1: trees instead of net
  TreeEnsemble* context = nullptr;  // and its second stage, learn.peak_context 1
  // Under learn.peak_rows 1, each row's piece and onset frame (for the second stage).
  std::vector<std::pair<std::size_t, Eigen::Index>> rows_at;
  Standardisation* norm = nullptr;
  NetworkReport* report = nullptr;
  std::uint64_t seed = 0;
};

// One seed per network from the model's seed, so that each network's
// initial weights do not depend on which thread trains it or in what order.
std::uint64_t network_seed(std::uint64_t seed, int index) {
  core::Rng mix(seed);
  std::uint64_t s = 0;
  for (int i = 0; i <= index; ++i) s = mix.next_u64();
  return s;
}

// Checks the shapes of the examples and counts the valid frames of each hand
// (adding every frame to `frames_total`).
std::array<long, 2> count_valid_frames(const std::vector<PieceData>& pieces, const core::MusicParams& music,
                                       long& frames_total) {
  std::array<long, 2> rows{0, 0};
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const PieceData& pd = pieces[p];
    const std::string at = "pieces[" + std::to_string(p) + "]";
    const Eigen::Index frames = pd.spatial.rows();
    if (pd.spatial.cols() != spatial_inputs(music))
      core::throw_invalid_argument(at + ".spatial", "expected " + std::to_string(spatial_inputs(music)) + " columns");
    if (pd.temporal.cols() != temporal_inputs(music))
      core::throw_invalid_argument(at + ".temporal", "expected " + std::to_string(temporal_inputs(music)) + " columns");
    if (pd.temporal.rows() != frames)
      core::throw_invalid_argument(at + ".temporal", "must have as many frames as spatial");
    frames_total += static_cast<long>(frames);
    for (std::size_t k = 0; k < pd.onset_frames.size(); ++k) {
      const Eigen::Index i = pd.onset_frames[k];
      if (i < 0 || i >= frames || (k > 0 && i <= pd.onset_frames[k - 1]))
        core::throw_invalid_argument(at + ".onset_frames", "must be ascending frames of the piece, each once (entry " +
                                                               std::to_string(k) + ")");
    }
    for (int h = 0; h < 2; ++h) {
      const HandTargetData& ht = h == 0 ? pd.left : pd.right;
      const std::string hat = at + (h == 0 ? ".left" : ".right");
      if (ht.targets.rows() == 0 && ht.valid.empty()) continue;
      if (ht.targets.rows() != frames || ht.targets.cols() != 5)
        core::throw_invalid_argument(hat + ".targets", "expected frames x 5 (mu_m, sigma_m, mu_v, sigma_v, peak)");
      if (static_cast<Eigen::Index>(ht.valid.size()) != frames)
        core::throw_invalid_argument(hat + ".valid", "expected one entry per frame");
      for (Eigen::Index i = 0; i < frames; ++i) {
        if (!ht.valid[i]) continue;
        if (!ht.targets.row(i).allFinite())
          core::throw_invalid_argument(hat + ".targets",
                                       "a valid frame has a non-finite target (frame " + std::to_string(i) + ")");
        ++rows[h];
      }
    }
  }
  return rows;
}

// The temporal rows of hand h under peak_rows 1: the inputs and peak
// targets of its valid frames at onset groups (replacing xt and peak); the
// targets are the frames' peak(t), or under peak_targets 1 the hand's
// onset_peak.
void onset_rows(int h, const std::vector<PieceData>& pieces, bool onset_peak, core::RowMatrix& xt,
                core::Vector& peak, std::vector<std::pair<std::size_t, Eigen::Index>>& rows_at) {
  struct Row {
    std::size_t piece;
    Eigen::Index frame;
    double target;
  };
  std::vector<Row> at;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const PieceData& pd = pieces[p];
    const HandTargetData& ht = h == 0 ? pd.left : pd.right;
    if (ht.valid.empty()) continue;
    const std::string field = "pieces[" + std::to_string(p) + "]." + (h == 0 ? "left" : "right") + ".onset_peak";
    if (onset_peak && ht.onset_peak.size() != static_cast<Eigen::Index>(pd.onset_frames.size()))
      core::throw_invalid_argument(field, "learn.peak_targets 1 needs one target per onset frame (" +
                                              std::to_string(pd.onset_frames.size()) + ")");
    for (std::size_t k = 0; k < pd.onset_frames.size(); ++k) {
      const Eigen::Index i = pd.onset_frames[k];
      if (!ht.valid[static_cast<std::size_t>(i)]) continue;
      const double t = onset_peak ? ht.onset_peak(static_cast<Eigen::Index>(k)) : ht.targets(i, kPeak);
      if (!std::isfinite(t))
        core::throw_invalid_argument(field, "a usable onset frame has a non-finite target (entry " +
                                                std::to_string(k) + ")");
      at.push_back({p, i, t});
    }
  }
  if (at.empty())
    throw core::Error(core::ErrorKind::kInvalidData,
                      "learn.peak_rows is 1 but no onset group of the music falls on a usable frame of this hand",
                      core::Location{{}, -1, -1, h == 0 ? "left" : "right"});
  xt.resize(static_cast<Eigen::Index>(at.size()), xt.cols());
  peak.resize(xt.rows());
  rows_at.clear();
  for (Eigen::Index r = 0; r < xt.rows(); ++r) {
    const Row& row = at[static_cast<std::size_t>(r)];
    xt.row(r) = pieces[row.piece].temporal.row(row.frame);
    peak(r) = row.target;
    rows_at.emplace_back(row.piece, row.frame);
  }
}

// Under learn.amplitude_rows 1, keeps the rows of xs and y at a performer's
// peak (kAtPeak); keeps every row when none is.
void keep_peak_rows(core::RowMatrix& xs, core::RowMatrix& y) {
  std::vector<Eigen::Index> keep;
  for (Eigen::Index r = 0; r < y.rows(); ++r)
    if (y(r, kPeak) >= kAtPeak) keep.push_back(r);
  if (keep.empty()) return;
  const auto n = static_cast<Eigen::Index>(keep.size());
  core::RowMatrix x2(n, xs.cols()), y2(n, y.cols());
  for (Eigen::Index k = 0; k < n; ++k) {
    x2.row(k) = xs.row(keep[static_cast<std::size_t>(k)]);
    y2.row(k) = y.row(keep[static_cast<std::size_t>(k)]);
  }
  xs.swap(x2);
  y.swap(y2);
}

// Adds the two jobs of hand h (temporal, then spatial) trained on its `rows`
// valid frames (the temporal job on its onset frames under peak_rows 1, the
// spatial job on those at a peak under amplitude_rows 1), and fills the
// hand's standardisations and target scales.
void add_hand_jobs(int h, long rows, const std::vector<PieceData>& pieces, const core::MusicParams& music,
                   const core::LearnParams& learn, HandModel& hm, HandReport& hr, std::vector<Job>& jobs) {
  core::RowMatrix xs(rows, spatial_inputs(music)), xt(rows, temporal_inputs(music)), y(rows, 5);
  Eigen::Index r = 0;
  for (const PieceData& pd : pieces) {
    const HandTargetData& ht = h == 0 ? pd.left : pd.right;
    if (ht.valid.empty()) continue;
    for (Eigen::Index i = 0; i < pd.spatial.rows(); ++i) {
      if (!ht.valid[i]) continue;
      xs.row(r) = pd.spatial.row(i);
      xt.row(r) = pd.temporal.row(i);
      y.row(r) = ht.targets.row(i);
      ++r;
    }
  }
  if (!xs.allFinite() || !xt.allFinite())
    core::throw_invalid_argument(h == 0 ? "left" : "right", "the music features of a valid frame are not finite");
  core::Vector peak = y.col(kPeak);
  if (learn.amplitude_rows == 1) keep_peak_rows(xs, y);
  // Spatial targets into [0, 1]: divide by target_scale x the maximum.
  for (int k = 0; k < kSpatialOutputs; ++k) {
    const double mx = y.col(k).cwiseAbs().maxCoeff();
    hm.target_scale[k] = mx > 0.0 ? learn.target_scale * mx : 1.0;
  }
  Job jt;
  jt.hand = h;
  jt.spatial = false;
  if (learn.peak_rows == 1) onset_rows(h, pieces, learn.peak_targets == 1, xt, peak, jt.rows_at);
  hm.temporal_norm = Standardisation::fit(xt);
  jt.x = hm.temporal_norm.apply(xt);
  jt.t = peak.cwiseMax(0.0).cwiseMin(1.0);
  jt.net = &hm.temporal;
  if (learn.peak_model == 1) jt.trees = &hm.temporal_trees;
  if (learn.peak_context == 1) jt.context = &hm.temporal_context;
  jt.norm = &hm.temporal_norm;
  jt.report = &hr.temporal;
  jt.seed = network_seed(learn.seed, 2 * h);
  Job js;
  js.hand = h;
  js.spatial = true;
  hm.spatial_norm = Standardisation::fit(xs);
  js.x = hm.spatial_norm.apply(xs);
  js.t.resize(xs.rows(), kSpatialOutputs);
  for (int k = 0; k < kSpatialOutputs; ++k) js.t.col(k) = (y.col(k) / hm.target_scale[k]).cwiseMax(0.0).cwiseMin(1.0);
  js.net = &hm.spatial;
  js.norm = &hm.spatial_norm;
  js.report = &hr.spatial;
  js.seed = network_seed(learn.seed, 2 * h + 1);
  jobs.push_back(std::move(jt));
  jobs.push_back(std::move(js));
  hm.trained = true;
}

// Rows of x whose entry in `take` is true, and their targets.
void select_rows(const core::RowMatrix& x, const core::Vector& t, const std::vector<bool>& take, core::RowMatrix& xs,
                 core::Vector& ts) {
  const auto n = static_cast<Eigen::Index>(std::count(take.begin(), take.end(), true));
  xs.resize(n, x.cols());
  ts.resize(n);
  for (Eigen::Index r = 0, k = 0; r < x.rows(); ++r)
    if (take[static_cast<std::size_t>(r)]) {
      xs.row(k) = x.row(r);
      ts(k++) = t(r);
    }
}

// Out-of-fold first-stage outputs of the job's rows (learn/peak_context.h):
// each piece's rows from trees trained on the other pieces' rows; with one
// piece, each half of its rows (by frame) from the other half.
core::Vector out_of_fold(const Job& job, const TreeOptions& opt) {
  const Eigen::Index n = job.x.rows();
  std::vector<int> fold(static_cast<std::size_t>(n));
  std::vector<std::size_t> pieces;
  for (const auto& [piece, frame] : job.rows_at)
    if (std::find(pieces.begin(), pieces.end(), piece) == pieces.end()) pieces.push_back(piece);
  if (pieces.size() >= 2) {
    for (Eigen::Index r = 0; r < n; ++r)
      fold[static_cast<std::size_t>(r)] = static_cast<int>(
          std::find(pieces.begin(), pieces.end(), job.rows_at[static_cast<std::size_t>(r)].first) - pieces.begin());
  } else {
    for (Eigen::Index r = 0; r < n; ++r) fold[static_cast<std::size_t>(r)] = 2 * r < n ? 0 : 1;  // rows by frame
  }
  const int folds = *std::max_element(fold.begin(), fold.end()) + 1;
  core::Vector out = core::Vector::Zero(n);
  for (int f = 0; f < folds; ++f) {
    std::vector<bool> train(static_cast<std::size_t>(n));
    for (Eigen::Index r = 0; r < n; ++r) train[static_cast<std::size_t>(r)] = fold[static_cast<std::size_t>(r)] != f;
    core::RowMatrix xs;
    core::Vector ts;
    select_rows(job.x, job.t.col(0), train, xs, ts);
    if (xs.rows() == 0) continue;  // one row in all: nothing to learn from
    const TreeEnsemble trees = boost_trees(xs, ts, opt);
    const core::Vector p = trees.evaluate(job.x).cwiseMax(0.0).cwiseMin(1.0);
    for (Eigen::Index r = 0; r < n; ++r)
      if (!train[static_cast<std::size_t>(r)]) out(r) = p(r);
  }
  return out;
}

// The second stage's rows: the standardised inputs and the context columns
// of the out-of-fold outputs, per piece at frame / fps seconds.
core::RowMatrix second_stage_inputs(const Job& job, const TreeOptions& opt, double fps) {
  const core::Vector p = out_of_fold(job, opt);
  core::RowMatrix x2(job.x.rows(), job.x.cols() + kPeakContextInputs);
  x2.leftCols(job.x.cols()) = job.x;
  for (Eigen::Index r0 = 0; r0 < job.x.rows();) {  // the rows of one piece are consecutive, frames ascending
    Eigen::Index r1 = r0;
    std::vector<double> times;
    while (r1 < job.x.rows() && job.rows_at[static_cast<std::size_t>(r1)].first ==
                                    job.rows_at[static_cast<std::size_t>(r0)].first) {
      times.push_back(static_cast<double>(job.rows_at[static_cast<std::size_t>(r1)].second) / fps);
      ++r1;
    }
    x2.block(r0, job.x.cols(), r1 - r0, kPeakContextInputs) = peak_context_columns(times, p.segment(r0, r1 - r0));
    r0 = r1;
  }
  return x2;
}

// Runs the jobs on a small pool of threads; each job is independent and
// deterministic. Progress sums the iterations of all jobs; a callback that
// returns false, or a job that fails, stops the others.
class JobPool {
 public:
  JobPool(std::vector<Job>& jobs, const core::MusicParams& music, const core::LearnParams& learn,
          const core::ProgressFn& progress)
      : jobs_(jobs), music_(music), learn_(learn), progress_(progress),
        total_(static_cast<long>(jobs.size()) * learn.max_iterations), done_(jobs.size(), 0),
        failures_(jobs.size()) {}

  // Runs every job on up to `threads` threads (this one included); rethrows
  // the first failure, or throws kCancelled.
  void run(int threads);

 private:
  void run_job(std::size_t j);
  void run_tree_job(std::size_t j);
  bool report_progress(std::size_t j, long step, double error);
  void work();

  std::vector<Job>& jobs_;
  const core::MusicParams& music_;
  const core::LearnParams& learn_;
  const core::ProgressFn& progress_;
  const long total_;
  std::atomic<bool> cancelled_{false};
  std::mutex progress_mutex_;
  std::vector<int> done_;  // iterations done by each job
  std::atomic<std::size_t> next_{0};
  std::vector<std::exception_ptr> failures_;
};

bool JobPool::report_progress(std::size_t j, long step, double error) {
  if (cancelled_.load()) return false;
  std::lock_guard<std::mutex> lock(progress_mutex_);
  done_[j] = static_cast<int>(step);
  long sum = 0;
  for (int d : done_) sum += d;
  if (progress_ && !progress_(sum, total_, error)) {
    cancelled_.store(true);
    return false;
  }
  return true;
}

// The peak model of learn.peak_model 1; its progress counts as the
// network's would (max_iterations steps over all its trees).
void JobPool::run_tree_job(std::size_t j) {
  Job& job = jobs_[j];
  const auto t0 = std::chrono::steady_clock::now();
  TreeOptions opt;
  opt.rounds = learn_.tree_rounds;
  opt.depth = learn_.tree_depth;
  opt.shrinkage = learn_.tree_shrinkage;
  opt.min_leaf = learn_.tree_min_leaf;
  const long steps = learn_.max_iterations;
  BoostReport rep;
  *job.trees = boost_trees(job.x, job.t.col(0), opt, [this, j, steps, &opt](int done, double error) {
    return report_progress(j, done * steps / opt.rounds, error);
  }, &rep);
  if (job.context != nullptr && !rep.cancelled && !cancelled_.load())
    *job.context = boost_trees(second_stage_inputs(job, opt, learn_.fps), job.t.col(0), opt);
  NetworkReport& nr = *job.report;
  nr.trained = true;
  nr.rows = static_cast<long>(job.x.rows());
  nr.iterations = nr.successful_steps = rep.rounds;
  nr.initial_error = rep.initial_error;
  nr.final_error = rep.final_error;
  nr.stop_reason = rep.cancelled ? "cancelled" : "max_iterations";
  nr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rep.cancelled) cancelled_.store(true);
}

void JobPool::run_job(std::size_t j) {
  Job& job = jobs_[j];
  if (job.trees != nullptr) return run_tree_job(j);
  const auto t0 = std::chrono::steady_clock::now();
  *job.net = Network(job.spatial ? spatial_inputs(music_) : temporal_inputs(music_), learn_.hidden_units,
                     job.spatial ? kSpatialOutputs : 1);
  core::Rng rng(job.seed);
  job.net->initialise(rng);
  CrossEntropyObjective objective(job.net->inputs(), job.net->hidden(), job.net->outputs(), job.x, job.t,
                                  learn_.weight_decay);
  ScgOptions opt;
  opt.max_iterations = learn_.max_iterations;
  opt.error_threshold = learn_.error_threshold;
  opt.step_tolerance = learn_.step_tolerance;
  opt.error_tolerance = learn_.error_tolerance;
  opt.progress = [this, j](long step, long, double error) -> bool { return report_progress(j, step, error); };
  core::Vector w = job.net->pack();
  const ScgReport rep = minimise_scg(objective.as_function(), w, opt);
  job.net->unpack(w);
  NetworkReport& nr = *job.report;
  nr.trained = true;
  nr.rows = static_cast<long>(job.x.rows());
  nr.iterations = rep.iterations;
  nr.successful_steps = rep.successful_steps;
  nr.initial_error = rep.initial_error;
  nr.final_error = rep.final_error;
  nr.function_evaluations = rep.function_evaluations;
  nr.gradient_evaluations = rep.gradient_evaluations;
  nr.stop_reason = stop_reason_name(rep.reason);
  nr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rep.reason == StopReason::kCancelled) cancelled_.store(true);
}

void JobPool::work() {
  for (;;) {
    const std::size_t j = next_.fetch_add(1);
    if (j >= jobs_.size()) return;
    if (cancelled_.load()) continue;
    try {
      run_job(j);
    } catch (...) {
      failures_[j] = std::current_exception();
      cancelled_.store(true);
    }
  }
}

void JobPool::run(int threads) {
  std::vector<std::thread> pool;
  try {
    pool.reserve(static_cast<std::size_t>(threads));
    for (int i = 1; i < threads; ++i) pool.emplace_back([this] { work(); });
  } catch (const std::exception&) {
    // No more threads (or memory) to be had: the ones started and this one
    // share the jobs; a pool left unjoined would end the process.
  }
  work();
  for (auto& t : pool) t.join();
  for (auto& f : failures_)
    if (f) std::rethrow_exception(f);
  if (cancelled_.load()) throw core::Error(core::ErrorKind::kCancelled, "training was cancelled");
}

}  // namespace

Model train(const std::vector<PieceData>& pieces, const MotionStats& stats,
            const core::MusicParams& music, const core::MotionParams& motion,
            const core::LearnParams& learn, const core::ProgressFn& progress) {
  music.validate();
  motion.validate();
  learn.validate();
  if (learn.peak_rows == 1 && music.causal)
    core::throw_invalid_argument("learn.peak_rows",
                                 "onset-group rows need the whole file; causal (live) inputs train on every frame");
  const auto t_start = std::chrono::steady_clock::now();

  Model model;
  model.music = music;
  model.motion = motion;
  model.learn = learn;
  model.window_frames = stats.window_frames;
  model.report.pieces = static_cast<int>(pieces.size());

  const std::array<long, 2> rows = count_valid_frames(pieces, music, model.report.frames);
  if (rows[0] == 0 && rows[1] == 0)
    throw core::Error(core::ErrorKind::kInvalidData,
                      "no frame of the examples is usable for training (check takes, offsets "
                      "and trims)");

  // Gather the training sets; one job per network.
  std::vector<Job> jobs;
  for (int h = 0; h < 2; ++h) {
    HandModel& hm = model.hand(h);
    const HandMotionStats& hs = h == 0 ? stats.left : stats.right;
    hm.arm_length = hs.arm_length;
    hm.v_max = hs.v_max;
    hm.a_max = hs.a_max;
    hm.centre = hs.centre;
    hm.depth_mean_rad = hs.depth_mean_rad;
    hm.depth_sd_rad = hs.depth_sd_rad;
    HandReport& hr = h == 0 ? model.report.left : model.report.right;
    hr.usable_frames = rows[h];
    if (rows[h] > 0) add_hand_jobs(h, rows[h], pieces, music, learn, hm, hr, jobs);
  }

  int threads = learn.threads > 0 ? learn.threads
                                  : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min<int>(threads, static_cast<int>(jobs.size()));
  model.report.threads = threads;
  JobPool(jobs, music, learn, progress).run(threads);
  model.report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return model;
}

}  // namespace midimotion::learn

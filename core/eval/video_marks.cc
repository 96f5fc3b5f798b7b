// Scoring a tracked video against hand marks (core/eval/video_marks.h).
#include "core/eval/video_marks.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/common/error.h"

namespace hgpt {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

bool ThetaInRange(double theta_deg, const ViewRange& r) {
  const double t = WrapDeg360(theta_deg);
  if (r.theta_lo_deg <= r.theta_hi_deg)  // [lo, hi] within [0, 360]; 360 is 0 again
    return (t >= r.theta_lo_deg && t <= r.theta_hi_deg) || (t + 360.0 >= r.theta_lo_deg && t + 360.0 <= r.theta_hi_deg);
  return t >= r.theta_lo_deg || t <= r.theta_hi_deg;  // wraps through 0
}

// Absolute azimuth difference in [0, 180].
double ThetaGap(double a_deg, double b_deg) { return std::abs(WrapDeg180(a_deg - b_deg)); }

}  // namespace

double ViewRangeDistanceDeg(const ViewAngles& view, const ViewRange& r) {
  const bool phi_inside = view.phi_deg >= r.phi_lo_deg && view.phi_deg <= r.phi_hi_deg;
  const bool theta_inside = ThetaInRange(view.theta_deg, r);
  if (phi_inside && theta_inside) return 0.0;
  // Outside, the nearest view of the range lies on its boundary: two
  // meridian arcs (theta = lo, hi) and two parallels (phi = lo, hi).
  double best = 180.0;
  const double phi = view.phi_deg / kDegPerRad;
  for (double meridian : {r.theta_lo_deg, r.theta_hi_deg}) {
    // cos d = sin(phi) sin(p) + cos(phi) cos(p) cos(dtheta) is A sin p + B cos p,
    // largest at p = atan2(A, B) and falling off on either side.
    const double dtheta = (view.theta_deg - meridian) / kDegPerRad;
    const double p = std::atan2(std::sin(phi), std::cos(phi) * std::cos(dtheta)) * kDegPerRad;
    const double clamped = std::clamp(p, r.phi_lo_deg, r.phi_hi_deg);
    best = std::min(best, ViewDistanceDeg(view, {WrapDeg360(meridian), clamped}));
  }
  // On a parallel the nearest point has the nearest azimuth of the range.
  double theta_near = view.theta_deg;
  if (!theta_inside)
    theta_near = ThetaGap(view.theta_deg, r.theta_lo_deg) <= ThetaGap(view.theta_deg, r.theta_hi_deg)
                     ? r.theta_lo_deg
                     : r.theta_hi_deg;
  for (double parallel : {r.phi_lo_deg, r.phi_hi_deg})
    best = std::min(best, ViewDistanceDeg(view, {WrapDeg360(theta_near), parallel}));
  return best;
}

const char* HeightSourceName(HeightSource source) {
  return source == HeightSource::kFeet ? "feet" : "clip_median";
}

namespace {

// Head top to the lower foot tip (larger v), when both are marked.
std::optional<double> FeetHeight(const FrameMarks& m) {
  if (!m.head_top) return std::nullopt;
  std::optional<Vec2> lower;
  for (const auto& f : m.foot_tips)
    if (f && (!lower || f->y() > lower->y())) lower = f;
  if (!lower) return std::nullopt;
  return (*lower - *m.head_top).norm();
}

void Tally(const std::optional<double>& error_px, double height_px, double pck_fraction, PointTally* kind,
           PointTally* all) {
  for (PointTally* t : {kind, all}) {
    ++t->marked;
    if (!error_px) continue;
    ++t->reported;
    t->sum_px += *error_px;
    t->sum_height += *error_px / height_px;
    if (*error_px <= pck_fraction * height_px) ++t->correct;
  }
}

// The better of the straight and swapped assignment of a marked pair to the
// stage's left/right points: more matched points first, then the smaller sum.
std::array<std::optional<double>, 2> MatchPair(const std::array<std::optional<Vec2>, 2>& marked,
                                               const StageFramePoints* stage, int left, int right) {
  std::array<std::optional<double>, 2> best;
  int best_matched = -1;
  double best_sum = 0.0;
  for (int swap = 0; swap < 2; ++swap) {
    std::array<std::optional<double>, 2> errors;
    int matched = 0;
    double sum = 0.0;
    for (int i = 0; i < 2; ++i) {
      const int j = (i == swap) ? left : right;  // swap 0: (0->left, 1->right); swap 1: (0->right, 1->left)
      if (!marked[i] || stage == nullptr || !stage->visible[j]) continue;
      errors[i] = (stage->points_px[j] - *marked[i]).norm();
      ++matched;
      sum += *errors[i];
    }
    if (matched > best_matched || (matched == best_matched && sum < best_sum)) {
      best = errors;
      best_matched = matched;
      best_sum = sum;
    }
  }
  return best;
}

}  // namespace

VideoScore ScoreAgainstMarks(const VideoMarks& marks, const std::vector<StagePoints>& stages, double pck_fraction) {
  if (!(pck_fraction > 0.0)) throw std::invalid_argument("ScoreAgainstMarks: pck_fraction must be > 0");
  VideoScore score;
  score.pck_fraction = pck_fraction;
  score.marked_frames = static_cast<int>(marks.frames.size());
  std::vector<double> heights;
  for (const FrameMarks& m : marks.frames)
    if (const auto h = FeetHeight(m)) heights.push_back(*h);
  if (heights.empty())
    throw InputError(marks.path, "no marked frame has head_top and a foot tip, so no body height can be measured");
  score.frames_with_feet_height = static_cast<int>(heights.size());
  std::vector<double> sorted = heights;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  score.median_height_px = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);

  for (const StagePoints& stage : stages) {
    for (size_t i = 1; i < stage.frames.size(); ++i)
      if (stage.frames[i].frame <= stage.frames[i - 1].frame)
        throw std::invalid_argument("ScoreAgainstMarks: stage " + stage.name + " frames out of order");
    StageScore s;
    s.name = stage.name;
    s.pelvis_shift_height = stage.pelvis_shift_height;
    std::vector<double> view_errors;  // in frame order
    for (const FrameMarks& m : marks.frames) {
      const auto it = std::lower_bound(stage.frames.begin(), stage.frames.end(), m.frame,
                                       [](const StageFramePoints& p, uint64_t f) { return p.frame < f; });
      const StageFramePoints* p = (it != stage.frames.end() && it->frame == m.frame) ? &*it : nullptr;
      FrameScore fs;
      fs.frame = m.frame;
      const std::optional<double> own = FeetHeight(m);
      fs.height_px = own ? *own : score.median_height_px;
      fs.height_source = own ? HeightSource::kFeet : HeightSource::kClipMedian;
      auto single = [&](const std::optional<Vec2>& mark, int index, const char* name, PointTally* kind,
                        const Vec2& shift_px) {
        if (!mark) return;
        std::optional<double> e;
        if (p != nullptr && p->visible[index]) e = (p->points_px[index] + shift_px - *mark).norm();
        Tally(e, fs.height_px, pck_fraction, kind, &s.all);
        fs.points.push_back({name, e});
      };
      auto pair = [&](const std::array<std::optional<Vec2>, 2>& mark, int left, int right, const char* name,
                      PointTally* kind) {
        const auto errors = MatchPair(mark, p, left, right);
        for (int i = 0; i < 2; ++i) {
          if (!mark[i]) continue;
          Tally(errors[i], fs.height_px, pck_fraction, kind, &s.all);
          fs.points.push_back({name, errors[i]});
        }
      };
      single(m.head_top, kHeadIndex, "head_top", &s.head_top, Vec2::Zero());
      pair(m.hands, kLeftHandIndex, kRightHandIndex, "hand", &s.hands);
      pair(m.foot_tips, kLeftFootIndex, kRightFootIndex, "foot_tip", &s.foot_tips);
      single(m.pelvis, kPelvisIndex, "pelvis", &s.pelvis, stage.pelvis_shift_height * fs.height_px);
      const std::optional<ViewRange>& true_view = m.view ? m.view : marks.view;
      if (true_view && p != nullptr && p->has_view) {
        fs.view_error_deg = ViewRangeDistanceDeg(p->view, *true_view);
        view_errors.push_back(*fs.view_error_deg);
        s.max_view_error_deg = std::max(s.max_view_error_deg, *fs.view_error_deg);
      }
      s.frames.push_back(std::move(fs));
    }
    s.view_frames = static_cast<int>(view_errors.size());
    if (!view_errors.empty()) {
      const auto late = view_errors.begin() + static_cast<std::ptrdiff_t>(view_errors.size() / 2);
      s.mean_view_error_deg = std::accumulate(view_errors.begin(), view_errors.end(), 0.0) / view_errors.size();
      s.late_view_error_deg = std::accumulate(late, view_errors.end(), 0.0) / static_cast<double>(view_errors.end() - late);
      s.final_view_error_deg = view_errors.back();
    }
    score.stages.push_back(std::move(s));
  }
  return score;
}

}  // namespace hgpt

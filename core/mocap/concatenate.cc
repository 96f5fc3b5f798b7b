#include "core/mocap/concatenate.h"

#include <Eigen/Geometry>

#include <cmath>
#include <stdexcept>

#include "core/common/error.h"
#include "core/geometry/view_sphere.h"
#include "core/mocap/features.h"

namespace hgpt {
namespace {

// The ground-plane (x, z) vector v turned by `deg` about +Y.
Vec3 TurnAboutY(const Vec3& v, double deg) {
  return Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3::UnitY()) * v;
}

}  // namespace

ConcatenatedMotion ConcatenateMotions(const std::vector<Motion>& parts, int blend_frames) {
  if (parts.empty()) throw std::invalid_argument("ConcatenateMotions: no parts");
  if (blend_frames < 0) throw std::invalid_argument("ConcatenateMotions: blend_frames < 0");
  const Motion& first = parts.front();
  for (size_t p = 0; p < parts.size(); ++p) {
    const Motion& m = parts[p];
    if (!SameSkeleton(m.skeleton, first.skeleton)) throw InputError(m.source, "cannot join motions of different skeletons (another subject?)");
    if (std::abs(m.fps - first.fps) > 1e-9 * first.fps)
      throw InputError(m.source, "cannot join motions at different frame rates (" + std::to_string(m.fps) + " and " +
                                     std::to_string(first.fps) + " fps)");
    if (m.NumFrames() < blend_frames + 2)
      throw InputError(m.source, "a part of " + std::to_string(m.NumFrames()) + " frames is too short for a blend of " +
                                     std::to_string(blend_frames));
  }
  const FeatureSet layout = ExtractFeatures(first);
  std::vector<VecX> y;
  std::vector<double> heading;
  std::vector<Vec3> position;
  ConcatenatedMotion out;
  for (size_t p = 0; p < parts.size(); ++p) {
    const FeatureSet f = ExtractFeatures(parts[p]);
    if (f.names != layout.names) throw InputError(parts[p].source, "cannot join motions with other channels");
    const int n = static_cast<int>(f.y_all.rows());
    int overlap = 0;
    double turn = 0.0;
    Vec3 anchor = f.root[0].position_m;
    if (p > 0) {
      const int have = static_cast<int>(y.size());
      overlap = blend_frames;
      if (overlap > 0) {
        // Frame 0 of the part sits on frame have - overlap.
        turn = heading[have - overlap] - f.root[0].heading_deg;
        anchor = position[have - overlap];
      } else {
        // Frame 0 one step after the last frame (the last step repeated).
        const double d_heading = heading[have - 1] - heading[have - 2];
        turn = heading[have - 1] + d_heading - f.root[0].heading_deg;
        anchor = position[have - 1] + (position[have - 1] - position[have - 2]);
      }
    }
    out.part_start.push_back(static_cast<int>(y.size()) - overlap);
    for (int i = 0; i < n; ++i) {
      // The part's ground track, turned about its frame 0 and moved to the
      // anchor; its height stays its own.
      Vec3 ground = f.root[i].position_m - f.root[0].position_m;
      ground.y() = 0.0;
      Vec3 pos = anchor + TurnAboutY(ground, turn);
      pos.y() = f.root[i].position_m.y();
      const double h = f.root[i].heading_deg + turn;
      VecX row = f.y_all.row(i).transpose();
      if (i < overlap) {
        // Cross-fade with the frame already there.
        const int k = static_cast<int>(y.size()) - overlap + i;
        const double w = (i + 1.0) / (overlap + 1.0);
        for (int c = 0; c < row.size(); ++c) row(c) = y[k](c) + w * WrapDeg180(row(c) - y[k](c));
        y[k] = row;
        heading[k] = heading[k] + w * (h - heading[k]);
        position[k] = position[k] + w * (pos - position[k]);
        if (w >= 0.5) out.part_of_frame[k] = static_cast<int>(p);
        continue;
      }
      y.push_back(row);
      heading.push_back(h);
      position.push_back(pos);
      out.part_of_frame.push_back(static_cast<int>(p));
    }
  }
  out.motion.skeleton = first.skeleton;
  out.motion.fps = first.fps;
  for (const Motion& m : parts) out.motion.source += (out.motion.source.empty() ? "" : " + ") + m.source;
  out.motion.frames.resize(static_cast<int>(y.size()), first.skeleton.NumChannels());
  for (size_t i = 0; i < y.size(); ++i)
    out.motion.frames.row(static_cast<int>(i)) =
        FrameFromFeatures(first.skeleton, layout, y[i], heading[i], position[i]).transpose();
  return out;
}

}  // namespace hgpt
